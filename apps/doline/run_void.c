/* [void] method = M1-M4 of doline run (run_model.h; paper B1, B2, Fig. 5): the circular
 * cavity installed through the run_model callbacks (dem_void_install), the excavation-induced
 * surface displacement profile, the bulk properties of the assembly measured (not assumed),
 * and the comparison with the BEM box (bem_benchmark_surface) run with those properties and
 * with the Kirsch and Mindlin solutions.
 *
 * Order: reference state (bonded equilibrium; hybrid: the switch) -> measurement circles at
 * the cavity depth (density, porosity, K0; before the void, away from walls and cavity) ->
 * E, nu of the assembly itself: an oedometric load step on a copy (measure_oedometer) ->
 * the void -> equilibrium -> the profile -> a cross-check of E, nu on a separately generated
 * sample of the material (dem_rocktest_stiffness: 10 m x 8 m or 30 x 24 mean radii if larger,
 * confined isotropically at the measured mean stress, strain 1e-5; logged and in /bulk, not
 * used) -> BEM with the 2-D pair and with its plane-strain equivalents,
 * Kirsch, Mindlin -> /bulk, /profile, /comparison, /results, the CSV and the PNG.
 * Diagnostics (issue 5 item 1; run_void_int.h, run_void_load.c, run_void_elastic.c): before
 * the void, the frame test of the whole plane tensor (/frame) and the forces the zone's
 * particles exert on the rest (/released); after it, two more BEM rows with the plane-strain
 * pair, bemwall (the DEM box's roller bottom) and bemload (the DEM's own released forces), and
 * the hole test (/hole: the DEM's response to the deleted weight, a smooth pull, the smooth
 * part of the released load, the released load itself, against the same loads in the BEM).
 * They split DEM / BEM into boundary (bemwall / bemps), load (bemload / bemwall) and medium
 * (DEM / bemload) factors. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "doline/bem.h"
#include "doline/bem_analytic.h"
#include "doline/dem_measure.h"
#include "doline/dem_rocktest.h"
#include "doline/dem_voids.h"
#include "run_model.h"
#include "run_void_int.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Strain of the stiffness test: the cavity's surface strains are ~1e-6-1e-5 (0.1 mm over
 * tens of metres); a disk network's secant stiffness falls with the amplitude
 * (dem_rocktest.h), so the test stays at the small end that its equilibrium still resolves. */
#define RUN_STIFFNESS_STRAIN (-1e-5)
#define RUN_PICTURE "picture.png" /* the particles after the void */
/* The hole test is 5 static solves of copies of the whole box: a few seconds for the coarse
 * benchmark (1900 particles), minutes for the 390 000 of the full one (each solve there costs
 * about what the void's own equilibrium does); above this [output] hole_test = auto skips it
 * (the released load and the bemwall / bemload rows are always there). The frame test always
 * runs: its copies are cut to the frame (run_void_elastic.c), 9 solves of ~1 500 particles at
 * r = 10 m whatever the box. */
#define RUN_DIAG_MAX_PARTICLES 20000

/* Profiles. The first five are the comparison; the next two are the diagnostic rows
 * (run_void_int.h) that split the DEM-BEM difference, both with the plane-strain pair:
 *   bemwall  the BEM box with the DEM box's bottom (a low-friction wall: a roller) instead of
 *            a fixed one, geostatic load (boundary conditions);
 *   bemload  the same box loaded by the forces the deleted particles exerted on the others,
 *            removed, on a cavity of their contact points' mean radius (the DEM's own load:
 *            what is left between it and the DEM is the medium);
 * the last, bemsec, is the BEM box with the secant constants at the cavity's strain (the
 * medium's nonlinearity at the void's strains, /frame_secant). */
enum { P_DEM = 0, P_BEM2D, P_BEMPS, P_KIRSCH, P_MINDLIN, P_BEMWALL, P_BEMLOAD, P_BEMSEC, NP };
#define NCMP 5 /* compared BEM rows: bem2d, bemps, bemwall, bemload, bemsec */
static const char *const pname[NP] = {"dem", "bem2d", "bemps", "kirsch", "mindlin", "bemwall", "bemload", "bemsec"};
static const int cmp_row[NCMP] = {P_BEM2D, P_BEMPS, P_BEMWALL, P_BEMLOAD, P_BEMSEC};

/* The largest strain change at the cavity wall in the plane-strain Kirsch solution (Brady &
 * Brown 2006, ch. 7: sigma_rr = 0 and sigma_tt = (1 + K0) sigma_v + 2 (1 - K0) sigma_v cos 2 theta
 * at r = a), excavated from sigma_v (magnitude) and K0 sigma_v, with plane-strain E, nu: at the
 * springline d sigma_tt = (2 - K0) sigma_v, d sigma_rr = -K0 sigma_v; at the crown
 * d sigma_tt = (2 K0 - 1) sigma_v, d sigma_rr = -sigma_v; eps = ((1 - nu^2) d s1 - nu (1 + nu) d s2) / E. */
static double kirsch_wall_strain(double sigma_v, double k0, double E, double nu)
{
  const double d[2][2] = {{(2 - k0) * sigma_v, -k0 * sigma_v}, {(2 * k0 - 1) * sigma_v, -sigma_v}};
  double e = 0;
  for (int k = 0; k < 2; k++) {
    const double ett = ((1 - nu * nu) * d[k][0] - nu * (1 + nu) * d[k][1]) / E;
    const double err = ((1 - nu * nu) * d[k][1] - nu * (1 + nu) * d[k][0]) / E;
    e = fmax(e, fmax(fabs(ett), fabs(err)));
  }
  return e;
}

typedef struct bulk {
  int ncircles;
  double rc;                 /* circle radius, m */
  double porosity, sxx, syy, k0, rho_por, rho_stress; /* means over the circles */
  double E2d, nu2d, E_ps, nu_ps;           /* used by the BEM: the oedometric step's */
  double s_E2d, s_nu2d, s_E_ps, s_nu_ps, pressure, strain; /* the sample's (cross-check) */
  double s_ratio;  /* its solve ratio before the strain step; NaN when it did not rest */
  int stiffness_ok, sample_particles;
  double t_stiffness;
  double cx[2], cy;          /* circle centres, m */
  double cav_sxx, cav_syy;   /* stress in the cavity's circle before the void, Pa */
  /* the oedometric loading of the assembly itself (a copy, before the void) */
  double q, eps_yy, eps_xx, dsxx, dsyy, M, oed_E2d, oed_nu2d, oed_E_ps, oed_nu_ps, t_oed;
  int oed_particles;
} bulk;

/* ---- the callbacks as the dem library's void driver ---- */

typedef struct drv_ctx {
  run_model *m;
  doline_progress *pg;
  const char *method;
} drv_ctx;

static int drv_equilibrate(void *ctx, double ratio, int64_t max_steps, double *ratio_out, int64_t *steps)
{
  drv_ctx *d = ctx;
  return d->m->equilibrate(d->m, ratio, max_steps, ratio_out, steps);
}

static int drv_changed(void *ctx)
{
  drv_ctx *d = ctx;
  return d->m->changed ? d->m->changed(d->m) : DOLINE_OK;
}

static void drv_progress(void *ctx, int k, int n)
{
  drv_ctx *d = ctx;
  doline_progress_field(d->pg, "stage", "%s %d/%d", d->method, k, n);
  doline_progress_update(d->pg, k);
}

/* ---- bulk properties ---- */

/* Circles at the cavity depth, halfway between the cavity and the box sides, radius as large
 * as fits (at most 10 m), so they see neither the walls nor the cavity's own disturbance
 * (they are measured before the void anyway). */
