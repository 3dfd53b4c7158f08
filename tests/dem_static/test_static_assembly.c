/* Issue 10, test 2 in small: a generated, settled, bonded assembly (paper A2 generator,
 * Table B1 micro-properties, 24 m x 16 m box, about 1000 particles, walls on three sides),
 * a circular cavity (radius 2 m, centre 8 m deep) removed at once (M1), against dynamic
 * relaxation of the same removal to 1e-8.
 *  - The static increment alone (dem_static_excavate) is a predictor here: around the cavity
 *    contacts open, close and start sliding, which the linearised steps do not settle (the
 *    iteration chatters); its field error is printed and checked only loosely (20 %).
 *  - static+dynamic (the predictor, then the dynamics to 1e-8) against the dynamic relaxation:
 *    surface Uy (top particle of every 1 m column) relative to the peak surface |Uy|, the
 *    field relative to its maximum. A frictional assembly whose contacts open and slide has
 *    no unique equilibrium: two dynamic relaxations (local damping 0.7 and 0.5) differ by
 *    1.7-1.8 % here, so the check is 3 times that spread (3.3-3.7 % seen), in fewer steps.
 *    Bonded, elastic cases (test_static_gravity) agree to 1e-5.
 *  - the static procedure alone to equilibrium (opts.reuse + opts.accel, what solver = static
 *    runs): one factorisation, then steps with it on the engine's true out-of-balance force,
 *    Anderson mixed, to ratio 1e-8; held to the same spread (4.4 % surface, 3.0 % field seen,
 *    60 steps; the same steps without the mixing stall near 1e-4).
 * Both copies come from the same seed (bitwise the same assembly) and are first brought to
 * the same static equilibrium (ratio 1e-12) so that only the removal differs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_assembly.h"
#include "doline/dem_static.h"

static dem_sim *make(void)
{
  dem_sim *s;
  dem_create(&s);
  dem_material m;
  dem_material_default(&m);
  dem_material_add(s, &m, NULL);
  dem_set_threads(s, 2);
  dem_assembly_params p;
  dem_assembly_params_default(&p);
  p.width = 24.0;
  p.height = 16.0;
  p.seed = 7;
  p.nthreads = 2;
  p.settle_ratio = 1e-5;
  dem_assembly_report r;
  int rc = dem_assembly_generate(s, &p, &r);
  if (rc) {
    fprintf(stderr, "generate: %s\n", doline_errmsg());
    dem_destroy(s);
    return NULL;
  }
  printf("assembly: %d particles, %d bonds, porosity %.3f, surface at %.2f m, %.1f s\n",
         r.particles, r.bonds, r.porosity, r.y_surface, r.seconds);
  return s;
}

/* max |a - b| and max |b| of the increments (field and surface Uy). */
static void compare(int nk, const double *x0, const double *y0, const double *xa,
                    const double *ya, const double *xb, const double *yb, const double *s0,
                    const double *sa, const double *sb, double *e, double *m, double *es,
                    double *ms)
{
  *e = *m = *es = *ms = 0.0;
  for (int k = 0; k < nk; k++) {
    double ux = xa[k] - x0[k], uy = ya[k] - y0[k], vx = xb[k] - x0[k], vy = yb[k] - y0[k];
    *e = fmax(*e, hypot(ux - vx, uy - vy));
    *m = fmax(*m, hypot(vx, vy));
  }
  for (int c = 0; c < 24; c++) {
    *es = fmax(*es, fabs(sa[c] - sb[c]));
    *ms = fmax(*ms, fabs(sb[c] - s0[c]));
  }
}

typedef struct zone {
  double x, y, r;
} zone;

static int in_zone(const dem_particle *p, void *ctx)
{
  const zone *z = ctx;
  return hypot(p->x - z->x, p->y - z->y) < z->r;
}

