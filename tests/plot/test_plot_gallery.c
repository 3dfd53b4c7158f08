/* Example figures of the kinds the project draws (paper Figs. 5, 6, 8/9 and 14) from synthetic
 * data, written to the working directory (build/tests/plot/gallery_*.png) for a look. Checks
 * that each one is written at its size and is not blank. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "doline/plot.h"
#include "png_read.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Written, of the right size, with a reasonable share of non-white pixels. */
static void check_png(const char *path, int w, int h)
{
  png_image im;
  CHECK(png_open(&im, path) == 0);
  if (!im.s)
    return;
  CHECK(im.w == w && im.h == h);
  double m = png_mean(&im, 0, 0, im.w, im.h);
  CHECK(m < 0.995 && m > 0.2);
  png_close(&im);
}

/* Paper Fig. 5: Ux, Uy, dUx, dUy against x for a shallow cavity; here a Kirsch-like and a
 * Mindlin-like shape and a scattered "DEM" series, in mm. */
static void fig5(void)
{
  enum { N = 401, M = 41 };
  static double x[N], u[4][2][N], xs[M], us[4][M];
  const double h = 35.0;
  for (int i = 0; i < N; i++) {
    x[i] = -200.0 + i;
    for (int m = 0; m < 2; m++) {
      double s = 1.0 + 0.2 * m, d = x[i] * x[i] + h * h;
      u[0][m][i] = -1.6 * s * x[i] * h / d;
      u[1][m][i] = -0.22 * s * h * h / d + 0.03 * m;
    }
    u[2][0][i] = u[2][1][i] = 0;
    u[3][0][i] = u[3][1][i] = 0;
  }
  for (int i = 0; i < N; i++)
    for (int k = 0; k < 2; k++)
      u[2 + k][1][i] = u[k][1][i] - u[k][0][i];
  for (int j = 0; j < M; j++) {
    int i = 10 * j;
    xs[j] = x[i];
    double noise = 0.004 * sin(7.0 * j);
    us[0][j] = 1.1 * u[0][0][i] + noise;
    us[1][j] = 1.1 * u[1][0][i] + 0.01 + noise;
    us[2][j] = us[0][j] - u[0][0][i];
    us[3][j] = us[1][j] - u[1][0][i];
  }
  plot_figure *f = plot_figure_create(2, 2, 1200, 900);
  CHECK(f != NULL);
  if (!f)
    return;
  plot_figure_set_title(f, "Cavity r = 5 m at h = 35 m, box 400 m \xc3\x97 400 m");
  const char *title[4] = {"(a) Horizontal displacement", "(b) Vertical displacement",
                          "(c) Horizontal difference", "(d) Vertical difference"};
  const char *ylab[4] = {"U_x (mm)", "U_y (mm)", "\xce\x94U_x (mm)", "\xce\x94U_y (mm)"};
  plot_style kir = {.color = PLOT_BLACK}, mdl = {.line = PLOT_LINE_DASHED};
  plot_style dem = {.line = PLOT_LINE_NONE, .marker = PLOT_MARKER_CIRCLE, .marker_size = 6,
                    .color = PLOT_RGB(0xd62728)};
  for (int p = 0; p < 4; p++) {
    int r = p / 2, c = p % 2;
    CHECK(plot_panel_set_labels(f, r, c, title[p], "x (m)", ylab[p]) == DOLINE_OK);
    plot_panel_set_zero_line(f, r, c, 1);
    plot_panel_set_xrange(f, r, c, -200, 200);
    plot_panel_add_series(f, r, c, x, u[p][0], N, "Kirsch", kir);
    plot_panel_add_series(f, r, c, x, u[p][1], N, "Mindlin (d/h = 4)", mdl);
    plot_panel_add_series(f, r, c, xs, us[p], M, "DEM, R = 0.32 m", dem);
  }
  CHECK(plot_figure_write_png(f, "gallery_fig5.png") == DOLINE_OK);
  plot_figure_destroy(f);
  check_png("gallery_fig5.png", 1200, 900);
}

