/* dem/assembly.c: generation of a gravity-loaded bonded assembly (paper A2) and material
 * layers. The procedure and its choices are described in doline/dem_assembly.h:
 * reduced-radius random sequential placement (GSL mt19937), radius expansion in a private
 * closed box, gravity settling at low friction in the caller's sim (three walls, open top),
 * layers, bonding, bonded equilibrium. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "dem_internal.h"
#include "doline/dem_assembly.h"
#include "doline/dem_measure.h"
#include "doline/dem_static.h"
#include "doline/io.h"

/* dem/assembly_deposit.c */
int dem_assembly_deposit_(gsl_rng *rng, double x0, double y0, double width, int n, const double *r,
                          double rmax, double *x, double *y, int *nstuck);

void dem_assembly_params_default(dem_assembly_params *p)
{
  memset(p, 0, sizeof *p);
  p->width = 100.0;
  p->height = 60.0;
  p->rmin = 0.24;
  p->rmax = 0.40;
  p->porosity = 0.2;
  p->seed = 1;
  p->material = 0;
  p->wall_emod = 5e9;
  p->wall_kratio = 2.5;
  p->wall_friction = 0.01;
  p->settle_friction = -1.0;
  p->timestep_safety = 0.5;
  p->gap = 0.021 * 0.24;
  p->gravity = 9.81;
  p->damping = 0.7;
  p->relax_stages = 4;
  p->relax_ratio = 1e-4;
  p->relax_steps = 10000;
  p->settle_ratio = 1e-6;
  p->settle_steps = 2000000;
  p->bond = 1;
  p->bonded_ratio = 1e-5;
  p->bonded_steps = 1000000;
  p->density_scaling = 0;
  p->nthreads = 0;
  p->placement = DEM_PLACE_EXPAND;
  p->settle_static = 0;
}

int dem_layers_assign(dem_sim *s, const dem_layer *layers, int nl, double y_ref, int *counts)
{
  if (nl <= 0 || !layers)
    return doline_error(DOLINE_EINVAL, "dem: no layers given");
  for (int l = 0; l < nl; l++) {
    if (!(layers[l].bottom > layers[l].top))
      return doline_error(DOLINE_EINVAL, "dem: layer %d: bottom depth %g m must exceed top %g m",
                          l, layers[l].bottom, layers[l].top);
    if (layers[l].material < 0 || layers[l].material >= s->nmat)
      return doline_error(DOLINE_EINVAL, "dem: layer %d: no material %d (have %d)", l,
                          layers[l].material, s->nmat);
  }
  dem_particles *p = &s->p;
  int *lay = malloc(sizeof(int) * (size_t)(p->n > 0 ? p->n : 1));
  if (!lay)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the layer map");
  for (int i = 0; i < p->n; i++) {
    double d = y_ref - p->y[i];
    lay[i] = -1;
    for (int l = 0; l < nl; l++)
      if (d >= layers[l].top && d < layers[l].bottom) {
        lay[i] = l;
        break;
      }
    if (lay[i] < 0) {
      int id = p->id[i];
      double y = p->y[i];
      free(lay);
      return doline_error(DOLINE_EINVAL,
                          "dem: particle %d at depth %g m (y = %g m) lies in no layer", id, d, y);
    }
  }
  if (counts)
    memset(counts, 0, sizeof(int) * (size_t)nl);
  int changed = 0;
  for (int i = 0; i < p->n; i++) {
    int m = layers[lay[i]].material;
    if (counts)
      counts[lay[i]]++;
    if (p->mat[i] != m) {
      p->mat[i] = m;
      dem_update_mass(s, i);
      changed = 1;
    }
  }
  free(lay);
  if (changed)
    s->dirty = 1; /* pair mixes and stiffnesses are rebuilt */
  return DOLINE_OK;
}

