/* `doline run` modes dem and hybrid (run_model.h): the flow (build, attach, the void) and the
 * mode-dem attach: the box keeps its walls, equilibrium by [case] solver (dem_equilibrate),
 * the surface by the surface particle line (dem_tracker_create_surface) averaged locally
 * onto the profile abscissae. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "doline/dem_measure.h"
#include "run_model.h"

/* ---- mode dem: the callbacks ---- */
/* The box keeps its three walls, made frictionless after the settling (run_dem_attach). */

typedef struct dem_ctx {
  dem_tracker *surf;   /* surface particle line, one bin per mean particle diameter */
  int n;               /* its size */
  double *x0, *y0;     /* reference positions, m */
  double *top0;        /* ground height at x0 at the reference, m: the deformed free surface */
  double *ux, *uy;     /* scratch */
  double window;       /* half-width of the local average, m */
  dem_static_opts opts;
} dem_ctx;

static int dem_cb_equilibrate(run_model *m, double target, int64_t max_steps, double *ratio, int64_t *steps)
{
  dem_ctx *c = m->ctx;
  dem_static_report rep;
  int rc = dem_equilibrate(m->sim, m->s->solver, &c->opts, target, max_steps, &rep);
  if (ratio)
    *ratio = rep.dyn_ratio;
  if (steps)
    *steps = rep.dyn_steps;
  return rc;
}

static int dem_cb_reset(run_model *m)
{
  dem_ctx *c = m->ctx;
  int rc = dem_tracker_reset(c->surf, m->sim);
  if (!rc)
    rc = dem_tracker_reference(c->surf, c->x0, c->y0);
  if (!rc)
    rc = dem_tracker_surface_tops(c->surf, m->sim, c->top0);
  return rc;
}

/* Displacements of the surface particles within +-window of each x, with triangular
 * weights 1 - |x0 - x| / window on their reference abscissae: single particles move by
 * their own rotation and contact adjustments, the average over a few diameters is the
 * displacement of the ground surface. A surface particle deleted since the reference (it fell
 * into the growing zone) gives uy from the deformed free surface instead: the ground height at
 * its reference abscissa now minus then (dem_tracker_get_surface); without it the sinkhole left the
 * profile once its surface particles were gone. Its ux is unknown and skipped. No sample in the
 * window gives NAN. */
static int dem_cb_surface(run_model *m, const double *x, size_t n, double *u)
{
  dem_ctx *c = m->ctx;
  int rc = dem_tracker_get_surface(c->surf, m->sim, c->top0, c->ux, c->uy, NULL);
  if (rc)
    return rc;
  for (size_t i = 0; i < n; i++) {
    double wx = 0, wy = 0, sx = 0, sy = 0;
    for (int k = 0; k < c->n; k++) {
      double d = fabs(c->x0[k] - x[i]);
      if (!(d < c->window))
        continue;
      double w = 1.0 - d / c->window;
      if (isfinite(c->ux[k]))
        wx += w, sx += w * c->ux[k];
      if (isfinite(c->uy[k]))
        wy += w, sy += w * c->uy[k];
    }
    u[2 * i] = wx > 0 ? sx / wx : NAN;
    u[2 * i + 1] = wy > 0 ? sy / wy : NAN;
  }
  return DOLINE_OK;
}

/* blob: int32 n | n int32 IDs | n x0 | n y0 | n top0 | double window (native layout, same build). */
static int dem_cb_pack_ref(run_model *m, void **blob, size_t *size)
{
  dem_ctx *c = m->ctx;
  size_t n = (size_t)c->n, bytes = sizeof(int32_t) + n * (sizeof(int32_t) + 3 * sizeof(double)) + sizeof(double);
  unsigned char *b = malloc(bytes), *q = b;
  if (!b)
    return doline_error(DOLINE_ENOMEM, "out of memory for the surface reference");
  int32_t n32 = c->n;
  const int *ids = dem_tracker_ids(c->surf);
  memcpy(q, &n32, sizeof n32), q += sizeof n32;
  for (size_t k = 0; k < n; k++) {
    int32_t id = ids[k];
    memcpy(q, &id, sizeof id), q += sizeof id;
  }
  memcpy(q, c->x0, n * sizeof(double)), q += n * sizeof(double);
  memcpy(q, c->y0, n * sizeof(double)), q += n * sizeof(double);
  memcpy(q, c->top0, n * sizeof(double)), q += n * sizeof(double);
  memcpy(q, &c->window, sizeof(double));
  *blob = b;
  *size = bytes;
  return DOLINE_OK;
}

