/* Nice ticks, colour maps and the palette of libdoline-plot. */
#include <math.h>
#include <stdint.h>

#include "check.h"
#include "doline/plot.h"

static unsigned hex_of(const double c[3])
{
  unsigned r = (unsigned)lround(255 * c[0]), g = (unsigned)lround(255 * c[1]),
           b = (unsigned)lround(255 * c[2]);
  return (r << 16) | (g << 8) | b;
}

/* Largest channel difference (0..255). */
static int dist(unsigned a, unsigned b)
{
  int d = 0;
  for (int k = 0; k < 24; k += 8) {
    int x = (int)((a >> k) & 255) - (int)((b >> k) & 255);
    d = x < 0 ? (-x > d ? -x : d) : (x > d ? x : d);
  }
  return d;
}

static void test_ticks(void)
{
  double t[32], step;
  /* The brief's example: [-0.07, 0.23] with about 6 ticks -> steps of 0.05 from -0.05 to 0.2. */
  size_t n = plot_nice_ticks(-0.07, 0.23, 6, t, 32, &step);
  CHECK(n == 6);
  CHECK_NEAR(step, 0.05, 1e-15);
  CHECK_NEAR(t[0], -0.05, 1e-15);
  CHECK_NEAR(t[5], 0.20, 1e-15);
  CHECK(t[1] == 0.0); /* zero exactly, so its label is "0.00" and not "-0.00" */
  for (size_t i = 1; i < n; i++)
    CHECK_NEAR(t[i] - t[i - 1], 0.05, 1e-12);

  /* More ticks allowed -> the next finer 1-2-5 step. */
  n = plot_nice_ticks(-0.07, 0.23, 16, t, 32, &step);
  CHECK_NEAR(step, 0.02, 1e-15);
  CHECK(n == 15); /* -0.06 .. 0.22 */

  /* Order of the ends does not matter; ticks come ascending. */
  n = plot_nice_ticks(10.0, 0.0, 6, t, 32, &step);
  CHECK(n == 6);
  CHECK_NEAR(step, 2.0, 0);
  CHECK(t[0] == 0.0 && t[5] == 10.0);

  /* Every step is 1, 2 or 5 times a power of ten and the count never exceeds the request. */
  const double ranges[][2] = {{0, 1}, {-3.3e-4, 1.7e-4}, {1e5, 3.7e5}, {-200, 200}, {0.1, 0.1003},
                              {-1e-9, 1e-9}, {17, 18}, {-5, -4.2}};
  for (size_t k = 0; k < sizeof ranges / sizeof ranges[0]; k++)
    for (int mt = 2; mt <= 10; mt++) {
      n = plot_nice_ticks(ranges[k][0], ranges[k][1], mt, t, 32, &step);
      CHECK(n >= 1 && n <= (size_t)mt);
      double m = step / pow(10.0, floor(log10(step) + 1e-12));
      CHECK(fabs(m - 1) < 1e-9 || fabs(m - 2) < 1e-9 || fabs(m - 5) < 1e-9);
      CHECK(t[0] >= ranges[k][0] - 1e-12 * fabs(ranges[k][0]) - 1e-300);
      CHECK(t[n - 1] <= ranges[k][1] + 1e-12 * fabs(ranges[k][1]) + 1e-300);
      /* The step is the smallest that fits: the next smaller one would give too many. */
      double smaller = (fabs(m - 1) < 1e-9 ? 0.5 : fabs(m - 2) < 1e-9 ? 0.5 : 0.4) * step;
      double cnt = floor(ranges[k][1] / smaller + 1e-9) - ceil(ranges[k][0] / smaller - 1e-9) + 1;
      CHECK(cnt > mt);
    }

  /* Degenerate input: one tick for an empty range, none for non-finite ends, cap respected. */
  CHECK(plot_nice_ticks(3.0, 3.0, 6, t, 32, &step) == 1 && t[0] == 3.0);
  CHECK(plot_nice_ticks(NAN, 1.0, 6, t, 32, &step) == 0);
  CHECK(plot_nice_ticks(0.0, INFINITY, 6, t, 32, &step) == 0);
  CHECK(plot_nice_ticks(-1.7e308, 1.7e308, 6, t, 32, &step) == 0); /* span overflows */
  t[2] = 42.0;
  CHECK(plot_nice_ticks(0.0, 1.0, 6, t, 2, &step) == 6 && t[2] == 42.0);
  CHECK(plot_nice_ticks(0.0, 1.0, 6, NULL, 0, NULL) == 6);
}

