/* Particle pictures: disks land where plot_picture_map says with equal aspect and y up, have
 * the right size and colour, tiny disks keep their area, overlays are clipped, errors are clean. */
#define _POSIX_C_SOURCE 200809L /* getpid, access */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "doline/plot.h"
#include "png_read.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define WHITE 0xffffffu
static char path[256];

static void map(const plot_picture *p, double x, double y, double *px, double *py)
{
  CHECK(plot_picture_map(p, x, y, px, py) == DOLINE_OK);
}

static void test_red_disk(void)
{
  plot_picture *p = plot_picture_create(400, 300, 0.0, 0.0, 10.0, 5.0);
  if (!p) {
    CHECK(0);
    return;
  }
  CHECK(plot_picture_set_title(p, "One red disk") == DOLINE_OK);
  double x[2] = {3.0, 8.0}, y[2] = {2.0, 4.0}, r[2] = {0.5, 0.3};
  int cat[2] = {0, 1};
  unsigned pal[2] = {0xff0000, 0x0000ff};
  CHECK(plot_picture_add_disks_category(p, x, y, r, 2, cat, pal, 2, NULL, 0) == DOLINE_OK);
  /* Mapping: equal aspect, y up, the window inside the image. */
  double ox, oy, ax, ay, bx, by;
  map(p, 0, 0, &ox, &oy);
  map(p, 1, 0, &ax, &ay);
  map(p, 0, 1, &bx, &by);
  double s = ax - ox;
  CHECK(s > 20);
  CHECK_NEAR(oy - by, s, 1e-9);
  CHECK_NEAR(ay, oy, 1e-12);
  CHECK_NEAR(bx, ox, 1e-12);
  double ex, ey;
  map(p, 10, 5, &ex, &ey);
  CHECK(ox >= 0 && ey >= 0 && ex <= 400 && oy <= 300);
  CHECK(plot_picture_write_png(p, path) == DOLINE_OK);
  double cx, cy, dx, dy;
  map(p, 3, 2, &cx, &cy);
  map(p, 8, 4, &dx, &dy);
  plot_picture_destroy(p);

  png_image im;
  CHECK(png_open(&im, path) == 0);
  if (!im.s)
    return;
  CHECK(im.w == 400 && im.h == 300);
  double rp = 0.5 * s; /* disk radius in px */
  CHECK(rgb_dist(png_pixel(&im, cx, cy), 0xff0000) <= 2);
  for (int k = 0; k < 4; k++) {
    double ux = k == 0 ? 1 : k == 1 ? -1 : 0, uy = k == 2 ? 1 : k == 3 ? -1 : 0;
    CHECK(rgb_dist(png_pixel(&im, cx + 0.75 * rp * ux, cy + 0.75 * rp * uy), 0xff0000) <= 2);
    CHECK(rgb_dist(png_pixel(&im, cx + 1.3 * rp * ux, cy + 1.3 * rp * uy), WHITE) <= 2);
  }
  CHECK(rgb_dist(png_pixel(&im, dx, dy), 0x0000ff) <= 2);
  /* A disk drawn y-down would be at the mirrored height: there is only background. */
  double my = oy - (5.0 - 2.0) * s;
  CHECK(rgb_dist(png_pixel(&im, cx, my), WHITE) <= 2);
  CHECK(plot_picture_map(NULL, 0, 0, &cx, &cy) == DOLINE_EINVAL);
  png_close(&im);
}

/* Small disks: one of ~3 px radius (own rasteriser) and one of ~0.6 px (area-equivalent
 * square): the first is solid red in the middle and ends within a pixel of its radius, the
 * second deposits exactly its area pi r^2 of red into the pixels around it. */