static int measure_circles(run_model *m, double yc, bulk *b)
{
  const run_setup *s = m->s;
  double xl = s->ap.x0, xr = s->ap.x0 + s->ap.width, xv = s->void_x, rmax = s->ap.rmax;
  double cxs[2] = {0.5 * (xl + xv - s->void_radius), 0.5 * (xr + xv + s->void_radius)};
  double gapw = fmin(cxs[0] - xl, xr - cxs[1]) - 2 * rmax;          /* to the wall */
  double gapv = fmin(xv - s->void_radius - cxs[0], cxs[1] - xv - s->void_radius); /* to the cavity */
  double rc = fmin(fmin(gapw, gapv), fmin(10.0, 0.5 * (m->y_surface - yc)));
  rc = fmin(rc, yc - s->ap.y0 - 2 * rmax);
  if (!(rc >= 3 * rmax))
    return doline_error(DOLINE_ERANGE, "the measurement circles at the cavity depth would be %.3g m across, less than 3 particles; allowed: a wider DEM box", 2 * rc);
  double xc[2] = {cxs[0], cxs[1]}, ycs[2] = {yc, yc}, rcs[2] = {rc, rc};
  dem_mcircle out[2];
  int rc_ = dem_measure_circles(m->sim, 2, xc, ycs, rcs, out);
  if (rc_)
    return rc_;
  b->ncircles = 2;
  b->rc = rc;
  b->cx[0] = xc[0];
  b->cx[1] = xc[1];
  b->cy = yc;
  double rho = s->mat[s->ap.material].mat.density, g = s->gravity, h = m->y_surface - yc;
  for (int k = 0; k < 2; k++) {
    b->porosity += 0.5 * out[k].porosity;
    b->sxx += 0.5 * out[k].sxx;
    b->syy += 0.5 * out[k].syy;
    doline_log_info("measurement circle %d at (%.2f, %.2f) m, r = %.2f m: %d particles, porosity %.4f, sxx %.4g kPa, syy %.4g kPa (compression negative)",
                    k, xc[k], yc, rc, out[k].nparticles, out[k].porosity, out[k].sxx / 1e3, out[k].syy / 1e3);
  }
  /* The stress where the cavity will be (what its excavation releases), for the log. */
  dem_mcircle cav;
  if (!dem_measure_circle(m->sim, xv, yc, s->void_radius, &cav)) {
    b->cav_sxx = cav.sxx;
    b->cav_syy = cav.syy;
    doline_log_info("the cavity's circle before the void (r = %g m): %d particles, porosity %.4f, sxx %.4g kPa, syy %.4g kPa, K0 %.4f",
                    s->void_radius, cav.nparticles, cav.porosity, cav.sxx / 1e3, cav.syy / 1e3, cav.sxx / cav.syy);
  }
  /* The material of the circles: the layer at the cavity depth. */
  for (int l = 0; l < s->nlayers; l++)
    if (h >= s->layer[l].top && h < s->layer[l].bottom)
      rho = s->mat[s->layer[l].material].mat.density;
  b->k0 = b->sxx / b->syy;
  b->rho_por = rho * (1.0 - b->porosity);
  b->rho_stress = g > 0 ? -b->syy / (g * h) : NAN;
  return DOLINE_OK;
}

/* E and nu: dem_rocktest_stiffness on a bonded sample of the cavity depth's material. */
static int measure_stiffness(run_model *m, double yc, bulk *b)
{
  const run_setup *s = m->s;
  double h = m->y_surface - yc;
  int mi = s->ap.material;
  for (int l = 0; l < s->nlayers; l++)
    if (h >= s->layer[l].top && h < s->layer[l].bottom)
      mi = s->layer[l].material;
  const run_material *rm = &s->mat[mi];
  dem_rocktest_params tp;
  dem_rocktest_params_default(&tp);
  double rmean = 0.5 * (rm->rmin + rm->rmax);
  tp.width = fmax(10.0, 30 * rmean);
  tp.height = fmax(8.0, 24 * rmean);
  tp.rmin = rm->rmin;
  tp.rmax = rm->rmax;
  tp.porosity = rm->porosity;
  tp.gap_frac = rm->gap / rm->rmin;
  tp.wall_emod = rm->wall_emod;
  tp.wall_friction = rm->wall_friction;
  tp.damping = rm->damping;
  tp.settle_gravity = s->gravity > 0 ? s->gravity : 9.81;
  tp.nthreads = 1;
  b->pressure = 0.5 * (b->sxx + b->syy);
  b->strain = RUN_STIFFNESS_STRAIN;
  double t0 = doline_clock_seconds();
  dem_rocktest_sample smp;
  memset(&smp, 0, sizeof smp);
  int rc = dem_rocktest_sample_generate(&rm->mat, &tp, (unsigned long)s->seed, &smp);
  dem_stiffness st;
  if (!rc)
    rc = dem_rocktest_stiffness(&rm->mat, &smp, &tp, b->pressure, b->strain, &st);
  b->sample_particles = smp.n;
  dem_rocktest_sample_free(&smp);
  b->t_stiffness = doline_clock_seconds() - t0;
  if (rc)
    return doline_error_prefix(rc, "the stiffness test of [material.%s]: ", rm->name);
  b->s_ratio = st.converged ? st.ratio : NAN;
  b->s_E2d = st.el.E2d;
  b->s_nu2d = st.el.nu2d;
  b->s_E_ps = st.el.E_ps;
  b->s_nu_ps = st.el.nu_ps;
  b->stiffness_ok = isfinite(b->s_E2d) && b->s_E2d > 0 && isfinite(b->s_nu2d) && b->s_nu2d > -1 && b->s_nu2d < 1;
  doline_log_info("stiffness test of [material.%s]: %g m x %g m sample, %d particles, confined at %.4g kPa, strain %g: E2D %.4g GPa, nu2D %.4f; plane strain E %.4g GPa, nu %.4f (%.1f s)",
                  rm->name, tp.width, tp.height, b->sample_particles, b->pressure / 1e3, b->strain, b->s_E2d / 1e9,
                  b->s_nu2d, b->s_E_ps / 1e9, b->s_nu_ps, b->t_stiffness);
  if (!st.converged)
    doline_log_warn("the stiffness test of [material.%s] was not at rest before its strain step (the "
                    "confinement's tolerance or the solve ratio 1e-7 not met; ratio %.3g): E and nu are uncertain",
                    rm->name, st.ratio);
  if (!b->stiffness_ok)
    doline_log_warn("the stiffness test of [material.%s] gave E2D %g Pa, nu2D %g: not an elastic solid", rm->name,
                    b->s_E2d, b->s_nu2d);
  return DOLINE_OK;
}

/* E and nu of the assembly itself: an oedometric load step on a copy of the bonded
 * assembly before the void. A uniform vertical load q on the surface particles (the surface
 * line, one per bin of a mean diameter; q = 1e-5 contact_modulus, so the strain is ~1e-5,
 * that of the cavity), equilibrium by [case] solver; the box walls (friction 0.01) keep the
 * sides from moving, so the column is in 1-D compression:
 *   M = dsyy / eps_yy (constrained modulus), dsxx / dsyy = nu / (1 - nu) (plane strain),
 *   E = M (1 + nu)(1 - 2 nu) / (1 - nu), and the 2-D pair nu2D = nu / (1 - nu), E2D = E / (1 - nu^2)
 * (the inverse of DESIGN.md 8's rule). eps_yy: least-squares slope of uy against y of the
 * particles in the middle half of the width and depths 20-80 % of the box; dsxx, dsyy: the
 * change of the measurement circles' stresses. */
