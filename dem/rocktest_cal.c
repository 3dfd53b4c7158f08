/* dem/rocktest_cal.c: calibration of one material (paper 2.4.2, Table 4): samples of several
 * seeds, biaxial tests at every confining stress and a direct tension test per sample, the
 * Mohr-Coulomb fit of each sample's compression peaks, the Hoek-Brown fit of its compression
 * and tension peaks, and means and standard deviations over the samples (GSL statistics).
 * Tests are independent simulations and run concurrently on nworkers OpenMP threads. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_statistics_double.h>

#include "doline/dem_rocktest.h"
#include "doline/io.h"

void dem_calibration_free(dem_calibration *c)
{
  if (!c)
    return;
  int nt = c->npressures + c->tension;
  if (c->tests)
    for (int k = 0; k < c->nassemblies * nt; k++)
      dem_rocktest_result_free(&c->tests[k]);
  if (c->rate_tests)
    for (int k = 0; k < c->nrate; k++)
      dem_rocktest_result_free(&c->rate_tests[k]);
  if (c->samples)
    for (int a = 0; a < c->nassemblies; a++)
      dem_rocktest_sample_free(&c->samples[a]);
  free(c->tests);
  free(c->rate_tests);
  free(c->rate_pressures);
  free(c->samples);
  free(c->pressures);
  free(c->mc);
  free(c->mc_ok);
  free(c->hb);
  free(c->hb_ok);
  memset(c, 0, sizeof *c);
}

/* Mean and sd of the finite values of v[0..n) where ok[i] (ok may be NULL). */
static dem_stat stat_of(const double *v, const int *ok, int n)
{
  double *w = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
  dem_stat s = {NAN, NAN, 0};
  if (!w)
    return s;
  int m = 0;
  for (int i = 0; i < n; i++)
    if ((!ok || ok[i]) && isfinite(v[i]))
      w[m++] = v[i];
  s.n = m;
  if (m > 0) {
    s.mean = gsl_stats_mean(w, 1, (size_t)m);
    s.sd = m > 1 ? gsl_stats_sd_m(w, 1, (size_t)m, s.mean) : 0.0;
  }
  free(w);
  return s;
}