static void test_small_disks(void)
{
  plot_picture *p = plot_picture_create(220, 220, 0.0, 0.0, 100.0, 100.0);
  if (!p) {
    CHECK(0);
    return;
  }
  plot_picture_set_axes(p, 0, NULL, NULL);
  double ox, oy, ax, ay;
  map(p, 0, 0, &ox, &oy);
  map(p, 1, 0, &ax, &ay);
  double s = ax - ox; /* px per metre, about 2 */
  double x[2] = {30.0, 70.3}, y[2] = {50.0, 50.2}, r[2] = {3.0 / s, 0.6 / s};
  int cat[2] = {0, 0};
  unsigned red = 0xff0000;
  CHECK(plot_picture_add_disks_category(p, x, y, r, 2, cat, &red, 1, NULL, 0) == DOLINE_OK);
  CHECK(plot_picture_write_png(p, path) == DOLINE_OK);
  double c0x, c0y, c1x, c1y;
  map(p, x[0], y[0], &c0x, &c0y);
  map(p, x[1], y[1], &c1x, &c1y);
  plot_picture_destroy(p);
  png_image im;
  CHECK(png_open(&im, path) == 0);
  if (!im.s)
    return;
  CHECK(rgb_dist(png_pixel(&im, c0x, c0y), 0xff0000) <= 2);
  CHECK(rgb_dist(png_pixel(&im, c0x + 1.8, c0y), 0xff0000) <= 2);
  CHECK(rgb_dist(png_pixel(&im, c0x + 4.6, c0y), WHITE) <= 2);
  CHECK(rgb_dist(png_pixel(&im, c0x, c0y - 4.6), WHITE) <= 2);
  /* Red deposited = missing green, summed over a 5 x 5 neighbourhood, in px^2. */
  double red_area = 0, big_area = 0;
  for (int j = -2; j <= 2; j++)
    for (int i = -2; i <= 2; i++)
      red_area += 1.0 - ((png_pixel(&im, c1x + i, c1y + j) >> 8) & 255) / 255.0;
  for (int j = -5; j <= 5; j++)
    for (int i = -5; i <= 5; i++)
      big_area += 1.0 - ((png_pixel(&im, c0x + i, c0y + j) >> 8) & 255) / 255.0;
  CHECK_NEAR(red_area, M_PI * 0.36, 0.03);  /* 8-bit rounding of up to 4 pixels */
  CHECK_NEAR(big_area, M_PI * 9.0, 0.3);     /* the edge ramp keeps the area to ~1 % */
  png_close(&im);
}

static void test_scalar_colours(void)
{
  plot_picture *p = plot_picture_create(500, 240, 0.0, 0.0, 4.0, 1.0);
  if (!p) {
    CHECK(0);
    return;
  }
  CHECK(plot_picture_set_axes(p, 0, NULL, NULL) == DOLINE_OK);
  double x[4] = {0.5, 2.0, 3.5, 1.25}, y[4] = {0.5, 0.5, 0.5, 0.5}, r[4] = {0.4, 0.4, 0.4, 0.2};
  double v[4] = {0.0, 0.5, 1.0, NAN};
  CHECK(plot_picture_add_disks_scalar(p, x, y, r, 4, v, PLOT_CMAP_VIRIDIS, 0.0, 1.0, "v (-)") ==
        DOLINE_OK);
  CHECK(plot_picture_write_png(p, path) == DOLINE_OK);
  double px[4], py[4], right, dummy;
  for (int i = 0; i < 4; i++)
    map(p, x[i], y[i], &px[i], &py[i]);
  map(p, 4.0, 0.0, &right, &dummy);
  plot_picture_destroy(p);
  png_image im;
  CHECK(png_open(&im, path) == 0);
  if (!im.s)
    return;
  /* Ends and midpoint of viridis (quantised to 256 levels: within a few units). */
  CHECK(rgb_dist(png_pixel(&im, px[0], py[0]), 0x440154) <= 4);
  CHECK(rgb_dist(png_pixel(&im, px[1], py[1]), 0x21918c) <= 4);
  CHECK(rgb_dist(png_pixel(&im, px[2], py[2]), 0xfde725) <= 4);
  CHECK(rgb_dist(png_pixel(&im, px[3], py[3]), 0xb0b0b0) <= 2); /* NaN is grey */
  /* The colour bar right of the map shows both ends of the map. */
  int top = 0, bottom = 0;
  for (int j = 0; j < im.h; j++)
    for (int i = (int)right + 2; i < im.w; i++) {
      uint32_t c = png_pixel(&im, i, j);
      top += rgb_dist(c, 0xfde725) <= 6;
      bottom += rgb_dist(c, 0x440154) <= 6;
    }
  CHECK(top > 10 && bottom > 10);
  png_close(&im);

  /* Diverging with automatic range: symmetric about zero, so 0 is white even though the data
   * span [-3, 1]. */
  p = plot_picture_create(500, 240, 0.0, 0.0, 4.0, 1.0);
  if (!p) {
    CHECK(0);
    return;
  }
  double w[3] = {-3.0, 0.0, 1.0};
  CHECK(plot_picture_add_disks_scalar(p, x, y, r, 3, w, PLOT_CMAP_DIVERGING, 0, 0, NULL) ==
        DOLINE_OK);
  CHECK(plot_picture_write_png(p, path) == DOLINE_OK);
  for (int i = 0; i < 3; i++)
    map(p, x[i], y[i], &px[i], &py[i]);
  plot_picture_destroy(p);
  CHECK(png_open(&im, path) == 0);
  if (!im.s)
    return;
  CHECK(rgb_dist(png_pixel(&im, px[0], py[0]), 0x2166ac) <= 4);
  CHECK(rgb_dist(png_pixel(&im, px[1], py[1]), WHITE) <= 4);
  uint32_t c = png_pixel(&im, px[2], py[2]);
  CHECK(((c >> 16) & 255) > (c & 255) + 40); /* +1 of 3 is light red */
  png_close(&im);
}

