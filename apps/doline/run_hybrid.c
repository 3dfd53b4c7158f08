/* Mode hybrid of doline run (run_model.h; DESIGN.md section 5, issue 7): the settled, bonded
 * DEM patch built by run_model_build inside its walls is switched to the BEM far field of the
 * [domain] box minus the patch (layers -> multi-region BEM with each layer material's bem_*
 * constants, bulk density and K0), and the run_model callbacks are filled with coupled cycling,
 * the coupled time step, the stitched ground-surface profile over the whole [domain] width and
 * the interface-band guard. What the switch did and what the guard saw go into /hybrid. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "doline/coupling.h"
#include "run_model.h"

/* Solve ratio the patch reaches in its walls before the switch (see run_hybrid_attach). */
#define SWITCH_RATIO 1e-8
/* Static steps at most per equilibrium ([case] solver static, static+dynamic). */
#define HYBRID_STATIC_STEPS 8
/* Coupled steps of the equilibrium check after the switch (see run_hybrid_attach). */
#define SWITCH_CHECK_STEPS 8000

/* What a stop by the guard tells the user. */
#define STOP_TEXT                                                                                   \
  "the linear elastic far field is not valid next to a damaged band, so the run stops "           \
  "([patch] stop_on_band_damage = true); a wider or deeper [patch] keeps the damage inside"

typedef struct hybrid_ctx {
  cpl_farfield *ff;
  cpl_hybrid *hy;
  doline_h5 *h5;          /* the run file (kept open by the flow for the whole run) */
  double window;          /* m: half-width of the DEM surface smoothing */
  double edge_jump[2];    /* m: |DEM - BEM| at the patch edge of the last profile (ux, uy) */
  double edge_rel;        /* edge jump of uy / peak |uy| of the last profile (-) */
  int warned;             /* the guard's warning has been written to /hybrid */
  char warning[768];      /* the text of the run file's root "warning" attribute, once written */
  double static_steps;    /* [case] solver static, static+dynamic: static steps taken so far */
  double static_time;     /* s, wall clock of those steps */
  /* what the switch did (/hybrid switch_* attributes; kept for a resumed run's new run file) */
  struct {
    double motion, ratio_before, ratio_after, target, imbalance[2], weight;
    int64_t settle_steps;
  } sw;
} hybrid_ctx;

static int set_num(doline_h5 *h5, const char *name, const char *fmt, double v)
{
  char buf[64];
  snprintf(buf, sizeof buf, fmt, v);
  return doline_h5_set_attr(h5, "/hybrid", name, buf);
}

/* /hybrid attributes: what the switch did and the guard's counts so far (units in the names'
 * descriptions of the "units" attribute). */
