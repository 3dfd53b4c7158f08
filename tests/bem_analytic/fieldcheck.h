/* Numerical checks of a plane-strain field given as a function of (x, y): equilibrium
 * (divergence of the stress), compatibility (stress from the differentiated displacement
 * through Hooke's law) and tractions. Derivatives by 4th-order central differences,
 * f' = [-f(+2d) + 8 f(+d) - 8 f(-d) + f(-2d)] / (12 d), truncation error d^4 f^(5) / 30. */
#ifndef DOLINE_TEST_FIELDCHECK_H
#define DOLINE_TEST_FIELDCHECK_H

#include "doline/bem_analytic.h"

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef int (*field_fn)(void *ctx, double x, double y, bem_analytic_field *out);

/* d(field)/dx and d(field)/dy at (x, y) with step d; returns nonzero on evaluation failure. */
static inline int field_grad(field_fn f, void *ctx, double x, double y, double d,
                             bem_analytic_field *dx, bem_analytic_field *dy)
{
  static const double w[4] = {1.0 / 12, -8.0 / 12, 8.0 / 12, -1.0 / 12};
  static const double o[4] = {-2, -1, 1, 2};
  bem_analytic_field s[2] = {{0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}};
  for (int dir = 0; dir < 2; dir++)
    for (int k = 0; k < 4; k++) {
      bem_analytic_field v;
      int rc = dir ? f(ctx, x, y + o[k] * d, &v) : f(ctx, x + o[k] * d, y, &v);
      if (rc)
        return rc;
      s[dir].ux += w[k] * v.ux / d;
      s[dir].uy += w[k] * v.uy / d;
      s[dir].sxx += w[k] * v.sxx / d;
      s[dir].syy += w[k] * v.syy / d;
      s[dir].sxy += w[k] * v.sxy / d;
    }
  *dx = s[0];
  *dy = s[1];
  return 0;
}

/* Equilibrium residual div(sigma) + b (Pa/m) for the body force b = (0, by) (N/m^3). */
static inline int field_div(field_fn f, void *ctx, double x, double y, double d, double by,
                            double *rx, double *ry)
{
  bem_analytic_field gx, gy;
  int rc = field_grad(f, ctx, x, y, d, &gx, &gy);
  if (rc)
    return rc;
  *rx = gx.sxx + gy.sxy;
  *ry = gx.sxy + gy.syy + by;
  return 0;
}

/* Plane-strain Hooke stress (tension positive) of the displacement gradient:
 * sigma = lambda tr(eps) I + 2 G eps, lambda = 2 G nu / (1 - 2 nu)
 * (Timoshenko & Goodier 1970, section 6 with eps_zz = 0). */
static inline int field_hooke(field_fn f, void *ctx, double x, double y, double d, double E,
                              double nu, double *sxx, double *syy, double *sxy)
{
  bem_analytic_field gx, gy;
  int rc = field_grad(f, ctx, x, y, d, &gx, &gy);
  if (rc)
    return rc;
  double G = E / (2 * (1 + nu)), lam = 2 * G * nu / (1 - 2 * nu);
  double exx = gx.ux, eyy = gy.uy, exy = 0.5 * (gy.ux + gx.uy);
  *sxx = lam * (exx + eyy) + 2 * G * exx;
  *syy = lam * (exx + eyy) + 2 * G * eyy;
  *sxy = 2 * G * exy;
  return 0;
}

/* Traction sigma . n at (x, y) for the unit normal (nx, ny). */
static inline void field_traction(const bem_analytic_field *s, double nx, double ny, double *tx,
                                  double *ty)
{
  *tx = s->sxx * nx + s->sxy * ny;
  *ty = s->sxy * nx + s->syy * ny;
}

/* Resultant of sigma . n_out over the arc (xc + R cos t, yc + R sin t), t in [t0, t1],
 * n_out the outward radial normal; composite Simpson with n (even) panels. */
static inline int field_arc_resultant(field_fn f, void *ctx, double xc, double yc, double R,
                                      double t0, double t1, int n, double *fx, double *fy)
{
  double h = (t1 - t0) / n, sx = 0, sy = 0;
  for (int i = 0; i <= n; i++) {
    double t = i == n ? t1 : t0 + i * h, c = cos(t), s = sin(t); /* exact end point */
    bem_analytic_field v;
    int rc = f(ctx, xc + R * c, yc + R * s, &v);
    if (rc)
      return rc;
    double tx, ty;
    field_traction(&v, c, s, &tx, &ty);
    double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    sx += w * tx;
    sy += w * ty;
  }
  *fx = sx * h * R / 3;
  *fy = sy * h * R / 3;
  return 0;
}

#endif