/* Black disks on a square lattice of spacing a with radius rd cover pi rd^2 / a^2 of the area;
 * the mean brightness of the image inside must be 1 minus that, whether the disks are drawn
 * as arcs or, below 0.7 px, as area-weighted pixels. */
static double lattice_brightness(double a, double rd, double *rpx, size_t *ndisks)
{
  const double L = 100.0;
  int m = (int)floor(L / a + 1e-9);
  size_t n = (size_t)m * m;
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *r = malloc(n * sizeof *r);
  int *cat = calloc(n, sizeof *cat);
  double mean = NAN;
  plot_picture *p = plot_picture_create(600, 600, 0.0, 0.0, L, L);
  if (!x || !y || !r || !cat || !p) {
    CHECK(0);
    goto out;
  }
  for (int j = 0; j < m; j++)
    for (int i = 0; i < m; i++) {
      size_t k = (size_t)j * m + i;
      x[k] = (i + 0.5) * a;
      y[k] = (j + 0.5) * a;
      r[k] = rd;
    }
  unsigned black = 0x000000;
  plot_picture_set_axes(p, 0, NULL, NULL);
  CHECK(plot_picture_add_disks_category(p, x, y, r, n, cat, &black, 1, NULL, 0) == DOLINE_OK);
  CHECK(plot_picture_write_png(p, path) == DOLINE_OK);
  double x0, y0, x1, y1;
  map(p, 10.0, 90.0, &x0, &y0);
  map(p, 90.0, 10.0, &x1, &y1);
  *rpx = rd * (x1 - x0) / 80.0;
  *ndisks = n;
  png_image im;
  CHECK(png_open(&im, path) == 0);
  if (im.s) {
    mean = png_mean(&im, (int)x0, (int)y0, (int)x1, (int)y1);
    png_close(&im);
  }
out:
  plot_picture_destroy(p);
  free(x);
  free(y);
  free(r);
  free(cat);
  return mean;
}

static void test_area(void)
{
  double rpx;
  size_t n;
  /* 632^2 = 399 424 tiny disks (0.37 px): the splat path, and the size of a full-DEM run. */
  double a = 100.0 / 632, rd = a * sqrt(0.5 / M_PI);
  double b = lattice_brightness(a, rd, &rpx, &n);
  CHECK(rpx < 0.7);
  CHECK(n > 390000);
  CHECK_NEAR(b, 0.5, 0.02); /* 0.02: the box edges cut lattice cells, and 8-bit rounding */
  /* Disks of 2.3 px: the library's own antialiased rasteriser with additive coverage. */
  a = 1.0;
  rd = a * sqrt(0.5 / M_PI);
  b = lattice_brightness(a, rd, &rpx, &n);
  CHECK(rpx > 1.5 && rpx < 3.0);
  CHECK_NEAR(b, 0.5, 0.02);
  /* Disks of 8 px: cairo arcs, one fill per colour. */
  a = 3.5;
  rd = a * sqrt(0.5 / M_PI);
  b = lattice_brightness(a, rd, &rpx, &n);
  CHECK(rpx > 7.0);
  CHECK_NEAR(b, 0.5, 0.02);
}

