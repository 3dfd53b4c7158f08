/* The frame test of the assembly's plane elasticity tensor (run_void_int.h; issue 5 item 1:
 * the oedometric step sees only the vertical constrained modulus and the lateral ratio, the
 * cavity's closure is governed by the shear modulus as well). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "doline/dem_measure.h"
#include "doline/error.h"
#include "doline/io.h"
#include "run_void_int.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* One strain (exx, eyy, gxy) about (xc, yc) on a fresh copy: the stress change of the inner
 * circle, ds = {dsxx, dsyy, dsxy}. */
/* The equilibrium of a test copy; a cap reached is logged, the state reached kept. */
static int settle(dem_sim *c, dem_solver solver, double ratio, int64_t max_steps, const char *what)
{
  dem_static_opts o;
  dem_static_opts_default(&o);
  int rc = dem_equilibrate(c, solver == DEM_SOLVER_DYNAMIC ? DEM_SOLVER_STATIC_DYNAMIC : solver, &o, ratio, max_steps,
                           NULL);
  if (rc == DOLINE_ENOCONV) {
    doline_log_warn("%s: %s (the state reached is used)", what, doline_errmsg());
    doline_error_clear();
    rc = DOLINE_OK;
  }
  return rc;
}

static int frame_case(const void *buf, size_t size, dem_solver solver, double ratio, int64_t max_steps, double xc,
                      double yc, double rf, double rin, const double e[3], double ds[3])
{
  dem_sim *c = NULL;
  dem_static *st = NULL;
  double *du = NULL, *px = NULL, *py = NULL;
  dem_mcircle before, after;
  int rc = dem_snapshot_read_mem(&c, buf, size, "frame test copy");
  if (!rc)
    rc = dem_set_threads(c, 1);
  if (!rc)
    rc = dem_measure_circle(c, xc, yc, rin, &before);
  /* the affine field on every particle, applied through the static step's element law so the
   * bonds and contact shear springs take it (raw: nothing held) */
  dem_static_opts o;
  dem_static_opts_default(&o);
  o.raw = 1;
  if (!rc)
    rc = dem_static_create(&st);
  if (!rc)
    rc = dem_static_assemble(st, c, &o);
  int nd = rc ? 0 : dem_static_ndof(st), np = nd / 3;
  if (!rc) {
    du = calloc((size_t)nd + 1, sizeof *du);
    px = malloc(sizeof *px * ((size_t)np + 1));
    py = malloc(sizeof *py * ((size_t)np + 1));
    if (!du || !px || !py)
      rc = doline_error(DOLINE_ENOMEM, "out of memory");
  }
  const int *ids = rc ? NULL : dem_static_ids(st);
  if (!rc)
    rc = dem_get_field(c, DEM_X, np, ids, px);
  if (!rc)
    rc = dem_get_field(c, DEM_Y, np, ids, py);
  for (int k = 0; !rc && k < np; k++) {
    double dx = px[k] - xc, dy = py[k] - yc;
    du[3 * k] = e[0] * dx + 0.5 * e[2] * dy;
    du[3 * k + 1] = 0.5 * e[2] * dx + e[1] * dy;
  }
  if (!rc)
    rc = dem_static_apply(st, c, du);
  /* hold the frame, relax the inside */
  for (int k = 0; !rc && k < np; k++)
    if (hypot(px[k] - xc, py[k] - yc) > rf)
      rc = dem_particle_fix(c, ids[k], DEM_FIX_ALL);
  if (!rc)
    rc = settle(c, solver, ratio, max_steps, "frame test");
  if (!rc)
    rc = dem_measure_circle(c, xc, yc, rin, &after);
  if (!rc) {
    ds[0] = after.sxx - before.sxx;
    ds[1] = after.syy - before.syy;
    ds[2] = after.sxy - before.sxy;
  }
  free(du), free(px), free(py);
  dem_static_destroy(st);
  dem_destroy(c);
  return rc;
}

/* The test's copy of the sim cut down to the particles within rcut of (xc, yc): the inside of
 * the frame (r < rf) is relaxed, everything beyond rf is held, and a particle inside touches
 * only particles within rf + 2 rmax, so with rcut = rf + 4 rmax the particles farther out
 * change nothing but the cost (the 390 000-particle box would otherwise be copied, assembled
 * and relaxed 9 times; cut, a location of rf = 10 m is ~1 500 particles). */