static int check_params(const dem_sim *s, const dem_assembly_params *p)
{
  if (!(p->width > 0.0) || !(p->height > 0.0) || !isfinite(p->width + p->height + p->x0 + p->y0))
    return doline_error(DOLINE_EINVAL, "dem: assembly box %g m x %g m must be positive", p->width,
                        p->height);
  if (!(p->rmin > 0.0) || !(p->rmax >= p->rmin))
    return doline_error(DOLINE_EINVAL, "dem: radius range [%g, %g] m invalid", p->rmin, p->rmax);
  if (!(4.0 * p->rmax < p->width) || !(4.0 * p->rmax < p->height))
    return doline_error(DOLINE_EINVAL, "dem: box %g m x %g m too small for radius %g m", p->width,
                        p->height, p->rmax);
  if (!(p->porosity >= 0.12 && p->porosity < 0.9))
    return doline_error(DOLINE_ERANGE,
                        "dem: target porosity %g must be in [0.12, 0.9) (denser than random close "
                        "packing cannot be placed)", p->porosity);
  if (s->nmat == 0)
    return doline_error(DOLINE_EINVAL, "dem: add the materials before generating an assembly");
  if (s->p.n != 0)
    return doline_error(DOLINE_EINVAL, "dem: the sim already holds %d particles", s->p.n);
  if (p->nlayers == 0 && (p->material < 0 || p->material >= s->nmat))
    return doline_error(DOLINE_EINVAL, "dem: no material %d (have %d)", p->material, s->nmat);
  if (p->nlayers < 0 || (p->nlayers > 0 && !p->layers))
    return doline_error(DOLINE_EINVAL, "dem: %d layers but no layer array", p->nlayers);
  if (!(p->wall_emod > 0.0) || !(p->wall_kratio > 0.0) || !(p->wall_friction >= 0.0) ||
      !(p->timestep_safety > 0.0 && p->timestep_safety <= 1.0))
    return doline_error(DOLINE_ERANGE, "dem: wall modulus %g Pa, ratio %g, friction %g, time step "
                        "safety %g invalid", p->wall_emod, p->wall_kratio, p->wall_friction,
                        p->timestep_safety);
  if (!(p->gap >= 0.0) || !(p->gravity >= 0.0) || !(p->damping >= 0.0 && p->damping < 1.0))
    return doline_error(DOLINE_ERANGE, "dem: gap %g m, gravity %g m/s^2, damping %g invalid", p->gap,
                        p->gravity, p->damping);
  if (p->relax_stages < 1 || !(p->relax_ratio > 0.0) || p->relax_steps < 0 ||
      !(p->settle_ratio > 0.0) || p->settle_steps < 0 || !(p->bonded_ratio > 0.0) ||
      p->bonded_steps < 0)
    return doline_error(DOLINE_ERANGE, "dem: relaxation stages, ratio targets and step caps must "
                                       "be positive");
  if (p->settle_static != 0 && p->settle_static != 1)
    return doline_error(DOLINE_EINVAL, "dem: settle_static %d must be 0 or 1", p->settle_static);
  if (p->settle_hook && (p->settle_hook_steps < 0 || p->settle_hook_steps % 10))
    return doline_error(DOLINE_EINVAL, "dem: settle_hook_steps %lld must be a multiple of 10 (the "
                        "equilibrium-check interval)", (long long)p->settle_hook_steps);
  if (p->placement != DEM_PLACE_EXPAND && p->placement != DEM_PLACE_DEPOSIT)
    return doline_error(DOLINE_EINVAL, "dem: placement %d unknown (allowed: %d expand, %d deposit)",
                        p->placement, DEM_PLACE_EXPAND, DEM_PLACE_DEPOSIT);
  return DOLINE_OK;
}

/* Random sequential addition of disks of radii s r[k] in the box (inset by s r), no overlap,
 * up to `tries` positions per disk; a disk that finds no free spot takes its least-overlapping
 * candidate (counted). Cell grid of size 2 s rmax. Deterministic for a given RNG state. */
