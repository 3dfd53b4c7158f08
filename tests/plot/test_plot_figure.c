/* Line charts: data land where the axes say, NaN gaps, clipping of huge values, automatic
 * ranges, panel layout, and clean errors. Images are read back with cairo. */
#define _POSIX_C_SOURCE 200809L /* getpid, access */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "doline/plot.h"
#include "png_read.h"

#define RED 0xd62728u
#define BLUE 0x1f3fbfu
#define GREEN 0x10a010u
#define WHITE 0xffffffu

static char path_a[256], path_b[256];

/* Pixel of data point (x, y) for a linear panel with frame f and range rg. */
static void to_px(const double f[4], const double rg[4], double x, double y, double *px,
                  double *py)
{
  *px = f[0] + (x - rg[0]) / (rg[1] - rg[0]) * (f[2] - f[0]);
  *py = f[3] - (y - rg[2]) / (rg[3] - rg[2]) * (f[3] - f[1]);
}

static void test_known_points(void)
{
  plot_figure *fig = plot_figure_create(1, 1, 640, 480);
  CHECK(fig != NULL);
  if (!fig)
    return;
  /* A fixed font makes the tick step deterministic (2 on both axes), so (7, 7) lies between
   * grid lines and x = 6 on one. */
  CHECK(plot_figure_set_font_size(fig, 14) == DOLINE_OK);
  CHECK(plot_panel_set_labels(fig, 0, 0, "Known points", "x (m)", "y (m)") == DOLINE_OK);
  CHECK(plot_panel_set_xrange(fig, 0, 0, 0.0, 10.0) == DOLINE_OK);
  CHECK(plot_panel_set_yrange(fig, 0, 0, 0.0, 10.0) == DOLINE_OK);
  plot_panel_set_legend(fig, 0, 0, PLOT_LEGEND_NONE);
  /* A red square marker (12 px) at (2, 3). */
  double mx[1] = {2.0}, my[1] = {3.0};
  plot_style mk = {.line = PLOT_LINE_NONE, .marker = PLOT_MARKER_SQUARE, .marker_size = 12,
                   .color = PLOT_RGB(RED)};
  CHECK(plot_panel_add_series(fig, 0, 0, mx, my, 1, "peak", mk) == DOLINE_OK);
  /* A 4 px blue line at y = 5 with a NaN at x = 5: the pieces 0..4 and 6..10 only. */
  double lx[11], ly[11];
  for (int i = 0; i <= 10; i++) {
    lx[i] = i;
    ly[i] = i == 5 ? NAN : 5.0;
  }
  plot_style ln = {.line_width = 4, .color = PLOT_RGB(BLUE)};
  CHECK(plot_panel_add_series(fig, 0, 0, lx, ly, 11, "line", ln) == DOLINE_OK);
  /* A green vertical line x = 8 through points far outside the range (1e300): must be clipped
   * in double precision and still drawn, not overflow cairo's fixed-point coordinates. */
  double vx[3] = {8.0, 8.0, 8.0}, vy[3] = {-1e300, 1e300, INFINITY};
  plot_style gs = {.line_width = 4, .color = PLOT_RGB(GREEN)};
  CHECK(plot_panel_add_series(fig, 0, 0, vx, vy, 3, NULL, gs) == DOLINE_OK);
  /* Points with NaN or Inf in x are skipped without breaking anything else. */
  double bx[4] = {NAN, INFINITY, -INFINITY, NAN}, by[4] = {1, NAN, 2, 3};
  CHECK(plot_panel_add_series(fig, 0, 0, bx, by, 4, "bad", (plot_style){0}) == DOLINE_OK);

  double f[4], rg[4];
  CHECK(plot_panel_frame(fig, 0, 0, f, rg) == DOLINE_OK);
  CHECK(rg[0] == 0.0 && rg[1] == 10.0 && rg[2] == 0.0 && rg[3] == 10.0);
  /* The frame sits inside the image with room for labels on the left and below. */
  CHECK(f[0] > 40 && f[2] < 640 && f[1] > 10 && f[3] < 480 - 30);
  CHECK(f[2] - f[0] > 400 && f[3] - f[1] > 300);

  CHECK(plot_figure_write_png(fig, path_a) == DOLINE_OK);
  plot_figure_destroy(fig);

  png_image im;
  CHECK(png_open(&im, path_a) == 0);
  if (!im.s)
    return;
  CHECK(im.w == 640 && im.h == 480);
  double px, py;
  to_px(f, rg, 2.0, 3.0, &px, &py);
  CHECK(rgb_dist(png_pixel(&im, px, py), RED) <= 10);
  CHECK(rgb_dist(png_pixel(&im, px + 3, py - 3), RED) <= 10);   /* inside the 12 px square */
  CHECK(rgb_dist(png_pixel(&im, px + 12, py), RED) > 100);      /* well outside it */
  to_px(f, rg, 2.5, 5.0, &px, &py);
  CHECK(rgb_dist(png_pixel(&im, px, py), BLUE) <= 10);
  CHECK(rgb_dist(png_pixel(&im, px, py - 8), BLUE) > 100);      /* 4 px line, not 16 */
  to_px(f, rg, 5.0, 5.0, &px, &py);
  CHECK(rgb_dist(png_pixel(&im, px, py), WHITE) <= 10);         /* the NaN gap */
  to_px(f, rg, 8.0, 1.3, &px, &py);
  CHECK(rgb_dist(png_pixel(&im, px, py), GREEN) <= 10);
  to_px(f, rg, 8.0, 9.3, &px, &py);
  CHECK(rgb_dist(png_pixel(&im, px, py), GREEN) <= 10);
  /* Background between grid lines (ticks every 2) and in the right margin. */
  to_px(f, rg, 7.0, 7.0, &px, &py);
  CHECK(rgb_dist(png_pixel(&im, px, py), WHITE) <= 2);
  CHECK(rgb_dist(png_pixel(&im, f[2] + 4, 0.5 * (f[1] + f[3])), WHITE) <= 2);
  /* Light grid line at x = 6, dark frame on the left. */
  to_px(f, rg, 6.0, 7.0, &px, &py);
  uint32_t g = png_pixel(&im, floor(px) + 0.5, py);
  CHECK(rgb_dist(g, WHITE) > 8 && rgb_dist(g, WHITE) < 60);
  CHECK(rgb_dist(png_pixel(&im, f[0] - 1, 0.5 * (f[1] + f[3])), 0x000000) <= 30);
  /* Some dark text pixels (tick labels) below the frame. */
  int dark = 0;
  for (int j = (int)f[3] + 4; j < (int)f[3] + 30; j++)
    for (int i = (int)f[0]; i < (int)f[2]; i++)
      dark += rgb_dist(png_pixel(&im, i, j), 0x000000) < 120;
  CHECK(dark > 30);
  png_close(&im);
}

