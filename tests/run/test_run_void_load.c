/* The diagnostic BEM box of run_void_load.c (issue 5 item 1, run_void_int.h):
 *   - with the fixed bottom and the geostatic excavation it is bem_benchmark_model's box
 *     (same mesh, same conditions): the surface displacements agree to round-off;
 *   - loaded by a "released" Fourier series built from the geostatic stress itself on the
 *     cavity circle (f = -r sigma0 e_r, the force per radian the removed disk exerted) it
 *     gives the excavated box again (the superposition of DESIGN.md section 4: the removal of
 *     those forces is the excavation), to the truncation of the series (16 harmonics of a
 *     field that has only k <= 2: round-off);
 *   - the roller bottom (the DEM box's low-friction bottom wall) changes the profile little
 *     for the coarse benchmark's box but is not the fixed bottom (uplift differs). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "run_void_int.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define NX 9

int main(void)
{
  /* the coarse benchmark's box (cases/benchmark-cavity-coarse.ini) and measured constants */
  bem_benchmark_params bp;
  bem_benchmark_defaults(&bp);
  bp.radius = 5;
  bp.depth = 20;
  bp.width = 80;
  bp.height = 59.4;
  bp.E = 4.71e9;
  bp.nu = 0.197;
  bp.K0 = 0.72;
  bp.rho = 2018;
  bp.g = 9.81;
  double x[NX] = {-40, -30, -20, -10, 0, 5, 10, 20, 40};
  double ux0[NX], uy0[NX], ux1[NX], uy1[NX], ux2[NX], uy2[NX], ux3[NX], uy3[NX];
  CHECK(bem_benchmark_surface(&bp, BEM_MODE_BOX, BEM_LOAD_GRAVITY, x, NX, ux0, uy0, NULL) == DOLINE_OK);
  CHECK(run_void_bem_box(&bp, 0, NULL, bp.radius, x, NX, ux1, uy1, NULL) == DOLINE_OK);
  double peak = 0;
  for (int i = 0; i < NX; i++)
    peak = fmax(peak, fmax(fabs(uy0[i]), fabs(ux0[i])));
  CHECK(peak > 1e-5 && peak < 1e-3); /* 0.1-0.2 mm: the coarse benchmark's BEM */
  for (int i = 0; i < NX; i++) {
    CHECK_NEAR(ux1[i], ux0[i], 1e-9 * peak);
    CHECK_NEAR(uy1[i], uy0[i], 1e-9 * peak);
  }

  /* the geostatic forces of the removed disk on the rest, as run_void_released would find
   * them on a continuum: f(theta) = -r sigma0(theta) e_r, quadrature of the coefficients */
  run_released rl;
  memset(&rl, 0, sizeof rl);
  const int nq = 4096;
  double a = bp.radius;
  for (int q = 0; q < nq; q++) {
    double th = 2 * M_PI * (q + 0.5) / nq, y = -bp.depth + a * sin(th), w = 2 * M_PI / nq;
    double syy = bp.rho * bp.g * y, sxx = bp.K0 * syy; /* compression negative, y < 0 */
    double fx = -a * sxx * cos(th), fy = -a * syy * sin(th);
    rl.cx[0] += fx * w / (2 * M_PI);
    rl.cy[0] += fy * w / (2 * M_PI);
    for (int k = 1; k <= RUN_VOID_HARMONICS; k++) {
      rl.cx[k] += fx * cos(k * th) * w / M_PI;
      rl.sx[k] += fx * sin(k * th) * w / M_PI;
      rl.cy[k] += fy * cos(k * th) * w / M_PI;
      rl.sy[k] += fy * sin(k * th) * w / M_PI;
    }
  }
  /* the resultant is the disk's weight, downwards on the rest */
  CHECK_REL(2 * M_PI * rl.cy[0], -bp.rho * bp.g * M_PI * a * a, 1e-9);
  CHECK(run_void_bem_box(&bp, 1, NULL, a, x, NX, ux2, uy2, NULL) == DOLINE_OK);
  CHECK(run_void_bem_box(&bp, 1, &rl, a, x, NX, ux3, uy3, NULL) == DOLINE_OK);
  double dmax = 0, dbot = 0;
  for (int i = 0; i < NX; i++) {
    CHECK_NEAR(ux3[i], ux2[i], 1e-6 * peak);
    CHECK_NEAR(uy3[i], uy2[i], 1e-6 * peak);
    dmax = fmax(dmax, fabs(uy3[i] - uy2[i]));
    dbot = fmax(dbot, fabs(uy2[i] - uy0[i]));
  }
  /* roller vs fixed bottom: the bottom is 40 m below the cavity; the uplift of the removed
   * weight changes by a little (measured: at most 0.9 % of the peak), not zero */
  printf("same-load box vs excavated box: max |dUy| %.3g m; roller vs fixed bottom: max |dUy| %.3g m (peak %.3g m)\n",
         dmax, dbot, peak);
  CHECK(dbot > 0 && dbot < 0.05 * peak);

  /* a bad radius is refused */
  CHECK(run_void_bem_box(&bp, 1, &rl, 25.0, x, NX, ux3, uy3, NULL) == DOLINE_ERANGE);
  doline_error_clear();
  return check_report("test_run_void_load");
}