static int cropped_copy(const void *buf, size_t size, double xc, double yc, double rcut, void **out, size_t *osize)
{
  dem_sim *c = NULL;
  int *ids = NULL;
  double *px = NULL, *py = NULL;
  int rc = dem_snapshot_read_mem(&c, buf, size, "frame test copy");
  int n = rc ? 0 : dem_particle_count(c), nd = 0;
  if (!rc) {
    ids = malloc(sizeof *ids * ((size_t)n + 1));
    px = malloc(sizeof *px * ((size_t)n + 1));
    py = malloc(sizeof *py * ((size_t)n + 1));
    if (!ids || !px || !py)
      rc = doline_error(DOLINE_ENOMEM, "out of memory");
  }
  if (!rc)
    rc = dem_particle_ids(c, ids);
  if (!rc)
    rc = dem_get_field(c, DEM_X, n, ids, px);
  if (!rc)
    rc = dem_get_field(c, DEM_Y, n, ids, py);
  for (int k = 0; !rc && k < n; k++)
    if (hypot(px[k] - xc, py[k] - yc) > rcut)
      ids[nd++] = ids[k];
  if (!rc && nd > 0)
    rc = dem_particles_delete(c, nd, ids);
  if (!rc)
    rc = dem_snapshot_write_mem(c, out, osize);
  free(ids), free(px), free(py);
  dem_destroy(c);
  return rc;
}

int run_void_frame_test(const dem_sim *sim, dem_solver solver, double ratio, int64_t max_steps, int nloc,
                        const double *xc, const double *yc, double rf,
                        double rmax, double strain, run_frame_test *out)
{
  memset(out, 0, sizeof *out);
  double rin = rf - 2 * rmax, s = fabs(strain);
  if (!(rin > 2 * rmax) || nloc < 1)
    return doline_error(DOLINE_ERANGE, "frame test: circle %g m too small for particles of %g m", rf, rmax);
  void *buf = NULL;
  size_t size = 0;
  double t0 = 0;
  int rc = dem_snapshot_write_mem(sim, &buf, &size);
  double c11 = 0, c12 = 0, c21 = 0, c22 = 0, c66 = 0, q66 = 0, q22 = 0;
  (void)t0;
  for (int l = 0; !rc && l < nloc; l++) {
    double ex[3] = {s, 0, 0}, ey[3] = {0, s, 0}, eg[3] = {0, 0, s}, d1[3], d2[3], d3[3];
    void *cb = NULL;
    size_t cs = 0;
    rc = cropped_copy(buf, size, xc[l], yc[l], rf + 4 * rmax, &cb, &cs);
    if (!rc)
      rc = frame_case(cb, cs, solver, ratio, max_steps, xc[l], yc[l], rf, rin, ex, d1);
    if (!rc)
      rc = frame_case(cb, cs, solver, ratio, max_steps, xc[l], yc[l], rf, rin, ey, d2);
    if (!rc)
      rc = frame_case(cb, cs, solver, ratio, max_steps, xc[l], yc[l], rf, rin, eg, d3);
    free(cb);
    if (rc)
      break;
    c11 += d1[0] / s / nloc;
    c21 += d1[1] / s / nloc;
    c12 += d2[0] / s / nloc;
    c22 += d2[1] / s / nloc;
    c66 += d3[2] / s / nloc;
    q66 += (d3[2] / s) * (d3[2] / s) / nloc;
    q22 += (d2[1] / s) * (d2[1] / s) / nloc;
  }
  free(buf);
  if (rc)
    return doline_error_prefix(rc, "frame test: ");
  out->nloc = nloc;
  out->rf = rf;
  out->strain = s;
  out->C11 = c11;
  out->C12 = c12;
  out->C21 = c21;
  out->C22 = c22;
  out->C66 = c66;
  out->sd_C66 = sqrt(fmax(0, q66 - c66 * c66));
  out->sd_C22 = sqrt(fmax(0, q22 - c22 * c22));
  double cm = 0.5 * (c12 + c21);
  out->K = 0.25 * (c11 + c22 + 2 * cm);
  out->G = 0.5 * (0.25 * (c11 + c22 - 2 * cm) + c66);
  out->nu_ps = (out->K - out->G) / (2 * out->K);
  out->E_ps = 2 * out->G * (1 + out->nu_ps);
  out->G_oed = 0.5 * (c22 - c12);
  return DOLINE_OK;
}

