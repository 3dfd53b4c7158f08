/* Sample points of a surface profile and its differences (doline/bem.h bem_profile_points,
 * bem_profile_split): the paper's Fig. 5 panels, U(x) and dU(x) = U(x + dx/2) - U(x - dx/2). */
#include <math.h>
#include <stddef.h>

#include "doline/bem.h"

size_t bem_profile_count(double xmax, double dx)
{
  /* floor, not round: a last sample past xmax can lie outside the box (xmax 200 m, dx 2.4 m:
   * 200.8 m); the 1e-9 keeps an exact multiple whole against round-off */
  return (size_t)(2 * xmax / dx + 1e-9) + 1;
}

size_t bem_profile_points(double xmax, double dx, double edge, double *pts)
{
  const size_t n = bem_profile_count(xmax, dx);
  const double h = 0.5 * (double)(n - 1) * dx; /* = xmax when 2 xmax / dx is whole */
  for (size_t i = 0; i < n; i++)
    pts[i] = -h + (double)i * dx;
  for (size_t j = 0; j <= n; j++)
    pts[n + j] = fmin(edge, fmax(-edge, -h - 0.5 * dx + (double)j * dx));
  return n;
}

void bem_profile_split(const double *pts, const double *ux, const double *uy, size_t n, double dx, double *u,
                       double *du)
{
  const double *s = pts + n, *sx = ux + n, *sy = uy + n;
  for (size_t i = 0; i < n; i++) {
    double scale = dx / (s[i + 1] - s[i]);
    u[2 * i] = ux[i];
    u[2 * i + 1] = uy[i];
    du[2 * i] = scale * (sx[i + 1] - sx[i]);
    du[2 * i + 1] = scale * (sy[i + 1] - sy[i]);
  }
}