int dem_calibrate(const dem_material *m, const dem_calibration_params *p, dem_calibration *out)
{
  memset(out, 0, sizeof *out);
  if (p->nassemblies < 1 || p->npressures < 0 || (p->npressures > 0 && !p->pressures) ||
      p->npressures + (p->tension ? 1 : 0) < 1)
    return doline_error(DOLINE_EINVAL, "calibrate: need >= 1 assembly and some tests (%d "
                        "assemblies, %d pressures, tension %d)", p->nassemblies, p->npressures,
                        p->tension);
  for (int k = 0; k < p->npressures; k++)
    if (!(p->pressures[k] <= 0.0))
      return doline_error(DOLINE_ERANGE, "calibrate: confining stress %g Pa must be <= 0 "
                          "(compression negative)", p->pressures[k]);
  if (p->nrate < 0 || (p->nrate > 0 && (!p->rate_pressures || !(p->rate_factor > 0.0))))
    return doline_error(DOLINE_EINVAL, "calibrate: rate check of %d tests needs their pressures "
                        "and a rate factor > 0 (%g)", p->nrate, p->rate_factor);
  for (int k = 0; k < p->nrate; k++)
    if (!(p->rate_pressures[k] <= 0.0))
      return doline_error(DOLINE_ERANGE, "calibrate: rate-check confining stress %g Pa must be "
                          "<= 0 (compression negative)", p->rate_pressures[k]);
  const double t0 = doline_clock_seconds();
  const int na = p->nassemblies, np = p->npressures, nt = np + (p->tension ? 1 : 0);
  out->nassemblies = na;
  out->npressures = np;
  out->tension = p->tension ? 1 : 0;
  out->pressures = malloc(sizeof(double) * (size_t)(np > 0 ? np : 1));
  out->samples = calloc((size_t)na, sizeof *out->samples);
  out->tests = calloc((size_t)(na * nt), sizeof *out->tests);
  out->mc = calloc((size_t)na, sizeof *out->mc);
  out->hb = calloc((size_t)na, sizeof *out->hb);
  out->mc_ok = calloc((size_t)na, sizeof(int));
  out->hb_ok = calloc((size_t)na, sizeof(int));
  const int nr = p->nrate;
  out->nrate = nr;
  out->rate_factor = p->rate_factor;
  out->rate_pressures = malloc(sizeof(double) * (size_t)(nr > 0 ? nr : 1));
  out->rate_tests = calloc((size_t)(nr > 0 ? nr : 1), sizeof *out->rate_tests);
  double *buf = malloc(sizeof(double) * 16 * (size_t)(na + nt + 1));
  if (!out->pressures || !out->samples || !out->tests || !out->mc || !out->hb || !out->mc_ok ||
      !out->hb_ok || !out->rate_pressures || !out->rate_tests || !buf) {
    free(buf);
    dem_calibration_free(out);
    return doline_error(DOLINE_ENOMEM, "calibrate: cannot allocate %d x %d tests", na, nt);
  }
  if (np)
    memcpy(out->pressures, p->pressures, sizeof(double) * (size_t)np);
  if (nr)
    memcpy(out->rate_pressures, p->rate_pressures, sizeof(double) * (size_t)nr);
  dem_rocktest_params slow = p->test;
  slow.strain_rate *= nr ? p->rate_factor : 1.0;
  slow.strain_increment *= nr ? p->rate_factor : 1.0; /* quasi-static tests: half the increment */
  const int nw = p->nworkers > 0 ? p->nworkers : 1;
  int rc = DOLINE_OK, done = 0;
  char msg[512] = "";
  (void)nw;

  /* 1. samples */
#pragma omp parallel for schedule(dynamic, 1) num_threads(nw)
  for (int a = 0; a < na; a++) {
    int e;
#pragma omp atomic read
    e = rc;
    if (e)
      continue;
    e = dem_rocktest_sample_generate(m, &p->test, p->seed0 + (unsigned long)a, &out->samples[a]);
    if (e) {
#pragma omp critical(dem_cal)
      if (!rc) {
        snprintf(msg, sizeof msg, "assembly %d (seed %lu): %s", a, p->seed0 + (unsigned long)a,
                 doline_errmsg());
#pragma omp atomic write
        rc = e;
      }
    }
  }
  /* 2. tests: the rate check's (slow, long) first, then assembly by assembly */
  if (!rc) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(nw)
    for (int q = 0; q < nr + na * nt; q++) {
      int e;
#pragma omp atomic read
      e = rc;
      if (e)
        continue;
      dem_rocktest_result *res;
      char what[96];
      if (q < nr) {
        snprintf(what, sizeof what, "the quasi-static check (rate x %g), p = %g MPa", p->rate_factor,
                 p->rate_pressures[q] / 1e6);
        res = &out->rate_tests[q];
        e = dem_rocktest_run(m, &out->samples[0], &slow, DEM_TEST_BIAXIAL, p->rate_pressures[q], res);
      } else {
        const int k = q - nr, a = k / nt, j = k % nt;
        const int tens = j == np;
        res = &out->tests[k];
        if (tens)
          snprintf(what, sizeof what, "assembly %d (seed %lu), direct tension", a, p->seed0 + (unsigned long)a);
        else
          snprintf(what, sizeof what, "assembly %d (seed %lu), biaxial at p = %g MPa", a,
                   p->seed0 + (unsigned long)a, p->pressures[j] / 1e6);
        e = dem_rocktest_run(m, &out->samples[a], &p->test, tens ? DEM_TEST_TENSION : DEM_TEST_BIAXIAL,
                             tens ? 0.0 : p->pressures[j], res);
      }
#pragma omp critical(dem_cal)
      {
        if (e && !rc) {
          snprintf(msg, sizeof msg, "%s: %s", what, doline_errmsg());
#pragma omp atomic write
          rc = e;
        }
        done++;
        if (!e && p->progress)
          p->progress(p->ctx, done, nr + na * nt, res);
      }
    }
  }
  if (rc) {
    free(buf);
    dem_calibration_free(out);
    return doline_error(rc, "%s", msg);
  }

  /* 3. envelopes per assembly */
  double *s3 = buf, *s1 = buf + (nt + 1);
  for (int a = 0; a < na; a++) {
    const dem_rocktest_result *r = out->tests + (size_t)a * nt;
    for (int j = 0; j < np; j++) {
      s3[j] = r[j].sigma3;
      s1[j] = r[j].sigma1;
    }
    if (np >= 2) {
      out->mc_ok[a] = dem_fit_mohr_coulomb(s3, s1, (size_t)np, &out->mc[a]) == DOLINE_OK;
      if (!out->mc_ok[a])
        doline_error_clear();
    }
    int nh = np;
    if (out->tension) {
      s3[nh] = r[np].sigma3;
      s1[nh] = r[np].sigma1;
      nh++;
    }
    if (nh >= 2) {
      out->hb_ok[a] = dem_fit_hoek_brown_nls(s3, s1, (size_t)nh, &out->hb[a]) == DOLINE_OK;
      if (!out->hb_ok[a])
        doline_error_clear();
    }
  }

  /* 4. Table 4 statistics over the assemblies */
  double *v = buf + 2 * (nt + 1);
  int *ok = calloc((size_t)na, sizeof(int));
  if (!ok) {
    free(buf);
    dem_calibration_free(out);
    return doline_error(DOLINE_ENOMEM, "calibrate: no memory for the statistics");
  }