static int dem_cb_restore_ref(run_model *m, const void *blob, size_t size)
{
  dem_ctx *c = m->ctx;
  const unsigned char *q = blob;
  int32_t n32 = -1;
  if (size >= sizeof n32)
    memcpy(&n32, q, sizeof n32);
  size_t n = n32 >= 0 ? (size_t)n32 : 0;
  if (n32 < 0 || size != sizeof(int32_t) + n * (sizeof(int32_t) + 3 * sizeof(double)) + sizeof(double))
    return doline_error(DOLINE_ECORRUPT, "surface reference: %zu bytes do not hold a surface line", size);
  q += sizeof n32;
  int *ids = malloc(sizeof(int) * (n + 1));
  double *x0 = malloc(sizeof(double) * (n + 1)), *y0 = malloc(sizeof(double) * (n + 1));
  double *ux = malloc(sizeof(double) * (n + 1)), *uy = malloc(sizeof(double) * (n + 1));
  double *top0 = malloc(sizeof(double) * (n + 1));
  dem_tracker *t = NULL;
  int rc = ids && x0 && y0 && ux && uy && top0 ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "out of memory");
  if (!rc) {
    for (size_t k = 0; k < n; k++) {
      int32_t id;
      memcpy(&id, q, sizeof id), q += sizeof id;
      ids[k] = id;
    }
    memcpy(x0, q, n * sizeof(double)), q += n * sizeof(double);
    memcpy(y0, q, n * sizeof(double)), q += n * sizeof(double);
    memcpy(top0, q, n * sizeof(double)), q += n * sizeof(double);
    memcpy(&c->window, q, sizeof(double));
    rc = dem_tracker_restore((int)n, ids, x0, y0, &t);
  }
  free(ids);
  if (rc) {
    free(x0), free(y0), free(ux), free(uy), free(top0);
    return rc;
  }
  dem_tracker_destroy(c->surf);
  free(c->x0), free(c->y0), free(c->ux), free(c->uy), free(c->top0);
  c->surf = t, c->n = (int)n, c->x0 = x0, c->y0 = y0, c->ux = ux, c->uy = uy, c->top0 = top0;
  return DOLINE_OK;
}

static void dem_cb_detach(run_model *m)
{
  dem_ctx *c = m->ctx;
  if (!c)
    return;
  dem_tracker_destroy(c->surf);
  free(c->x0);
  free(c->y0);
  free(c->ux);
  free(c->uy);
  free(c->top0);
  free(c);
  m->ctx = NULL;
}

