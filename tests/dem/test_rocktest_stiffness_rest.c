/* test_rocktest_stiffness_rest: dem_rocktest_stiffness measures a sample at rest.
 * The benchmark's material (Table B1: radii 0.24-0.40 m, E* = Eb = 5 GPa, dashpots beta_n 0.7)
 * in the 10 m x 8 m sample that `doline run` tests, confined at -653 kPa (the benchmark's cavity
 * depth), strain -1e-5. At the engine's time-step safety 0.8 no seed (1-3) met the confinement
 * tolerance in its 200 000 steps, and a 178-disk sample of radii 0.6-1 m kept a local limit
 * cycle (3 cm/s, solve ratio 0.07 after 4e5 steps): the dashpots lower the central-difference
 * limit to sqrt(1 + beta^2) - beta = 0.52 of the undamped one. At 0.5 (stiffness_safety) both
 * directions of seeds 1-2 rest (confinement met, ratio <= 1e-7) within 13-25k steps.
 * Checks per seed: converged, ratio <= 1e-7; an elastic network has a potential, so C12 = C21
 * (Betti), here within 3 %; E2D in (1, 5) GPa (below the particles' 5 GPa: porosity 0.2 and
 * soft contacts) and nu2D in (0, 0.5). */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "doline/dem_rocktest.h"

int main(void)
{
  dem_material m;
  dem_material_default(&m);
  m.density = 2500.0;
  m.emod = m.pb_emod = 5e9;
  m.kratio = m.pb_kratio = 2.5;
  m.friction = 0.5;
  m.damp_n = 0.7;
  m.pb_ten = m.pb_coh = 1e9;
  m.anneal = 0;
  dem_rocktest_params tp;
  dem_rocktest_params_default(&tp);
  tp.width = 10.0;
  tp.height = 8.0;
  tp.rmin = 0.24;
  tp.rmax = 0.40;
  tp.porosity = 0.2;
  tp.gap_frac = 0.021;
  for (unsigned long seed = 1; seed <= 2; seed++) {
    dem_rocktest_sample smp;
    if (dem_rocktest_sample_generate(&m, &tp, seed, &smp)) {
      fprintf(stderr, "sample %lu: %s\n", seed, doline_errmsg());
      return 1;
    }
    dem_stiffness st;
    CHECK(dem_rocktest_stiffness(&m, &smp, &tp, -653.1e3, -1e-5, &st) == DOLINE_OK);
    printf("seed %lu: %d particles, converged %d, ratio %.3g; C11 %.4g C22 %.4g C12 %.4g C21 %.4g GPa; "
           "E2D %.4g GPa nu2D %.4f\n",
           seed, smp.n, st.converged, st.ratio, st.c11 / 1e9, st.c22 / 1e9, st.c12 / 1e9, st.c21 / 1e9,
           st.el.E2d / 1e9, st.el.nu2d);
    CHECK(st.converged == 1);
    CHECK(st.ratio <= 1e-7);
    CHECK_REL(st.c12, st.c21, 0.03);
    CHECK(st.el.E2d > 1e9 && st.el.E2d < 5e9);
    CHECK(st.el.nu2d > 0.0 && st.el.nu2d < 0.5);
    dem_rocktest_sample_free(&smp);
  }
  /* the parameter is checked */
  tp.stiffness_safety = 0.0;
  dem_rocktest_sample smp = {0};
  dem_stiffness st;
  CHECK(dem_rocktest_stiffness(&m, &smp, &tp, -653.1e3, -1e-5, &st) == DOLINE_ERANGE);
  return check_report("test_rocktest_stiffness_rest");
}