static int write_info(const run_model *m, hybrid_ctx *c)
{
  cpl_hybrid_info in;
  int rc = cpl_hybrid_get_info(c->hy, &in);
  doline_h5 *h = c->h5;
  if (!h || rc)
    return rc;
  rc = doline_h5_create_group(h, "/hybrid");
  if (!rc)
    rc = set_num(h, "band_particles", "%.0f", (double)in.n_band);
  if (!rc)
    rc = set_num(h, "interface_nodes", "%.0f", (double)in.n_nodes);
  if (!rc)
    rc = set_num(h, "surface_particles", "%.0f", (double)in.n_surface);
  if (!rc)
    rc = set_num(h, "band_forced", "%.0f", (double)in.n_band_forced);
  if (!rc)
    rc = set_num(h, "support_grown_nodes", "%.0f", (double)in.n_support_grown);
  if (!rc)
    rc = set_num(h, "support_growth_max", "%.4g", in.support_growth_max);
  if (!rc)
    rc = set_num(h, "dt_dem", "%.6g", in.dt_dem);
  if (!rc)
    rc = set_num(h, "dt_coupled", "%.6g", in.dt);
  if (!rc)
    rc = set_num(h, "farfield_build_time", "%.4g", cpl_farfield_build_time(c->ff));
  if (!rc)
    rc = set_num(h, "wall_force_mismatch", "%.4g", in.wall_force_mismatch);
  if (!rc)
    rc = set_num(h, "coupled_steps", "%.0f", (double)in.steps);
  if (!rc)
    rc = set_num(h, "band_breaks", "%.0f", (double)in.band_breaks);
  if (!rc)
    rc = set_num(h, "patch_breaks", "%.0f", (double)in.patch_breaks);
  if (!rc)
    rc = set_num(h, "strain_events", "%.0f", (double)in.strain_events);
  if (!rc)
    rc = set_num(h, "band_strain_max", "%.4g", in.band_strain_max);
  if (!rc)
    rc = set_num(h, "escaped_particles", "%.0f", (double)in.n_escaped);
  if (!rc)
    rc = set_num(h, "escaped_band_particles", "%.0f", (double)in.n_band_lost);
  if (!rc)
    rc = set_num(h, "band_strain_limit", "%.4g", m->s->band_strain_limit);
  if (!rc)
    rc = set_num(h, "edge_jump_ux", "%.4g", c->edge_jump[0]);
  if (!rc)
    rc = set_num(h, "edge_jump_uy", "%.4g", c->edge_jump[1]);
  if (!rc)
    rc = set_num(h, "edge_jump_rel", "%.4g", c->edge_rel);
  if (!rc)
    rc = set_num(h, "time_coupled_forces", "%.4g", in.t_force);
  if (!rc)
    rc = set_num(h, "time_dem", "%.4g", in.t_dem);
  if (!rc && m->s->solver != DEM_SOLVER_DYNAMIC)
    rc = set_num(h, "static_steps", "%.0f", c->static_steps);
  if (!rc && m->s->solver != DEM_SOLVER_DYNAMIC)
    rc = set_num(h, "time_static", "%.4g", c->static_time);
  if (!rc)
    rc = doline_h5_set_attr(h, "/hybrid", "units",
                            "counts, switch_check_steps, switch_settle_steps: 1; support_growth_max: 1 (the largest factor by which an interface node's "
                            "MLS support grew where the band is sparse); switch_surface_motion: m (largest |u| of the stitched profile after "
                            "switch_check_steps coupled steps without a void, from the switch); switch_ratio_*: 1 (solve ratio "
                            "target in the walls before the switch, reached in switch_settle_steps steps; before and after "
                            "the check); switch_force_imbalance_x, _y, patch_weight: N (per m; total force of the walls on "
                            "the patch at the switch plus its weight, zero in equilibrium); dt_dem, dt_coupled, farfield_build_time, time_*: s; wall_force_mismatch: N "
                            "(per m); static_steps ([case] solver static or static+dynamic: CHOLMOD steps with the far field on the band): 1; band_breaks, patch_breaks: 1 "
                            "(bond breaks since the switch in the band and in the whole patch); band_strain_*: 1; escaped_particles: 1 (deleted for "
                            "leaving the patch through its bottom or sides); escaped_band_particles: 1 (of them, interface-band "
                            "particles, gone from the coupling); edge_jump_ux, edge_jump_uy: m (|DEM - BEM| at the patch "
                            "edge of the last profile); edge_jump_rel: edge_jump_uy / peak |uy| of that profile");
  if (!rc && (in.band_breaks > 0 || in.strain_events > 0 || in.n_escaped > 0)) {
    char buf[768], share[160] = "";
    int np = dem_particle_count(m->sim);
    if (in.band_breaks > 0 && in.patch_breaks > 0 && np > 0)
      snprintf(share, sizeof share, " (%.2g %% of the patch's %d since the switch; the band holds %.2g %% of its particles)",
               100.0 * in.band_breaks / in.patch_breaks, in.patch_breaks, 100.0 * (double)in.n_band / np);
    snprintf(buf, sizeof buf,
             "WARNING: %d bond break(s) inside the interface band%s, %d band-strain event(s) (largest band strain "
             "%.3g, limit %.3g), %d particle(s) deleted for leaving the patch (%d of the band): the far field is "
             "linear elastic and holds no particles, the DEM patch may be too small",
             in.band_breaks, share, in.strain_events, in.band_strain_max, m->s->band_strain_limit, in.n_escaped,
             in.n_band_lost);
    rc = doline_h5_set_attr(h, "/hybrid", "guard", buf);
    if (!rc && !c->warned) {
      rc = doline_h5_set_attr(h, "/", "warning", buf);
      snprintf(c->warning, sizeof c->warning, "%s", buf);
    }
    c->warned = 1;
  } else if (!rc && !c->warned) {
    rc = doline_h5_set_attr(h, "/hybrid", "guard", "ok: no bond break in the interface band, band strain below the limit");
  }
  if (!rc)
    rc = doline_h5_flush(h);
  return rc ? doline_error_prefix(rc, "hybrid: run file: ") : DOLINE_OK;
}

