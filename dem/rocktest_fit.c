/* Analysis of simulated rock tests: elastic moduli, post-peak character, Mohr-Coulomb and
 * Hoek-Brown envelopes (paper Appendix B4). See doline/dem_rocktest.h. */
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_fit.h>
#include <gsl/gsl_multimin.h>

#include "doline/dem_rocktest.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define RAD2DEG (180.0 / M_PI)

/* Coefficient of determination of y ~ c0 + c1 x. */
static double r_squared(const double *x, const double *y, size_t n, double c0, double c1)
{
  double mean = 0, ss_tot = 0, ss_res = 0;
  for (size_t i = 0; i < n; i++)
    mean += y[i] / n;
  for (size_t i = 0; i < n; i++) {
    double r = y[i] - (c0 + c1 * x[i]);
    ss_res += r * r;
    ss_tot += (y[i] - mean) * (y[i] - mean);
  }
  return ss_tot > 0 ? 1.0 - ss_res / ss_tot : 1.0;
}

/* At least two peak pairs, all finite, at two or more confining stresses (an envelope through
 * one sigma3 has no slope). */
static int check_peaks(const char *fn, const double *s3, const double *s1, size_t n)
{
  if (n < 2)
    return doline_error(DOLINE_EINVAL, "%s: need at least 2 peak points, got %zu", fn, n);
  for (size_t i = 0; i < n; i++)
    if (!isfinite(s3[i]) || !isfinite(s1[i]))
      return doline_error(DOLINE_EINVAL, "%s: peak point %zu (%g, %g) is not finite", fn, i, s3[i], s1[i]);
  for (size_t i = 1; i < n; i++)
    if (s3[i] != s3[0])
      return DOLINE_OK;
  return doline_error(DOLINE_EINVAL, "%s: all %zu peak points have sigma3 = %g Pa; an envelope needs "
                      "two or more confining stresses", fn, n, s3[0]);
}

int dem_fit_mohr_coulomb(const double *s3, const double *s1, size_t n, dem_mohr_coulomb *out)
{
  const char *fn = "dem_fit_mohr_coulomb";
  int rc = check_peaks(fn, s3, s1, n);
  if (rc)
    return rc;
  double C, q, v00, v01, v11, sumsq;
  gsl_fit_linear(s3, 1, s1, 1, n, &C, &q, &v00, &v01, &v11, &sumsq);
  if (!(q >= 1) || !(C < 0))
    return doline_error(DOLINE_ERANGE,
                        "%s: fit gives intercept %g Pa and slope %g; a Mohr-Coulomb envelope needs a "
                        "compressive (negative) intercept and a slope tan^2(45 + phi/2) >= 1 (phi >= 0)",
                        fn, C, q);
  if (n == 2)
    v00 = v01 = v11 = 0; /* an exact line through two points has no residual to estimate from */
  const double sq = sqrt(q), beta = atan(sq);
  dem_mohr_coulomb m = {0};
  m.ucs = C;
  m.ucs_err = sqrt(v00);
  m.slope = q;
  m.tensile = -C / q;
  /* First-order error propagation with the fit covariance. */
  double dTdC = -1.0 / q, dTdq = C / (q * q);
  m.tensile_err = sqrt(fmax(0.0, dTdC * dTdC * v00 + dTdq * dTdq * v11 + 2 * dTdC * dTdq * v01));
  m.cohesion = -C / (2.0 * sq);
  double dcdC = -1.0 / (2.0 * sq), dcdq = C / (4.0 * q * sq);
  m.cohesion_err = sqrt(fmax(0.0, dcdC * dcdC * v00 + dcdq * dcdq * v11 + 2 * dcdC * dcdq * v01));
  m.phi = (2.0 * beta - M_PI / 2) * RAD2DEG;
  m.phi_err = 2.0 / (2.0 * sq * (1.0 + q)) * sqrt(v11) * RAD2DEG;
  m.r2 = r_squared(s3, s1, n, C, q);
  *out = m;
  return DOLINE_OK;
}

