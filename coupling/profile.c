/* The stitched ground-surface profile: DEM surface particles inside the patch, BEM nodes outside. */
#include <math.h>

#include "doline/coupling.h"

/* Local linear least-squares fit of the DEM samples within `w` of x0 (tent weights),
 * evaluated at x0, per component; the samples may be on one side only (at the patch edges). A
 * NAN component (the ux of a surface particle deleted since the reference, whose uy comes from
 * the deformed free surface) is left out of that component's fit only; a component with no
 * finite sample in the window is NAN (over a sinkhole whose surface particles have all gone,
 * ux is unknown). No sample at all in the window is an error: the window is narrower than the
 * surface particles' spacing. */
static int dem_at(const cpl_profile_input *in, double x0, double u[2])
{
  size_t any = 0;
  for (size_t i = 0; i < in->n_dem; i++)
    any += fabs(in->dem_x[i] - x0) <= in->window;
  if (any == 0)
    return doline_error(DOLINE_EINVAL, "cpl_profile_stitch: no DEM surface particle within %g m of x = %g m",
                        in->window, x0);
  for (int k = 0; k < 2; k++) {
    double s0 = 0, s1 = 0, s2 = 0, t0 = 0, t1 = 0;
    size_t m = 0;
    for (size_t i = 0; i < in->n_dem; i++) {
      double d = in->dem_x[i] - x0, v = in->dem_u[2 * i + k];
      if (fabs(d) > in->window || !isfinite(v))
        continue;
      double w = 1.0 - fabs(d) / in->window + 1e-12;
      s0 += w; s1 += w * d; s2 += w * d * d;
      t0 += w * v;
      t1 += w * d * v;
      m++;
    }
    if (m == 0) {
      u[k] = NAN;
      continue;
    }
    double det = s0 * s2 - s1 * s1;
    u[k] = (m >= 2 && det > 1e-12 * s0 * s2) ? (s2 * t0 - s1 * t1) / det : t0 / s0;
  }
  return DOLINE_OK;
}

static int bem_at(const cpl_profile_input *in, double x, double u[2])
{
  const double *bx = in->bem_x;
  size_t n = in->n_bem;
  if (n == 0 || x < bx[0] || x > bx[n - 1])
    return doline_error(DOLINE_EINVAL, "cpl_profile_stitch: x = %g m outside the BEM surface [%g, %g] m",
                        x, n ? bx[0] : NAN, n ? bx[n - 1] : NAN);
  size_t lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (bx[mid] <= x) lo = mid; else hi = mid;
  }
  double t = bx[hi] > bx[lo] ? (x - bx[lo]) / (bx[hi] - bx[lo]) : 0.0;
  for (int k = 0; k < 2; k++)
    u[k] = (1 - t) * in->bem_u[2 * lo + k] + t * in->bem_u[2 * hi + k];
  return DOLINE_OK;
}

int cpl_profile_stitch(const cpl_profile_input *in, const double *x_out, size_t n_out,
                       double *u_out, double edge_jump[2])
{
  if (!in || !(in->window > 0) || !(in->patch_x1 > in->patch_x0))
    return doline_error(DOLINE_EINVAL, "cpl_profile_stitch: need window > 0 and patch_x1 > patch_x0");
  for (size_t i = 0; i < n_out; i++) {
    double x = x_out[i];
    int inside = x >= in->patch_x0 && x <= in->patch_x1;
    int rc = inside ? dem_at(in, x, u_out + 2 * i) : bem_at(in, x, u_out + 2 * i);
    if (rc)
      return rc;
  }
  if (edge_jump) {
    edge_jump[0] = edge_jump[1] = 0;
    const double edges[2] = {in->patch_x0, in->patch_x1};
    for (int e = 0; e < 2; e++) {
      double ud[2] = {0, 0}, ub[2] = {0, 0};
      int rc = dem_at(in, edges[e], ud);
      if (!rc)
        rc = bem_at(in, edges[e], ub);
      if (rc)
        return rc;
      for (int k = 0; k < 2; k++)
        edge_jump[k] = fmax(edge_jump[k], fabs(ud[k] - ub[k]));
    }
  }
  return DOLINE_OK;
}