/* A resumed run's callbacks before restore_reference brought the coupling back. */
static int no_coupling(const hybrid_ctx *c)
{
  return c->hy ? DOLINE_OK
               : doline_error(DOLINE_EINVAL, "hybrid: the coupling of the resumed rounds is not restored yet "
                              "(restore_reference first)");
}

/* Every band particle must still exist: a void reaching the band cuts the coupling. */
static int band_intact(hybrid_ctx *c)
{
  if (no_coupling(c))
    return DOLINE_EINVAL;
  size_t n = cpl_farfield_size(c->ff);
  double *u = malloc((n ? n : 1) * sizeof *u);
  if (!u)
    return doline_error(DOLINE_ENOMEM, "hybrid: no memory");
  int rc = cpl_hybrid_interface_displacement(c->hy, u);
  free(u);
  if (rc) {
    doline_error_clear();
    return doline_error(DOLINE_ERANGE, "hybrid: particles of the interface band were deleted (the void reaches the "
                        "band): the DEM patch is too small; widen or deepen [patch]");
  }
  return DOLINE_OK;
}

static int hy_equilibrate(run_model *m, double target, int64_t max_steps, double *ratio, int64_t *steps)
{
  hybrid_ctx *c = m->ctx;
  if (no_coupling(c))
    return DOLINE_EINVAL;
  cpl_hybrid_info a, b;
  cpl_hybrid_get_info(c->hy, &a);
  double r = 0.0;
  const dem_solver solver = m->s->solver;
  int rc = band_intact(c);
  if (!rc && solver != DEM_SOLVER_DYNAMIC) {
    /* the static predictor with the far field on the band (coupling.h cpl_hybrid_static_solve) */
    dem_static_report sr;
    double t0 = doline_clock_seconds();
    rc = cpl_hybrid_static_solve(c->hy, NULL, HYBRID_STATIC_STEPS, target, &sr);
    c->static_time += doline_clock_seconds() - t0;
    if (!rc) {
      c->static_steps += sr.iterations;
      r = sr.ratio_after;
      cpl_hybrid_info si;
      cpl_hybrid_get_info(c->hy, &si);
      doline_log_info("hybrid static: %d step%s (%d factorisation%s), ratio %.3g -> %.3g, largest step %.3g m; "
                      "assembly %.2f s, ordering %.2f s, factorisation %.2f s, solves %.2f s; K %lld entries, factor %lld; "
                      "far-field block %lld entries (built in %.2f s)",
                      sr.iterations, sr.iterations == 1 ? "" : "s", sr.nfactor, sr.nfactor == 1 ? "" : "s",
                      sr.ratio_before, sr.ratio_after, sr.du_max, sr.t_assemble, sr.t_analyze, sr.t_factorize,
                      sr.t_solve + sr.t_apply, (long long)sr.nnz, (long long)sr.nnz_factor,
                      (long long)si.n_static_block, si.t_static_block);
    }
    if (!rc && solver == DEM_SOLVER_STATIC && !(r <= target))
      rc = doline_error(DOLINE_ENOCONV, "hybrid: solve ratio %.3g above %.3g after %d static steps (solver static)",
                        r, target, sr.iterations);
  }
  if (!rc && solver != DEM_SOLVER_STATIC)
    rc = cpl_hybrid_cycle_to_equilibrium(c->hy, target, max_steps, &r);
  if ((rc == DOLINE_OK || rc == DOLINE_ENOCONV) && solver != DEM_SOLVER_STATIC)
    r = dem_solve_ratio(m->sim);
  cpl_hybrid_get_info(c->hy, &b);
  if (ratio)
    *ratio = r;
  if (steps)
    *steps = b.steps - a.steps;
  /* keep the message of rc across the run-file update */
  char msg[1024];
  snprintf(msg, sizeof msg, "%s", rc ? doline_errmsg() : "");
  int rc2 = write_info(m, c);
  if (rc == DOLINE_ERANGE)
    return doline_error(DOLINE_ERANGE, "%s: " STOP_TEXT, msg);
  if (rc)
    return doline_error(rc, "%s", msg);
  return rc2;
}