static int measure_oedometer(run_model *m, const char *dir, bulk *b)
{
  const run_setup *s = m->s;
  double t0 = doline_clock_seconds();
  char path[4200];
  snprintf(path, sizeof path, "%s/.oedometer.snap", dir);
  dem_sim *c = NULL;
  dem_tracker *tr = NULL;
  int *ids = NULL;
  double *x0 = NULL, *y0 = NULL, *y1 = NULL;
  int rc = dem_snapshot_write(m->sim, path);
  if (!rc)
    rc = dem_snapshot_read(&c, path);
  remove(path);
  if (!rc && s->threads > 0)
    rc = dem_set_threads(c, s->threads);
  double rmean = 0.5 * (s->ap.rmin + s->ap.rmax), xl = s->ap.x0, xr = s->ap.x0 + s->ap.width;
  int nb = (int)floor((xr - xl) / (2 * rmean));
  if (!rc)
    rc = dem_tracker_create_surface(c, xl, xr, nb, &tr);
  const dem_material *mat = &s->mat[s->ap.material].mat;
  b->q = 1e-5 * mat->emod;
  if (!rc) {
    int nt = dem_tracker_size(tr);
    const int *tid = dem_tracker_ids(tr);
    int nload = 0;
    for (int k = 0; k < nt; k++)
      nload += tid[k] >= 0;
    /* the load q W shared by the surface particles */
    double f = -b->q * (xr - xl) / (nload > 0 ? nload : 1);
    for (int k = 0; k < nt && !rc; k++)
      if (tid[k] >= 0)
        rc = dem_particle_apply(c, tid[k], 0.0, f, 0.0);
  }
  dem_mcircle before[2], after[2];
  double rcs[2] = {b->rc, b->rc}, ycs[2] = {b->cy, b->cy};
  if (!rc)
    rc = dem_measure_circles(c, 2, b->cx, ycs, rcs, before);
  int n = dem_particle_count(m->sim);
  if (!rc) {
    ids = malloc(sizeof(int) * (size_t)n);
    x0 = malloc(sizeof(double) * (size_t)n);
    y0 = malloc(sizeof(double) * (size_t)n);
    y1 = malloc(sizeof(double) * (size_t)n);
    if (!ids || !x0 || !y0 || !y1)
      rc = doline_error(DOLINE_ENOMEM, "out of memory");
  }
  if (!rc)
    rc = dem_particle_ids(c, ids);
  if (!rc)
    rc = dem_get_field(c, DEM_X, n, ids, x0);
  if (!rc)
    rc = dem_get_field(c, DEM_Y, n, ids, y0);
  double *x1 = NULL;
  if (!rc) {
    dem_static_opts o;
    dem_static_opts_default(&o);
    dem_static_report rep;
    rc = dem_equilibrate(c, s->solver, &o, s->round_ratio, s->round_max_steps, &rep);
    if (rc == DOLINE_ENOCONV) {
      doline_log_warn("oedometric step: %s (the state reached is used)", doline_errmsg());
      doline_error_clear();
      rc = DOLINE_OK;
    }
  }
  if (!rc)
    rc = dem_measure_circles(c, 2, b->cx, ycs, rcs, after);
  if (!rc && !(x1 = malloc(sizeof(double) * (size_t)n)))
    rc = doline_error(DOLINE_ENOMEM, "out of memory");
  if (!rc)
    rc = dem_get_field(c, DEM_Y, n, ids, y1);
  if (!rc)
    rc = dem_get_field(c, DEM_X, n, ids, x1);
  if (!rc) {
    /* least squares uy = a + eps_yy y, ux = c + eps_xx x over the middle block */
    double ytop = m->y_surface, H = ytop - s->ap.y0, xm = 0.5 * (xl + xr), W = xr - xl;
    double sy = 0, syy = 0, su = 0, syu = 0, sx = 0, sxx = 0, sv = 0, sxv = 0;
    int k = 0;
    for (int i = 0; i < n; i++) {
      double d = ytop - y0[i];
      if (fabs(x0[i] - xm) > 0.25 * W || d < 0.2 * H || d > 0.8 * H)
        continue;
      double u = y1[i] - y0[i], v = x1[i] - x0[i];
      sy += y0[i], syy += y0[i] * y0[i], su += u, syu += y0[i] * u;
      sx += x0[i], sxx += x0[i] * x0[i], sv += v, sxv += x0[i] * v;
      k++;
    }
    b->oed_particles = k;
    b->eps_yy = k > 2 ? (k * syu - sy * su) / (k * syy - sy * sy) : NAN;
    b->eps_xx = k > 2 ? (k * sxv - sx * sv) / (k * sxx - sx * sx) : NAN;
    b->dsxx = 0.5 * (after[0].sxx - before[0].sxx + after[1].sxx - before[1].sxx);
    b->dsyy = 0.5 * (after[0].syy - before[0].syy + after[1].syy - before[1].syy);
    /* compression negative: dsyy < 0 and eps_yy: uy grows upwards (less settlement at depth), > 0 slope
     * of u against y means shortening: eps_yy = d uy / dy is negative in compression */
    b->M = b->dsyy / b->eps_yy;
    double r = b->dsxx / b->dsyy, nu = r / (1 + r);
    b->oed_nu_ps = nu;
    b->oed_E_ps = b->M * (1 + nu) * (1 - 2 * nu) / (1 - nu);
    b->oed_nu2d = nu / (1 - nu);
    b->oed_E2d = b->oed_E_ps / (1 - nu * nu);
    b->t_oed = doline_clock_seconds() - t0;
    doline_log_info("oedometric step of the assembly (q = %.4g kPa on %d surface particles): eps_yy %.4g, eps_xx %.3g over %d particles, dsyy %.4g kPa, dsxx %.4g kPa: M %.4g GPa, plane strain E %.4g GPa, nu %.4f; 2-D E2D %.4g GPa, nu2D %.4f (%.1f s)",
                    b->q / 1e3, nb, b->eps_yy, b->eps_xx, k, b->dsyy / 1e3, b->dsxx / 1e3, b->M / 1e9, b->oed_E_ps / 1e9,
                    b->oed_nu_ps, b->oed_E2d / 1e9, b->oed_nu2d, b->t_oed);
    if (!(b->M > 0) || !(nu > 0 && nu < 0.5))
      rc = doline_error(DOLINE_ERANGE, "the oedometric step of the assembly gave M = %g Pa, nu = %g: not an elastic solid (eps_yy %g, dsxx %g Pa, dsyy %g Pa)",
                        b->M, nu, b->eps_yy, b->dsxx, b->dsyy);
  }
  free(ids);
  free(x0);
  free(y0);
  free(x1);
  free(y1);
  dem_tracker_destroy(tr);
  dem_destroy(c);
  if (rc)
    doline_error_prefix(rc, "the oedometric step of the assembly: ");
  return rc;
}

/* ---- the profile ---- */

typedef struct profile {
  size_t n;
  double *x, *pts;   /* samples; 2n + 2 evaluation points: samples, mid-points, the axis */
  double *u[NP], *du[NP];
  double axis_uy[NP];
  int have[NP];
} profile;

static void profile_free(profile *p)
{
  free(p->x);
  free(p->pts);
  for (int k = 0; k < NP; k++) {
    free(p->u[k]);
    free(p->du[k]);
  }
}

/* u at the 2n + 2 points (ux, uy pairs) -> samples and dU = U(x + dx/2) - U(x - dx/2) per dx
 * (bem-bench: mid-points clamped to the box edge, differences scaled to the spacing). */
static void split(const profile *p, const double *v, double dx, int k)
{
  size_t n = p->n;
  const double *s = p->pts + n;
  for (size_t i = 0; i < n; i++) {
    double scale = dx / (s[i + 1] - s[i]);
    p->u[k][2 * i] = v[2 * i];
    p->u[k][2 * i + 1] = v[2 * i + 1];
    p->du[k][2 * i] = scale * (v[2 * (n + i + 1)] - v[2 * (n + i)]);
    p->du[k][2 * i + 1] = scale * (v[2 * (n + i + 1) + 1] - v[2 * (n + i) + 1]);
  }
}

static int bem_run(const bem_benchmark_params *bp, const profile *p, double xv, double *v, double *ux, double *uy,
                   bem_info *info)
{
  size_t np = 2 * p->n + 2;
  double *xs = calloc(np, sizeof *xs); /* calloc: gcc cannot see the loop below fill it */
  if (!xs)
    return doline_error(DOLINE_ENOMEM, "out of memory");
  for (size_t i = 0; i < np; i++)
    xs[i] = p->pts[i] - xv; /* the benchmark's cavity is on its axis */
  int rc = bem_benchmark_surface(bp, BEM_MODE_BOX, BEM_LOAD_GRAVITY, xs, np, ux, uy, info);
  for (size_t i = 0; !rc && i < np; i++) {
    v[2 * i] = ux[i];
    v[2 * i + 1] = uy[i];
  }
  free(xs);
  return rc;
}