static int cmp_angle(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int run_void_hole_test(const dem_sim *sim, dem_solver solver, double ratio, int64_t max_steps, const dem_zone *z,
                       const run_released *rl, double g,
                       double x0, double x1, int nbins, double hw, const bem_benchmark_params *bp,
                       double void_uy, run_hole_test *out)
{
  memset(out, 0, sizeof *out);
  int n = rl->ninter;
  if (n < 3)
    return doline_error(DOLINE_ERANGE, "hole test: %d interactions", n);
  /* the angle each interaction spans: half the gaps to its neighbours in angle */
  double *ang = malloc(sizeof *ang * (size_t)n), *span = malloc(sizeof *span * (size_t)n);
  void *buf = NULL;
  size_t size = 0;
  int rc = ang && span ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "out of memory");
  if (!rc) {
    memcpy(ang, rl->theta, sizeof *ang * (size_t)n);
    qsort(ang, (size_t)n, sizeof *ang, cmp_angle);
    for (int i = 0; i < n; i++) {
      double th = rl->theta[i];
      int k = 0;
      while (k < n - 1 && ang[k] < th)
        k++;
      double prev = k > 0 ? ang[k - 1] : ang[n - 1] - 2 * M_PI, next = k < n - 1 ? ang[k + 1] : ang[0] + 2 * M_PI;
      span[i] = 0.5 * (next - prev);
    }
    double tot = 0;
    for (int i = 0; i < n; i++)
      tot += span[i];
    for (int i = 0; i < n; i++)
      span[i] *= 2 * M_PI / tot; /* ties: normalised to the full circle */
  }
  out->p = -0.5 * (rl->sxx + rl->syy);
  if (!rc)
    rc = dem_snapshot_write_mem(sim, &buf, &size);
  for (int mode = 0; !rc && mode < 5; mode++) {
    dem_sim *c = NULL;
    dem_tracker *tr = NULL;
    rc = dem_snapshot_read_mem(&c, buf, size, "hole test copy");
    if (!rc)
      rc = dem_set_threads(c, 1);
    if (!rc)
      rc = dem_tracker_create_surface(c, x0, x1, nbins, &tr);
    /* the load, summed per particle (dem_particle_apply sets, it does not add) */
    for (int i = 0; !rc && i < n; i++) {
      double fx = 0, fy = 0, mz = 0;
      for (int j = 0; j < n; j++)
        if (rl->rid[j] == rl->rid[i]) {
          if (j < i)
            break; /* done at its first interaction */
          if (mode == 0)
            fy += rl->mass * g * span[j] / (2 * M_PI);
          else if (mode == 3) {
            double gx = rl->cx[0], gy = rl->cy[0];
            for (int q = 1; q <= 2; q++) {
              double cq = cos(q * rl->theta[j]), sq = sin(q * rl->theta[j]);
              gx += rl->cx[q] * cq + rl->sx[q] * sq;
              gy += rl->cy[q] * cq + rl->sy[q] * sq;
            }
            fx -= gx * span[j];
            fy -= gy * span[j];
          } else if (mode == 4) {
            fx -= rl->f[3 * j];
            fy -= rl->f[3 * j + 1];
          } else if (mode == 2) {
            fx += rl->f[3 * j];
            fy += rl->f[3 * j + 1];
            mz += rl->f[3 * j + 2];
          } else {
            double f = out->p * rl->r_load * span[j];
            fx -= f * cos(rl->theta[j]);
            fy -= f * sin(rl->theta[j]);
          }
        }
      if (fx != 0 || fy != 0 || mz != 0)
        rc = dem_particle_apply(c, rl->rid[i], fx, fy, mz);
    }
    if (!rc)
      rc = settle(c, solver, ratio, max_steps, "hole test");
    int nt = rc ? 0 : dem_tracker_size(tr);
    double *tx = malloc(sizeof *tx * (size_t)(nt + 1)), *ty = malloc(sizeof *ty * (size_t)(nt + 1));
    double *tux = malloc(sizeof *tux * (size_t)(nt + 1)), *tuy = malloc(sizeof *tuy * (size_t)(nt + 1));
    double *bx = malloc(sizeof *bx * (size_t)(nt + 1)), *bux = malloc(sizeof *bux * (size_t)(nt + 1));
    double *buy = malloc(sizeof *buy * (size_t)(nt + 1));
    if (!rc && (!tx || !ty || !tux || !tuy || !bx || !bux || !buy))
      rc = doline_error(DOLINE_ENOMEM, "out of memory");
    if (!rc)
      rc = dem_tracker_get(tr, c, tx, ty, tux, tuy, NULL);
    int m = 0;
    double su = 0;
    for (int k = 0; !rc && k < nt; k++)
      if (isfinite(tux[k]) && fabs(tx[k] - z->cx) <= hw) {
        su += tuy[k];
        bx[m++] = tx[k] - z->cx;
      }
    if (!rc && m == 0)
      rc = doline_error(DOLINE_ERANGE, "hole test: no surface particle within %g m of the void", hw);
    run_released sl;
    memset(&sl, 0, sizeof sl);
    if (mode == 0)
      sl.cy[0] = -rl->mass * g / (2 * M_PI);
    else if (mode == 1)
      sl.cx[1] = sl.sy[1] = out->p * rl->r_load;
    else if (mode == 4)
      sl = *rl;
    else if (mode == 3)
      for (int q = 0; q <= 2; q++) {
        sl.cx[q] = rl->cx[q];
        sl.sx[q] = rl->sx[q];
        sl.cy[q] = rl->cy[q];
        sl.sy[q] = rl->sy[q];
      }
    if (!rc && mode != 2)
      rc = run_void_bem_box(bp, 1, &sl, rl->r_load, bx, (size_t)m, bux, buy, NULL);
    if (!rc) {
      double sb = 0;
      for (int k = 0; k < m; k++)
        sb += mode != 2 ? buy[k] : -void_uy;
      out->dem_uy[mode] = su / m;
      out->bem_uy[mode] = sb / m;
      out->nsurf = m;
    }
    free(tx), free(ty), free(tux), free(tuy), free(bx), free(bux), free(buy);
    dem_tracker_destroy(tr);
    dem_destroy(c);
  }
  free(buf);
  free(ang);
  free(span);
  return rc ? doline_error_prefix(rc, "hole test: ") : DOLINE_OK;
}