/* Paper Fig. 6: differential stress against vertical strain at three confining pressures, for
 * three materials, with the strain cut-off of panel (a) as a reference line. */
static void fig6(void)
{
  enum { N = 300 };
  static double e[N], s[3][3][N];
  const double peak[3] = {0.6, 2.5, 8.0}; /* MPa at 0.1 MPa confinement */
  const double conf[3] = {0.1, 1.5, 4.0};
  for (int i = 0; i < N; i++) {
    e[i] = -0.05 * i / (N - 1.0);
    for (int m = 0; m < 3; m++)
      for (int c = 0; c < 3; c++) {
        double q = peak[m] * (1.0 + 0.9 * conf[c]), e0 = 0.004 + 0.002 * c + 0.003 * m;
        double t = -e[i] / e0;
        s[m][c][i] = -q * t * exp(1.0 - t) * (1.0 - 0.02 * sin(40.0 * e[i] * (c + 1)));
      }
  }
  plot_figure *f = plot_figure_create(1, 3, 1500, 480);
  if (!f) {
    CHECK(0);
    return;
  }
  const char *title[3] = {"(a) Lacustrine mud", "(b) Alluvium", "(c) Holocene salt"};
  const char *lab[3] = {"\xcf\x83_3 = \xe2\x88\x92" "0.1 MPa", "\xcf\x83_3 = \xe2\x88\x92" "1.5 MPa",
                        "\xcf\x83_3 = \xe2\x88\x92" "4.0 MPa"};
  for (int m = 0; m < 3; m++) {
    plot_panel_set_labels(f, 0, m, title[m], "E_{yy} (\xe2\x88\x92)", "\xcf\x83_1 \xe2\x88\x92 \xcf\x83_3 (MPa)");
    for (int c = 0; c < 3; c++)
      plot_panel_add_series(f, 0, m, e, s[m][c], N, lab[c], (plot_style){.line = (plot_line)c});
  }
  plot_panel_add_vline(f, 0, 0, -0.02, "cut-off", (plot_style){.line = PLOT_LINE_DASHED,
                       .color = PLOT_BLACK, .line_width = 1.2});
  CHECK(plot_figure_write_png(f, "gallery_fig6.png") == DOLINE_OK);
  plot_figure_destroy(f);
  check_png("gallery_fig6.png", 1500, 480);
}

/* Paper Fig. 14a: surface profiles of five assemblies at three stages, normalised. */
static void fig14(void)
{
  enum { N = 161 };
  static double x[N], y[N];
  plot_figure *f = plot_figure_create(1, 3, 1500, 450);
  if (!f) {
    CHECK(0);
    return;
  }
  const char *stage[3] = {"Early", "Middle", "Late"};
  for (int st = 0; st < 3; st++) {
    plot_panel_set_labels(f, 0, st, stage[st], "x (m)", "surface elevation (m)");
    plot_panel_set_yrange(f, 0, st, -16, 2);
    for (int a = 0; a < 5; a++) {
      double depth = (2.0 + 5.0 * st) * (1.0 + 0.08 * (a - 2)), w = 8.0 + 4.0 * st + a;
      for (int i = 0; i < N; i++) {
        x[i] = -40.0 + 0.5 * i;
        y[i] = -depth * exp(-pow(fabs(x[i]) / w, 4.0)) + 0.2 * sin(0.7 * x[i] + a);
      }
      char lab[32];
      snprintf(lab, sizeof lab, "assembly %d", a + 1);
      plot_panel_add_series(f, 0, st, x, y, N, lab, (plot_style){.line_width = 1.6});
    }
  }
  CHECK(plot_figure_write_png(f, "gallery_fig14.png") == DOLINE_OK);
  plot_figure_destroy(f);
  check_png("gallery_fig14.png", 1500, 450);
}

/* Paper Figs. 8/9: a collapsing cover of marker layers with broken bonds and the surface
 * profile, and the same disks coloured by a shear-stress-like field. */