#define STAT(field, expr, okexpr)                \
  do {                                           \
    for (int a = 0; a < na; a++) {               \
      v[a] = (expr);                             \
      ok[a] = (okexpr);                          \
    }                                            \
    out->field = stat_of(v, ok, na);             \
  } while (0)
  STAT(porosity, out->samples[a].porosity, 1);
  STAT(bulk_density, out->samples[a].bulk_density, 1);
  /* rows without data stay NAN (n = 0), not the zeros of a mean of nothing */
  const dem_stat none = {NAN, NAN, 0};
  out->E = out->nu = out->E_ps = out->nu_ps = none;
  out->t_direct = out->E_tension = out->nu_tension = none;
  out->elastic_pressure_used = NAN;
  /* E, nu: the test at the pressure closest to elastic_pressure */
  int je = -1;
  for (int j = 0; j < np; j++)
    if (je < 0 || fabs(p->pressures[j] - p->elastic_pressure) < fabs(p->pressures[je] - p->elastic_pressure))
      je = j;
  if (je >= 0) {
    out->elastic_pressure_used = p->pressures[je];
    STAT(E, out->tests[a * nt + je].elastic.E2d, out->tests[a * nt + je].elastic_ok);
    STAT(nu, out->tests[a * nt + je].elastic.nu2d, out->tests[a * nt + je].elastic_ok);
    STAT(E_ps, out->tests[a * nt + je].elastic.E_ps, out->tests[a * nt + je].elastic_ok);
    STAT(nu_ps, out->tests[a * nt + je].elastic.nu_ps, out->tests[a * nt + je].elastic_ok);
  }
  STAT(mc_ucs, out->mc[a].ucs, out->mc_ok[a]);
  STAT(mc_t, out->mc[a].tensile, out->mc_ok[a]);
  STAT(mc_c, out->mc[a].cohesion, out->mc_ok[a]);
  STAT(mc_phi, out->mc[a].phi, out->mc_ok[a]);
  STAT(hb_ucs, out->hb[a].ucs, out->hb_ok[a]);
  STAT(hb_t, out->hb[a].tensile, out->hb_ok[a]);
  STAT(hb_ratio, out->hb[a].ucs_over_t, out->hb_ok[a]);
  if (out->tension) {
    STAT(t_direct, out->tests[a * nt + np].sigma3, 1);
    STAT(E_tension, out->tests[a * nt + np].elastic.E2d, out->tests[a * nt + np].elastic_ok);
    STAT(nu_tension, out->tests[a * nt + np].elastic.nu2d, out->tests[a * nt + np].elastic_ok);
  }
#undef STAT
  free(ok);
  free(buf);
  out->seconds = doline_clock_seconds() - t0;
  return DOLINE_OK;
}