int run_dem_attach(run_model *m, doline_h5 *h5)
{
  const run_setup *s = m->s;
  dem_ctx *c = calloc(1, sizeof *c);
  if (!c)
    return doline_error(DOLINE_ENOMEM, "out of memory");
  m->ctx = c;
  m->detach = dem_cb_detach;
  m->equilibrate = dem_cb_equilibrate;
  m->changed = NULL;
  m->surface = dem_cb_surface;
  m->reset_reference = dem_cb_reset;
  m->pack_reference = dem_cb_pack_ref;
  m->restore_reference = dem_cb_restore_ref;
  dem_static_opts_default(&c->opts);
  /* The box's sides as the BEM box's rollers: the walls lose their friction once the box is
   * settled and bonded (Table 1: wall friction 0.01 during settling), and the box comes back
   * to equilibrium before the reference is taken. With the friction the 400 m box's side walls
   * (about 0.01 sigma_h over 2 x 400 m, 19 MN/m) held the column's rebound from the void's
   * removed weight (1.56 MN/m): Uy(0) -0.178 mm, +0.012 mm without (BEM +0.028 / +0.044 mm;
   * bench/RESULTS.md, "Full-DEM benchmark"). */
  {
    dem_wall w;
    int nw = 0, nrough = 0;
    for (; dem_wall_get(m->sim, nw, &w) == DOLINE_OK; nw++)
      nrough += w.friction != 0.0;
    doline_error_clear();
    /* already frictionless (a sim resumed after its rounds began): nothing to do, so that the
     * resumed state is the checkpoint's */
    if (nrough > 0) {
      int rc0 = DOLINE_OK;
      for (int k = 0; rc0 == DOLINE_OK && k < nw; k++)
        rc0 = dem_wall_set_friction(m->sim, k, 0.0);
      double r = NAN;
      int64_t steps = 0;
      if (!rc0)
        rc0 = dem_cb_equilibrate(m, s->round_ratio, s->round_max_steps, &r, &steps);
      if (rc0 == DOLINE_ENOCONV) {
        doline_log_warn("mode dem: after the walls lost their friction the box reached only ratio %.3g in %lld steps",
                        r, (long long)steps);
        doline_error_clear();
        rc0 = DOLINE_OK;
      }
      if (rc0)
        return doline_error_prefix(rc0, "mode dem: frictionless walls: ");
      doline_log_info("mode dem: %d walls made frictionless (rollers, as the BEM box's sides), equilibrium again in %lld steps (ratio %.3g)",
                      nw, (long long)steps, r);
    }
  }
  double rmean = 0.5 * (s->ap.rmin + s->ap.rmax);
  double x0 = s->ap.x0, x1 = s->ap.x0 + s->ap.width;
  int nbins = (int)floor((x1 - x0) / (2 * rmean));
  if (nbins < 4)
    nbins = 4;
  int rc = dem_tracker_create_surface(m->sim, x0, x1, nbins, &c->surf);
  if (rc)
    return rc;
  c->n = dem_tracker_size(c->surf);
  c->x0 = malloc(sizeof(double) * (size_t)c->n);
  c->y0 = malloc(sizeof(double) * (size_t)c->n);
  c->ux = malloc(sizeof(double) * (size_t)c->n);
  c->uy = malloc(sizeof(double) * (size_t)c->n);
  c->top0 = malloc(sizeof(double) * (size_t)c->n);
  if (!c->x0 || !c->y0 || !c->ux || !c->uy || !c->top0)
    return doline_error(DOLINE_ENOMEM, "out of memory for %d surface particles", c->n);
  /* Two mean diameters each side (about 5 surface particles), at least the profile spacing. */
  c->window = fmax(4 * rmean, s->profile_spacing);
  rc = dem_cb_reset(m); /* the reference positions and ground heights */
  char buf[160];
  snprintf(buf, sizeof buf, "%d surface particles in %d bins of %g m, local average +-%g m", c->n, nbins,
           (x1 - x0) / nbins, c->window);
  if (!rc && h5)
    rc = doline_h5_set_attr(h5, "/", "surface_line", buf);
  doline_log_info("mode dem: walls kept, solver %s; surface line: %s", dem_solver_name(s->solver), buf);
  return rc;
}

/* ---- the flow ---- */

void run_dem_describe(const run_setup *s, char *buf, size_t size)
{
  char shape[96];
  if (s->circle)
    snprintf(shape, sizeof shape, "circle r = %g m", s->void_radius);
  else /* growth: a half-ellipse of linear eccentricity e, no radius */
    snprintf(shape, sizeof shape, "half-ellipse e = %g m, A0 = %g m^2", s->eccentricity, s->area0);
  snprintf(buf, size,
           "%s: DEM box %g m x %g m%s, %d layer%s, %d material%s, radii %g-%g m, seed %lld, solver %s; void %s %s at x = %g m, %g m deep; profile every %g m",
           s->hybrid ? "hybrid" : "dem", s->ap.width, s->ap.height, s->hybrid ? " (the patch)" : "", s->nlayers,
           s->nlayers > 1 ? "s" : "", s->nmat, s->nmat > 1 ? "s" : "", s->ap.rmin, s->ap.rmax, s->seed,
           dem_solver_name(s->solver), s->method, shape, s->void_x, s->void_depth, s->profile_spacing);
}

static int write_assembly(doline_h5 *h5, const run_model *m)
{
  const dem_assembly_report *r = &m->assembly;
  const char *names[] = {"particles", "bonds", "porosity", "bulk_density", "y_top", "y_surface", "relax_steps",
                         "settle_steps", "settle_ratio", "bonded_steps", "bonded_ratio", "seconds"};
  const char *units[] = {"1", "1", "1", "kg/m^3", "m", "m", "1", "1", "1", "1", "1", "s"};
  double row[] = {r->particles, r->bonds, r->porosity, r->bulk_density, r->y_top, r->y_surface,
                  (double)r->relax.steps, (double)r->settle.steps, r->settle.ratio, (double)r->bonded.steps,
                  r->bonded.ratio, r->seconds};
  int rc = doline_h5_table_create(h5, "/assembly", sizeof row / sizeof row[0], names, units);
  if (!rc)
    rc = doline_h5_table_append(h5, "/assembly", row);
  if (!rc)
    rc = doline_h5_set_attr(h5, "/assembly", "description",
                            "the generated, settled and bonded DEM box (paper A2): porosity and bulk density over the box below the mean surface");
  return rc;
}