static int write_outputs(const run_model *m, const profile *p, const bulk *b, const dem_void_report *vr,
                         const run_released *rl, const run_frame_test *ft, const run_frame_test *fs,
                         const run_hole_test *ht,
                         const double near[NCMP][2], const double peaks[NCMP][2], int moved,
                         double umax, doline_h5 *h5, const char *dir, const run_results *res)
{
  const run_setup *s = m->s;
  int rc;
  /* /bulk */
  {
    const char *names[] = {"circles", "circle_radius", "porosity", "sxx", "syy", "k0", "bulk_density",
                           "bulk_density_stress", "q", "eps_yy", "eps_xx", "dsxx", "dsyy", "M", "E2d", "nu2d", "E_ps",
                           "nu_ps", "oedometer_particles", "oedometer_seconds", "pressure", "strain", "sample_particles",
                           "sample_E2d", "sample_nu2d", "sample_E_ps", "sample_nu_ps", "sample_seconds", "sample_ratio"};
    const char *units[] = {"1", "m", "1", "Pa", "Pa", "1", "kg/m^3", "kg/m^3", "Pa", "1", "1", "Pa", "Pa", "Pa", "Pa", "1",
                           "Pa", "1", "1", "s", "Pa", "1", "1", "Pa", "1", "Pa", "1", "s", "1"};
    double row[] = {b->ncircles, b->rc, b->porosity, b->sxx, b->syy, b->k0, b->rho_por, b->rho_stress, b->q, b->eps_yy,
                    b->eps_xx, b->dsxx, b->dsyy, b->M, b->E2d, b->nu2d, b->E_ps, b->nu_ps, b->oed_particles, b->t_oed,
                    b->pressure, b->strain, b->sample_particles, b->s_E2d, b->s_nu2d, b->s_E_ps, b->s_nu_ps,
                    b->t_stiffness, b->s_ratio};
    rc = doline_h5_table_create(h5, "/bulk", sizeof row / sizeof row[0], names, units);
    if (!rc)
      rc = doline_h5_table_append(h5, "/bulk", row);
    if (!rc)
      rc = doline_h5_set_attr(h5, "/bulk", "description",
                              "bulk properties measured in the assembly: porosity, stresses (compression negative), K0 = sxx/syy, bulk density (1 - n) rho and -syy / (g h) from measurement circles at the cavity depth before the void; "
                              "E, nu (used by the BEM): an oedometric load step q on the surface of a copy of the assembly before the void: M = dsyy/eps_yy, dsxx/dsyy = nu/(1-nu) (plane strain), E = M (1+nu)(1-2nu)/(1-nu), 2-D pair nu2D = nu/(1-nu), E2D = E/(1-nu^2); "
                              "sample_*: cross-check, dem_rocktest_stiffness of a separately generated bonded sample of the same material confined at (sxx + syy)/2, strain 'strain'; sample_ratio: its solve ratio before the strain step (NaN: the test did not rest)");
    if (rc)
      return rc;
  }
  /* /profile and the CSV: x, then u of each model, then du of each model. */
  int ncol = 1 + 4 * NP;
  char nbuf[4 * NP][24];
  const char *names[1 + 4 * NP], *units[1 + 4 * NP];
  names[0] = "x";
  for (int k = 0; k < NP; k++) {
    snprintf(nbuf[2 * k], sizeof nbuf[0], "ux_%s", pname[k]);
    snprintf(nbuf[2 * k + 1], sizeof nbuf[0], "uy_%s", pname[k]);
    snprintf(nbuf[2 * NP + 2 * k], sizeof nbuf[0], "dux_%s", pname[k]);
    snprintf(nbuf[2 * NP + 2 * k + 1], sizeof nbuf[0], "duy_%s", pname[k]);
  }
  for (int k = 0; k < 4 * NP; k++)
    names[1 + k] = nbuf[k];
  for (int k = 0; k < ncol; k++)
    units[k] = "m";
  rc = doline_h5_table_create(h5, "/profile", (size_t)ncol, names, units);
  if (!rc)
    rc = doline_h5_set_attr(h5, "/profile", "description",
                            "excavation-induced ground-surface displacement from the reference state (bonded equilibrium before the void): u at x, du = U(x + dx/2) - U(x - dx/2); x to the right from the box centre, y up; "
                            "dem: the surface particle line averaged over +-2 mean diameters; bem2d: BEM box with the measured 2-D pair E2D, nu2D; bemps: with the plane-strain equivalents; kirsch, mindlin: with the plane-strain pair; all with the measured K0 and bulk density; "
                            "diagnostic rows with the plane-strain pair: bemwall: the BEM box with a roller bottom (the DEM box's low-friction bottom wall), geostatic load; bemload: that box loaded by the forces the deleted particles exerted on the remaining ones, removed (Fourier series to 16 harmonics), on a cavity of the contact points' mean radius (/released); bemsec: the BEM box with the secant constants of the frame test at the cavity's wall strain (/frame_secant; without a frame test the plane-strain pair)");
  double row[1 + 4 * NP];
  for (size_t i = 0; i < p->n && !rc; i++) {
    row[0] = p->x[i];
    for (int k = 0; k < NP; k++) {
      row[1 + 2 * k] = p->u[k][2 * i];
      row[2 + 2 * k] = p->u[k][2 * i + 1];
      row[1 + 2 * NP + 2 * k] = p->du[k][2 * i];
      row[2 + 2 * NP + 2 * k] = p->du[k][2 * i + 1];
    }
    rc = doline_h5_table_append(h5, "/profile", row);
  }
  /* /comparison: near-field agreement of the DEM with each BEM */
  if (!rc) {
    const char *cn[] = {"model", "max_duy", "max_dux", "peak_subsidence", "peak_ux", "rel_uy", "rel_ux"};
    const char *cu[] = {"1", "m", "m", "m", "m", "1", "1"};
    rc = doline_h5_table_create(h5, "/comparison", 7, cn, cu);
    for (int k = 0; k < NCMP && !rc; k++) {
      double r2[7] = {k, near[k][1], near[k][0], peaks[k][1], peaks[k][0], near[k][1] / peaks[k][1], near[k][0] / peaks[k][0]};
      rc = doline_h5_table_append(h5, "/comparison", r2);
    }
    if (!rc)
      rc = doline_h5_set_attr(h5, "/comparison", "description",
                              "near field |x - x_void| <= 40 m: max |DEM - BEM| of Uy and Ux, the BEM's peak subsidence (its peak |Uy| when it has no subsidence) and peak |Ux| over the whole profile, and their ratios; model 0: BEM with the 2-D pair (E2D, nu2D), 1: with the plane-strain equivalents; diagnostic rows (plane-strain pair): 2: bemwall (roller bottom as the DEM box), 3: bemload (that box with the DEM's released forces); 4: bemsec, the plane-strain BEM at the frame test's secant constants at the cavity's wall strain (/frame_secant; without a frame test the plane-strain pair)");
  }
  /* /released: the load the void released in the DEM (run_void_int.h) */
  if (!rc) {
    const char *rn[] = {"deleted", "mass", "area", "interactions", "wall_particles", "Fx", "Fy", "weight", "moment",
                        "couple", "r_load", "r_load_sd", "r_centre", "sxx", "syy", "sxy"};
    const char *ru[] = {"1", "kg/m", "m^2", "1", "1", "N/m", "N/m", "N/m", "N", "N", "m", "m", "m", "Pa", "Pa", "Pa"};
    double rr[] = {rl->ndeleted, rl->mass, rl->area, rl->ninter, rl->nwall, rl->Fx, rl->Fy, rl->mass * s->gravity,
                   rl->moment, rl->couple, rl->r_load, rl->r_load_sd, rl->r_centre, rl->sxx, rl->syy, rl->sxy};
    rc = doline_h5_table_create(h5, "/released", sizeof rr / sizeof rr[0], rn, ru);
    if (!rc)
      rc = doline_h5_table_append(h5, "/released", rr);
    if (!rc)
      rc = doline_h5_set_attr(h5, "/released", "description",
                              "the forces the particles of the void zone exerted on the remaining ones before the void (contacts and bonds, at their contact points): count, resultant (Fx, Fy) against the deleted weight (0, -weight), moment about the zone centre, sum of the bond couples (not given to the BEM), "
                              "|F|-weighted mean and s.d. of the contact points' radius, mean radius of the touched particles' centres, and the zone's stress from the first harmonic of the force per radian, f = -r sigma e_r (compression negative)");
  }
  /* /frame: the assembly's plane tensor by the frame test (not in mode hybrid with given constants) */
  if (!rc && ft->nloc > 0) {
    const char *fn[] = {"circles", "radius", "strain", "C11", "C12", "C21", "C22", "C66", "sd_C22", "sd_C66", "K", "G",
                        "E_ps", "nu_ps", "G_isotropy", "seconds"};
    const char *fu[] = {"1", "m", "1", "Pa", "Pa", "Pa", "Pa", "Pa", "Pa", "Pa", "Pa", "Pa", "Pa", "1", "Pa", "s"};
    double fr[] = {ft->nloc, ft->rf, ft->strain, ft->C11, ft->C12, ft->C21, ft->C22, ft->C66, ft->sd_C22, ft->sd_C66,
                   ft->K, ft->G, ft->E_ps, ft->nu_ps, ft->G_oed, ft->seconds};
    rc = doline_h5_table_create(h5, "/frame", sizeof fr / sizeof fr[0], fn, fu);
    if (!rc)
      rc = doline_h5_table_append(h5, "/frame", fr);
    if (!rc)
      rc = doline_h5_set_attr(h5, "/frame", "description",
                              "frame test of the assembly before the void (run_void_int.h): affine strain 'strain' on every particle, those outside circles of radius 'radius' at the cavity and the two measurement circles held, the inside relaxed; "
                              "C_ij from the stress change of the inner circles (means over the circles), G_isotropy = (C22 - C12)/2 (what the oedometric step implies), K, G the isotropic projection, E_ps, nu_ps its plane-strain pair (not given to the BEM: a cross-check of the oedometric constants)");
  }
  /* /frame_secant: the same at the cavity's wall strain (the bemsec row's constants) */
  if (!rc && fs->nloc > 0) {
    const char *fn[] = {"strain", "C11", "C12", "C21", "C22", "C66", "K", "G", "E_ps", "nu_ps", "seconds"};
    const char *fu[] = {"1", "Pa", "Pa", "Pa", "Pa", "Pa", "Pa", "Pa", "Pa", "1", "s"};
    double fr[] = {fs->strain, fs->C11, fs->C12, fs->C21, fs->C22, fs->C66, fs->K, fs->G, fs->E_ps, fs->nu_ps, fs->seconds};
    rc = doline_h5_table_create(h5, "/frame_secant", sizeof fr / sizeof fr[0], fn, fu);
    if (!rc)
      rc = doline_h5_table_append(h5, "/frame_secant", fr);
    if (!rc)
      rc = doline_h5_set_attr(h5, "/frame_secant", "description",
                              "the frame test of /frame at 'strain', the largest strain change at the cavity wall of the plane-strain Kirsch solution (sigma_v = bulk density g depth, the measured K0) with the secant constants themselves (one fixed-point step from the small-strain ones): the secant tensor; its E_ps, nu_ps are the bemsec row's");
  }
  /* /hole: the hole's compliance by load mode (mode dem) */
  if (!rc && ht->nsurf > 0) {
    const char *hn[] = {"mode", "dem_uy", "bem_uy", "ratio"};
    const char *hu[] = {"1", "m", "m", "1"};
    rc = doline_h5_table_create(h5, "/hole", 4, hn, hu);
    for (int k = 0; k < 5 && !rc; k++) {
      double hr[4] = {k, ht->dem_uy[k], ht->bem_uy[k], ht->dem_uy[k] / ht->bem_uy[k]};
      rc = doline_h5_table_append(h5, "/hole", hr);
    }
    if (!rc)
      rc = doline_h5_set_attr(h5, "/hole", "description",
                              "the hole's compliance after the void (run_void_int.h): Uy of the surface particles within +-2 mean diameters of the void, DEM (a load on the particles that touched the deleted ones, static solve on a copy) against the BEM box with a roller bottom and the same load on a cavity of the contact points' mean radius; "
                              "mode 0: the deleted weight upwards; 1: a uniform pull of the zone's mean stress; 2: the released forces put back (bem_uy = -the void's own Uy: ratio 1 = an elastic void); 3: the released load's Fourier series to k = 2 removed; 4: the released forces removed at the particles' centres without moments (BEM: bemload)");
  }
  double rrow[RUN_NRESULTS];
  run_results_to_row(res, rrow);
  if (!rc)
    rc = doline_h5_table_create(h5, "/results", RUN_NRESULTS, run_result_names, run_result_units);
  if (!rc)
    rc = doline_h5_table_append(h5, "/results", rrow);
  char a[256];
  const char *better = near[0][1] / peaks[0][1] + near[0][0] / peaks[0][0] <= near[1][1] / peaks[1][1] + near[1][0] / peaks[1][0]
                           ? "2-D pair (E2D, nu2D)"
                           : "plane-strain equivalents";
  struct { const char *k; double v; } at[] = {
    {"nearfield_uy_bem2d", near[0][1] / peaks[0][1]}, {"nearfield_ux_bem2d", near[0][0] / peaks[0][0]},
    {"nearfield_uy_bemps", near[1][1] / peaks[1][1]}, {"nearfield_ux_bemps", near[1][0] / peaks[1][0]},
    {"nearfield_uy_bemwall", near[2][1] / peaks[2][1]}, {"nearfield_ux_bemwall", near[2][0] / peaks[2][0]},
    {"nearfield_uy_bemload", near[3][1] / peaks[3][1]}, {"nearfield_ux_bemload", near[3][0] / peaks[3][0]},
    {"nearfield_uy_bemsec", near[4][1] / peaks[4][1]}, {"nearfield_ux_bemsec", near[4][0] / peaks[4][0]},
    {"E2d", b->E2d}, {"nu2d", b->nu2d}, {"E_ps", b->E_ps}, {"nu_ps", b->nu_ps}, {"k0", b->k0},
    {"bulk_density", b->rho_por}, {"porosity", b->porosity}, {"particles_removed", vr->removed},
    {"void_seconds", vr->seconds}, {"void_steps", (double)vr->steps}, {"void_equilibria", vr->rounds},
    {"void_ratio", vr->ratio}, {"void_converged", vr->converged}, {"particles_moved_1mm", moved},
    {"max_particle_displacement", umax}};
  for (size_t k = 0; !rc && k < sizeof at / sizeof at[0]; k++) {
    snprintf(a, sizeof a, "%.10g", at[k].v);
    rc = doline_h5_set_attr(h5, "/results", at[k].k, a);
  }
  if (!rc)
    rc = doline_h5_set_attr(h5, "/results", "better_moduli", better);
  if (!rc)
    rc = doline_h5_set_attr(h5, "/results", "method", s->method);
  if (rc)
    return rc;

  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, RUN_CSV);
  doline_atomic *at_ = NULL;
  if ((rc = doline_atomic_begin(path, &at_, NULL)))
    return rc;
  FILE *f = doline_atomic_stream(at_);
  for (int k = 0; k < ncol; k++)
    fprintf(f, "%s%s", k ? "," : "", names[k]);
  fputc('\n', f);
  for (size_t i = 0; i < p->n; i++) {
    fprintf(f, "%.10g", p->x[i]);
    for (int k = 0; k < NP; k++)
      fprintf(f, ",%.10e,%.10e", p->u[k][2 * i], p->u[k][2 * i + 1]);
    for (int k = 0; k < NP; k++)
      fprintf(f, ",%.10e,%.10e", p->du[k][2 * i], p->du[k][2 * i + 1]);
    fputc('\n', f);
  }
  if (ferror(f)) {
    doline_atomic_abort(at_);
    return doline_error(DOLINE_EIO, "%s: write error", path);
  }
  if ((rc = doline_atomic_commit(at_)))
    return rc;

  snprintf(path, sizeof path, "%s/%s", dir, RUN_PNG);
  const char *name = "";
  doline_case_get_string(s->c, "case", "name", &name);
  char title[512], l0[80], l1[80], l2[80];
  snprintf(title, sizeof title, "%s: %s, r = %g m at h = %g m, %d particles; measured K0 %.3f", name, s->method,
           s->void_radius, s->void_depth, m->assembly.particles, b->k0);
  snprintf(l0, sizeof l0, "DEM (%s)", s->method);
  snprintf(l1, sizeof l1, "BEM E2D %.3g GPa, nu2D %.3f", b->E2d / 1e9, b->nu2d);
  snprintf(l2, sizeof l2, "BEM plane strain %.3g GPa, %.3f", b->E_ps / 1e9, b->nu_ps);
  const char *labels[NP] = {l0, l1, l2, "Kirsch (plane strain)", "Mindlin (plane strain)",
                            "BEM plane strain, roller bottom", "BEM with the DEM's released forces",
                            "BEM, secant constants at the cavity's strain"};
  const double *u[NP], *du[NP];
  for (int k = 0; k < NP; k++) {
    u[k] = p->u[k];
    du[k] = p->du[k];
  }
  return run_plot_profiles(path, title, p->n, p->x, NP, u, du, labels);
}

