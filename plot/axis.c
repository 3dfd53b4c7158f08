/* plot/axis.c: nice ticks (1-2-5 steps), tick labels, log decades, and fitting the tick count
 * to the space so that labels never overlap. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"

static const char MINUS[] = "\xe2\x88\x92"; /* U+2212 MINUS SIGN */

size_t plot_nice_ticks(double lo, double hi, int max_ticks, double *ticks, size_t cap,
                       double *step)
{
  if (step)
    *step = 0.0;
  if (!isfinite(lo) || !isfinite(hi) || !isfinite(hi - lo))
    return 0;
  if (lo > hi) {
    double t = lo;
    lo = hi;
    hi = t;
  }
  if (max_ticks < 2)
    max_ticks = 2;
  double mag = fmax(fabs(lo), fabs(hi));
  if (hi - lo <= 1e-12 * mag || hi == lo) {
    if (cap > 0 && ticks)
      ticks[0] = lo;
    if (step)
      *step = mag > 0 ? pow(10.0, floor(log10(mag))) : 1.0;
    return 1;
  }
  double span = hi - lo;
  /* Start one decade below the step that would give max_ticks intervals and take the first
   * 1-2-5 step whose tick count fits. */
  int e = (int)floor(log10(span / max_ticks)) - 1;
  static const double mult[3] = {1.0, 2.0, 5.0};
  double s = 0.0, kmin = 0.0, kmax = 0.0;
  for (int it = 0; it < 60; it++) {
    s = mult[it % 3] * pow(10.0, e + it / 3);
    kmin = ceil(lo / s - 1e-9);
    kmax = floor(hi / s + 1e-9);
    if (kmax - kmin + 1 <= max_ticks)
      break;
  }
  size_t n = (size_t)(kmax - kmin + 1);
  for (size_t i = 0; i < n && i < cap && ticks; i++) {
    double v = (kmin + (double)i) * s;
    if (fabs(v) < 1e-9 * s)
      v = 0.0;
    ticks[i] = v;
  }
  if (step)
    *step = s;
  return n;
}

/* "%.*f" with a true minus sign. */
static void format_number(double v, int decimals, char *buf, size_t n)
{
  char tmp[48]; /* fits a label of plt_axis with the 3-byte minus sign */
  snprintf(tmp, sizeof tmp, "%.*f", decimals, v);
  /* Values that round to zero print without sign. */
  int allzero = 1;
  for (const char *p = tmp; *p; p++)
    if (*p >= '1' && *p <= '9')
      allzero = 0;
  const char *digits = tmp;
  if (tmp[0] == '-') {
    digits = tmp + 1;
    if (allzero) {
      snprintf(buf, n, "%s", digits);
      return;
    }
    snprintf(buf, n, "%s%s", MINUS, digits);
    return;
  }
  snprintf(buf, n, "%s", tmp);
}

static int decimals_for(double step)
{
  if (!(step > 0))
    return 0;
  int d = (int)ceil(-log10(step) - 1e-9);
  if (d < 0)
    d = 0;
  if (d > 12)
    d = 12;
  return d;
}

static void build_linear(plt_axis *a, int max_ticks)
{
  double step;
  size_t n = plot_nice_ticks(a->lo, a->hi, max_ticks, a->ticks, PLT_MAX_TICKS, &step);
  if (n > PLT_MAX_TICKS)
    n = PLT_MAX_TICKS;
  a->nticks = (int)n;
  double m = 0.0;
  for (size_t i = 0; i < n; i++)
    m = fmax(m, fabs(a->ticks[i]));
  /* A common factor 10^e when labels would otherwise need more than three decimals or six
   * digits ("0.0005" and "250000" read worse than "5" and "2.5" with a x10^e note). */
  a->exp10 = 0;
  if (m > 0.0) {
    int e = (int)floor(log10(m) + 1e-9);
    if (e >= 5 || decimals_for(step) > 3)
      a->exp10 = e;
  }
  double scale = pow(10.0, -a->exp10);
  int d = decimals_for(step * scale);
  for (size_t i = 0; i < n; i++)
    format_number(a->ticks[i] * scale, d, a->labels[i], sizeof a->labels[i]);
}

