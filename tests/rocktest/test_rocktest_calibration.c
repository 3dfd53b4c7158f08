/* Reduced calibration (verify): alluvium (Table 3), 2 assemblies, biaxial tests at -0.1, -1 and
 * -3 MPa and direct tension, checked against physical facts, plus the elastic and
 * quasi-static checks of the test procedure:
 *  1. strength rises with confinement (every assembly);
 *  2. the stress-controlled lateral walls hold the confining stress up to the peak: rms within
 *     1 % of |p| + 2 kPa, max within 3 % + 10 kPa (the wall stress of a row is the mean over its
 *     50 steps; a sudden failure moves the walls, so the max is the looser bound);
 *  3. envelopes: Mohr-Coulomb with positive friction angle and compressive UCS, Hoek-Brown with
 *     m > 0; direct tension strength positive and below |UCS of the -0.1 MPa test|;
 *  4. an elastic sample (bonds unbreakable) at -1 MPa: E2D and nu2D of the biaxial curve (10-50 %
 *     of the deviator reached at 0.1 % strain) agree with the stiffness of the same bonded
 *     assembly from two fixed-wall tests (C11, C12, C22; no servo, no fit) within 10 % in E and
 *     0.05 in nu, when the fixed-wall strain (1e-3) spans the same range as the biaxial window.
 *     The network is not linear even at small strain: the fixed-wall secant E2D is 0.307, 0.245,
 *     0.222 GPa at strains 1e-5, 1e-4, 1e-3 (seed 1, time-step safety 0.8; at the stiffness
 *     test's 0.5, which lets the sample rest first, 0.213 GPa at 1e-3; the biaxial 0.211 GPa),
 *     also with contact the 1e-4 gap stays with contact friction 100 or local damping 0.3: it is the amplitude,
 *     not sliding or damping;
 *  5. halving the strain rate changes the peak at -1 MPa by less than 8 % and E2D by less than
 *     5 % (quasi-static; a brittle peak is a sampling of a few bond breaks, hence 8 %). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "doline/dem_rocktest.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void alluvium(dem_material *m)
{
  dem_material_default(m);
  m->density = 2750;
  m->emod = m->pb_emod = 0.2e9;
  m->kratio = m->pb_kratio = 2.5;
  m->friction = 0.5;
  m->damp_n = 0.7;
  m->damp_s = 0.0;
  m->pb_ten = 0.5e6;
  m->pb_coh = 0.5e6;
  m->pb_phi = 34.0 * M_PI / 180.0;
  m->pb_mcf = 1.0;
  m->pb_rmul = 1.0;
  m->anneal = 0;
}

int main(void)
{
  dem_material m;
  alluvium(&m);
  const double ps[3] = {-0.1e6, -1e6, -3e6};
  dem_calibration_params cp;
  memset(&cp, 0, sizeof cp);
  dem_rocktest_params_default(&cp.test);
  cp.test.strain_limit = 0.02;
  cp.npressures = 3;
  cp.pressures = ps;
  cp.tension = 1;
  cp.nassemblies = 2;
  cp.seed0 = 1;
  cp.elastic_pressure = -0.3e6; /* not tested: E and nu come from the nearest test, -0.1 MPa */
  cp.nworkers = 2;
  dem_calibration cal;
  int rc = dem_calibrate(&m, &cp, &cal);
  CHECK(rc == DOLINE_OK);
  CHECK(rc || (cal.elastic_pressure_used == -0.1e6 && cal.E.n == 2 && cal.t_direct.n == 2));
  if (rc) {
    fprintf(stderr, "%s\n", doline_errmsg());
    return check_report("test_rocktest_calibration");
  }
  const int nt = 4;
  for (int a = 0; a < 2; a++) {
    const dem_rocktest_result *r = cal.tests + a * nt;
    printf("assembly %d: particles %d porosity %.3f\n", a, cal.samples[a].n, cal.samples[a].porosity);
    for (int j = 0; j < 3; j++) {
      printf("  p %5.1f MPa: sigma1 %.4f sigma3 %.4f MPa, E2D %.4g GPa nu2D %.3f, servo rms %.2f max %.2f kPa, %s\n",
             ps[j] / 1e6, r[j].sigma1 / 1e6, r[j].sigma3 / 1e6, r[j].elastic.E2d / 1e9, r[j].elastic.nu2d,
             r[j].servo_err_rms / 1e3, r[j].servo_err_max / 1e3, dem_failure_style_name(r[j].peak.style));
      /* 2. servo */
      CHECK(r[j].servo_err_rms <= 0.01 * fabs(ps[j]) + 2e3);
      CHECK(r[j].servo_err_max <= 0.03 * fabs(ps[j]) + 10e3);
      CHECK(r[j].elastic_ok);
    }
    printf("  tension: T %.4f MPa, E2D %.4g GPa\n", r[3].sigma3 / 1e6, r[3].elastic.E2d / 1e9);
    /* 1. strength rises with confinement */
    CHECK(r[1].sigma1 < r[0].sigma1 && r[2].sigma1 < r[1].sigma1);
    /* 3. tension */
    CHECK(r[3].sigma3 > 0 && r[3].sigma3 < fabs(r[0].sigma1));
    CHECK(cal.mc_ok[a] && cal.mc[a].phi > 0 && cal.mc[a].ucs < 0);
    CHECK(cal.hb_ok[a] && cal.hb[a].m > 0 && cal.hb[a].ucs < 0);
  }
  printf("MC UCS %.4f MPa phi %.2f deg, HB UCS %.4f MPa m %.2f, E2D %.4g GPa nu2D %.3f (%.1f s)\n",
         cal.mc_ucs.mean / 1e6, cal.mc_phi.mean, cal.hb_ucs.mean / 1e6, cal.hb_ratio.mean,
         cal.E.mean / 1e9, cal.nu.mean, cal.seconds);

  /* 4. elastic sample against the small-strain stiffness */
  {
    dem_rocktest_params tp = cp.test;
    tp.unbreakable = 1;
    tp.strain_limit = 1e-3;
    dem_rocktest_result r;
    CHECK(dem_rocktest_run(&m, &cal.samples[0], &tp, DEM_TEST_BIAXIAL, -1e6, &r) == DOLINE_OK);
    dem_stiffness st;
    CHECK(dem_rocktest_stiffness(&m, &cal.samples[0], &tp, -1e6, -1e-3, &st) == DOLINE_OK);
    printf("elastic: biaxial E2D %.4g GPa nu2D %.3f; stiffness C11 %.4g C22 %.4g C12 %.4g C21 %.4g GPa -> "
           "E2D %.4g GPa nu2D %.3f (plane strain E %.4g GPa nu %.3f)\n",
           r.elastic.E2d / 1e9, r.elastic.nu2d, st.c11 / 1e9, st.c22 / 1e9, st.c12 / 1e9, st.c21 / 1e9,
           st.el.E2d / 1e9, st.el.nu2d, st.el.E_ps / 1e9, st.el.nu_ps);
    CHECK(r.elastic_ok);
    CHECK(st.converged == 1); /* at rest before the strain step */
    CHECK_REL(r.elastic.E2d, st.el.E2d, 0.10);
    CHECK_NEAR(r.elastic.nu2d, st.el.nu2d, 0.05);
    /* nearly symmetric (an elastic network has a potential, C12 = C21); the nonlinearity above
     * leaves some 5-8 %: 15 % allowed */
    CHECK_REL(st.c12, st.c21, 0.15);
    dem_rocktest_result_free(&r);
  }
  /* 5. half the strain rate */
  {
    dem_rocktest_params tp = cp.test;
    tp.strain_rate *= 0.5;
    dem_rocktest_result r;
    CHECK(dem_rocktest_run(&m, &cal.samples[0], &tp, DEM_TEST_BIAXIAL, -1e6, &r) == DOLINE_OK);
    const dem_rocktest_result *f = &cal.tests[1];
    printf("rate: sigma1 %.4f MPa at %g/s, %.4f MPa at %g/s; E2D %.4g / %.4g GPa\n", f->sigma1 / 1e6,
           cp.test.strain_rate, r.sigma1 / 1e6, tp.strain_rate, f->elastic.E2d / 1e9, r.elastic.E2d / 1e9);
    CHECK_REL(r.sigma1, f->sigma1, 0.08);
    CHECK_REL(r.elastic.E2d, f->elastic.E2d, 0.05);
    dem_rocktest_result_free(&r);
  }
  /* 6. tension sampled every 13 steps (reads in chunks of 2): the strain, rate x time, is the
   * rate x steps x dt that the result reports (14 steps ran per row of 13 counted, and dt was
   * the confined step, 2.6 x smaller than the loading's without walls) */
  {
    dem_rocktest_params tp = cp.test;
    tp.sample_interval = 13;
    tp.strain_limit = 2e-4;
    dem_rocktest_result r;
    CHECK(dem_rocktest_run(&m, &cal.samples[0], &tp, DEM_TEST_TENSION, 0.0, &r) == DOLINE_OK);
    const double *last = r.curve + DEM_RT_NCOL * (r.nrows - 1);
    printf("tension at 13: %zu rows, step %g, ea %.4g, rate x steps x dt %.4g\n", r.nrows,
           last[DEM_RT_STEP], last[DEM_RT_EA], tp.strain_rate * last[DEM_RT_STEP] * r.dt);
    CHECK(r.nrows > 2);
    CHECK_REL(last[DEM_RT_EA], tp.strain_rate * last[DEM_RT_STEP] * r.dt, 0.01);
    dem_rocktest_result_free(&r);
  }
  dem_calibration_free(&cal);
  return check_report("test_rocktest_calibration");
}