/* The assembly checkpoint (stage "assembly"): the generated, settled and bonded box, the
 * expensive part of a short run; a resume from it does the attach and the void again. */
static int checkpoint_assembly(const run_model *m, const char *dir)
{
  if (m->s->checkpoint_rounds <= 0)
    return DOLINE_OK;
  void *blob = NULL;
  size_t n = 0;
  double t0 = doline_clock_seconds();
  int rc = run_model_pack(m, &blob, &n);
  if (!rc)
    rc = run_checkpoint_write(dir, "assembly", 0, m->sim, blob, n, NULL, 0);
  free(blob);
  if (!rc)
    doline_log_info("checkpoint %s/%s (stage assembly) in %.2f s", dir, RUN_CHECKPOINT, doline_clock_seconds() - t0);
  return rc;
}

int run_dem_execute(const run_setup *s, doline_h5 *h5, const char *dir, int quiet, run_checkpoint *ck,
                    run_checkpoint *from, run_results *res)
{
  run_results_init(res);
  res->seed = s->seed;
  res->depth = s->void_depth;
  res->radius = s->circle ? s->void_radius : NAN;
  doline_progress *pg = NULL;
  if (doline_progress_create(s->hybrid ? "hybrid" : "dem", 0, &pg) == DOLINE_OK && quiet)
    doline_progress_set_mode(pg, DOLINE_PROGRESS_QUIET);
  run_model m;
  int rc;
  if (ck && !strcmp(ck->stage, "settling")) {
    /* killed while its box settled: the generation goes on, then the run as a new one */
    rc = run_model_resume_settling(s, &m, ck, dir, pg);
    ck = NULL;
  } else if (ck) {
    rc = run_model_restore(s, &m, ck);
    if (!rc)
      doline_log_info("restored the DEM box of %s: %d particles, %d bonds, stage %s, round %lld", ck->path,
                      dem_particle_count(m.sim), dem_bond_count(m.sim), ck->stage, ck->round);
  } else if (from) {
    /* the box another run stored (run_assembly_source_read matched its case to this one):
     * the run goes on exactly as that run did after its generation */
    rc = run_model_restore(s, &m, from);
    if (!rc)
      doline_log_info("assembly from %s (generated there in %.1f s): %d particles, %d bonds", from->path,
                      m.assembly.seconds, dem_particle_count(m.sim), dem_bond_count(m.sim));
    if (!rc)
      rc = doline_h5_set_attr(h5, "/", "assembly_from", from->path);
  } else {
    rc = run_model_build(s, &m, dir, pg);
  }
  if (!rc)
    rc = write_assembly(h5, &m);
  if (!rc)
    rc = doline_h5_flush(h5);
  if (!rc && !ck)
    rc = checkpoint_assembly(&m, dir); /* a run from a stored box too: it can be resumed */
  if (!rc) {
    m.resume_rounds = ck && !strcmp(ck->stage, "growth");
    doline_progress_field(pg, "stage", "attach");
    rc = s->hybrid ? run_hybrid_attach(&m, h5) : run_dem_attach(&m, h5);
  }
  if (!rc) {
    /* a growth checkpoint continues its rounds; the assembly one starts the void afresh */
    run_checkpoint *gck = ck && !strcmp(ck->stage, "growth") ? ck : NULL;
    if (ck && !gck && strcmp(ck->stage, "assembly"))
      rc = doline_error(DOLINE_EUNSUP,
                        "%s: stage '%s' is not one this build resumes (allowed: settling, assembly, growth)",
                        ck->path, ck->stage);
    else if (!strcmp(s->method, "growth"))
      rc = run_growth_execute(&m, h5, dir, pg, gck, res);
    else if (gck)
      rc = doline_error(DOLINE_ECORRUPT, "%s: a growth checkpoint, but the case's [void] method is %s", ck->path,
                        s->method);
    else
      rc = run_void_execute(&m, h5, dir, pg, res);
  }
  doline_progress_field(pg, "stage", rc ? "failed" : "done");
  doline_progress_finish(pg, -1); /* the rounds done (growth), else 0 */
  doline_progress_destroy(pg);
  run_model_free(&m);
  return rc;
}