/* Runs of pixels of colour c along row y from x0 to x1: how many, how many short (<= 5 px)
 * and how many long (>= 9 px). */
static void runs(const png_image *im, double y, int x0, int x1, uint32_t c, int *n, int *nshort,
                 int *nlong)
{
  *n = *nshort = *nlong = 0;
  int len = 0;
  for (int i = x0; i <= x1; i++) {
    int on = i < x1 && rgb_dist(png_pixel(im, i, y), c) < 90;
    if (on) {
      len++;
    } else if (len > 0) {
      (*n)++;
      *nshort += len <= 5;
      *nlong += len >= 9;
      len = 0;
    }
  }
}

/* Line styles: solid is one run, dashed long runs, dotted short runs, dash-dot both. */
static void test_line_styles(void)
{
  plot_figure *fig = plot_figure_create(1, 1, 600, 400);
  if (!fig) {
    CHECK(0);
    return;
  }
  plot_panel_set_xrange(fig, 0, 0, 0, 1);
  plot_panel_set_yrange(fig, 0, 0, 0, 1);
  plot_panel_set_grid(fig, 0, 0, 0);
  plot_panel_set_legend(fig, 0, 0, PLOT_LEGEND_NONE);
  const plot_line ls[4] = {PLOT_LINE_SOLID, PLOT_LINE_DASHED, PLOT_LINE_DOTTED, PLOT_LINE_DASHDOT};
  for (int k = 0; k < 4; k++)
    CHECK(plot_panel_add_hline(fig, 0, 0, 0.2 + 0.2 * k, NULL,
                               (plot_style){.line = ls[k], .line_width = 3,
                                            .color = PLOT_RGB(RED)}) == DOLINE_OK);
  double f[4], rg[4];
  CHECK(plot_panel_frame(fig, 0, 0, f, rg) == DOLINE_OK);
  CHECK(plot_figure_write_png(fig, path_b) == DOLINE_OK);
  plot_figure_destroy(fig);
  png_image im;
  CHECK(png_open(&im, path_b) == 0);
  if (!im.s)
    return;
  int n[4], ns[4], nl[4];
  for (int k = 0; k < 4; k++) {
    double px, py;
    to_px(f, rg, 0.0, 0.2 + 0.2 * k, &px, &py);
    runs(&im, py, (int)f[0] + 2, (int)f[2] - 2, RED, &n[k], &ns[k], &nl[k]);
  }
  CHECK(n[0] == 1);
  CHECK(n[1] > 10 && nl[1] >= n[1] - 2);                  /* dashes 4w = 12 px (ends cut) */
  CHECK(n[2] > 30 && ns[2] >= n[2] - 2);                  /* dots of diameter w = 3 px */
  CHECK(n[3] > 10 && ns[3] >= n[3] / 2 - 2 && nl[3] >= n[3] / 2 - 2); /* dash, dot, dash */
  png_close(&im);
}