static void fig8(void)
{
  const double W = 120.0, H = 60.0, R = 0.3;
  int nx = (int)(W / (2 * R)), ny = (int)(H / (1.732 * R));
  size_t n = (size_t)nx * ny, k = 0;
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *r = malloc(n * sizeof *r);
  double *tau = malloc(n * sizeof *tau), *seg = malloc(4 * 2000 * sizeof *seg);
  int *cat = malloc(n * sizeof *cat);
  if (!x || !y || !r || !tau || !cat || !seg) {
    CHECK(0);
    goto out;
  }
  unsigned seed = 12345;
  size_t nseg = 0;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      seed = seed * 1103515245u + 12345u;
      double jit = ((seed >> 8) % 1000) / 1000.0;
      double px = -W / 2 + (i + 0.5 + 0.5 * (j % 2)) * 2 * R, py = (j + 0.5) * 1.732 * R;
      /* A cavity at 35 m depth of 8 m radius, and a trough above it. */
      double cx = px, cy = py - (H - 35.0), d = hypot(cx, cy);
      if (d < 8.0)
        continue;
      double sag = 3.0 * exp(-pow(px / 14.0, 2)) * (py / H);
      x[k] = px;
      y[k] = py - sag;
      r[k] = R * (0.85 + 0.25 * jit);
      cat[k] = ((int)((H - py) / 6.0)) % 2;
      tau[k] = 0.2 + 1.5 * exp(-pow((d - 8.0) / 6.0, 2)) * (0.7 + 0.3 * jit) + 0.004 * (H - py);
      if (d < 14.0 && fabs(cx) < 12.0 && nseg < 2000 && jit < 0.2) {
        double a = atan2(cy, cx) + M_PI / 2;
        seg[4 * nseg] = x[k];
        seg[4 * nseg + 1] = y[k];
        seg[4 * nseg + 2] = x[k] + 2 * R * cos(a);
        seg[4 * nseg + 3] = y[k] + 2 * R * sin(a);
        nseg++;
      }
      k++;
    }
  double sx[241], sy[241];
  for (int i = 0; i < 241; i++) {
    sx[i] = -W / 2 + 0.5 * i;
    sy[i] = H + 0.3 - 3.0 * exp(-pow(sx[i] / 14.0, 2));
  }
  unsigned pal[2] = {0xd9b26f, 0x8c6a3a};
  const char *names[2] = {"marker layer A", "marker layer B"};
  plot_picture *p = plot_picture_create(1400, 760, -W / 2, 0, W / 2, H + 2);
  if (!p) {
    CHECK(0);
    goto out;
  }
  plot_picture_set_title(p, "Alluvium, stage 3: marker layers and broken bonds");
  CHECK(plot_picture_add_disks_category(p, x, y, r, k, cat, pal, 2, names, 2) == DOLINE_OK);
  CHECK(plot_picture_add_segments(p, seg, nseg, 0xc00000, 1.6) == DOLINE_OK);
  CHECK(plot_picture_add_polyline(p, sx, sy, 241, (plot_style){.line_width = 2, .line = PLOT_LINE_DASHED}) == DOLINE_OK);
  CHECK(plot_picture_write_png(p, "gallery_fig8.png") == DOLINE_OK);
  plot_picture_destroy(p);
  check_png("gallery_fig8.png", 1400, 760);

  p = plot_picture_create(1400, 760, -W / 2, 0, W / 2, H + 2);
  if (!p) {
    CHECK(0);
    goto out;
  }
  plot_picture_set_title(p, "Alluvium, stage 3: maximum shear stress");
  CHECK(plot_picture_add_disks_scalar(p, x, y, r, k, tau, PLOT_CMAP_VIRIDIS, 0, 0,
                                      "\xcf\x84_{max} (MPa)") == DOLINE_OK);
  CHECK(plot_picture_write_png(p, "gallery_fig9.png") == DOLINE_OK);
  plot_picture_destroy(p);
  check_png("gallery_fig9.png", 1400, 760);
out:
  free(x);
  free(y);
  free(r);
  free(tau);
  free(cat);
  free(seg);
}

int main(void)
{
  fig5();
  fig6();
  fig14();
  fig8();
  return check_report("test_plot_gallery");
}
