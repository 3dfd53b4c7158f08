/* Rock-test analysis against data generated from known envelopes and moduli. */
#include <string.h>

#include "check.h"
#include "doline/dem_rocktest.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

int main(void)
{
  /* 1. Mohr-Coulomb: exact peaks of UCS -0.52 MPa, phi 22.3 deg at the paper's confinements
   * (0 ... -5 MPa) are recovered to round-off; T and c follow from Eq. B7. */
  const double s3[9] = {0, -0.1e6, -0.5e6, -1e6, -1.5e6, -2e6, -3e6, -4e6, -5e6};
  const double ucs = -0.52e6, phi = 22.3, beta = (45 + phi / 2) * M_PI / 180;
  const double q = tan(beta) * tan(beta);
  double s1[9];
  for (int i = 0; i < 9; i++) s1[i] = ucs + q * s3[i];
  dem_mohr_coulomb mc;
  CHECK(dem_fit_mohr_coulomb(s3, s1, 9, &mc) == DOLINE_OK);
  CHECK_REL(mc.ucs, ucs, 1e-9);
  CHECK_REL(mc.phi, phi, 1e-9);
  CHECK_REL(mc.tensile, -ucs / q, 1e-9);
  CHECK_REL(mc.cohesion, -ucs / (2 * tan(beta)), 1e-9);
  CHECK_NEAR(mc.r2, 1.0, 1e-12);
  /* The paper's Table 4 alluvium row is consistent with Eq. B7: c = 0.18, T = 0.24 MPa. */
  CHECK_NEAR(mc.cohesion, 0.18e6, 0.01e6);
  CHECK_NEAR(mc.tensile, 0.24e6, 0.02e6);

  /* With +-1 % scatter the estimate moves but stays within 3 standard errors. */
  for (int i = 0; i < 9; i++) s1[i] *= 1.0 + 0.01 * ((i % 3) - 1);
  CHECK(dem_fit_mohr_coulomb(s3, s1, 9, &mc) == DOLINE_OK);
  CHECK(mc.ucs_err > 0 && mc.phi_err > 0 && mc.tensile_err > 0 && mc.cohesion_err > 0);
  CHECK(fabs(mc.ucs - ucs) < 3 * mc.ucs_err);
  CHECK(fabs(mc.phi - phi) < 3 * mc.phi_err);
  /* Points that are not an envelope (strength falling with confinement) are refused. */
  for (int i = 0; i < 9; i++) s1[i] = ucs - 0.5 * s3[i];
  CHECK(dem_fit_mohr_coulomb(s3, s1, 9, &mc) == DOLINE_ERANGE);
  /* Strength rising more slowly than the confinement (slope 0.5): phi would be -19.5 deg, an
   * envelope that crosses sigma1 = sigma3; refused */
  {
    double a3[3] = {0, -1e6, -2e6}, a1[3] = {-1e6, -1.5e6, -2e6};
    CHECK(dem_fit_mohr_coulomb(a3, a1, 3, &mc) == DOLINE_ERANGE);
  }

  /* 2. Hoek-Brown (s = 1): sigma0 1.54 MPa, m 5, compression points plus the tension point
   * sigma1' = 0, sigma3' = (m - sqrt(m^2 + 4)) sigma0 / 2 (compression positive). */
  const double s0 = 1.54e6, m = 5.0;
  double h3[9], h1[9];
  for (int i = 0; i < 8; i++) {
    double x = -s3[i]; /* compression positive */
    h3[i] = s3[i];
    h1[i] = -(x + sqrt(m * s0 * x + s0 * s0));
  }
  h3[8] = -(m - sqrt(m * m + 4)) * s0 / 2; /* positive: tension */
  h1[8] = 0;
  dem_hoek_brown hb;
  CHECK(dem_fit_hoek_brown(h3, h1, 9, &hb) == DOLINE_OK);
  CHECK_REL(hb.ucs, -s0, 1e-9);
  CHECK_REL(hb.m, m, 1e-9);
  CHECK_REL(hb.tensile, s0 / m, 1e-9);
  CHECK_REL(hb.ucs_over_t, m, 1e-9);

  /* 3. Elastic part: a plane-strain continuum E 5 GPa, nu 0.39 under constant confinement
   * -1 MPa deforms with dEps1 = (1 - nu^2)/E dS1 and dEps3 = -nu (1 + nu)/E dS1; beyond
   * 60 % of the peak it yields (softer, dilatant). The fit over 10-50 % recovers E and nu. */
  enum { NE = 200 };
  double ea[NE], el[NE], sa[NE];
  const double E = 5e9, nu = 0.39, qpk = 4e6;
  double dq = qpk / 100;
  ea[0] = el[0] = 0;
  sa[0] = -1e6;
  for (int i = 1; i < NE; i++) {
    double qi = i <= 100 ? i * dq : qpk - (i - 100) * dq * 0.3;
    double dsig = -(qi - fabs(sa[i - 1] - sa[0]));
    double soft = qi > 0.6 * qpk || i > 100 ? 3.0 : 1.0;
    sa[i] = sa[0] - qi;
    ea[i] = ea[i - 1] + soft * (1 - nu * nu) / E * dsig;
    el[i] = el[i - 1] - soft * 1.5 * nu * (1 + nu) / E * dsig * (soft > 1 ? 1.5 : 1.0 / 1.5);
  }
  dem_elastic el_fit;
  CHECK(dem_fit_elastic(ea, el, sa, NE, 0.1, 0.5, &el_fit) == DOLINE_OK);
  CHECK_REL(el_fit.E_ps, E, 1e-9);
  CHECK_REL(el_fit.nu_ps, nu, 1e-9);
  CHECK_REL(el_fit.E2d, E / (1 - nu * nu), 1e-9);
  CHECK_REL(el_fit.nu2d, nu / (1 - nu), 1e-9);
  CHECK(el_fit.n_used == 41);
  /* One noisy sample dipping below 10 % inside the window is left out; it no longer ends the
   * window (which then held 2 samples and failed, or 3 and a biased E) */
  {
    enum { NL = 101 };
    double la[NL], ll[NL], ls[NL];
    for (int i = 0; i < NL; i++) {
      ls[i] = -1e4 * i; /* q = 1e4 i Pa, peak 1 MPa at the end */
      la[i] = -1e4 * i / 1e8;
      ll[i] = 0.25 * 1e4 * i / 1e8;
    }
    ls[12] = -0.09e6; /* 9 % of the peak: below the window's 10 % */
    CHECK(dem_fit_elastic(la, ll, ls, NL, 0.1, 0.5, &el_fit) == DOLINE_OK);
    CHECK(el_fit.n_used == 40);
    CHECK_REL(el_fit.E2d, 1e8, 1e-9);
    CHECK_REL(el_fit.nu2d, 0.25, 1e-9);
    ls[12] = -0.12e6; /* back on the line */
    ls[5] = -0.6e6;   /* a spike above 50 % before the window opens: noise too */
    CHECK(dem_fit_elastic(la, ll, ls, NL, 0.1, 0.5, &el_fit) == DOLINE_OK);
    CHECK(el_fit.n_used == 41);
    CHECK_REL(el_fit.E2d, 1e8, 1e-9);
  }

  /* 4. Post-peak character: a 60 % drop within 0.5 % strain is brittle, a plateau ductile. */
  double e[50], qb[50], qd[50];
  for (int i = 0; i < 50; i++) {
    e[i] = 1e-3 * i;
    qb[i] = i <= 20 ? 1e5 * i : (i <= 24 ? 2e6 * (1 - 0.15 * (i - 20)) : 0.8e6);
    qd[i] = i <= 20 ? 1e5 * i : 2e6 * (1 - 0.001 * (i - 20));
  }
  dem_peak pk;
  CHECK(dem_curve_peak(e, qb, 50, 5e-3, 0.25, 0.05, &pk) == DOLINE_OK);
  CHECK(pk.style == DEM_BRITTLE && pk.i_peak == 20);
  CHECK_NEAR(pk.drop, 0.6, 1e-12);
  CHECK(dem_curve_peak(e, qd, 50, 5e-3, 0.25, 0.05, &pk) == DOLINE_OK);
  CHECK(pk.style == DEM_DUCTILE);
  CHECK(strcmp(dem_failure_style_name(pk.style), "ductile") == 0);
  CHECK(dem_curve_peak(e, qb, 20, 5e-3, 0.25, 0.05, &pk) == DOLINE_ERANGE);
  /* 5. Hoek-Brown by nonlinear least squares on sigma1: the exact envelope of item 2 is
   * recovered (simplex to a size of 1e-12 in ln sigma0, ln m: far below 1e-6 relative). */
  dem_hoek_brown hn;
  CHECK(dem_fit_hoek_brown_nls(h3, h1, 9, &hn) == DOLINE_OK);
  CHECK_REL(hn.ucs, -s0, 1e-6);
  CHECK_REL(hn.m, m, 1e-6);
  CHECK_NEAR(hn.r2, 1.0, 1e-9);
  /* Low-friction peaks (sigma1 = -0.4 MPa + 1.5 sigma3, as a bonded-disk material gives):
   * (sigma1 - sigma3)^2 grows quadratically, Hoek's regression has a negative intercept and
   * is refused, the direct fit still returns a positive sigma0 and m with a good sigma1 fit. */
  double l3[6] = {0, -0.1e6, -0.5e6, -1e6, -2e6, -4e6}, l1[6];
  for (int i = 0; i < 6; i++) l1[i] = -0.4e6 + 1.5 * l3[i];
  CHECK(dem_fit_hoek_brown(l3, l1, 6, &hb) == DOLINE_ERANGE);
  CHECK(dem_fit_hoek_brown_nls(l3, l1, 6, &hn) == DOLINE_OK);
  CHECK(hn.ucs < 0 && hn.m > 0 && hn.r2 > 0.95);
  /* One confining stress only: no envelope (the simplex returned an arbitrary one, m 7.6) */
  {
    double o3[3] = {-1e6, -1e6, -1e6}, o1[3] = {-3e6, -3.1e6, -2.9e6};
    dem_mohr_coulomb mo;
    CHECK(dem_fit_hoek_brown_nls(o3, o1, 3, &hn) == DOLINE_EINVAL);
    CHECK(dem_fit_hoek_brown(o3, o1, 3, &hb) == DOLINE_EINVAL);
    CHECK(dem_fit_mohr_coulomb(o3, o1, 3, &mo) == DOLINE_EINVAL);
  }
  /* A constant deviator (sigma1 - sigma3 = 1 MPa): a flat envelope, m -> 0 and T = sigma0/m
   * unbounded (4e21 Pa before); refused */
  {
    double f3[4] = {0, -1e6, -2e6, -4e6}, f1[4];
    for (int i = 0; i < 4; i++) f1[i] = f3[i] - 1e6;
    CHECK(dem_fit_hoek_brown_nls(f3, f1, 4, &hn) == DOLINE_ERANGE);
    CHECK(dem_fit_hoek_brown(f3, f1, 4, &hb) == DOLINE_ERANGE);
  }

  /* The fitting settings are checked before any test runs (they had only marked the results
   * unfitted, or silently "ductile, drop 0"), and each message names its setting */
  {
    dem_material mat;
    dem_material_default(&mat);
    dem_rocktest_params tp;
    dem_rocktest_params_default(&tp);
    dem_rocktest_sample smp;
    tp.brittle_drop = 0.01; /* below ductile_drop */
    CHECK(dem_rocktest_sample_generate(&mat, &tp, 1, &smp) == DOLINE_ERANGE);
    CHECK(strstr(doline_errmsg(), "ductile") != NULL);
    dem_rocktest_params_default(&tp);
    tp.elastic_lo = 0.6; /* above elastic_hi */
    CHECK(dem_rocktest_sample_generate(&mat, &tp, 1, &smp) == DOLINE_ERANGE);
    CHECK(strstr(doline_errmsg(), "elastic window") != NULL);
    dem_rocktest_params_default(&tp);
    tp.servo_interval = 2;
    CHECK(dem_rocktest_sample_generate(&mat, &tp, 1, &smp) == DOLINE_EINVAL);
    CHECK(strstr(doline_errmsg(), "servo interval 2 must be 1") != NULL);
  }
  return check_report("test_rocktest_fit");
}