int main(void)
{
  dem_sim *a = make(), *b = make();
  CHECK(a && b);
  if (!a || !b)
    return check_report("test_static_assembly");
  dem_static_opts o;
  dem_static_opts_default(&o);
  o.iterations = 8;
  o.ratio = 1e-12;
  dem_static_report rep;
  CHECK(dem_static_solve(a, &o, &rep) == DOLINE_OK);
  printf("static equilibrium of the settled assembly: %d steps (%d factorisations), ratio %.2e -> "
         "%.2e; %d bonds, %d contacts, %d wall contacts; floating %d, regularised %d, mechanisms "
         "%d; slipping %d\n", rep.iterations, rep.nfactor, rep.ratio_before, rep.ratio_after,
         rep.nbonds, rep.ncontacts, rep.nwall, rep.nfloating, rep.nregularised, rep.nmechanism,
         rep.nslip);
  CHECK(dem_static_solve(b, &o, &rep) == DOLINE_OK);
  const int n = dem_particle_count(a);
  int *ids = malloc(sizeof(int) * n);
  dem_particle_ids(a, ids);
  double ytop = -1e30;
  for (int k = 0; k < n; k++) {
    dem_particle p;
    dem_particle_get(a, ids[k], &p);
    ytop = fmax(ytop, p.y + p.r);
  }
  zone z = {12.0, ytop - 8.0, 2.0};
  int *del = malloc(sizeof(int) * n), *keep = malloc(sizeof(int) * n), nd = 0, nk = 0;
  int top[24];
  double topy[24];
  for (int c = 0; c < 24; c++)
    top[c] = -1, topy[c] = -1e30;
  double wdel = 0.0;
  for (int k = 0; k < n; k++) {
    dem_particle p;
    dem_particle_get(a, ids[k], &p);
    if (in_zone(&p, &z)) {
      del[nd++] = ids[k];
      wdel += p.mass * 9.81;
      continue;
    }
    keep[nk++] = ids[k];
    int c = (int)floor(p.x);
    if (c >= 0 && c < 24 && p.y + p.r > topy[c])
      topy[c] = p.y + p.r, top[c] = ids[k];
  }
  double *x0 = malloc(sizeof(double) * nk), *y0 = malloc(sizeof(double) * nk);
  double *xa = malloc(sizeof(double) * nk), *ya = malloc(sizeof(double) * nk);
  double *xb = malloc(sizeof(double) * nk), *yb = malloc(sizeof(double) * nk);
  dem_get_field(a, DEM_X, nk, keep, x0);
  dem_get_field(a, DEM_Y, nk, keep, y0);
  double s0y[24];
  dem_get_field(a, DEM_Y, 24, top, s0y);
  CHECK(dem_static_excavate(a, nd, del, &o, &rep) == DOLINE_OK);
  printf("cavity: %d particles removed (weight %.4e N), load (%.3e, %.4e) N; static: %d steps, %d "
         "factorisations, ratio %.2e, %.3f s (assembly %.3f, analysis %.3f, factorisation %.3f); "
         "regularised %d, mechanisms %d, slipping %d, opened %d, closed %d\n", nd, wdel,
         rep.load_fx, rep.load_fy, rep.iterations, rep.nfactor, rep.ratio_after,
         rep.t_assemble + rep.t_analyze + rep.t_factorize + rep.t_solve + rep.t_apply,
         rep.t_assemble, rep.t_analyze, rep.t_factorize, rep.nregularised, rep.nmechanism,
         rep.nslip, rep.nopened, rep.nclosed);
  CHECK_REL(rep.load_fy, wdel, 1e-6);
  dem_get_field(a, DEM_X, nk, keep, xa);
  dem_get_field(a, DEM_Y, nk, keep, ya);
  double sa[24], sb[24];
  dem_get_field(a, DEM_Y, 24, top, sa);
  int ndel = 0;
  CHECK(dem_particles_delete_if(b, in_zone, &z, &ndel) == DOLINE_OK && ndel == nd);
  double ratio = 0.0;
  const int64_t b0 = dem_step(b);
  CHECK(dem_cycle_to_equilibrium(b, 1e-8, 5000000, &ratio) == DOLINE_OK);
  const int64_t dyn_steps = dem_step(b) - b0;
  dem_get_field(b, DEM_X, nk, keep, xb);
  dem_get_field(b, DEM_Y, nk, keep, yb);
  dem_get_field(b, DEM_Y, 24, top, sb);
  double e, m, es, ms;
  compare(nk, x0, y0, xa, ya, xb, yb, s0y, sa, sb, &e, &m, &es, &ms);
  printf("static alone vs dynamic relaxation to 1e-8 (%lld steps): surface Uy %.3e of the peak "
         "surface |Uy| %.4e m (above the cavity: static %.4e, dynamic %.4e m); field %.3e of the "
         "max %.4e m\n", (long long)dyn_steps, es / ms, ms, sa[12] - s0y[12], sb[12] - s0y[12],
         e / m, m);
  CHECK(e <= 0.2 * m); /* a predictor: contacts opening/closing and sliding are left to the dynamics */
  /* static+dynamic: the dynamics from the static prediction to the same ratio */
  const int64_t a0 = dem_step(a);
  CHECK(dem_cycle_to_equilibrium(a, 1e-8, 5000000, &ratio) == DOLINE_OK);
  const int64_t sd_steps = dem_step(a) - a0;
  dem_get_field(a, DEM_X, nk, keep, xa);
  dem_get_field(a, DEM_Y, nk, keep, ya);
  dem_get_field(a, DEM_Y, 24, top, sa);
  compare(nk, x0, y0, xa, ya, xb, yb, s0y, sa, sb, &e, &m, &es, &ms);
  printf("static+dynamic (%lld dynamic steps after the predictor, against %lld from the removal) "
         "vs dynamic: surface Uy %.3e of the peak surface |Uy|; field %.3e of the max\n",
         (long long)sd_steps, (long long)dyn_steps, es / ms, e / m);
  /* path dependence: the same removal relaxed dynamically along another path (local damping
   * 0.5 instead of 0.7) */
  double e2, m2, es2, ms2;
  {
    dem_sim *c = make();
    CHECK(dem_static_solve(c, &o, &rep) == DOLINE_OK);
    CHECK(dem_particles_delete_if(c, in_zone, &z, &ndel) == DOLINE_OK && ndel == nd);
    dem_set_damping(c, 0.5);
    CHECK(dem_cycle_to_equilibrium(c, 1e-8, 5000000, &ratio) == DOLINE_OK);
    double *xc = malloc(sizeof(double) * nk), *yc = malloc(sizeof(double) * nk), sc[24];
    dem_get_field(c, DEM_X, nk, keep, xc);
    dem_get_field(c, DEM_Y, nk, keep, yc);
    dem_get_field(c, DEM_Y, 24, top, sc);
    compare(nk, x0, y0, xc, yc, xb, yb, s0y, sc, sb, &e2, &m2, &es2, &ms2);
    printf("dynamic (damping 0.5) vs dynamic (0.7): surface Uy %.3e of the peak; field %.3e of the max\n",
           es2 / ms2, e2 / m2);
    free(xc);
    free(yc);
    dem_destroy(c);
  }
  /* a frictional assembly has no unique equilibrium: static+dynamic is held to the spread of
   * two dynamic paths (x 3), or 1 %, whichever is larger */
  CHECK(es / ms <= fmax(0.01, 3.0 * es2 / ms2));
  CHECK(e / m <= fmax(0.01, 3.0 * e2 / m2));
  CHECK(sd_steps < dyn_steps);
  /* the static procedure on its own to equilibrium (opts.reuse + opts.accel: one
   * factorisation, then steps with it and the engine's true out-of-balance force, Anderson
   * mixed): it must reach the dynamic relaxation's ratio, and land within the path spread */
  {
    dem_sim *c = make();
    CHECK(dem_static_solve(c, &o, &rep) == DOLINE_OK);
    CHECK(dem_particles_delete_if(c, in_zone, &z, &ndel) == DOLINE_OK && ndel == nd);
    dem_static_opts q;
    dem_static_opts_default(&q);
    q.reuse = 1;
    q.accel = 10;
    q.iterations = 100;
    q.ratio = 1e-8;
    CHECK(dem_static_solve(c, &q, &rep) == DOLINE_OK);
    double *xc = malloc(sizeof(double) * nk), *yc = malloc(sizeof(double) * nk), sc[24];
    dem_get_field(c, DEM_X, nk, keep, xc);
    dem_get_field(c, DEM_Y, nk, keep, yc);
    dem_get_field(c, DEM_Y, 24, top, sc);
    double e3, m3, es3, ms3;
    compare(nk, x0, y0, xc, yc, xb, yb, s0y, sc, sb, &e3, &m3, &es3, &ms3);
    /* the engine's own ratio of the state left: one step from rest */
    CHECK(dem_cycle(c, 1) == DOLINE_OK);
    printf("static (reuse, Anderson 10): %d steps, %d factorisation, ratio %.2e (engine, one step "
           "later: %.2e), vs dynamic: surface Uy %.3e of the peak, field %.3e of the max\n",
           rep.iterations, rep.nfactor, rep.ratio_after, dem_solve_ratio(c), es3 / ms3, e3 / m3);
    CHECK(rep.nfactor == 1);
    CHECK(rep.ratio_after <= 1e-8);
    CHECK(dem_solve_ratio(c) <= 1e-7);
    CHECK(es3 / ms3 <= fmax(0.01, 3.0 * es2 / ms2));
    CHECK(e3 / m3 <= fmax(0.01, 3.0 * e2 / m2));
    free(xc);
    free(yc);
    dem_destroy(c);
  }
  free(ids), free(del), free(keep), free(x0), free(y0), free(xa), free(ya), free(xb), free(yb);
  dem_destroy(a);
  dem_destroy(b);
  return check_report("test_static_assembly");
}