static void test_log_axis(void)
{
  plot_figure *fig = plot_figure_create(1, 1, 500, 400);
  if (!fig) {
    CHECK(0);
    return;
  }
  plot_panel_set_log(fig, 0, 0, 1, 0);
  plot_panel_set_xrange(fig, 0, 0, 1.0, 1000.0);
  plot_panel_set_yrange(fig, 0, 0, 0.0, 1.0);
  /* A point at x = 10 is one third along a log axis over [1, 1000]; x <= 0 is a gap. */
  double x[3] = {10.0, 0.0, -5.0}, y[3] = {0.5, 0.5, 0.5};
  plot_style mk = {.line = PLOT_LINE_NONE, .marker = PLOT_MARKER_CIRCLE, .marker_size = 12,
                   .color = PLOT_RGB(RED)};
  CHECK(plot_panel_add_series(fig, 0, 0, x, y, 3, NULL, mk) == DOLINE_OK);
  double f[4], rg[4];
  CHECK(plot_panel_frame(fig, 0, 0, f, rg) == DOLINE_OK);
  CHECK(rg[0] == 1.0 && rg[1] == 1000.0);
  CHECK(plot_figure_write_png(fig, path_b) == DOLINE_OK);
  plot_figure_destroy(fig);
  png_image im;
  CHECK(png_open(&im, path_b) == 0);
  if (!im.s)
    return;
  double px = f[0] + (f[2] - f[0]) / 3.0, py = 0.5 * (f[1] + f[3]);
  CHECK(rgb_dist(png_pixel(&im, px, py), RED) <= 10);
  /* Where x = 10 would be on a linear axis (0.9 % along) there is nothing red. */
  CHECK(rgb_dist(png_pixel(&im, f[0] + 0.009 * (f[2] - f[0]) + 8, py), RED) > 100);
  png_close(&im);
}

static void test_auto_range_and_layout(void)
{
  plot_figure *fig = plot_figure_create(2, 2, 900, 700);
  if (!fig) {
    CHECK(0);
    return;
  }
  CHECK(plot_figure_set_title(fig, "Layout") == DOLINE_OK);
  /* Lines span x exactly; y gets a 5 % margin on each side. */
  double x[5] = {0, 1, 2, 3, 4}, y[5] = {1, 3, 2, 1.5, 1};
  CHECK(plot_panel_add_series(fig, 0, 0, x, y, 5, "a", (plot_style){0}) == DOLINE_OK);
  /* All-NaN data: a default [0, 1] range, no crash. */
  double nx[3] = {NAN, NAN, NAN};
  CHECK(plot_panel_add_series(fig, 0, 1, nx, nx, 3, "nan", (plot_style){0}) == DOLINE_OK);
  /* A constant series still gets a non-empty range. */
  double cy[5] = {2, 2, 2, 2, 2};
  CHECK(plot_panel_add_series(fig, 1, 0, x, cy, 5, NULL, (plot_style){0}) == DOLINE_OK);
  /* Empty series and a zero-point series are fine too. */
  CHECK(plot_panel_add_series(fig, 1, 1, NULL, NULL, 0, "empty", (plot_style){0}) == DOLINE_OK);
  /* Fixed x: y range follows only the points inside it. */
  double wx[4] = {0, 1, 2, 100}, wy[4] = {0, 1, 2, 1000};
  CHECK(plot_panel_add_series(fig, 1, 1, wx, wy, 4, NULL, (plot_style){0}) == DOLINE_OK);
  CHECK(plot_panel_set_xrange(fig, 1, 1, 0.0, 2.0) == DOLINE_OK);

  double f[4][4], rg[4][4];
  for (int i = 0; i < 4; i++)
    CHECK(plot_panel_frame(fig, i / 2, i % 2, f[i], rg[i]) == DOLINE_OK);
  CHECK(rg[0][0] == 0.0 && rg[0][1] == 4.0);
  CHECK_NEAR(rg[0][2], 0.9, 1e-12);
  CHECK_NEAR(rg[0][3], 3.1, 1e-12);
  CHECK(rg[1][0] == 0.0 && rg[1][1] == 1.0 && rg[1][2] == 0.0 && rg[1][3] == 1.0);
  CHECK(rg[2][2] < 2.0 && rg[2][3] > 2.0);
  CHECK_NEAR(rg[3][2], -0.1, 1e-12);
  CHECK_NEAR(rg[3][3], 2.1, 1e-12);
  /* Frames: equal sizes, aligned in rows and columns, inside the image, not overlapping. */
  CHECK(f[0][0] == f[2][0] && f[1][0] == f[3][0] && f[0][1] == f[1][1] && f[2][1] == f[3][1]);
  CHECK(f[0][2] - f[0][0] == f[3][2] - f[3][0] && f[0][3] - f[0][1] == f[3][3] - f[3][1]);
  CHECK(f[0][2] < f[1][0] && f[0][3] < f[2][1]);
  CHECK(f[0][0] > 0 && f[0][1] > 0 && f[3][2] < 900 && f[3][3] < 700);
  CHECK(plot_figure_write_png(fig, path_a) == DOLINE_OK);
  plot_figure_destroy(fig);
}

