/* The stitched surface profile: a smooth field sampled by noisy irregular DEM points inside
 * the patch and by BEM nodes outside comes back continuous and close to the field. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "doline/coupling.h"

/* A Gaussian subsidence trough (m): the shape of the paper's Fig. 5 profiles. */
static double trough_uy(double x) { return -7.4e-5 * exp(-x * x / (2 * 25.0 * 25.0)); }
static double trough_ux(double x) { return 4e-6 * x / 25.0 * exp(-x * x / (2 * 25.0 * 25.0)); }

int main(void)
{
  enum { ND = 160, NB = 401, NO = 201 };
  double dx[ND], du[2 * ND], bx[NB], bu[2 * NB], xo[NO], uo[2 * NO], jump[2];
  unsigned s = 99u;
  for (int i = 0; i < ND; i++) {  /* surface particles about 0.64 m apart with jitter and noise */
    s = s * 1664525u + 1013904223u;
    double r = (s >> 8) / 16777216.0 - 0.5;
    dx[i] = -50.0 + 0.64 * i + 0.2 * r;
    du[2 * i] = trough_ux(dx[i]) + 1e-7 * r;
    du[2 * i + 1] = trough_uy(dx[i]) - 1e-7 * r;
  }
  for (int i = 0; i < NB; i++) {
    bx[i] = -200.0 + i;
    bu[2 * i] = trough_ux(bx[i]);
    bu[2 * i + 1] = trough_uy(bx[i]);
  }
  for (int i = 0; i < NO; i++) xo[i] = -100.0 + i;
  cpl_profile_input in = {dx, du, ND, bx, bu, NB, -50.0, 50.0, 3.0};
  CHECK(cpl_profile_stitch(&in, xo, NO, uo, jump) == DOLINE_OK);
  /* The window-3 m linear fit of a trough with 25 m width has a curvature bias of about
   * u'' w^2 / 6 ~ 1.5e-7 m, plus the 1e-7 noise: 1 % of the 7.4e-5 m peak is a safe bound. */
  double err = 0;
  for (int i = 0; i < NO; i++)
    err = fmax(err, fmax(fabs(uo[2 * i] - trough_ux(xo[i])), fabs(uo[2 * i + 1] - trough_uy(xo[i]))));
  CHECK_NEAR(err, 0.0, 0.01 * 7.4e-5);
  CHECK_NEAR(jump[1], 0.0, 0.01 * 7.4e-5);
  CHECK_NEAR(jump[0], 0.0, 0.01 * 7.4e-5);
  /* Samples whose ux is unknown (surface particles deleted since the reference: uy from the
   * deformed free surface, ux NAN) count in uy and not in ux: every fourth sample of the middle
   * 20 m loses its ux, and both components stay within the same bound. */
  {
    double keep[ND];
    for (int i = 0; i < ND; i++) {
      keep[i] = du[2 * i];
      if (fabs(dx[i]) < 10.0 && i % 4 == 0)
        du[2 * i] = NAN;
    }
    CHECK(cpl_profile_stitch(&in, xo, NO, uo, jump) == DOLINE_OK);
    double e2 = 0;
    for (int i = 0; i < NO; i++)
      e2 = fmax(e2, fmax(fabs(uo[2 * i] - trough_ux(xo[i])), fabs(uo[2 * i + 1] - trough_uy(xo[i]))));
    CHECK_NEAR(e2, 0.0, 0.01 * 7.4e-5);
    for (int i = 0; i < ND; i++)
      du[2 * i] = keep[i];
  }
  /* Every sample within 5 m of x = 0 has lost its ux (a sinkhole whose surface particles have
   * all gone): ux is NAN at x = 0 and uy still within the bound; with no sample at all within
   * the window (the samples there removed from the list) x = 0 is an error. */
  {
    double keep[ND];
    for (int i = 0; i < ND; i++) {
      keep[i] = du[2 * i];
      if (fabs(dx[i]) < 5.0)
        du[2 * i] = NAN;
    }
    double x0 = 0.0, u0[2];
    CHECK(cpl_profile_stitch(&in, &x0, 1, u0, NULL) == DOLINE_OK);
    CHECK(isnan(u0[0]));
    CHECK_NEAR(u0[1], trough_uy(0.0), 0.01 * 7.4e-5);
    for (int i = 0; i < ND; i++)
      du[2 * i] = keep[i];
    double gx[ND], gu[2 * ND];
    size_t ng = 0;
    for (int i = 0; i < ND; i++)
      if (fabs(dx[i]) >= 5.0)
        gx[ng] = dx[i], gu[2 * ng] = du[2 * i], gu[2 * ng + 1] = du[2 * i + 1], ng++;
    cpl_profile_input gap = {gx, gu, ng, bx, bu, NB, -50.0, 50.0, 3.0};
    CHECK(cpl_profile_stitch(&gap, &x0, 1, u0, NULL) == DOLINE_EINVAL);
    CHECK(strstr(doline_errmsg(), "no DEM surface particle within 3 m of x = 0 m") != NULL);
  }
  /* A DEM offset of 1e-5 m (a discontinuity) shows up as the edge jump. */
  for (int i = 0; i < ND; i++) du[2 * i + 1] += 1e-5;
  CHECK(cpl_profile_stitch(&in, xo, NO, uo, jump) == DOLINE_OK);
  CHECK_NEAR(jump[1], 1e-5, 0.1e-5);
  /* Outside the BEM range: a clear error. */
  xo[0] = -300.0;
  CHECK(cpl_profile_stitch(&in, xo, NO, uo, NULL) == DOLINE_EINVAL);
  CHECK(strstr(doline_errmsg(), "outside the BEM surface") != NULL);
  return check_report("test_cpl_profile");
}