int dem_fit_hoek_brown(const double *s3, const double *s1, size_t n, dem_hoek_brown *out)
{
  const char *fn = "dem_fit_hoek_brown";
  int rc = check_peaks(fn, s3, s1, n);
  if (rc)
    return rc;
  /* Compression positive: x = sigma3', y = (sigma1' - sigma3')^2 = m sigma0 x + sigma0^2. */
  double *x = malloc(2 * n * sizeof *x), *y = x + n;
  if (!x)
    return doline_error(DOLINE_ENOMEM, "%s: no memory for %zu points", fn, n);
  for (size_t i = 0; i < n; i++) {
    x[i] = -s3[i];
    double d = -s1[i] + s3[i];
    y[i] = d * d;
  }
  double c0, c1, v00, v01, v11, sumsq;
  gsl_fit_linear(x, 1, y, 1, n, &c0, &c1, &v00, &v01, &v11, &sumsq);
  double r2 = r_squared(x, y, n, c0, c1);
  free(x);
  if (!(c0 > 0) || !(c1 > 0))
    return doline_error(DOLINE_ERANGE,
                        "%s: regression of (sigma1 - sigma3)^2 on sigma3 gives intercept %g Pa^2 and "
                        "slope %g Pa; Hoek-Brown needs both positive", fn, c0, c1);
  dem_hoek_brown h;
  double s0 = sqrt(c0);
  if (!(c1 / s0 >= 1e-2 && c1 / s0 <= 1e6))
    return doline_error(DOLINE_ERANGE, "%s: m = %g outside [0.01, 1e6]: the envelope is flat or "
                        "vertical, T = sigma0/m meaningless", fn, c1 / s0);
  h.ucs = -s0;
  h.m = c1 / s0;
  h.tensile = s0 / h.m;
  h.ucs_over_t = h.m;
  h.r2 = r2;
  *out = h;
  return DOLINE_OK;
}

/* Sum of squared sigma1 residuals of Hoek-Brown (s = 1) in compression-positive variables;
 * v = (ln sigma0, ln m) keeps both positive. A point below the envelope's tension cut-off
 * (m sigma0 sigma3' + sigma0^2 < 0) is compared with sigma1' = sigma3'. */
typedef struct hb_data { const double *x, *y; size_t n; double scale; } hb_data;

static double hb_sse(const gsl_vector *v, void *ctx)
{
  const hb_data *d = ctx;
  const double s0 = exp(gsl_vector_get(v, 0)), m = exp(gsl_vector_get(v, 1));
  double sse = 0.0;
  for (size_t i = 0; i < d->n; i++) {
    double arg = m * s0 * d->x[i] + s0 * s0;
    double pred = d->x[i] + (arg > 0 ? sqrt(arg) : 0.0);
    double r = (d->y[i] - pred) / d->scale;
    sse += r * r;
  }
  /* GSL's simplex calls its error handler, whose default aborts, on a non-finite value (a wild
   * step in log space: exp overflows): a huge finite one only turns it back */
  return isfinite(sse) ? sse : 1e300;
}