static void format_decade(int k, char *buf, size_t n)
{
  if (k < 0)
    snprintf(buf, n, "10^{%s%d}", MINUS, -k);
  else
    snprintf(buf, n, "10^{%d}", k);
}

static void build_log(plt_axis *a, int max_ticks)
{
  double l0 = log10(a->lo), l1 = log10(a->hi);
  int k0 = (int)ceil(l0 - 1e-9), k1 = (int)floor(l1 + 1e-9);
  a->exp10 = 0;
  a->nminor = 0;
  if (k1 - k0 + 1 < 2) {
    /* Less than two decades inside: linear nice ticks read better than a lone 10^k. */
    build_linear(a, max_ticks);
    int j = 0;
    for (int i = 0; i < a->nticks; i++)
      if (a->ticks[i] > 0.0) {
        a->ticks[j] = a->ticks[i];
        memmove(a->labels[j], a->labels[i], sizeof a->labels[j]);
        j++;
      }
    a->nticks = j;
    return;
  }
  int stride = (k1 - k0 + max_ticks) / max_ticks;
  if (stride < 1)
    stride = 1;
  a->nticks = 0;
  for (int k = k0; k <= k1 && a->nticks < PLT_MAX_TICKS; k += stride) {
    a->ticks[a->nticks] = pow(10.0, k);
    format_decade(k, a->labels[a->nticks], sizeof a->labels[a->nticks]);
    a->nticks++;
  }
  if (stride == 1)
    for (int k = k0 - 1; k <= k1; k++)
      for (int m = 2; m <= 9; m++) {
        double v = m * pow(10.0, k);
        if (v >= a->lo && v <= a->hi && a->nminor < PLT_MAX_MINOR)
          a->minor[a->nminor++] = v;
      }
}

void plt_axis_build(plt_axis *a, double lo, double hi, int log, int max_ticks)
{
  memset(a, 0, sizeof *a);
  a->lo = lo;
  a->hi = hi;
  a->log = log && lo > 0.0 && hi > lo;
  if (a->log)
    build_log(a, max_ticks);
  else
    build_linear(a, max_ticks);
}

double plt_axis_frac(const plt_axis *a, double v)
{
  if (a->log) {
    if (!(v > 0.0))
      return NAN;
    return (log10(v) - log10(a->lo)) / (log10(a->hi) - log10(a->lo));
  }
  return (v - a->lo) / (a->hi - a->lo);
}

double plt_axis_label_width(cairo_t *cr, plt_font f, const plt_axis *a)
{
  double w = 0.0;
  for (int i = 0; i < a->nticks; i++)
    w = fmax(w, plt_text_width(cr, f, a->labels[i]));
  return w;
}

void plt_axis_fit(cairo_t *cr, plt_font f, plt_axis *a, double lo, double hi, int log,
                  double length_px, int horizontal)
{
  double h = plt_text_height(cr, f);
  int start = (int)(length_px / (horizontal ? 4.5 * f.size : 3.2 * f.size));
  if (start > 10)
    start = 10;
  if (start < 2)
    start = 2;
  for (int mt = start; mt >= 2; mt--) {
    plt_axis_build(a, lo, hi, log, mt);
    int ok = 1;
    for (int i = 1; i < a->nticks && ok; i++) {
      double gap = fabs(plt_axis_frac(a, a->ticks[i]) - plt_axis_frac(a, a->ticks[i - 1])) *
                   length_px;
      double need = horizontal ? 0.5 * (plt_text_width(cr, f, a->labels[i]) +
                                        plt_text_width(cr, f, a->labels[i - 1])) +
                                     0.9 * f.size
                               : 1.5 * h;
      if (gap < need)
        ok = 0;
    }
    if (ok)
      return;
  }
}

void plt_axis_exp_text(const plt_axis *a, char *buf, size_t n)
{
  if (a->exp10 < 0)
    snprintf(buf, n, "\xc3\x97" "10^{%s%d}", MINUS, -a->exp10);
  else
    snprintf(buf, n, "\xc3\x97" "10^{%d}", a->exp10);
}
