/* test_rocktest_cutoff: a biaxial test with a peak cut-off (paper Fig. 6a: the mud's peak is
 * taken up to 2 % axial strain) is not stopped by the post-peak rule before the cut-off.
 * The unconfined annealing mud (Table 3, sample seed 1) loses > 20 % after a first peak at
 * 0.5 % strain and then hardens again: stopped there (the rule before the fix), its "peak" was
 * -0.027 MPa and the curve brittle; run to the cut-off, the peak within 2 % is higher.
 * Checks: with the cut-off the curve reaches it and the peak found lies within it and is
 * stronger than the peak of the same curve up to 1 %; without a cut-off the post-peak rule
 * still ends the same test early (well before the strain limit). */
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
  if (dem_rocktest_sample_generate(&m, &tp, 1, &smp)) {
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
    CHECK(-r.sigma1 > 1.1 * q1); /* the first peak is not the peak within the cut-off */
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