int dem_fit_hoek_brown_nls(const double *s3, const double *s1, size_t n, dem_hoek_brown *out)
{
  const char *fn = "dem_fit_hoek_brown_nls";
  int rc = check_peaks(fn, s3, s1, n);
  if (rc)
    return rc;
  double *x = malloc(2 * n * sizeof *x), *y = x + n;
  if (!x)
    return doline_error(DOLINE_ENOMEM, "%s: no memory for %zu points", fn, n);
  double scale = 0.0;
  for (size_t i = 0; i < n; i++) {
    x[i] = -s3[i];
    y[i] = -s1[i];
    scale = fmax(scale, fabs(y[i] - x[i]));
  }
  /* start: the linearised regression when it works, else sigma0 from the smallest
   * confinement and m = 5 */
  double s0 = 0.0, m = 5.0;
  dem_hoek_brown lin;
  if (dem_fit_hoek_brown(s3, s1, n, &lin) == DOLINE_OK) {
    s0 = -lin.ucs;
    m = lin.m;
  } else {
    doline_error_clear();
    size_t k = 0;
    for (size_t i = 1; i < n; i++)
      if (fabs(x[i]) < fabs(x[k]) && y[i] > 0)
        k = i;
    s0 = fmax(y[k] - x[k], 1e-3 * scale);
  }
  hb_data d = {x, y, n, scale > 0 ? scale : 1.0};
  gsl_multimin_function f = {hb_sse, 2, &d};
  doline_gsl_begin(); /* GSL's errors (no memory, a failed contraction) return here */
  gsl_vector *v = gsl_vector_alloc(2), *step = gsl_vector_alloc(2);
  gsl_multimin_fminimizer *mz = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 2);
  if (!v || !step || !mz) {
    gsl_vector_free(v), gsl_vector_free(step), gsl_multimin_fminimizer_free(mz), free(x);
    doline_gsl_end();
    return doline_error(DOLINE_ENOMEM, "%s: no memory for the minimiser", fn);
  }
  gsl_vector_set(v, 0, log(s0));
  gsl_vector_set(v, 1, log(fmax(m, 1e-3)));
  gsl_vector_set_all(step, 0.3);
  gsl_multimin_fminimizer_set(mz, &f, v, step);
  int status = GSL_CONTINUE;
  for (int it = 0; it < 5000 && status == GSL_CONTINUE; it++) {
    if (gsl_multimin_fminimizer_iterate(mz))
      break;
    status = gsl_multimin_test_size(gsl_multimin_fminimizer_size(mz), 1e-12);
  }
  const int grc = doline_gsl_end();
  if (grc) {
    gsl_vector_free(v), gsl_vector_free(step), gsl_multimin_fminimizer_free(mz), free(x);
    return doline_error_prefix(grc, "%s: Hoek-Brown minimiser: ", fn);
  }
  const double ls0 = gsl_vector_get(mz->x, 0), lm = gsl_vector_get(mz->x, 1);
  /* r2 of sigma1 */
  s0 = exp(ls0);
  m = exp(lm);
  double mean = 0, sst = 0, sse = mz->fval * d.scale * d.scale;
  for (size_t i = 0; i < n; i++)
    mean += y[i] / n;
  for (size_t i = 0; i < n; i++)
    sst += (y[i] - mean) * (y[i] - mean);
  gsl_vector_free(v), gsl_vector_free(step), gsl_multimin_fminimizer_free(mz), free(x);
  /* m -> 0 is a flat envelope (sigma1 - sigma3 = sigma0): no curvature, T = sigma0/m unbounded */
  if (!isfinite(s0) || !isfinite(m) || m > 1e6 || m < 1e-2)
    return doline_error(DOLINE_ERANGE, "%s: no Hoek-Brown envelope fits (sigma0 %g Pa, m %g; m must lie "
                        "in [0.01, 1e6])", fn, s0, m);
  dem_hoek_brown h;
  h.ucs = -s0;
  h.m = m;
  h.tensile = s0 / m;
  h.ucs_over_t = m;
  h.r2 = sst > 0 ? 1.0 - sse / sst : 1.0;
  *out = h;
  return DOLINE_OK;
}