static int rsa_place(gsl_rng *rng, const dem_assembly_params *p, int n, const double *r, double sc,
                     double *x, double *y, int *noverlap)
{
  const double cell = 2.0 * sc * p->rmax;
  const int nx = (int)(p->width / cell) + 1, ny = (int)(p->height / cell) + 1;
  int *head = malloc(sizeof(int) * (size_t)nx * (size_t)ny), *next = malloc(sizeof(int) * (size_t)n);
  if (!head || !next) {
    free(head), free(next);
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the placement grid");
  }
  for (int c = 0; c < nx * ny; c++)
    head[c] = -1;
  const int tries = 60;
  int bad = 0;
  for (int k = 0; k < n; k++) {
    const double rk = sc * r[k];
    double bx = 0, by = 0, bov = INFINITY;
    for (int t = 0; t < tries; t++) {
      double cx = p->x0 + rk + (p->width - 2.0 * rk) * gsl_rng_uniform(rng);
      double cy = p->y0 + rk + (p->height - 2.0 * rk) * gsl_rng_uniform(rng);
      int ix = (int)((cx - p->x0) / cell), iy = (int)((cy - p->y0) / cell);
      double worst = 0.0;
      for (int jy = iy - 1; jy <= iy + 1; jy++)
        for (int jx = ix - 1; jx <= ix + 1; jx++) {
          if (jx < 0 || jy < 0 || jx >= nx || jy >= ny)
            continue;
          for (int q = head[jy * nx + jx]; q >= 0; q = next[q]) {
            double dx = x[q] - cx, dy = y[q] - cy, rs = rk + sc * r[q];
            double d2 = dx * dx + dy * dy;
            if (d2 < rs * rs) {
              double ov = rs - sqrt(d2);
              if (ov > worst)
                worst = ov;
            }
          }
        }
      if (worst < bov) {
        bov = worst;
        bx = cx;
        by = cy;
        if (worst == 0.0)
          break;
      }
    }
    if (bov > 0.0)
      bad++;
    x[k] = bx;
    y[k] = by;
    int c = (int)((bx - p->x0) / cell) + nx * (int)((by - p->y0) / cell);
    next[k] = head[c];
    head[c] = k;
  }
  free(head), free(next);
  *noverlap = bad;
  return DOLINE_OK;
}

static int add_box_walls(dem_sim *s, const dem_assembly_params *p, int lid, int *idx)
{
  dem_wall w;
  memset(&w, 0, sizeof w);
  w.emod = p->wall_emod;
  w.kratio = p->wall_kratio;
  w.friction = p->wall_friction;
  const double X0 = p->x0, X1 = p->x0 + p->width, Y0 = p->y0, Y1 = p->y0 + p->height;
  /* the side walls reach above the box: settling particles never pass their ends */
  const double top = Y1 + 0.5 * p->height;
  double seg[4][4] = {{X0, Y0, X0, top}, {X1, Y0, X1, top}, {X0, Y0, X1, Y0}, {X0, Y1, X1, Y1}};
  for (int k = 0; k < 3 + (lid ? 1 : 0); k++) {
    w.x0 = seg[k][0], w.y0 = seg[k][1], w.x1 = seg[k][2], w.y1 = seg[k][3];
    int rc = dem_wall_add(s, &w, idx ? &idx[k] : NULL);
    if (rc)
      return rc;
  }
  return DOLINE_OK;
}

/* Mean overlap of the touching pairs over the mean radius (0 if none touch). */
static double mean_overlap(const dem_sim *q)
{
  const dem_particles *p = &q->p;
  double sum = 0.0, rs = 0.0;
  int c = 0;
  for (int k = 0; k < q->pr.n; k++) {
    int i = q->pr.i[k], j = q->pr.j[k];
    double d = hypot(p->x[j] - p->x[i], p->y[j] - p->y[i]), ov = p->r[i] + p->r[j] - d;
    if (ov > 0.0)
      sum += ov, c++;
  }
  for (int i = 0; i < p->n; i++)
    rs += p->r[i];
  return c && rs > 0.0 ? (sum / c) / (rs / p->n) : 0.0;
}

