/* dem/voids_driver.c: M1-M4 (paper B1) through caller-supplied equilibrium callbacks
 * (doline/dem_voids.h); the zone tests and bond removal are dem/voids.c's. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "doline/dem_voids.h"
#include "doline/io.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct drv {
  dem_sim *sim;
  const dem_void_params *p;
  const dem_void_driver *d;
  dem_void_report *rep;
  int noconv, k, n;
} drv;

static int settle(drv *v)
{
  int rc = v->d->changed ? v->d->changed(v->d->ctx) : DOLINE_OK;
  if (rc)
    return rc;
  double ratio = NAN;
  int64_t steps = 0;
  rc = v->d->equilibrate(v->d->ctx, v->p->ratio, v->p->max_steps, &ratio, &steps);
  v->rep->rounds++;
  v->rep->steps += steps;
  v->rep->ratio = ratio;
  if (rc == DOLINE_ENOCONV) {
    v->noconv = 1;
    v->rep->converged = 0;
    doline_error_clear();
    rc = DOLINE_OK;
  }
  if (!rc && v->d->progress)
    v->d->progress(v->d->ctx, ++v->k, v->n);
  return rc;
}

/* Particles (IDs, original radii) whose centre lies in the zone scaled by sc, now. */
static int scaled_ids(dem_sim *sim, const dem_zone *z, double sc, const int *all, int nall, int *ids, int *n)
{
  int c = 0;
  for (int q = 0; q < nall; q++) {
    dem_particle pp;
    if (dem_particle_get(sim, all[q], &pp)) {
      doline_error_clear(); /* deleted earlier */
      continue;
    }
    if (dem_zone_contains_scaled(z, sc, pp.x, pp.y))
      ids[c++] = all[q];
  }
  *n = c;
  return DOLINE_OK;
}

int dem_void_install(dem_sim *sim, const dem_zone *z, dem_void_method method, const dem_void_params *p,
                     const dem_void_driver *d, dem_void_report *rep)
{
  dem_void_report local;
  if (!rep)
    rep = &local;
  memset(rep, 0, sizeof *rep);
  rep->converged = 1;
  double t0 = doline_clock_seconds();
  int rc = dem_zone_check(z);
  if (rc)
    return rc;
  if (!d || !d->equilibrate)
    return doline_error(DOLINE_EINVAL, "dem: void installation needs an equilibrium callback");
  if (method < DEM_VOID_M1 || method > DEM_VOID_M4)
    return doline_error(DOLINE_EINVAL, "dem: void method %d unknown (1-4 for M1-M4)", (int)method);
  if (!p || p->increments < 1 || p->reductions < 1 || !(p->factor > 0.0 && p->factor < 1.0) || !(p->ratio > 0.0) ||
      p->max_steps < 0)
    return doline_error(DOLINE_EINVAL, "dem: void parameters invalid (increments >= 1, reductions >= 1, factor in (0, 1), ratio > 0, step cap >= 0)");
  int inc = method == DEM_VOID_M2 || method == DEM_VOID_M4 ? p->increments : 1;
  drv v = {sim, p, d, rep, 0, 0, 0};
  v.n = method <= DEM_VOID_M2 ? inc : inc * p->reductions;
  /* Candidates: every particle in the whole zone now (a scaled zone lies inside it). */
  int n0 = 0;
  if ((rc = dem_zone_particles(sim, z, NULL, 0, &n0, NULL)))
    return rc;
  int *all = malloc(sizeof(int) * (size_t)(n0 + 1)), *ids = malloc(sizeof(int) * (size_t)(n0 + 1));
  double *r0 = malloc(sizeof(double) * (size_t)(n0 + 1)), *rr = malloc(sizeof(double) * (size_t)(n0 + 1));
  unsigned char *done = calloc((size_t)n0 + 1, 1);
  if (!all || !ids || !r0 || !rr || !done) {
    rc = doline_error(DOLINE_ENOMEM, "dem: cannot allocate the void lists (%d particles)", n0);
    goto out;
  }
  int nall = 0;
  if ((rc = dem_zone_particles(sim, z, all, n0, &nall, NULL)) || (rc = dem_get_field(sim, DEM_RADIUS, nall, all, r0)))
    goto out;
  for (int k = 1; k <= inc && !rc; k++) {
    double sc = sqrt((double)k / inc);
    int n = 0;
    if (method <= DEM_VOID_M2) {
      scaled_ids(sim, z, k == inc ? 1.0 : sc, all, nall, ids, &n);
      double a = 0.0;
      if (n && (rc = dem_get_field(sim, DEM_RADIUS, n, ids, rr)))
        break;
      for (int q = 0; q < n; q++)
        a += M_PI * rr[q] * rr[q];
      if (n && (rc = dem_particles_delete(sim, n, ids)))
        break;
      rep->removed += n;
      rep->area += a;
      rc = settle(&v);
      continue;
    }
    /* M3/M4: this increment's particles (not reduced before), their slots in all[] */
    int *slot = malloc(sizeof(int) * (size_t)(nall + 1));
    if (!slot) {
      rc = doline_error(DOLINE_ENOMEM, "dem: cannot allocate the increment");
      break;
    }
    for (int q = 0; q < nall; q++) {
      dem_particle pp;
      if (done[q] || dem_particle_get(sim, all[q], &pp))
        continue;
      if (k == inc || dem_zone_contains_scaled(z, sc, pp.x, pp.y)) {
        slot[n] = q;
        ids[n++] = all[q];
        done[q] = 1;
      }
    }
    int nb = 0;
    if ((rc = dem_bonds_remove_of(sim, n, ids, &nb))) {
      free(slot);
      break;
    }
    rep->bonds_removed += nb;
    rep->removed += n;
    double f = 1.0;
    for (int st = 0; st < p->reductions && !rc; st++) {
      f *= p->factor;
      for (int q = 0; q < n; q++)
        rr[q] = r0[slot[q]] * f;
      if (n && (rc = dem_set_field(sim, DEM_RADIUS, n, ids, rr)))
        break;
      rc = settle(&v);
    }
    for (int q = 0; q < n; q++)
      rep->area += M_PI * r0[slot[q]] * r0[slot[q]] * (1.0 - f * f);
    free(slot);
  }
  if (!rc && method >= DEM_VOID_M3 && p->delete_reduced) {
    /* the reduced particles go too, with the area they kept (their radii now, as M1/M2) */
    double rem = 0.0;
    int n = 0;
    for (int q = 0; q < nall; q++) {
      dem_particle pp;
      if (!done[q] || dem_particle_get(sim, all[q], &pp)) {
        doline_error_clear();
        continue;
      }
      ids[n++] = all[q];
    }
    if (n && (rc = dem_get_field(sim, DEM_RADIUS, n, ids, rr)) == DOLINE_OK)
      for (int q = 0; q < n; q++)
        rem += M_PI * rr[q] * rr[q];
    if (n && !rc && !(rc = dem_particles_delete(sim, n, ids))) {
      rep->area += rem;
      if (d->changed)
        rc = d->changed(d->ctx);
    }
  }
out:
  free(all);
  free(ids);
  free(r0);
  free(rr);
  free(done);
  rep->seconds = doline_clock_seconds() - t0;
  if (!rc && v.noconv)
    return doline_error(DOLINE_ENOCONV, "dem: M%d: an equilibrium hit its cap of %lld steps (last ratio %.3g)", (int)method,
                        (long long)p->max_steps, rep->ratio);
  return rc;
}