static int hy_changed(run_model *m)
{
  hybrid_ctx *c = m->ctx;
  int rc = band_intact(c);
  return rc ? rc : cpl_hybrid_update_timestep(c->hy);
}

static int hy_surface(run_model *m, const double *x, size_t n, double *u)
{
  hybrid_ctx *c = m->ctx;
  double jump[2] = {0, 0};
  int rc = no_coupling(c);
  if (!rc)
    rc = cpl_hybrid_profile(c->hy, x, n, c->window, u, jump);
  if (rc)
    return rc;
  double peak = 0.0;
  for (size_t i = 0; i < n; i++)
    peak = fmax(peak, fabs(u[2 * i + 1]));
  c->edge_jump[0] = jump[0];
  c->edge_jump[1] = jump[1];
  c->edge_rel = peak > 0 ? jump[1] / peak : 0.0;
  return write_info(m, c);
}

static int hy_reset_reference(run_model *m)
{
  hybrid_ctx *c = m->ctx;
  return no_coupling(c) ? DOLINE_EINVAL : cpl_hybrid_profile_reset(c->hy);
}

static void hy_detach(run_model *m)
{
  hybrid_ctx *c = m->ctx;
  if (!c)
    return;
  cpl_hybrid_destroy(c->hy);
  cpl_farfield_destroy(c->ff);
  free(c);
  m->ctx = NULL;
}

/* /hybrid switch_* attributes: what the switch did (c->sw). */
static int write_switch(hybrid_ctx *c)
{
  doline_h5 *h5 = c->h5;
  if (!h5)
    return DOLINE_OK;
  int rc = set_num(h5, "switch_surface_motion", "%.4g", c->sw.motion);
  if (!rc)
    rc = set_num(h5, "switch_ratio_before", "%.4g", c->sw.ratio_before);
  if (!rc)
    rc = set_num(h5, "switch_ratio_after", "%.4g", c->sw.ratio_after);
  if (!rc)
    rc = set_num(h5, "switch_check_steps", "%.0f", (double)SWITCH_CHECK_STEPS);
  if (!rc)
    rc = set_num(h5, "switch_ratio_target", "%.4g", c->sw.target);
  if (!rc)
    rc = set_num(h5, "switch_settle_steps", "%.0f", (double)c->sw.settle_steps);
  if (!rc)
    rc = set_num(h5, "switch_force_imbalance_x", "%.4g", c->sw.imbalance[0]);
  if (!rc)
    rc = set_num(h5, "switch_force_imbalance_y", "%.4g", c->sw.imbalance[1]);
  if (!rc)
    rc = set_num(h5, "patch_weight", "%.6g", c->sw.weight);
  return rc ? doline_error_prefix(rc, "hybrid: run file: ") : DOLINE_OK;
}

/* The checkpoint blob of the rounds (run_model.h pack_reference): this file's own state (the
 * last profile's edge jump, the guard's warning, the switch record), then the coupling's
 * (cpl_hybrid_pack: the profile reference and everything the coupled forces depend on). */
static const char CTX_TAG[8] = {'D', 'L', 'H', 'Y', 'C', 'T', 'X', '3'}; /* 3: the warning's 768 bytes */
enum { CTX_WARN = 768, CTX_NUM = 11, CTX_SIZE = 8 + CTX_NUM * 8 + 2 * 4 + 8 + CTX_WARN };
_Static_assert(sizeof(((hybrid_ctx *)0)->warning) == CTX_WARN, "the blob holds the whole warning");

/* The ctx's numbers in the blob's order. */
static void ctx_numbers(hybrid_ctx *c, double **d)
{
  double *v[CTX_NUM] = {&c->edge_jump[0],     &c->edge_jump[1], &c->edge_rel,   &c->sw.motion,
                        &c->sw.ratio_before,  &c->sw.ratio_after, &c->sw.target, &c->sw.weight,
                        &c->sw.imbalance[0], &c->sw.imbalance[1], &c->static_steps};
  memcpy(d, v, sizeof v);
}