/* Radius expansion in a private closed box: returns relaxed positions in x, y. */
static int relax_private(const dem_sim *user, const dem_assembly_params *p, int n, const double *r,
                         double sc, double *x, double *y, dem_phase_report *rep)
{
  dem_sim *q = NULL;
  int rc = dem_create(&q);
  if (rc)
    return rc;
  dem_material m = user->mat[p->nlayers > 0 ? p->layers[0].material : p->material];
  m.friction = 0.0;  /* frictionless: the densest, most uniform relaxation */
  m.damp_n = 0.7;    /* dashpots speed up the removal of the overlap energy */
  m.damp_s = 0.0;
  m.anneal = 0;
  dem_assembly_params pw = *p;
  pw.wall_friction = 0.0;
  /* the lid 5 % above the box top: the relaxation stays clear of jamming (porosity 0.24 in the
   * private box for n = 0.2), where overlaps would relax slowly and lock in stresses */
  pw.height = 1.05 * p->height;
  if ((rc = dem_material_add(q, &m, NULL)) || (rc = dem_set_damping(q, p->damping)) ||
      (rc = dem_set_gap(q, p->gap)) || (rc = dem_set_timestep_safety(q, p->timestep_safety)) ||
      (rc = add_box_walls(q, &pw, 1, NULL)))
    goto out;
  if (p->nthreads > 0 && (rc = dem_set_threads(q, p->nthreads)))
    goto out;
  for (int k = 0; k < n; k++)
    if ((rc = dem_particle_add(q, x[k], y[k], sc * r[k], 0, NULL)))
      goto out;
  double *rr = malloc(sizeof(double) * (size_t)n), *zero = calloc((size_t)n, sizeof(double));
  if (!rr || !zero) {
    free(rr), free(zero);
    rc = doline_error(DOLINE_ENOMEM, "dem: cannot allocate the relaxation buffers");
    goto out;
  }
  rep->converged = 1;
  for (int st = 1; st <= p->relax_stages && !rc; st++) {
    double f = sc + (1.0 - sc) * (double)st / p->relax_stages;
    for (int k = 0; k < n; k++)
      rr[k] = f * r[k]; /* IDs 0..n-1 in order */
    if ((rc = dem_set_field(q, DEM_RADIUS, n, NULL, rr)))
      break;
    /* cycle until the mean overlap is below relax_ratio x mean radius (far from jamming the
     * overlaps vanish; the solve ratio means nothing without gravity and with no contacts) */
    int64_t s0 = dem_step(q);
    double ov = INFINITY;
    while (dem_step(q) - s0 < p->relax_steps) {
      if ((rc = dem_cycle(q, 100)))
        break;
      ov = mean_overlap(q);
      if (ov <= p->relax_ratio)
        break;
    }
    if (rc)
      break;
    if (ov > p->relax_ratio)
      rep->converged = 0;
    rep->steps += dem_step(q) - s0;
    rep->ratio = ov;
    /* calm: the next stage starts at rest */
    if ((rc = dem_set_field(q, DEM_VX, n, NULL, zero)) || (rc = dem_set_field(q, DEM_VY, n, NULL, zero)) ||
        (rc = dem_set_field(q, DEM_OMEGA, n, NULL, zero)))
      break;
  }
  if (!rc)
    rc = dem_get_field(q, DEM_X, n, NULL, x);
  if (!rc)
    rc = dem_get_field(q, DEM_Y, n, NULL, y);
  free(rr), free(zero);
out:
  dem_destroy(q);
  return rc;
}

static double top_of(const dem_sim *s)
{
  double t = -INFINITY;
  for (int i = 0; i < s->p.n; i++)
    t = fmax(t, s->p.y[i] + s->p.r[i]);
  return t;
}

/* Mean height of the surface profile away from the walls (one Rmax bin each side skipped). */
static int surface_mean(const dem_sim *s, const dem_assembly_params *p, double *ys)
{
  int nb = (int)(p->width / (2.0 * p->rmax));
  double *prof = malloc(sizeof(double) * (size_t)(nb > 0 ? nb : 1));
  if (!prof)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the surface profile");
  double sum = 0.0;
  int cnt = 0;
  dem_surface_profile(s, p->x0, p->x0 + p->width, nb, prof);
  for (int k = 1; k < nb - 1; k++)
    if (isfinite(prof[k]))
      sum += prof[k], cnt++;
  free(prof);
  *ys = cnt ? sum / cnt : top_of(s);
  return DOLINE_OK;
}

