/* Sample points of a surface profile and its differences (doline/bem.h bem_profile_points,
 * bem_profile_split): the paper's Fig. 5 panels, U(x) and dU(x) = U(x + dx/2) - U(x - dx/2). */
#include <math.h>
#include <stddef.h>

#include "doline/bem.h"

size_t bem_profile_points(double xmax, double dx, double edge, double *pts)
{
  size_t n = (size_t)(2 * xmax / dx + 0.5) + 1;
  for (size_t i = 0; i < n; i++)
    pts[i] = -xmax + (double)i * dx;
  for (size_t j = 0; j <= n; j++)
    pts[n + j] = fmin(edge, fmax(-edge, -xmax - 0.5 * dx + (double)j * dx));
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
