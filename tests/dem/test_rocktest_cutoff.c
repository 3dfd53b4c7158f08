/* test_rocktest_cutoff: a biaxial test with a peak cut-off (paper Fig. 6a: the mud's peak is
 * taken up to 2 % axial strain) is not stopped by the post-peak rule before the cut-off.
 * The unconfined annealing mud (Table 3, sample seed 4) loses > 20 % within 0.5 % strain after
 * a first peak at 0.18 % strain (-0.057 MPa); stopped there (the rule before the fix), the curve
 * ended at 0.7 % and nothing of it up to the 2 % cut-off was seen. (Before the unconfined test
 * bonded its sample at rest, seed 1 showed the same and hardened past its first peak; the
 * sample bonded at rest does not.)
 * Checks: with the cut-off the curve reaches it, the peak found lies within it and is at least
 * the largest stress up to 1 %; without a cut-off the post-peak rule still ends the same test
 * early (well before the strain limit). */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "doline/dem_rocktest.h"
#include "rocktest_mud.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif


static double last_strain(const dem_rocktest_result *r)
{
  return fabs(r->curve[DEM_RT_NCOL * (r->nrows - 1) + DEM_RT_EA]);
}

int main(void)
{
  dem_material m;
  rocktest_mud(&m);
  dem_rocktest_params tp;
  dem_rocktest_params_default(&tp);
  tp.strain_limit = 0.03;
  tp.peak_cutoff = 0.02;
  dem_rocktest_sample smp;
  if (dem_rocktest_sample_generate(&m, &tp, 4, &smp)) {
    fprintf(stderr, "sample: %s\n", doline_errmsg());
    return 1;
  }
  dem_rocktest_result r;
  CHECK(dem_rocktest_run(&m, &smp, &tp, DEM_TEST_BIAXIAL, 0.0, &r) == DOLINE_OK);
  if (r.curve) {
    double q1 = 0.0; /* the largest deviator up to 1 % strain */
    for (size_t i = 0; i < r.nrows; i++) {
      const double *row = r.curve + DEM_RT_NCOL * i;
      if (fabs(row[DEM_RT_EA]) <= 0.01)
        q1 = fmax(q1, row[DEM_RT_SL] - row[DEM_RT_SA]);
    }
    printf("cut-off 2 %%: %zu rows to %.4f strain, peak sigma1 %.4f MPa at %.4f (up to 1 %%: %.4f MPa), %s\n",
           r.nrows, last_strain(&r), r.sigma1 / 1e6, r.eps_peak, -q1 / 1e6,
           dem_failure_style_name(r.peak.style));
    CHECK(last_strain(&r) >= tp.peak_cutoff);
    CHECK(fabs(r.eps_peak) <= tp.peak_cutoff + 1e-12);
    CHECK(-r.sigma1 >= q1); /* the peak is sought over the whole cut-off, not up to a stop */
  }
  dem_rocktest_result_free(&r);
  tp.peak_cutoff = 0.0;
  CHECK(dem_rocktest_run(&m, &smp, &tp, DEM_TEST_BIAXIAL, 0.0, &r) == DOLINE_OK);
  if (r.curve) {
    printf("no cut-off: %zu rows to %.4f strain, peak sigma1 %.4f MPa at %.4f\n", r.nrows,
           last_strain(&r), r.sigma1 / 1e6, r.eps_peak);
    CHECK(last_strain(&r) < 0.5 * tp.strain_limit);
  }
  dem_rocktest_result_free(&r);
  dem_rocktest_sample_free(&smp);
  return check_report("test_rocktest_cutoff");
}