static int assign_all(dem_sim *s, const dem_assembly_params *p, double y_ref)
{
  if (p->nlayers > 0)
    return dem_layers_assign(s, p->layers, p->nlayers, y_ref, NULL);
  dem_layer all = {-INFINITY, INFINITY, p->material};
  return dem_layers_assign(s, &all, 1, y_ref, NULL);
}

static int cycle_phase(dem_sim *s, double target, int64_t cap, dem_phase_report *ph)
{
  double t0 = doline_clock_seconds();
  int64_t s0 = dem_step(s);
  double ratio = 0.0;
  int rc = dem_cycle_to_equilibrium(s, target, cap, &ratio);
  ph->steps = dem_step(s) - s0;
  ph->seconds = doline_clock_seconds() - t0;
  ph->ratio = ratio;
  ph->converged = rc == DOLINE_OK;
  return rc;
}

/* Puts the caller's materials back (anneal 0: with annealing off, as until the bonds are
 * installed); returns rc, or the first error of doing so when rc is 0. */
static int restore_materials(dem_sim *s, const dem_material *saved, int anneal, int rc)
{
  for (int m = 0; m < s->nmat; m++) {
    dem_material mm = saved[m];
    if (!anneal)
      mm.anneal = 0;
    int e = dem_material_set(s, m, &mm);
    if (e && !rc)
      rc = e;
  }
  return rc;
}

/* Step 3 from its settling cycles on, then step 4: the part of the generation that
 * dem_assembly_resume continues. The sim holds the settling copies of the materials, saved[]
 * the caller's, which are back in the sim when this returns (also on an error). rep->seconds
 * and rep->settle (steps, seconds) hold what was spent before the call. */
static int settle_finish(dem_sim *s, const dem_assembly_params *p, const dem_material *saved,
                         dem_assembly_report *rep)
{
  const double t_start = doline_clock_seconds() - rep->seconds, t_settle = doline_clock_seconds() - rep->settle.seconds;
  const int64_t s0 = dem_step(s) - rep->settle.steps;
  const int64_t hs = p->settle_hook ? p->settle_hook_steps : 0;
  int rc, restore = 1;
  double ratio = 0.0;
  /* in chunks of hs steps between the hook calls; the engine checks the ratio every 10 steps
   * from the start of each call, so chunks of a multiple of 10 check on the same steps */
  for (;;) {
    int64_t left = p->settle_steps - (dem_step(s) - s0);
    int64_t chunk = hs > 0 && hs < left ? hs : left;
    rc = dem_cycle_to_equilibrium(s, p->settle_ratio, chunk > 0 ? chunk : 0, &ratio);
    rep->settle.steps = dem_step(s) - s0;
    rep->settle.ratio = ratio;
    rep->settle.seconds = doline_clock_seconds() - t_settle;
    if (rc != DOLINE_ENOCONV || chunk >= left)
      break;
    rep->seconds = doline_clock_seconds() - t_start;
    if ((rc = p->settle_hook(p->settle_hook_ctx, s, rep)))
      break;
  }
  if (rc == DOLINE_ENOCONV)
    rc = doline_error(DOLINE_ENOCONV, "dem: settling: solve ratio %.3g above %.3g after %lld steps",
                      ratio, p->settle_ratio, (long long)rep->settle.steps);
  rep->settle.converged = rc == DOLINE_OK;
  /* friction restored; annealing only after the bonds are installed (step 4) */
  rc = restore_materials(s, saved, 0, rc);
  const int settle_rc = rc;
  rc = DOLINE_OK;

  /* bulk figures of the settled assembly (also when settling hit its cap) */
  {
    if ((rc = surface_mean(s, p, &rep->y_surface)))
      goto out;
    rep->y_top = top_of(s);
    double a2 = 0.0, mass = 0.0;
    for (int i = 0; i < s->p.n; i++) {
      a2 += M_PI * s->p.r[i] * s->p.r[i];
      mass += s->p.m[i];
    }
    double vol = p->width * (rep->y_surface - p->y0);
    rep->porosity = 1.0 - a2 / vol;
    rep->bulk_density = mass / vol;
  }
  if (settle_rc) {
    rc = settle_rc; /* its message is still the last one recorded */
    goto out;
  }

  /* 4. final layers, friction restored (above), bonds, bonded equilibrium */
  double t0 = doline_clock_seconds();
  if ((rc = assign_all(s, p, rep->y_top)))
    goto out;
  if (p->bond) {
    if ((rc = dem_bonds_install(s, p->gap, &rep->bonds)))
      goto out;
    /* annealing from now on: failed bonds may re-form (B5.1 step 2) */
    restore = 0;
    for (int m = 0; m < s->nmat; m++)
      if ((rc = dem_material_set(s, m, &saved[m])))
        goto out;
  }
  rc = cycle_phase(s, p->bonded_ratio, p->bonded_steps, &rep->bonded);
  rep->bonded.seconds = doline_clock_seconds() - t0;
  rep->bonds_intact = dem_bond_count(s);
  if (p->density_scaling)
    dem_set_density_scaling(s, 0);
out:
  /* the caller's materials as given (annealing too), also after an early exit */
  if (restore)
    rc = restore_materials(s, saved, 1, rc);
  rep->seconds = doline_clock_seconds() - t_start;
  return rc;
}