static int hy_pack_ref(run_model *m, void **blob, size_t *size)
{
  hybrid_ctx *c = m->ctx;
  void *hb = NULL;
  size_t nh = 0;
  int rc = no_coupling(c);
  if (!rc)
    rc = cpl_hybrid_pack(c->hy, &hb, &nh);
  if (rc)
    return rc;
  unsigned char *p = malloc(CTX_SIZE + nh), *q = p;
  if (!p) {
    free(hb);
    return doline_error(DOLINE_ENOMEM, "hybrid: no memory for the checkpoint");
  }
  double *d[CTX_NUM];
  ctx_numbers(c, d);
  int32_t iv[2] = {c->warned, 0};
  int64_t steps = c->sw.settle_steps;
  memcpy(q, CTX_TAG, 8), q += 8;
  for (int k = 0; k < CTX_NUM; k++)
    memcpy(q, d[k], 8), q += 8;
  memcpy(q, iv, sizeof iv), q += sizeof iv;
  memcpy(q, &steps, 8), q += 8;
  memcpy(q, c->warning, CTX_WARN), q += CTX_WARN;
  memcpy(q, hb, nh);
  free(hb);
  *blob = p;
  *size = CTX_SIZE + nh;
  return DOLINE_OK;
}

/* Back from hy_pack_ref's blob, on the sim of the same checkpoint: the coupling restored (no
 * switch), the run file's /hybrid attributes and root warning written again as they were. */
static int hy_restore_ref(run_model *m, const void *blob, size_t size)
{
  hybrid_ctx *c = m->ctx;
  const unsigned char *q = blob;
  if (size < CTX_SIZE || memcmp(q, CTX_TAG, 8))
    return doline_error(DOLINE_ECORRUPT, "hybrid reference: %zu bytes that are not a hybrid run's state", size);
  cpl_hybrid *hy = NULL;
  int rc = cpl_hybrid_restore(m->sim, c->ff, q + CTX_SIZE, size - CTX_SIZE, &hy);
  if (rc)
    return rc;
  cpl_hybrid_destroy(c->hy);
  c->hy = hy;
  double *d[CTX_NUM];
  ctx_numbers(c, d);
  q += 8;
  for (int k = 0; k < CTX_NUM; k++)
    memcpy(d[k], q, 8), q += 8;
  int32_t iv[2];
  int64_t steps;
  memcpy(iv, q, sizeof iv), q += sizeof iv;
  memcpy(&steps, q, 8), q += 8;
  memcpy(c->warning, q, CTX_WARN);
  c->warning[CTX_WARN - 1] = '\0';
  c->warned = iv[0] != 0;
  c->sw.settle_steps = steps;
  rc = write_info(m, c); /* creates /hybrid */
  if (!rc)
    rc = write_switch(c);
  if (!rc && c->warned && c->warning[0] && c->h5)
    rc = doline_h5_set_attr(c->h5, "/", "warning", c->warning);
  return rc;
}

static void set_callbacks(run_model *m, hybrid_ctx *c)
{
  m->ctx = c;
  m->detach = hy_detach;
  m->equilibrate = hy_equilibrate;
  m->changed = hy_changed;
  m->surface = hy_surface;
  m->reset_reference = hy_reset_reference;
  m->pack_reference = hy_pack_ref;
  m->restore_reference = hy_restore_ref;
  m->x_min = -m->s->width / 2;
  m->x_max = m->s->width / 2;
}

static void unset_callbacks(run_model *m)
{
  hy_detach(m);
  m->detach = NULL;
  m->equilibrate = NULL;
  m->changed = NULL;
  m->surface = NULL;
  m->reset_reference = NULL;
  m->pack_reference = NULL;
  m->restore_reference = NULL;
}

