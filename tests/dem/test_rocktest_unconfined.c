/* test_rocktest_unconfined: the unconfined (p = 0) biaxial test bonds a sample at rest and its
 * zero-force lateral walls follow the sample instead of drifting away.
 * Before the fix, the gravity-settled sample (gravity off in the test) sprang apart at p = 0
 * and the bonds joined flying particles (kinetic energy 770-1200 J per m at bonding, mud seeds
 * 1-3); the lateral walls, accelerated by every contact and never braked at a zero target,
 * kept moving out, so the lateral strain from the walls was up to 22 x the circle's (seed 3 at
 * 0.3 % axial strain; 3.0 x on average over seeds 1-3 at 0.5 %). Now the sample is unloaded in
 * halving stages and bonded under 1 kPa (0.1-2.2 J at bonding), and a wall without contact stops
 * (walls / circle 1.0-1.2 at 0.5 %).
 * Checks, mud (Table 3) seeds 1-3 to 0.5 % axial strain: the confinement reached its tolerance;
 * the kinetic energy at bonding is below 10 J (a bound 100 x under the old values, 5 x above the
 * largest new one); the mean over the seeds of (lateral wall strain) / (circle strain) at the
 * last row is below 1.5 (the sides bulge more than the centre, but they do not run away). */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "doline/dem_rocktest.h"
#include "rocktest_mud.h"

int main(void)
{
  dem_material m;
  rocktest_mud(&m);
  dem_rocktest_params tp;
  dem_rocktest_params_default(&tp);
  tp.strain_limit = 0.005;
  tp.post_peak_drop = 2.0; /* no post-peak stop: every seed runs to 0.5 % */
  double ratio_sum = 0.0;
  int nratio = 0;
  for (unsigned long seed = 1; seed <= 3; seed++) {
    dem_rocktest_sample smp;
    if (dem_rocktest_sample_generate(&m, &tp, seed, &smp)) {
      fprintf(stderr, "sample %lu: %s\n", seed, doline_errmsg());
      return 1;
    }
    dem_rocktest_result r;
    CHECK(dem_rocktest_run(&m, &smp, &tp, DEM_TEST_BIAXIAL, 0.0, &r) == DOLINE_OK);
    if (r.curve && r.nrows > 1) {
      const double *last = r.curve + DEM_RT_NCOL * (r.nrows - 1);
      const double ratio = last[DEM_RT_EL] / last[DEM_RT_CEXX];
      printf("seed %lu: confined %d after %lld cycles, %d bonds, kinetic energy at bonding %.3g J/m; "
             "at axial strain %.4f lateral strain walls %.5f, circle %.5f (ratio %.2f)\n",
             seed, r.confined, (long long)r.confine_steps, r.bonds0, r.kinetic0, last[DEM_RT_EA],
             last[DEM_RT_EL], last[DEM_RT_CEXX], ratio);
      CHECK(r.confined == 1);
      CHECK(r.kinetic0 < 10.0);
      CHECK(last[DEM_RT_CEXX] > 0.0); /* the sample dilates laterally */
      ratio_sum += ratio;
      nratio++;
    }
    dem_rocktest_result_free(&r);
    dem_rocktest_sample_free(&smp);
  }
  CHECK(nratio == 3);
  if (nratio > 0) {
    printf("mean lateral strain walls / circle: %.2f\n", ratio_sum / nratio);
    CHECK(ratio_sum / nratio < 1.5);
  }
  return check_report("test_rocktest_unconfined");
}