int dem_assembly_generate(dem_sim *s, const dem_assembly_params *p, dem_assembly_report *rep)
{
  dem_assembly_report local;
  if (!rep)
    rep = &local;
  memset(rep, 0, sizeof *rep);
  int rc = check_params(s, p);
  if (rc)
    return rc;
  double t_start = doline_clock_seconds(), t0 = t_start;
  int restore = 0; /* 1 while the sim's materials are the settling copies */

  /* 1. radii to the target solid area, reduced-radius placement */
  doline_gsl_begin(); /* no abort on a failed allocation (doline/error.h) */
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  doline_gsl_end();
  if (!rng)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the random number generator");
  gsl_rng_set(rng, p->seed);
  const double solid = (1.0 - p->porosity) * p->width * p->height;
  const double rm = 0.5 * (p->rmin + p->rmax);
  int cap = (int)(solid / (M_PI * p->rmin * p->rmin)) + 16, n = 0;
  double *r = malloc(sizeof(double) * (size_t)cap), *x = malloc(sizeof(double) * (size_t)cap),
         *y = malloc(sizeof(double) * (size_t)cap);
  dem_material *saved = malloc(sizeof(dem_material) * (size_t)s->nmat);
  if (!r || !x || !y || !saved) {
    rc = doline_error(DOLINE_ENOMEM, "dem: cannot allocate %d particles", cap);
    goto out;
  }
  double area = 0.0;
  (void)rm;
  while (n < cap) {
    double rk = p->rmin + (p->rmax - p->rmin) * gsl_rng_uniform(rng);
    if (area + M_PI * rk * rk > solid)
      break;
    r[n++] = rk;
    area += M_PI * rk * rk;
  }
  const int deposit = p->placement == DEM_PLACE_DEPOSIT;
  double sc = sqrt(0.4 / (1.0 - p->porosity)) < 1.0 ? sqrt(0.4 / (1.0 - p->porosity)) : 1.0;
  if (deposit) {
    /* geometric deposition instead of steps 1-2 (stuck disks counted in rsa_overlapping) */
    sc = 1.0;
    if ((rc = dem_assembly_deposit_(rng, p->x0, p->y0, p->width, n, r, p->rmax, x, y,
                                    &rep->rsa_overlapping)))
      goto out;
  } else if ((rc = rsa_place(rng, p, n, r, sc, x, y, &rep->rsa_overlapping)))
    goto out;
  rep->particles = n;
  rep->porosity_placed = 1.0 - area / (p->width * p->height);
  rep->place.seconds = doline_clock_seconds() - t0;
  rep->place.converged = 1;

  /* 2. radius expansion (private closed box) */
  t0 = doline_clock_seconds();
  if (sc < 1.0 && (rc = relax_private(s, p, n, r, sc, x, y, &rep->relax)))
    goto out;
  if (sc >= 1.0)
    rep->relax.converged = 1;
  rep->relax.seconds = doline_clock_seconds() - t0;

  /* 3. the caller's sim: walls, particles, layers, settling at low friction */
  t0 = doline_clock_seconds();
  if ((rc = dem_set_gap(s, p->gap)) || (rc = dem_set_damping(s, p->damping)) ||
      (rc = dem_set_timestep_safety(s, p->timestep_safety)) ||
      (rc = dem_set_gravity(s, 0.0, -p->gravity)) || (rc = add_box_walls(s, p, 0, rep->walls)))
    goto out;
  int mat0 = p->nlayers > 0 ? p->layers[0].material : p->material;
  for (int k = 0; k < n; k++)
    if ((rc = dem_particle_add(s, x[k], y[k], r[k], mat0, NULL)))
      goto out;
  if ((rc = assign_all(s, p, p->y0 + p->height)))
    goto out;
  /* Settling is unbonded (paper A2 steps 3-4: settle, then bond): annealing, which re-forms
   * FAILED bonds (B5.1 step 2), is off until the bonds are installed. Left on, it bonded every
   * touching pair of the mud during settling, the bonds broke and re-formed ~2e4 times
   * (30 m x 20 m mud box, seed 1: 30 567 breaks while settling), the settled packing carried
   * bonds under load instead of bonds at zero force, and dem_bonds_install found only the
   * 179 pairs in the gap still unbonded (the "179 bonds of 1467 particles" of
   * bench/RESULTS.md; 2366 bonds were intact). */
  for (int m = 0; m < s->nmat; m++) {
    saved[m] = s->mat[m];
    dem_material lo = saved[m];
    if (p->settle_friction >= 0.0)
      lo.friction = p->settle_friction;
    lo.anneal = 0;
    if ((rc = dem_material_set(s, m, &lo)))
      goto out;
  }
  restore = 1;
  if (deposit) {
    /* placed porosity: below the mean surface of the deposit */
    double ys;
    if ((rc = surface_mean(s, p, &ys)))
      goto out;
    rep->porosity_placed = 1.0 - area / (p->width * (ys - p->y0));
  }
  if (p->density_scaling) {
    dem_set_density_scaling(s, 1);
    rep->density_scaling = 1;
  }
  if (p->settle_static) {
    /* the elastic compression under gravity in a few sparse solves; what the linearisation
     * cannot follow (contacts that open or start to slide) is left to the dynamics below */
    double tp = doline_clock_seconds();
    dem_static_opts so;
    dem_static_opts_default(&so);
    dem_static_report sr;
    if ((rc = dem_static_solve(s, &so, &sr)))
      goto out;
    rep->predict.steps = sr.iterations;
    rep->predict.ratio = sr.ratio_after;
    rep->predict.converged = sr.ratio_after <= p->settle_ratio;
    rep->predict.seconds = doline_clock_seconds() - tp;
  }
  rep->settle.seconds = doline_clock_seconds() - t0 - rep->predict.seconds; /* the setting up of step 3 */
  rep->seconds = doline_clock_seconds() - t_start;
  restore = 0; /* settle_finish restores the materials whatever happens */
  rc = settle_finish(s, p, saved, rep);
out:
  /* the caller's materials as given (annealing too), also after an early exit */
  if (restore)
    rc = restore_materials(s, saved, 1, rc);
  rep->seconds = doline_clock_seconds() - t_start;
  gsl_rng_free(rng);
  free(r), free(x), free(y), free(saved);
  return rc;
}

int dem_assembly_resume(dem_sim *s, const dem_assembly_params *p, const dem_material *mats, int nmat,
                        dem_assembly_report *rep)
{
  if (!s || !p || !mats || !rep)
    return doline_error(DOLINE_EINVAL, "dem: dem_assembly_resume needs a sim, parameters, materials and a report");
  if (nmat != s->nmat)
    return doline_error(DOLINE_EINVAL, "dem: resuming a generation: %d materials given, the sim has %d", nmat,
                        s->nmat);
  if (s->p.n != rep->particles || rep->settle.steps < 0 || rep->settle.steps > p->settle_steps)
    return doline_error(DOLINE_EINVAL, "dem: resuming a generation: the sim holds %d particles, the report %d "
                        "after %lld settling steps (cap %lld): not the state a settle hook saw",
                        s->p.n, rep->particles, (long long)rep->settle.steps, (long long)p->settle_steps);
  return settle_finish(s, p, mats, rep);
}