int run_void_execute(run_model *m, doline_h5 *h5, const char *dir, doline_progress *pg, run_results *res)
{
  const run_setup *s = m->s;
  dem_void_method method = !strcmp(s->method, "M1")   ? DEM_VOID_M1
                           : !strcmp(s->method, "M2") ? DEM_VOID_M2
                           : !strcmp(s->method, "M3") ? DEM_VOID_M3
                           : !strcmp(s->method, "M4") ? DEM_VOID_M4
                                                      : 0;
  if (!method || !s->circle)
    return doline_error(DOLINE_EINVAL, "[void] method = %s shape %s: run_void_execute installs M1-M4 circles", s->method,
                        s->circle ? "circle" : "half-ellipse");
  double yc = m->y_surface - s->void_depth;
  dem_zone z = {.kind = DEM_ZONE_CIRCLE, .cx = s->void_x, .cy = yc, .a = s->void_radius};
  bulk b;
  memset(&b, 0, sizeof b);
  run_released rl;
  memset(&rl, 0, sizeof rl);
  run_frame_test ft, fs;
  memset(&ft, 0, sizeof ft);
  memset(&fs, 0, sizeof fs);
  run_hole_test ht;
  memset(&ht, 0, sizeof ht);
  profile p;
  memset(&p, 0, sizeof p);
  double *v = NULL, *ux = NULL, *uy = NULL, *xrel = NULL;
  void *snap = NULL; /* [void] sites: the sim before the void */
  size_t snap_size = 0;
  int vr_moved = 0;
  double vr_umax = 0;
  run_picture_ref *pref = NULL;
  int rc = m->reset_reference(m);
  if (!rc && s->pictures)
    rc = run_picture_ref_create(m, &pref);
  if (!rc)
    rc = measure_circles(m, yc, &b);
  const run_material *cm = &s->mat[s->ap.material];
  /* Mode hybrid with the far field's constants given: the patch lost its walls at the switch,
   * so it is no oedometer (the step can only end at its cap: 461 of 690 s of the hybrid
   * benchmark), and the BEM it is compared with is the far field itself. */
  int use_bem_constants = s->hybrid && cm->has_bem;
  if (!rc && !use_bem_constants) {
    doline_progress_field(pg, "stage", "oedometric step");
    rc = measure_oedometer(m, dir, &b);
  }
  if (!rc && use_bem_constants) {
    doline_log_info("the BEM comparison uses [material.%s] bem_modulus and bem_poisson (the far field's constants)",
                    cm->name);
    b.M = b.q = b.eps_yy = b.eps_xx = b.dsxx = b.dsyy = b.t_oed = NAN;
    b.pressure = b.strain = b.t_stiffness = NAN;
    b.oed_E_ps = cm->bem_E;
    b.oed_nu_ps = cm->bem_nu;
    b.oed_nu2d = cm->bem_nu / (1 - cm->bem_nu);
    b.oed_E2d = cm->bem_E / (1 - cm->bem_nu * cm->bem_nu);
  }
  int diag = !strcmp(s->hole_test, "on") ||
             (!strcmp(s->hole_test, "auto") && dem_particle_count(m->sim) <= RUN_DIAG_MAX_PARTICLES);
  if (!diag && !strcmp(s->hole_test, "off"))
    doline_log_info("the hole test is skipped ([output] hole_test = off)");
  else if (!diag)
    doline_log_info("%d particles: the hole test is skipped ([output] hole_test = auto: at most %d, 5 static solves of the whole box; 'on' runs it)",
                    dem_particle_count(m->sim), RUN_DIAG_MAX_PARTICLES);
  if (!rc && !use_bem_constants) {
    /* the whole plane tensor where the cavity will be and at the two circles (run_void_int.h) */
    doline_progress_field(pg, "stage", "frame test");
    double fx[3] = {s->void_x, b.cx[0], b.cx[1]}, fy[3] = {yc, yc, yc}, t0 = doline_clock_seconds();
    rc = run_void_frame_test(m->sim, s->solver, s->round_ratio, s->round_max_steps, 3, fx, fy, b.rc, s->ap.rmax, 1e-5, &ft);
    ft.seconds = doline_clock_seconds() - t0;
    if (rc == DOLINE_ERANGE) {
      /* a diagnostic only: a box too small for its circles runs without it (no /frame) */
      doline_log_warn("%s; the frame test is left out", doline_errmsg());
      doline_error_clear();
      ft.nloc = 0;
      rc = DOLINE_OK;
    } else if (!rc)
      doline_log_info("frame test (3 circles r = %.2f m at the cavity depth, strain 1e-5): C11 %.4g, C22 %.4g (s.d. %.2g), C12 %.4g, C21 %.4g, C66 %.4g (s.d. %.2g) GPa; isotropy from C22, C12 would give G %.4g GPa; isotropic projection K %.4g, G %.4g GPa: plane strain E %.4g GPa, nu %.4f (%.1f s)",
                      ft.rf, ft.C11 / 1e9, ft.C22 / 1e9, ft.sd_C22 / 1e9, ft.C12 / 1e9, ft.C21 / 1e9, ft.C66 / 1e9,
                      ft.sd_C66 / 1e9, ft.G_oed / 1e9, ft.K / 1e9, ft.G / 1e9, ft.E_ps / 1e9, ft.nu_ps, ft.seconds);
    /* The secant constants at the cavity's own strain (bench/RESULTS.md, session 6: the network
     * is ~20 % softer at 3e-4 than at 1e-5, and the isotropic DEM follows the BEM run with the
     * softer one): the frame test again at the Kirsch wall strain of the small-strain constants,
     * then once more at the wall strain of the secant constants found (a fixed-point step). */
    const double sv = b.rho_por * s->gravity * s->void_depth;
    for (int it = 0; !rc && ft.nloc > 0 && it < 2; it++) {
      const run_frame_test *base = it ? &fs : &ft;
      double eps = kirsch_wall_strain(sv, b.k0, base->E_ps, base->nu_ps);
      if (!(eps > 1e-7 && eps < 5e-3)) {
        doline_log_warn("the cavity's wall strain %.3g is out of the frame test's range: no secant constants", eps);
        fs.nloc = 0;
        break;
      }
      double t1 = doline_clock_seconds();
      rc = run_void_frame_test(m->sim, s->solver, s->round_ratio, s->round_max_steps, 3, fx, fy, b.rc, s->ap.rmax, eps, &fs);
      fs.seconds = doline_clock_seconds() - t1;
      if (!rc)
        doline_log_info("frame test at the cavity's wall strain %.3g (Kirsch, sigma_v %.4g kPa, K0 %.3f, with the %s constants): C11 %.4g, C22 %.4g, C12 %.4g, C66 %.4g GPa: plane strain E %.4g GPa, nu %.4f (%.1f s)",
                        eps, sv / 1e3, b.k0, it ? "secant" : "small-strain", fs.C11 / 1e9, fs.C22 / 1e9, fs.C12 / 1e9,
                        fs.C66 / 1e9, fs.E_ps / 1e9, fs.nu_ps, fs.seconds);
    }
  }
  if (rc)
    goto out;
  b.E2d = b.oed_E2d;
  b.nu2d = b.oed_nu2d;
  b.E_ps = b.oed_E_ps;
  b.nu_ps = b.oed_nu_ps;
  doline_log_info("bulk at the cavity depth (%g m): porosity %.4f, K0 %.4f, bulk density %.1f kg/m^3 ((1 - n) rho), %.1f kg/m^3 (-syy / g h)",
                  s->void_depth, b.porosity, b.k0, b.rho_por, b.rho_stress);

  /* Every particle's reference position: how far the particles around the void moved (a
   * particle dropping into the cavity shows here, not in the elastic profile). */
  int nref = dem_particle_count(m->sim);
  int *rid = malloc(sizeof(int) * (size_t)(nref + 1));
  double *rx = malloc(sizeof(double) * (size_t)(nref + 1)), *ry = malloc(sizeof(double) * (size_t)(nref + 1));
  rc = rid && rx && ry ? dem_particle_ids(m->sim, rid) : doline_error(DOLINE_ENOMEM, "out of memory");
  if (!rc)
    rc = dem_get_field(m->sim, DEM_X, nref, rid, rx);
  if (!rc)
    rc = dem_get_field(m->sim, DEM_Y, nref, rid, ry);
  if (rc) {
    free(rid), free(rx), free(ry);
    goto out;
  }

  /* The load the void will release: the zone's particles' forces on the others, now. */
  if ((rc = run_void_released(m->sim, &z, &rl))) {
    free(rid), free(rx), free(ry);
    goto out;
  }
  doline_log_info("released by the void: %d particles (%.4g kN/m), %d contacts and bonds with %d remaining particles; resultant (%.4g, %.4g) kN/m, moment %.4g kN m/m, bond couples %.4g kN m/m; contact points at r = %.3f +- %.3f m, the touched centres at %.3f m; stress of the zone (first harmonic) sxx %.4g, syy %.4g, sxy %.4g kPa",
                  rl.ndeleted, rl.mass * s->gravity / 1e3, rl.ninter, rl.nwall, rl.Fx / 1e3, rl.Fy / 1e3, rl.moment / 1e3,
                  rl.couple / 1e3, rl.r_load, rl.r_load_sd, rl.r_centre, rl.sxx / 1e3, rl.syy / 1e3, rl.sxy / 1e3);

  /* [void] sites > 1: the state the further sites start from (the reference state: the
   * measurements above worked on copies) */
  if (s->sites > 1 && (rc = dem_snapshot_write_mem(m->sim, &snap, &snap_size))) {
    free(rid), free(rx), free(ry);
    goto out;
  }

  /* The void. */
  dem_void_params vp;
  dem_void_params_default(&vp);
  vp.increments = s->deletion_steps;
  vp.reductions = s->reduction_steps;
  vp.factor = s->reduction_factor;
  vp.ratio = s->round_ratio;
  vp.max_steps = s->round_max_steps;
  drv_ctx dc = {m, pg, s->method};
  dem_void_driver drv = {drv_equilibrate, drv_changed, drv_progress, &dc};
  dem_void_report vr;
  doline_progress_field(pg, "stage", "%s", s->method);
  rc = dem_void_install(m->sim, &z, method, &vp, &drv, &vr);
  doline_log_info("void %s: %d particles %s, area %.4f m^2 (%.4f of the circle), %d bonds removed, %d equilibria, %lld steps, last ratio %.3g%s, %.2f s",
                  s->method, vr.removed, method <= DEM_VOID_M2 ? "deleted" : "reduced", vr.area,
                  vr.area / (M_PI * s->void_radius * s->void_radius), vr.bonds_removed, vr.rounds, (long long)vr.steps,
                  vr.ratio, vr.converged ? "" : " (NOT converged)", vr.seconds);
  if (rc == DOLINE_ENOCONV) {
    doline_log_warn("%s; the profile is of the state reached", doline_errmsg());
    doline_error_clear();
    rc = DOLINE_OK;
  }
  if (!rc) {
    int moved = 0, imax = -1;
    double umax = 0;
    for (int i = 0; i < nref; i++) {
      dem_particle pp;
      if (dem_particle_get(m->sim, rid[i], &pp)) {
        doline_error_clear(); /* deleted */
        continue;
      }
      double u = hypot(pp.x - rx[i], pp.y - ry[i]);
      moved += u > 1e-3;
      if (u > umax) {
        umax = u;
        imax = i;
      }
    }
    vr_moved = moved;
    vr_umax = umax;
    if (imax >= 0)
      doline_log_info("after the void: %d particles moved more than 1 mm; the largest displacement %.4g mm, of the particle at (%.2f, %.2f) m (%.2f m from the cavity centre)",
                      moved, 1e3 * umax, rx[imax], ry[imax], hypot(rx[imax] - z.cx, ry[imax] - z.cy));
  }
  free(rid), free(rx), free(ry);
  if (rc)
    goto out;
  res->removed_volume = vr.area * 1.0; /* unit thickness */

  /* Samples (bem-bench's): x = xc - w .. xc + w about the box centre, mid-points clamped. */
  double dx = s->profile_spacing;
  /* 0: the whole box; mode dem: the part the BEM box centred on the void covers (run_setup.c) */
  double xmax = s->profile_half_width > 0 ? s->profile_half_width
                                          : 0.5 * (m->x_max - m->x_min) - (s->hybrid ? 0.0 : fabs(s->void_x));
  double xcen = 0.5 * (m->x_min + m->x_max), edge = 0.5 * (m->x_max - m->x_min);
  p.n = bem_profile_count(xmax, dx);
  size_t np = 2 * p.n + 2;
  p.x = malloc(p.n * sizeof *p.x);
  p.pts = malloc(np * sizeof *p.pts);
  v = malloc(2 * np * sizeof *v);
  ux = malloc(np * sizeof *ux);
  uy = malloc(np * sizeof *uy);
  rc = p.x && p.pts && v && ux && uy ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "out of memory for %zu samples", p.n);
  for (int k = 0; k < NP && !rc; k++) {
    p.u[k] = malloc(2 * p.n * sizeof(double));
    p.du[k] = malloc(2 * p.n * sizeof(double));
    if (!p.u[k] || !p.du[k])
      rc = doline_error(DOLINE_ENOMEM, "out of memory for %zu samples", p.n);
  }
  if (rc)
    goto out;
  const double h = 0.5 * (double)(p.n - 1) * dx; /* the samples centred within +-xmax (bem.h) */
  for (size_t i = 0; i < p.n; i++)
    p.pts[i] = p.x[i] = xcen - h + (double)i * dx;
  /* mid-points clamped to the DEM box and (mode dem) to the BEM box centred on the void */
  double lo = xcen - edge, hi = xcen + edge;
  if (!s->hybrid)
    lo = fmax(lo, s->void_x - edge), hi = fmin(hi, s->void_x + edge);
  for (size_t j = 0; j <= p.n; j++)
    p.pts[p.n + j] = fmin(hi, fmax(lo, xcen - h - 0.5 * dx + (double)j * dx));
  p.pts[np - 1] = s->void_x;
  if ((rc = m->surface(m, p.pts, np, v)))
    goto out;
  split(&p, v, dx, P_DEM);
  p.axis_uy[P_DEM] = v[2 * (np - 1) + 1];

  /* E, nu of the material, then the continuum solutions with the measured constants. */
  if (use_bem_constants) {
    b.s_E2d = b.s_nu2d = b.s_E_ps = b.s_nu_ps = b.s_ratio = NAN; /* no cross-check: the constants are given */
  } else {
    doline_progress_field(pg, "stage", "stiffness test");
    if ((rc = measure_stiffness(m, yc, &b)))
      goto out;
  }
  doline_progress_field(pg, "stage", "BEM");
  bem_benchmark_params bp;
  bem_benchmark_defaults(&bp);
  bp.radius = s->void_radius;
  bp.depth = s->void_depth;
  bp.width = m->x_max - m->x_min;
  bp.height = s->hybrid ? s->height : m->y_surface - s->ap.y0;
  bp.K0 = b.k0;
  bp.rho = b.rho_por;
  bp.g = s->gravity;
  double dh = 4;
  long long ne = 64;
  doline_case_get_double(s->c, "bem", "fixed_depth_ratio", &dh);
  doline_case_get_int(s->c, "bem", "cavity_elements", &ne);
  bp.dh = dh;
  bp.elements = (int)ne;
  bem_info info;
  /* The geostatic box with the measured constants: the 2-D pair, the plane-strain pair, and the
   * secant constants at the cavity's strain (bemsec; without a frame test, e.g. mode hybrid with
   * the far field's constants or a box too small for the circles, the plane-strain pair again). */
  static const int geo_row[3] = {P_BEM2D, P_BEMPS, P_BEMSEC};
  for (int r = 0; r < 3 && !rc; r++) {
    const int k = geo_row[r];
    bp.E = k == P_BEM2D ? b.E2d : k == P_BEMSEC && fs.nloc > 0 ? fs.E_ps : b.E_ps;
    bp.nu = k == P_BEM2D ? b.nu2d : k == P_BEMSEC && fs.nloc > 0 ? fs.nu_ps : b.nu_ps;
    if (!(bp.nu >= 0 && bp.nu < 0.5)) {
      rc = doline_error(DOLINE_ERANGE, "measured Poisson ratio %g (%s) outside [0, 0.5) of the BEM", bp.nu, pname[k]);
      break;
    }
    if (!(rc = bem_run(&bp, &p, s->void_x, v, ux, uy, &info))) {
      split(&p, v, dx, k);
      p.axis_uy[k] = v[2 * (np - 1) + 1];
      doline_log_info("BEM box (%s: E %.4g GPa, nu %.4f, K0 %.4f, rho %.1f kg/m^3%s): %zu unknowns, %.2f s", pname[k],
                      bp.E / 1e9, bp.nu, bp.K0, bp.rho,
                      k != P_BEMSEC ? "" : fs.nloc > 0 ? "; the secant constants at the cavity's strain"
                                                       : "; no frame test: the plane-strain pair",
                      info.nunknowns, info.t_assemble + info.t_solve);
    }
  }
  /* The diagnostic rows (plane-strain pair): the DEM box's roller bottom, then its own load. */
  for (int k = P_BEMWALL; k <= P_BEMLOAD && !rc; k++) {
    bp.E = b.E_ps;
    bp.nu = b.nu_ps;
    double *xs = malloc(np * sizeof *xs);
    rc = xs ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "out of memory");
    for (size_t i = 0; !rc && i < np; i++)
      xs[i] = p.pts[i] - s->void_x;
    if (!rc)
      rc = run_void_bem_box(&bp, 1, k == P_BEMLOAD ? &rl : NULL, rl.r_load, xs, np, ux, uy, &info);
    free(xs);
    for (size_t i = 0; !rc && i < np; i++) {
      v[2 * i] = ux[i];
      v[2 * i + 1] = uy[i];
    }
    if (!rc) {
      split(&p, v, dx, k);
      p.axis_uy[k] = v[2 * (np - 1) + 1];
      doline_log_info("BEM box %s (plane strain E %.4g GPa, nu %.4f; roller bottom; %s): Uy above the cavity %.4f mm",
                      pname[k], bp.E / 1e9, bp.nu, k == P_BEMLOAD ? "the DEM's released forces" : "geostatic load",
                      1e3 * p.axis_uy[k]);
    }
  }
  if (!rc && !s->hybrid && diag) {
    /* the hole's compliance by load mode (run_void_int.h), plane-strain pair */
    double rmean = 0.5 * (s->ap.rmin + s->ap.rmax);
    int nbins = (int)floor((m->x_max - m->x_min) / (2 * rmean));
    doline_progress_field(pg, "stage", "hole test");
    rc = run_void_hole_test(m->sim, s->solver, s->round_ratio, s->round_max_steps, &z, &rl, s->gravity, m->x_min, m->x_max, nbins, 4 * rmean, &bp,
                            p.axis_uy[P_DEM], &ht);
    if (rc == DOLINE_ERANGE) {
      /* a diagnostic only, as the frame test: a void touching too few particles, or no
       * surface particle above it, runs without it (no /hole) */
      doline_log_warn("%s; the hole test is left out", doline_errmsg());
      doline_error_clear();
      memset(&ht, 0, sizeof ht);
      rc = DOLINE_OK;
    } else if (!rc)
      doline_log_info("hole test (%d surface particles within %.3g m): the deleted weight upwards: DEM Uy %.4f mm, BEM %.4f mm (x %.3f); a uniform pull p = %.4g kPa on the wall: DEM Uy %.4f mm, BEM %.4f mm (x %.3f); the released forces put back: Uy %.4f mm against %.4f mm for an elastic void (x %.3f); their smooth part (k <= 2) removed: DEM Uy %.4f mm, BEM %.4f mm (x %.3f); the forces removed at the centres without moments: DEM Uy %.4f mm, BEM %.4f mm (x %.3f)",
                      ht.nsurf, 4 * rmean, 1e3 * ht.dem_uy[0], 1e3 * ht.bem_uy[0], ht.dem_uy[0] / ht.bem_uy[0], ht.p / 1e3,
                      1e3 * ht.dem_uy[1], 1e3 * ht.bem_uy[1], ht.dem_uy[1] / ht.bem_uy[1], 1e3 * ht.dem_uy[2],
                      1e3 * ht.bem_uy[2], ht.dem_uy[2] / ht.bem_uy[2], 1e3 * ht.dem_uy[3], 1e3 * ht.bem_uy[3],
                      ht.dem_uy[3] / ht.bem_uy[3], 1e3 * ht.dem_uy[4], 1e3 * ht.bem_uy[4], ht.dem_uy[4] / ht.bem_uy[4]);
  }
  if (!rc) {
    /* Kirsch and Mindlin with the plane-strain pair (both are plane-strain solutions). */
    bem_analytic_params ap;
    bem_analytic_params_from_benchmark(&bp, &ap);
    double *xs = malloc(np * sizeof *xs);
    bem_analytic_mindlin *md = NULL;
    rc = xs ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "out of memory");
    for (size_t i = 0; !rc && i < np; i++)
      xs[i] = p.pts[i] - s->void_x;
    if (!rc)
      rc = bem_analytic_kirsch_surface(&ap, np, xs, ux, uy);
    for (size_t i = 0; !rc && i < np; i++) {
      v[2 * i] = ux[i];
      v[2 * i + 1] = uy[i];
    }
    if (!rc)
      split(&p, v, dx, P_KIRSCH);
    if (!rc)
      rc = bem_analytic_mindlin_create(&ap, 0, &md);
    if (!rc)
      rc = bem_analytic_mindlin_surface(md, np, xs, ux, uy);
    for (size_t i = 0; !rc && i < np; i++) {
      v[2 * i] = ux[i];
      v[2 * i + 1] = uy[i];
    }
    if (!rc)
      split(&p, v, dx, P_MINDLIN);
    bem_analytic_mindlin_destroy(md);
    free(xs);
    if (rc)
      doline_error_prefix(rc, "analytical solutions: ");
  }
  if (rc)
    goto out;

  /* Results (the DEM's) and the near-field agreement. */
  res->uy_axis = p.axis_uy[P_DEM];
  res->peak_subsidence = res->peak_uplift = res->peak_ux = 0;
  for (size_t i = 0; i < p.n; i++) {
    double uyi = p.u[P_DEM][2 * i + 1], uxi = p.u[P_DEM][2 * i];
    if (-uyi > res->peak_subsidence) {
      res->peak_subsidence = -uyi;
      res->x_peak_subsidence = p.x[i];
    }
    if (uyi > res->peak_uplift)
      res->peak_uplift = uyi;
    if (fabs(uxi) > res->peak_ux)
      res->peak_ux = fabs(uxi);
  }
  xrel = malloc((p.n ? p.n : 1) * sizeof *xrel);
  if (!xrel) {
    rc = doline_error(DOLINE_ENOMEM, "out of memory");
    goto out;
  }
  for (size_t i = 0; i < p.n; i++)
    xrel[i] = p.x[i] - s->void_x;
  double near[NCMP][2], peaks[NCMP][2];
  static const char *const cmp_name[NCMP] = {"(2-D pair)", "(plane-strain equivalents)", "bemwall (roller bottom)",
                                             "bemload (the DEM's released forces)",
                                             "bemsec (secant constants at the cavity's strain)"};
  for (int k = 0; k < NCMP; k++) {
    const double *bu = p.u[cmp_row[k]];
    near[k][0] = run_void_near_diff(p.n, xrel, p.u[P_DEM], bu, 0);
    near[k][1] = run_void_near_diff(p.n, xrel, p.u[P_DEM], bu, 1);
    int no_sub = run_void_peaks(p.n, bu, peaks[k]);
    doline_log_info("near field |x| <= %g m, DEM vs BEM %s: max |dUy| %.4g mm = %.1f %% of the BEM peak %s %.4g mm; max |dUx| %.4g mm = %.1f %% of the BEM peak |Ux| %.4g mm",
                    RUN_NEAR_FIELD, cmp_name[k], 1e3 * near[k][1],
                    100 * near[k][1] / peaks[k][1], no_sub ? "|Uy| (it has no subsidence)" : "subsidence",
                    1e3 * peaks[k][1], 1e3 * near[k][0], 100 * near[k][0] / peaks[k][0],
                    1e3 * peaks[k][0]);
  }
  /* The DEM's Ux split about the void's axis (issue 5 item 1): the excavation's Ux is odd in
   * x - x_void (the BEM's exactly), so the odd part (Ux(x) - Ux(-x)) / 2 is what a mean over
   * seeds converges to and the even part is the packing's asymmetry (seed noise, a rigid
   * shift): the even part's size says how many seeds a mean needs, the odd part's distance
   * from the BEM what no number of seeds removes. Needs samples symmetric about the void
   * (it is at the box centre, as in the benchmarks). */
  if (fabs(s->void_x - xcen) <= 1e-9 * (1 + edge)) {
    double omax = 0, emax = 0, e2 = 0, dodd[2] = {0, 0};
    int nev = 0;
    for (size_t i = 0; i < p.n; i++) {
      double ua = p.u[P_DEM][2 * i], ub = p.u[P_DEM][2 * (p.n - 1 - i)];
      if (fabs(p.x[i] - s->void_x) > RUN_NEAR_FIELD || !isfinite(ua) || !isfinite(ub))
        continue;
      double odd = 0.5 * (ua - ub), even = 0.5 * (ua + ub);
      omax = fmax(omax, fabs(odd));
      emax = fmax(emax, fabs(even));
      e2 += even * even;
      nev++;
      for (int k = 0; k < 2; k++)
        dodd[k] = fmax(dodd[k], fabs(odd - p.u[cmp_row[k]][2 * i]));
    }
    if (nev > 0)
      doline_log_info("near field |x| <= %g m, the DEM's Ux about the void's axis: odd part (the excavation's) peak %.4g mm, max |odd - BEM| %.4g mm = %.1f %% (2-D pair) / %.4g mm = %.1f %% (plane strain) of the BEM peak |Ux|; even part (the assembly's asymmetry) max %.4g mm, rms %.4g mm",
                      RUN_NEAR_FIELD, 1e3 * omax, 1e3 * dodd[0], 100 * dodd[0] / peaks[0][0], 1e3 * dodd[1],
                      100 * dodd[1] / peaks[1][0], 1e3 * emax, 1e3 * sqrt(e2 / nev));
  }
  double rho_p = s->mat[s->ap.material].mat.density;
  doline_log_info("removed weight %.4g kN/m (particles, %.1f kg/m^3) vs %.4g kN/m of the BEM's bulk circle; DEM Uy above the cavity %.4f mm, BEM %.4f mm (2-D pair), %.4f mm (plane strain)",
                  rho_p * s->gravity * vr.area / 1e3, rho_p,
                  b.rho_por * s->gravity * M_PI * s->void_radius * s->void_radius / 1e3, 1e3 * p.axis_uy[P_DEM],
                  1e3 * p.axis_uy[P_BEM2D], 1e3 * p.axis_uy[P_BEMPS]);
  doline_progress_field(pg, "stage", "writing");
  rc = write_outputs(m, &p, &b, &vr, &rl, &ft, &fs, &ht, (const double(*)[2])near, (const double(*)[2])peaks, vr_moved, vr_umax, h5, dir, res);
  if (!rc && pref) {
    /* The particles after the void (paper Fig. 4a setup), by [output] picture_colour. */
    char path[4200], title[256];
    snprintf(path, sizeof path, "%s/%s", dir, RUN_PICTURE);
    snprintf(title, sizeof title, "%s: %s cavity r = %g m at %g m depth", doline_case_path(s->c), s->method,
             s->void_radius, s->void_depth);
    rc = run_picture_write(m, pref, path, title);
  }
  if (!rc && s->sites > 1) {
    static const char *const row_names[3] = {"bem2d", "bemps", "bemsec"};
    const double *row_u[3] = {p.u[P_BEM2D], p.u[P_BEMPS], p.u[P_BEMSEC]};
    run_void_sites_in si = {.zone = &z, .method = method, .params = &vp, .driver = &drv, .snap = snap,
                            .snap_size = snap_size, .removed = vr.removed, .n = p.n, .xrel = xrel,
                            .dem_u = p.u[P_DEM], .nrows = 3, .row_names = row_names, .row_u = row_u};
    doline_progress_field(pg, "stage", "sites");
    rc = run_void_sites(m, &si, h5, dir);
  }
out:
  free(xrel);
  free(snap);
  run_released_free(&rl);
  run_picture_ref_destroy(pref);
  profile_free(&p);
  free(v);
  free(ux);
  free(uy);
  return rc;
}