static void test_overlays(void)
{
  plot_picture *p = plot_picture_create(400, 400, 0.0, 0.0, 10.0, 10.0);
  if (!p) {
    CHECK(0);
    return;
  }
  /* A broken-bond segment on the diagonal, one with NaN, and one far outside on both ends
   * (clipped in double precision, so it still shows across the window). */
  double seg[12] = {1, 1, 9, 9, NAN, 0, 5, 5, -1e300, 2, 1e300, 2};
  CHECK(plot_picture_add_segments(p, seg, 3, 0x000000, 4.0) == DOLINE_OK);
  /* A red profile broken at a NaN. */
  double lx[5] = {1, 2, NAN, 4, 5}, ly[5] = {8, 8, 8, 8, 8};
  CHECK(plot_picture_add_polyline(p, lx, ly, 5,
                                  (plot_style){.line_width = 4, .color = PLOT_RGB(0xff0000)}) ==
        DOLINE_OK);
  CHECK(plot_picture_write_png(p, path) == DOLINE_OK);
  double q[6][2];
  const double pts[6][2] = {{5, 5}, {5, 7}, {3, 2}, {1.5, 8}, {3, 8}, {4.5, 8}};
  for (int i = 0; i < 6; i++)
    map(p, pts[i][0], pts[i][1], &q[i][0], &q[i][1]);
  plot_picture_destroy(p);
  png_image im;
  CHECK(png_open(&im, path) == 0);
  if (!im.s)
    return;
  CHECK(rgb_dist(png_pixel(&im, q[0][0], q[0][1]), 0x000000) <= 10);
  CHECK(rgb_dist(png_pixel(&im, q[1][0], q[1][1]), WHITE) <= 2);
  CHECK(rgb_dist(png_pixel(&im, q[2][0], q[2][1]), 0x000000) <= 10);
  CHECK(rgb_dist(png_pixel(&im, q[3][0], q[3][1]), 0xff0000) <= 10);
  CHECK(rgb_dist(png_pixel(&im, q[4][0], q[4][1]), WHITE) <= 2); /* the NaN gap */
  CHECK(rgb_dist(png_pixel(&im, q[5][0], q[5][1]), 0xff0000) <= 10);
  png_close(&im);
}

static void test_errors(void)
{
  CHECK(plot_picture_create(400, 300, 0, 0, 0, 1) == NULL);
  CHECK(plot_picture_create(400, 300, 0, 0, 1, NAN) == NULL);
  CHECK(plot_picture_create(4, 300, 0, 0, 1, 1) == NULL);
  plot_picture *p = plot_picture_create(200, 200, 0, 0, 1, 1);
  if (!p) {
    CHECK(0);
    return;
  }
  double x[1] = {0.5}, r[1] = {0.1};
  int c[1] = {0};
  CHECK(plot_picture_add_disks_scalar(p, x, x, r, 1, NULL, PLOT_CMAP_VIRIDIS, 0, 1, NULL) ==
        DOLINE_EINVAL);
  CHECK(plot_picture_add_disks_scalar(p, x, x, NULL, 1, x, PLOT_CMAP_VIRIDIS, 0, 1, NULL) ==
        DOLINE_EINVAL);
  CHECK(plot_picture_add_disks_scalar(p, x, x, r, 1, x, (plot_colormap)7, 0, 1, NULL) ==
        DOLINE_EINVAL);
  unsigned pal[1] = {0};
  CHECK(plot_picture_add_disks_category(p, x, x, r, 1, c, pal, 0, NULL, 0) == DOLINE_EINVAL);
  CHECK(plot_picture_add_segments(p, NULL, 2, 0, 1) == DOLINE_EINVAL);
  CHECK(plot_picture_add_polyline(p, x, NULL, 1, (plot_style){0}) == DOLINE_EINVAL);
  /* Bad disks (negative, NaN radius, NaN centre) are skipped, not fatal. */
  double bx[3] = {0.5, NAN, 0.2}, br[3] = {-1, NAN, INFINITY};
  int bc[3] = {0, 1, -1};
  const char *names[2] = {"mud", NULL};
  CHECK(plot_picture_add_disks_category(p, bx, bx, br, 3, bc, NULL, 0, names, 2) == DOLINE_OK);
  const char *bad = "/nonexistent-doline-dir/pic.png";
  doline_error_clear();
  CHECK(plot_picture_write_png(p, bad) == DOLINE_EIO);
  CHECK(strstr(doline_errmsg(), bad) != NULL);
  CHECK(access(bad, F_OK) != 0);
  CHECK(plot_picture_write_png(p, path) == DOLINE_OK);
  plot_picture_destroy(p);
  plot_picture_destroy(NULL);
}

int main(void)
{
  snprintf(path, sizeof path, "test_plot_picture_%d.png", (int)getpid());
  test_red_disk();
  test_small_disks();
  test_scalar_colours();
  test_area();
  test_overlays();
  test_errors();
  remove(path);
  return check_report("test_plot_picture");
}