int dem_fit_elastic(const double *ea, const double *el, const double *sa, size_t n, double lo,
                    double hi, dem_elastic *out)
{
  const char *fn = "dem_fit_elastic";
  if (n < 3)
    return doline_error(DOLINE_EINVAL, "%s: need at least 3 samples, got %zu", fn, n);
  if (!(lo >= 0 && hi > lo && hi <= 1))
    return doline_error(DOLINE_ERANGE, "%s: window [%g, %g] must satisfy 0 <= lo < hi <= 1", fn, lo, hi);
  /* Deviatoric stress relative to the first sample; the peak is its largest magnitude. */
  size_t ip = 0;
  double qp = 0;
  for (size_t i = 0; i < n; i++) {
    double q = fabs(sa[i] - sa[0]);
    if (q > qp) {
      qp = q;
      ip = i;
    }
  }
  /* the window: from the first sample at lo of the peak to the first above hi; a sample that
   * dips back below lo inside it (sample noise) is left out, not the end of the window (one
   * dip had cut a -5 MPa mud curve's 505 samples to 2) */
  double *wx = malloc(3 * (ip + 1) * sizeof *wx), *ws = wx + ip + 1, *wl = ws + ip + 1;
  if (!wx)
    return doline_error(DOLINE_ENOMEM, "%s: no memory for %zu samples", fn, ip + 1);
  size_t count = 0;
  for (size_t i = 0; i <= ip; i++) {
    double q = fabs(sa[i] - sa[0]);
    if (q > hi * qp) {
      if (count)
        break;
      continue; /* a spike before the window opens is noise too */
    }
    if (q >= lo * qp) {
      wx[count] = ea[i], ws[count] = sa[i], wl[count] = el[i];
      count++;
    }
  }
  if (count < 3) {
    free(wx);
    return doline_error(DOLINE_ERANGE, "%s: only %zu samples between %g and %g of the peak; sample the "
                        "elastic part more densely", fn, count, lo, hi);
  }
  double c0, E, v00, v01, v11, ss, d0, slope_l;
  gsl_fit_linear(wx, 1, ws, 1, count, &c0, &E, &v00, &v01, &v11, &ss);
  gsl_fit_linear(wx, 1, wl, 1, count, &d0, &slope_l, &v00, &v01, &v11, &ss);
  free(wx);
  if (!(E > 0))
    return doline_error(DOLINE_ERANGE, "%s: stress-strain slope %g Pa is not positive", fn, E);
  dem_elastic r;
  r.E2d = E;
  r.nu2d = -slope_l;
  r.nu_ps = r.nu2d / (1.0 + r.nu2d);
  r.E_ps = r.E2d * (1.0 - r.nu_ps * r.nu_ps);
  r.n_used = count;
  *out = r;
  return DOLINE_OK;
}

int dem_curve_peak(const double *e, const double *q, size_t n, double window, double brittle_drop,
                   double ductile_drop, dem_peak *out)
{
  const char *fn = "dem_curve_peak";
  if (n < 3)
    return doline_error(DOLINE_EINVAL, "%s: need at least 3 samples, got %zu", fn, n);
  if (!(window > 0) || !(ductile_drop > 0 && brittle_drop > ductile_drop && brittle_drop < 1))
    return doline_error(DOLINE_ERANGE, "%s: need window > 0 and 0 < ductile_drop < brittle_drop < 1", fn);
  size_t ip = 0;
  for (size_t i = 1; i < n; i++)
    if (q[i] > q[ip])
      ip = i;
  if (ip == n - 1)
    return doline_error(DOLINE_ERANGE, "%s: the peak (%g Pa) is the last sample at strain %g; run the "
                        "test further to see the post-peak behaviour", fn, q[ip], e[ip]);
  double qmin = q[ip];
  for (size_t i = ip + 1; i < n && e[i] - e[ip] <= window; i++)
    qmin = fmin(qmin, q[i]);
  dem_peak p = {q[ip], e[ip], ip, q[ip] > 0 ? (q[ip] - qmin) / q[ip] : 0.0, DEM_DUCTILE};
  p.style = p.drop >= brittle_drop ? DEM_BRITTLE : (p.drop < ductile_drop ? DEM_DUCTILE : DEM_BRITTLE_DUCTILE);
  *out = p;
  return DOLINE_OK;
}

const char *dem_failure_style_name(dem_failure_style s)
{
  switch (s) {
  case DEM_BRITTLE: return "brittle";
  case DEM_BRITTLE_DUCTILE: return "brittle-ductile";
  case DEM_DUCTILE: return "ductile";
  }
  return "unknown";
}