/* The far field's ground: the [domain] box, the patch cut out, the case's layers. */
static int farfield_ground(const run_setup *s, bem_ground *gd)
{
  const doline_case *cs = s->c;
  bem_ground_defaults(gd);
  gd->width = s->width;
  gd->height = s->height;
  gd->g = s->gravity;
  double h = 2.0;
  if (doline_case_get_double(cs, "bem", "element_size", &h))
    return doline_error_prefix(DOLINE_EPARSE, "[bem] element_size: ");
  gd->h = h;
  if (doline_case_has(cs, "bem", "far_element_size") &&
      doline_case_get_double(cs, "bem", "far_element_size", &gd->h_far))
    return doline_error_prefix(DOLINE_EPARSE, "[bem] far_element_size: ");
  gd->has_patch = 1;
  gd->patch_x0 = -s->patch_width / 2;
  gd->patch_x1 = s->patch_width / 2;
  gd->patch_y0 = -s->patch_depth;
  if (s->nlayers < 1 || s->nlayers > BEM_MAX_LAYERS)
    return doline_error(DOLINE_EUNSUP, "%s: mode = hybrid needs 1 to %d layers, the case has %d",
                        doline_case_path(cs), BEM_MAX_LAYERS, s->nlayers);
  gd->nlayers = (size_t)s->nlayers;
  int ord[RUN_MAX_LAYERS]; /* the layers from the top down */
  for (int k = 0; k < s->nlayers; k++)
    ord[k] = k;
  for (int i = 1; i < s->nlayers; i++)
    for (int j = i; j > 0 && s->layer[ord[j]].top < s->layer[ord[j - 1]].top; j--) {
      int t = ord[j];
      ord[j] = ord[j - 1];
      ord[j - 1] = t;
    }
  for (int k = 0; k < s->nlayers; k++) {
    const dem_layer *ly = &s->layer[ord[k]];
    const run_material *rm = &s->mat[ly->material];
    if (!rm->has_bem) {
      char sec[80];
      snprintf(sec, sizeof sec, "material.%s", rm->name);
      return doline_error(DOLINE_EPARSE, "%s:%d: [%s] bem_modulus: missing; mode = hybrid needs bem_modulus and "
                          "bem_poisson of every layer material (the far field)",
                          doline_case_path(cs), doline_case_line(cs, sec, "density"), sec);
    }
    gd->mat[k] = (bem_material){rm->bem_E, rm->bem_nu, rm->bulk_density, rm->k0};
    gd->y_bottom[k] = k + 1 < s->nlayers ? -ly->bottom : -s->height;
  }
  return DOLINE_OK;
}