static void test_colormaps(void)
{
  double c[3];
  /* Viridis: the published end colours and midpoint (#440154, #fde725, #21918c). */
  CHECK(plot_colormap_rgb(PLOT_CMAP_VIRIDIS, 0.0, c) == DOLINE_OK);
  CHECK(dist(hex_of(c), 0x440154) <= 1);
  plot_colormap_rgb(PLOT_CMAP_VIRIDIS, 1.0, c);
  CHECK(dist(hex_of(c), 0xfde725) <= 1);
  plot_colormap_rgb(PLOT_CMAP_VIRIDIS, 0.5, c);
  CHECK(dist(hex_of(c), 0x21918c) <= 1);
  /* Out-of-range t clamps to the ends. */
  plot_colormap_rgb(PLOT_CMAP_VIRIDIS, -3.0, c);
  CHECK(dist(hex_of(c), 0x440154) <= 1);
  plot_colormap_rgb(PLOT_CMAP_VIRIDIS, 7.0, c);
  CHECK(dist(hex_of(c), 0xfde725) <= 1);
  /* Viridis is sequential: luminance (Rec. 709 weights) rises strictly along the map. */
  double prev = -1;
  for (int i = 0; i <= 50; i++) {
    plot_colormap_rgb(PLOT_CMAP_VIRIDIS, i / 50.0, c);
    double Y = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    CHECK(Y > prev);
    prev = Y;
  }
  /* Diverging: blue end, red end, white exactly at the centre, symmetric lightness. */
  plot_colormap_rgb(PLOT_CMAP_DIVERGING, 0.0, c);
  CHECK(c[2] > c[0] + 0.3);
  CHECK(dist(hex_of(c), 0x2166ac) <= 1);
  plot_colormap_rgb(PLOT_CMAP_DIVERGING, 1.0, c);
  CHECK(c[0] > c[2] + 0.3);
  CHECK(dist(hex_of(c), 0xb2182b) <= 1);
  plot_colormap_rgb(PLOT_CMAP_DIVERGING, 0.5, c);
  CHECK(c[0] == 1.0 && c[1] == 1.0 && c[2] == 1.0);
  for (int i = 0; i <= 10; i++) {
    double a[3], b[3];
    plot_colormap_rgb(PLOT_CMAP_DIVERGING, 0.5 - 0.05 * i, a);
    plot_colormap_rgb(PLOT_CMAP_DIVERGING, 0.5 + 0.05 * i, b);
    double La = a[0] + a[1] + a[2], Lb = b[0] + b[1] + b[2];
    CHECK_NEAR(La, Lb, 0.35); /* RdBu is close to symmetric in lightness */
  }
  /* Grey: black to white, linear. */
  plot_colormap_rgb(PLOT_CMAP_GREY, 0.25, c);
  CHECK_NEAR(c[0], 0.25, 1e-12);
  CHECK_NEAR(c[2], 0.25, 1e-12);
  /* NaN is mid grey, unknown maps are an error. */
  CHECK(plot_colormap_rgb(PLOT_CMAP_VIRIDIS, NAN, c) == DOLINE_OK && c[0] == 0.5 && c[1] == 0.5);
  CHECK(plot_colormap_rgb((plot_colormap)99, 0.5, c) == DOLINE_EINVAL);
  CHECK(plot_colormap_rgb(PLOT_CMAP_VIRIDIS, 0.5, NULL) == DOLINE_EINVAL);
}

static void test_palette(void)
{
  /* Ten different colours, each flagged as set, wrapping around. */
  for (int i = 0; i < 10; i++) {
    CHECK(plot_palette_color(i) & PLOT_COLOR_SET);
    for (int j = 0; j < i; j++)
      CHECK(dist(plot_palette_color(i) & 0xFFFFFF, plot_palette_color(j) & 0xFFFFFF) > 40);
  }
  CHECK(plot_palette_color(10) == plot_palette_color(0));
  CHECK(PLOT_RGB(0x123456) == (PLOT_COLOR_SET | 0x123456u));
  CHECK(PLOT_BLACK != 0);
}

/* plot_quantile: order statistics of the finite values, linear between them. */
static void test_quantile(void)
{
  const double v[] = {5, NAN, 1, 4, INFINITY, 2, 3};
  CHECK(plot_quantile(v, 7, 0.0) == 1 && plot_quantile(v, 7, 1.0) == 5 && plot_quantile(v, 7, 0.5) == 3);
  CHECK(fabs(plot_quantile(v, 7, 0.9) - 4.6) < 1e-12); /* t = 0.9 x 4 = 3.6: 4 + 0.6 x (5 - 4) */
  CHECK(isnan(plot_quantile(v + 1, 1, 0.5)) && isnan(plot_quantile(v, 7, 1.5)) && isnan(plot_quantile(v, 0, 0.5)));
  /* one runaway value does not move the 99th percentile of 1000 values by much */
  double w[1000];
  for (int i = 0; i < 1000; i++)
    w[i] = 1e-3 * (i % 100);
  w[17] = 5.0;
  CHECK(plot_quantile(w, 1000, 0.99) < 0.1);
}

int main(void)
{
  test_ticks();
  test_colormaps();
  test_palette();
  test_quantile();
  return check_report("test_plot_ticks");
}
