/* test_rocktest_quasistatic: the quasi-static (strain-increment) biaxial loading of dem/rocktest.c
 * converges as the increment is halved, where the continuous loading does not.
 *
 * The unconfined annealing mud (Table 3, samples 1-NSEED, p = 0) loaded continuously at
 * 0.002/s is not at equilibrium: held at 0.35 % strain its stress relaxes from -0.021 to
 * -0.011 MPa (18 further bond breaks), and over seeds 1-10 its peak falls by ~20 % with every
 * halving of the rate (cases/calibration-results.md, "The unconfined mud"). With increments h
 * (each followed by cycling to a solve ratio of 1e-3, at which the held sample's stress is
 * within 2 % of its fully relaxed value) each sample is run to LIMIT axial strain at h and h/2,
 * and continuously at 0.002/s and 0.001/s. Single peaks of this sample are chaotic (a change of
 * the loading path moves them by ~10 % either way), so the checks are on the means over the
 * samples: the peak changes by less than PEAK_TOL when h is halved, while the continuous
 * loading's falls by more than RATE_MIN when its rate is halved and stays more than OVER_MIN
 * above the quasi-static one (the test discriminates). Per run: every increment relaxed to the
 * ratio (none hit the step cap), one row per increment, each at the strain k h (increments do
 * not drift when the time step changes). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "doline/dem_rocktest.h"
#include "rocktest_mud.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

enum { NSEED = 4 };                /* samples 1-4 */
static const double H = 2e-4;      /* axial strain increment (-) */
static const double LIMIT = 0.005; /* test strain (-): elastic part, first peak and yield */
/* Tolerances from seeds 1-5 measured to 0.5 % (2026-12-20, /tmp/hc6/results.md): halving the
 * increment changed the single peaks by +12.2, +2.9, +11.6, -10.3, -10.1 % (scattered about
 * zero, mean of seeds 1-4 +4.1 %, single-seed sd ~10 %, so ~5 % for the mean of 4: the bound is
 * 2 sd); halving the rate of the continuous loading changed them by -23.4, -1.5, -10.7, -15.8,
 * -21.1 % (always down, mean of 1-4 -12.9 %), and continuous loading at 0.001/s was above the
 * quasi-static h/2 peak by 56, 44, 21, 58, 37 % (mean of 1-4 +45 %). With the sample bonded at
 * rest (session 6, rt_confine's staged unloading) seeds 1-4 give -7.6, +1.0, +3.9, +11.4 % on
 * halving h (mean +2.2 %), -16.3, -11.9, -17.8, -13.1 % on halving the rate (mean -14.8 %), and
 * +56, +32, +9, +23 % continuous over quasi-static (mean +30 %): the bounds hold either way. */
static const double PEAK_TOL = 0.10; /* |mean change| when h is halved */
static const double RATE_MIN = 0.05; /* continuous: the mean falls by more than this */
static const double OVER_MIN = 0.15; /* continuous at 0.001/s above quasi-static */


static double row(const dem_rocktest_result *r, size_t i, int c) { return r->curve[DEM_RT_NCOL * i + c]; }
static double dev(const dem_rocktest_result *r, size_t i)
{
  return row(r, i, DEM_RT_SL) - row(r, i, DEM_RT_SA);
}

/* deviator of r at axial strain magnitude e (linear between rows) */
static double dev_at(const dem_rocktest_result *r, double e)
{
  for (size_t i = 1; i < r->nrows; i++) {
    const double e0 = -row(r, i - 1, DEM_RT_EA), e1 = -row(r, i, DEM_RT_EA);
    if (e <= e1)
      return dev(r, i - 1) + (dev(r, i) - dev(r, i - 1)) * (e - e0) / (e1 - e0);
  }
  return dev(r, r->nrows - 1);
}

/* One test to LIMIT: quasi-static with increment h (> 0) or continuous at rate (h = 0). */
static int run(const dem_material *m, const dem_rocktest_sample *smp, double h, double rate,
               dem_rocktest_result *r)
{
  dem_rocktest_params tp;
  dem_rocktest_params_default(&tp);
  tp.strain_limit = LIMIT;
  tp.post_peak_drop = 2.0; /* no post-peak stop: all run to LIMIT */
  tp.strain_rate = rate;
  tp.strain_increment = h;
  tp.increment_ratio = 1e-3;
  int rc = dem_rocktest_run(m, smp, &tp, DEM_TEST_BIAXIAL, 0.0, r);
  if (rc) {
    fprintf(stderr, "h %g, rate %g: %s\n", h, rate, doline_errmsg());
    return rc;
  }
  double emax = 0.0;
  if (h > 0)
    for (size_t i = 0; i < r->nrows; i++)
      emax = fmax(emax, fabs(-row(r, i, DEM_RT_EA) - (double)i * h));
  printf("h %g, rate %g/s: %zu rows, %d increments (%d capped), %lld steps (%lld relaxing), peak "
         "sigma1 %.5f MPa at %.4f, largest row strain - k h %.2g, %.1f s\n", h, rate, r->nrows,
         r->increments, r->increments_capped, (long long)r->steps, (long long)r->relax_steps,
         r->sigma1 / 1e6, r->eps_peak, emax, r->seconds);
  CHECK(-row(r, r->nrows - 1, DEM_RT_EA) >= LIMIT - 1e-12);
  if (h > 0) {
    CHECK(r->increments_capped == 0);
    CHECK(r->nrows == (size_t)r->increments + 1);
    CHECK(emax < 0.25 * h);
  }
  return rc;
}