static void test_errors(void)
{
  doline_error_clear();
  CHECK(plot_figure_create(0, 1, 100, 100) == NULL);
  CHECK(strlen(doline_errmsg()) > 0);
  CHECK(plot_figure_create(1, 1, 5, 100) == NULL);
  CHECK(plot_figure_create(1, 1, 100, 100000) == NULL);
  plot_figure *fig = plot_figure_create(1, 2, 300, 200);
  if (!fig) {
    CHECK(0);
    return;
  }
  double x[2] = {0, 1};
  CHECK(plot_panel_add_series(fig, 1, 0, x, x, 2, NULL, (plot_style){0}) == DOLINE_EINVAL);
  CHECK(plot_panel_add_series(fig, 0, 2, x, x, 2, NULL, (plot_style){0}) == DOLINE_EINVAL);
  CHECK(plot_panel_add_series(fig, 0, 0, NULL, x, 2, NULL, (plot_style){0}) == DOLINE_EINVAL);
  CHECK(plot_panel_add_series(fig, 0, 0, x, x, 2, NULL, (plot_style){.line = 42}) ==
        DOLINE_EINVAL);
  CHECK(plot_panel_set_xrange(fig, 0, 0, 1.0, 1.0) == DOLINE_EINVAL);
  CHECK(plot_panel_set_yrange(fig, 0, 0, 0.0, NAN) == DOLINE_EINVAL);
  CHECK(plot_panel_auto_range(fig, 0, 0, 'z') == DOLINE_EINVAL);
  CHECK(plot_panel_add_hline(fig, 0, 0, NAN, NULL, (plot_style){0}) == DOLINE_EINVAL);
  CHECK(plot_figure_set_font_size(fig, 1000) == DOLINE_ERANGE);
  /* A span that overflows, and text cairo would refuse (invalid UTF-8), are rejected early. */
  CHECK(plot_panel_set_xrange(fig, 0, 0, -1.7e308, 1.7e308) == DOLINE_EINVAL);
  CHECK(plot_panel_set_labels(fig, 0, 0, "bad \xff\xfe", NULL, NULL) == DOLINE_EINVAL);
  CHECK(plot_panel_add_series(fig, 0, 0, x, x, 2, "\xe2\x88", (plot_style){0}) == DOLINE_EINVAL);
  CHECK(plot_panel_set_labels(fig, 0, 0, "\xcf\x83_{yy} ok", NULL, NULL) == DOLINE_OK);
  CHECK(plot_panel_add_series(fig, 0, 0, x, x, 2, "ok", (plot_style){0}) == DOLINE_OK);
  /* An unwritable path is a clean DOLINE_EIO naming the file, and leaves no file behind. */
  const char *bad = "/nonexistent-doline-dir/sub/fig.png";
  doline_error_clear();
  CHECK(plot_figure_write_png(fig, bad) == DOLINE_EIO);
  CHECK(strstr(doline_errmsg(), bad) != NULL);
  CHECK(access(bad, F_OK) != 0);
  CHECK(plot_figure_write_png(fig, "") == DOLINE_EINVAL);
  CHECK(plot_figure_write_png(NULL, path_a) == DOLINE_EINVAL);
  CHECK(plot_panel_frame(NULL, 0, 0, NULL, NULL) == DOLINE_EINVAL);
  plot_figure_destroy(fig);
  plot_figure_destroy(NULL);
}

int main(void)
{
  snprintf(path_a, sizeof path_a, "test_plot_figure_%d_a.png", (int)getpid());
  snprintf(path_b, sizeof path_b, "test_plot_figure_%d_b.png", (int)getpid());
  test_known_points();
  test_line_styles();
  test_log_axis();
  test_auto_range_and_layout();
  test_errors();
  remove(path_a);
  remove(path_b);
  return check_report("test_plot_figure");
}