int run_hybrid_attach(run_model *m, doline_h5 *h5)
{
  const run_setup *s = m->s;
  hybrid_ctx *c = calloc(1, sizeof *c);
  if (!c)
    return doline_error(DOLINE_ENOMEM, "hybrid: no memory");
  c->h5 = h5;
  double rmax = 0.0;
  for (int k = 0; k < s->nmat; k++)
    rmax = fmax(rmax, s->mat[k].rmax);
  /* DEM surface smoothing over +-5 mean radii (~2.5 diameters; test_hybrid_assembly's 1.6 m for
   * Table B1 radii), never below half the profile spacing */
  c->window = fmax(0.5 * s->profile_spacing, 5.0 * 0.5 * (s->ap.rmin + s->ap.rmax));
  /* The switch freezes the wall forces of the moment as F_w (coupling.h), so the patch must be
   * in equilibrium in its walls to the accuracy the far field needs, which is far tighter than
   * the settling's [equilibrium] settle_ratio: a patch still settling pushes on its walls with
   * more or less than its weight (at ratio 1e-6 the 100 m x 60 m benchmark patch's walls held
   * 5.2 kN/m more than its 117.7 MN/m weight, and 3.8 kN/m net sideways). The walls would take up
   * that excess as the settling ends; frozen into F_w, it is a load on the patch that the far
   * field, much softer than rigid walls, answers by moving the patch: 2.2e-6 m of surface motion
   * (2.9 % of the benchmark's 0.074 mm, issue 7 item 2) against 2.9e-7 m with the walls kept.
   * The motion scales with the ratio (ratio 1e-8: 0.6 N/m net, 2.4e-8 m; 1e-9: 2.6e-9 m; bench/
   * RESULTS.md "Hybrid"), so the patch is cycled in its walls to SWITCH_RATIO first (3 700-5 700
   * steps from 1e-6 for the benchmark patch, about 4 % of its settling). The net force the walls exert
   * besides the weight at the switch is written to /hybrid (switch_force_imbalance_*). */
  if (m->resume_rounds) {
    /* the sim is a checkpoint's from the rounds: switched long ago; the far field is built
     * again (deterministic) and restore_reference brings the coupling back */
    bem_ground gd;
    int rc = farfield_ground(s, &gd);
    if (!rc)
      rc = cpl_farfield_create(&gd, &c->ff);
    if (rc) {
      free(c);
      return doline_error_prefix(rc, "hybrid: far field: ");
    }
    doline_log_info("hybrid: far field built again for the resumed rounds (%zu interface nodes, %.3f s)",
                    cpl_farfield_node_count(c->ff), cpl_farfield_build_time(c->ff));
    set_callbacks(m, c);
    return DOLINE_OK;
  }
  const double switch_target = fmin(s->settle_ratio, SWITCH_RATIO);
  double rw = 0.0;
  int64_t step0 = dem_step(m->sim);
  int rc = dem_cycle_to_equilibrium(m->sim, switch_target, s->settle_max_steps, &rw);
  if (rc == DOLINE_ENOCONV) {
    doline_log_warn("hybrid: the patch in its walls reached only the solve ratio %.3g (the switch needs %.3g) within "
                    "%lld steps ([equilibrium] settle_max_steps): the surface will move after the switch",
                    rw, switch_target, (long long)s->settle_max_steps);
    doline_error_clear();
    rc = DOLINE_OK;
  }
  if (rc) {
    free(c);
    return doline_error_prefix(rc, "hybrid: before the switch: ");
  }
  int64_t switch_settle_steps = dem_step(m->sim) - step0;
  double weight = 0.0;
  {
    int np = dem_particle_count(m->sim);
    double *ms = malloc((size_t)(np > 0 ? np : 1) * sizeof *ms);
    if (!ms || dem_get_field(m->sim, DEM_MASS, np, NULL, ms)) {
      free(ms);
      free(c);
      return doline_error(DOLINE_ENOMEM, "hybrid: no memory for the particle masses");
    }
    for (int i = 0; i < np; i++)
      weight += ms[i] * s->gravity;
    free(ms);
  }
  doline_log_info("hybrid: patch in its walls at solve ratio %.3g before the switch (%lld steps to the switch's %.3g)",
                  rw, (long long)switch_settle_steps, switch_target);
  bem_ground gd;
  rc = farfield_ground(s, &gd);
  if (!rc)
    rc = cpl_farfield_create(&gd, &c->ff);
  if (rc) {
    free(c);
    return doline_error_prefix(rc, "hybrid: far field: ");
  }
  doline_log_info("hybrid: far field %g m x %g m minus the %g m x %g m patch, %zu layer%s, %zu interface nodes (%zu "
                  "dofs, elements of %g m), built in %.3f s",
                  gd.width, gd.height, s->patch_width, s->patch_depth, gd.nlayers, gd.nlayers > 1 ? "s" : "",
                  cpl_farfield_node_count(c->ff), cpl_farfield_size(c->ff), gd.h, cpl_farfield_build_time(c->ff));
  cpl_hybrid_params hp;
  cpl_hybrid_params_default(&hp);
  hp.band_width = s->band_width;
  hp.band_strain_limit = s->band_strain_limit;
  hp.stop_on_band_damage = s->stop_on_band_damage;
  hp.dt_safety = s->timestep_safety;
  /* the assembly's walls are left, right, bottom; the interface polyline runs left, bottom, right */
  hp.walls[0] = m->assembly.walls[0];
  hp.walls[1] = m->assembly.walls[2];
  hp.walls[2] = m->assembly.walls[1];
  hp.surface_bin = 2.0 * rmax;
  rc = cpl_hybrid_create(m->sim, c->ff, &hp, &c->hy);
  if (rc) {
    cpl_farfield_destroy(c->ff);
    free(c);
    return doline_error_prefix(rc, "hybrid: the switch: ");
  }
  cpl_hybrid_info in;
  cpl_hybrid_get_info(c->hy, &in);
  /* net force of the walls on the patch besides carrying its weight: zero in equilibrium */
  double imb[2] = {0.0, -weight};
  for (int k = 0; k < 3; k++) {
    imb[0] += in.wall_force[k][0];
    imb[1] += in.wall_force[k][1];
  }
  doline_log_info("hybrid: switch to the far field: %zu band particles (band %g m), %zu surface particles, dt_dem "
                  "%.4g s, coupled dt %.4g s, wall-force mismatch %.3g N; side walls pushed (%.4g, %.4g) N and (%.4g, "
                  "%.4g) N, bottom (%.4g, %.4g) N; walls minus weight (%.3g, %.3g) N (weight %.6g N)",
                  in.n_band, s->band_width, in.n_surface, in.dt_dem, in.dt, in.wall_force_mismatch,
                  in.wall_force[0][0], in.wall_force[0][1], in.wall_force[2][0], in.wall_force[2][1],
                  in.wall_force[1][0], in.wall_force[1][1], imb[0], imb[1], weight);
  if (in.n_band_forced)
    doline_log_info("hybrid: %zu band particle%s beyond the band width (%g m) touched an interface wall (a rough "
                    "top against a side wall): in the band to carry the wall's force", in.n_band_forced,
                    in.n_band_forced > 1 ? "s" : "", s->band_width);
  if (in.n_support_grown)
    doline_log_info("hybrid: %zu interface node%s had too few band particles within the automatic MLS support, "
                    "which grew there up to %.3g x (usually the top ends of the sides: the patch's mean settled "
                    "surface is at y = %.3f m, the far field's ground at y = 0)", in.n_support_grown,
                    in.n_support_grown > 1 ? "s" : "", in.support_growth_max, m->y_surface);
  /* Equilibrium at the switch (issue 7 item 2): the settled patch, now held by the far field
   * instead of the walls, is cycled for a while with no void; its surface must stay put. The
   * check lasts about two periods of the benchmark patch's slowest vertical mode (4 H / c with
   * c = sqrt(E / rho) of the far field: 60 m, ~4300 steps): a patch switched at ratio 1e-6 had
   * moved 2.2e-6 m after 4000 steps and 2.6e-6 m after 8000 (its largest; 2.4e-6 m at 16 000). */
  size_t ns = 201;
  double *xs = malloc(ns * sizeof *xs), *us = malloc(2 * ns * sizeof *us);
  if (!xs || !us)
    rc = doline_error(DOLINE_ENOMEM, "hybrid: no memory");
  for (size_t i = 0; i < ns && !rc; i++)
    xs[i] = -s->width / 2 + s->width * (double)i / (double)(ns - 1);
  double r0 = dem_solve_ratio(m->sim), r1 = r0, motion = 0.0;
  if (!rc)
    rc = cpl_hybrid_cycle(c->hy, SWITCH_CHECK_STEPS);
  if (!rc)
    rc = cpl_hybrid_profile(c->hy, xs, ns, c->window, us, NULL);
  for (size_t i = 0; i < 2 * ns && !rc; i++)
    motion = fmax(motion, fabs(us[i]));
  if (!rc) {
    r1 = dem_solve_ratio(m->sim);
    doline_log_info("hybrid: %d coupled steps after the switch without a void: largest surface motion %.3g m, solve "
                    "ratio %.3g -> %.3g", SWITCH_CHECK_STEPS, motion, r0, r1);
  }
  free(xs);
  free(us);
  if (!rc)
    rc = cpl_hybrid_profile_reset(c->hy);
  if (rc) {
    /* the guard may fire already here: its counts go to the run file before the error */
    char msg[1024];
    snprintf(msg, sizeof msg, "%s", doline_errmsg());
    write_info(m, c);
    doline_error(rc, "%s", msg);
    if (rc == DOLINE_ERANGE)
      doline_error(rc, "%s: " STOP_TEXT, msg);
    cpl_hybrid_destroy(c->hy);
    cpl_farfield_destroy(c->ff);
    free(c);
    return doline_error_prefix(rc, "hybrid: after the switch: ");
  }
  c->sw.motion = motion;
  c->sw.ratio_before = r0;
  c->sw.ratio_after = r1;
  c->sw.target = switch_target;
  c->sw.settle_steps = switch_settle_steps;
  c->sw.imbalance[0] = imb[0];
  c->sw.imbalance[1] = imb[1];
  c->sw.weight = weight;
  set_callbacks(m, c);
  rc = write_info(m, c);
  if (!rc)
    rc = write_switch(c);
  if (rc)
    unset_callbacks(m);
  return rc;
}