/* Relative change of the peak from a to b, and the mean |q_a - q_b| over the rows of a with b
 * interpolated there, over the larger peak. */
static void compare(const char *what, const dem_rocktest_result *a, const dem_rocktest_result *b,
                    double *peak, double *curve)
{
  *peak = (b->sigma1 - a->sigma1) / a->sigma1;
  double sum = 0.0;
  for (size_t i = 1; i < a->nrows; i++)
    sum += fabs(dev(a, i) - dev_at(b, -row(a, i, DEM_RT_EA)));
  *curve = sum / (double)(a->nrows - 1) / fmax(a->peak.q_peak, b->peak.q_peak);
  printf("%s: peak %+.1f %%, mean curve difference %.1f %% of the peak\n", what, 100 * *peak,
         100 * *curve);
}

int main(void)
{
  dem_material m;
  rocktest_mud(&m);
  dem_rocktest_params tp;
  dem_rocktest_params_default(&tp);
  const double rate = tp.strain_rate; /* 0.002/s, the case's */
  double mq = 0.0, mc = 0.0, mo = 0.0;
  for (int seed = 1; seed <= NSEED; seed++) {
    dem_rocktest_sample smp;
    if (dem_rocktest_sample_generate(&m, &tp, (unsigned long)seed, &smp)) {
      fprintf(stderr, "sample: %s\n", doline_errmsg());
      return 1;
    }
    printf("seed %d\n", seed);
    dem_rocktest_result a, b, c, d;
    CHECK(run(&m, &smp, H, rate, &a) == DOLINE_OK);
    CHECK(run(&m, &smp, 0.5 * H, rate, &b) == DOLINE_OK);
    CHECK(run(&m, &smp, 0.0, rate, &c) == DOLINE_OK);
    CHECK(run(&m, &smp, 0.0, 0.5 * rate, &d) == DOLINE_OK);
    if (a.curve && b.curve && c.curve && d.curve) {
      double pq, cq, pc, cc, po, co;
      compare("  quasi-static, increment halved", &a, &b, &pq, &cq);
      compare("  continuous, rate halved", &c, &d, &pc, &cc);
      compare("  continuous at half the rate against quasi-static at h/2", &b, &d, &po, &co);
      mq += pq / NSEED;
      mc += pc / NSEED;
      mo += po / NSEED;
    }
    dem_rocktest_result_free(&a);
    dem_rocktest_result_free(&b);
    dem_rocktest_result_free(&c);
    dem_rocktest_result_free(&d);
    dem_rocktest_sample_free(&smp);
  }
  printf("mean over seeds 1-%d: peak change on halving the increment %+.1f %%, on halving the "
         "rate %+.1f %%; continuous at half the rate above quasi-static by %+.1f %%\n", NSEED,
         100 * mq, 100 * mc, 100 * mo);
  /* the calibration's choice (quasi_static_above = 0): only the unconfined test is loaded in
   * increments, a confined one continuously; the selection changes nothing else */
  {
    dem_rocktest_sample smp;
    if (dem_rocktest_sample_generate(&m, &tp, 1, &smp)) {
      fprintf(stderr, "sample: %s\n", doline_errmsg());
      return 1;
    }
    dem_rocktest_params sel;
    dem_rocktest_params_default(&sel);
    sel.strain_limit = 0.001;
    sel.post_peak_drop = 2.0;
    sel.strain_increment = H;
    sel.increment_above = 0.0;
    dem_rocktest_params all = sel;
    all.increment_above = -INFINITY;
    dem_rocktest_params cont = sel;
    cont.strain_increment = 0.0;
    dem_rocktest_result r0, r0all, r1, r1cont;
    CHECK(dem_rocktest_run(&m, &smp, &sel, DEM_TEST_BIAXIAL, 0.0, &r0) == DOLINE_OK);
    CHECK(dem_rocktest_run(&m, &smp, &all, DEM_TEST_BIAXIAL, 0.0, &r0all) == DOLINE_OK);
    CHECK(dem_rocktest_run(&m, &smp, &sel, DEM_TEST_BIAXIAL, -0.1e6, &r1) == DOLINE_OK);
    CHECK(dem_rocktest_run(&m, &smp, &cont, DEM_TEST_BIAXIAL, -0.1e6, &r1cont) == DOLINE_OK);
    printf("quasi_static_above 0: p = 0 %d increments, p = -0.1 MPa %d increments (peaks %.5f / "
           "%.5f MPa, continuous alone %.5f MPa)\n", r0.increments, r1.increments,
           r0.sigma1 / 1e6, r1.sigma1 / 1e6, r1cont.sigma1 / 1e6);
    CHECK(r0.increments > 0 && r0.increments == r0all.increments && r0.sigma1 == r0all.sigma1);
    CHECK(r1.increments == 0 && r1.steps == r1cont.steps && r1.sigma1 == r1cont.sigma1);
    dem_rocktest_result_free(&r0);
    dem_rocktest_result_free(&r0all);
    dem_rocktest_result_free(&r1);
    dem_rocktest_result_free(&r1cont);
    dem_rocktest_sample_free(&smp);
  }
  CHECK(fabs(mq) < PEAK_TOL);
  /* the test discriminates: the continuous loading is rate-dependent and over-strong */
  CHECK(mc < -RATE_MIN);
  CHECK(mo > OVER_MIN);
  return check_report("test_rocktest_quasistatic");
}
