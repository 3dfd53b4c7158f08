/* run_picture.c (run_model.h, "particle pictures"): a bonded 12 x 6 square packing; one
 * particle pulled 0.2 m off breaks its bonds (1 Pa strength), another is deleted after a break.
 * The pictures must exist as PNG files for the three colourings; the displaced particle must be
 * drawn in the colour map's top colour (largest displacement) and a resting one in its bottom
 * colour, which checks that the displacement is taken against the reference by particle ID;
 * the broken bonds must be drawn in red over the gap between the separated particles.
 *   test_run_picture WORKDIR */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cairo.h>

#include "check.h"
#include "doline/plot.h"
#include "run_model.h"

static int is_png(const char *path)
{
  unsigned char b[8] = {0};
  FILE *f = fopen(path, "rb");
  if (!f)
    return 0;
  size_t n = fread(b, 1, 8, f);
  fclose(f);
  return n == 8 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G';
}

/* RGB of the pixel at world (x, y) of a picture written by run_picture_write (the same layout
 * as a plot_picture of the same window, size and decorations). */
static int pixel(const char *path, const plot_picture *layout, double x, double y, double rgb[3])
{
  double px = 0, py = 0;
  if (plot_picture_map(layout, x, y, &px, &py))
    return 1;
  cairo_surface_t *s = cairo_image_surface_create_from_png(path);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS)
    return 1;
  cairo_surface_flush(s);
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s), st = cairo_image_surface_get_stride(s);
  int ix = (int)floor(px), iy = (int)floor(py);
  int rc = 1;
  if (ix >= 0 && iy >= 0 && ix < w && iy < h) {
    const unsigned char *d = cairo_image_surface_get_data(s) + (size_t)iy * (size_t)st + 4 * (size_t)ix;
    uint32_t v;
    memcpy(&v, d, 4);
    rgb[0] = ((v >> 16) & 255) / 255.0;
    rgb[1] = ((v >> 8) & 255) / 255.0;
    rgb[2] = (v & 255) / 255.0;
    rc = 0;
  }
  cairo_surface_destroy(s);
  return rc;
}

static double dist(const double a[3], const double b[3])
{
  return fabs(a[0] - b[0]) + fabs(a[1] - b[1]) + fabs(a[2] - b[2]);
}

int main(int argc, char **argv)
{
  if (argc < 2)
    return 2;
  const char *work = argv[1];
  mkdir(work, 0777);
  dem_sim *sim = NULL;
  CHECK(dem_create(&sim) == DOLINE_OK);
  dem_material mat;
  dem_material_default(&mat);
  mat.pb_ten = mat.pb_coh = 1.0; /* Pa: any stretch breaks a bond */
  int mi = -1;
  CHECK(dem_material_add(sim, &mat, &mi) == DOLINE_OK);
  const int NX = 12, NY = 6;
  const double R = 0.5;
  int ids[12 * 6];
  for (int j = 0; j < NY; j++)
    for (int i = 0; i < NX; i++)
      CHECK(dem_particle_add(sim, R + 2 * R * i, R + 2 * R * j, R, mi, &ids[j * NX + i]) == DOLINE_OK);
  int nb = 0;
  CHECK(dem_bonds_install(sim, 1e-3, &nb) == DOLINE_OK);
  CHECK(nb == (NX - 1) * NY + NX * (NY - 1));

  static run_setup s; /* large: static storage */
  memset(&s, 0, sizeof s);
  s.nmat = 1;
  snprintf(s.mat[0].name, sizeof s.mat[0].name, "b1");
  s.mat[0].rmin = s.mat[0].rmax = R;
  s.ap.x0 = 0;
  s.ap.y0 = 0;
  s.ap.width = 2 * R * NX;
  s.ap.height = 2 * R * NY;
  s.picture_colour = "displacement";
  run_model m;
  memset(&m, 0, sizeof m);
  m.s = &s;
  m.sim = sim;

  run_picture_ref *ref = NULL;
  CHECK(run_picture_ref_create(&m, &ref) == DOLINE_OK);
  /* pull the top-row particle at i = 5 up (its bonds break), then put it 0.2 m above its place */
  int pulled = ids[(NY - 1) * NX + 5];
  dem_particle p;
  CHECK(dem_particle_get(sim, pulled, &p) == DOLINE_OK);
  /* bond forces grow with the relative motion of a step (incremental), so move it by velocity */
  CHECK(dem_particle_set_velocity(sim, pulled, 0.0, 50.0, 0.0) == DOLINE_OK);
  CHECK(dem_cycle(sim, 2) == DOLINE_OK);
  int breaks = dem_breaks_count(sim);
  printf("bonds %d, breaks after the pull %d\n", nb, breaks);
  CHECK(breaks >= 1);
  CHECK(dem_particle_set_position(sim, pulled, p.x, p.y + 0.2, 0.0) == DOLINE_OK); /* undo the step's motion */
  CHECK(dem_particle_set_velocity(sim, pulled, 0, 0, 0) == DOLINE_OK);

  char path[4096];
  snprintf(path, sizeof path, "%s/picture-displacement.png", work);
  CHECK(run_picture_write(&m, ref, path, "pulled") == DOLINE_OK);
  CHECK(is_png(path));
  /* the same layout as run_picture_write's, to find the pixels */
  double mx = 0.02 * s.ap.width, my = 0.02 * s.ap.height;
  double X0 = -mx, X1 = s.ap.width + mx, Y0 = -my, Y1 = s.ap.height + my;
  int wpx = 1600, hpx = (int)fmin(4000.0, fmax(400.0, wpx * (Y1 - Y0) / (X1 - X0) + 160.0));
  plot_picture *lay = plot_picture_create(wpx, hpx, X0, Y0, X1, Y1);
  CHECK(lay != NULL);
  double v[1] = {0};
  double zx = 1, zy = 1, zr = 0.1;
  plot_picture_set_title(lay, "pulled");
  plot_picture_add_disks_scalar(lay, &zx, &zy, &zr, 1, v, PLOT_CMAP_VIRIDIS, NAN, NAN,
                                "displacement since the reference (mm)");
  double top[3], bottom[3], hot[3], cold[3], gap[3] = {1, 1, 1};
  plot_colormap_rgb(PLOT_CMAP_VIRIDIS, 1.0, top);
  plot_colormap_rgb(PLOT_CMAP_VIRIDIS, 0.0, bottom);
  /* a point of the pulled disk away from its bond segments, and a resting disk's centre */
  CHECK(pixel(path, lay, p.x + 0.25, p.y + 0.2 + 0.25, hot) == 0);
  CHECK(pixel(path, lay, R + 2 * R * 1 + 0.2, R + 2 * R * 1 + 0.2, cold) == 0);
  printf("pulled disk rgb (%.2f %.2f %.2f) vs top (%.2f %.2f %.2f); resting (%.2f %.2f %.2f) vs bottom (%.2f %.2f %.2f)\n",
         hot[0], hot[1], hot[2], top[0], top[1], top[2], cold[0], cold[1], cold[2], bottom[0], bottom[1], bottom[2]);
  CHECK(dist(hot, top) < 0.1);
  CHECK(dist(cold, bottom) < 0.1);
  /* the broken vertical bond to the particle below crosses the 0.2 m gap at x = p.x: red */
  /* (the reddest pixel within +-0.1 m across and +-0.08 m along the line in the gap: it is
   * 2 px = 0.016 m wide, antialiased) */
  double best = -1;
  for (int k = -8; k <= 8; k++)
    for (int l = -4; l <= 4; l++) {
      double q[3];
      if (pixel(path, lay, p.x + k * 0.0125, p.y - R + 0.1 + l * 0.02, q) == 0 && q[0] - q[1] > best) {
        best = q[0] - q[1];
        memcpy(gap, q, sizeof q);
      }
    }
  printf("gap pixel rgb (%.2f %.2f %.2f)\n", gap[0], gap[1], gap[2]);
  CHECK(best > 0 && gap[0] > 0.7 && gap[1] < 0.4 && gap[2] < 0.4);
  plot_picture_destroy(lay);

  s.picture_colour = "shear";
  snprintf(path, sizeof path, "%s/picture-shear.png", work);
  CHECK(run_picture_write(&m, ref, path, NULL) == DOLINE_OK);
  CHECK(is_png(path));
  /* a particle deleted after the breaks: its breaks are drawn as crosses at the bond centres */
  CHECK(dem_particles_delete(sim, 1, &pulled) == DOLINE_OK);
  s.picture_colour = "material";
  snprintf(path, sizeof path, "%s/picture-material.png", work);
  CHECK(run_picture_write(&m, ref, path, "material") == DOLINE_OK);
  CHECK(is_png(path));
  /* no reference: displacement falls back to the material colouring */
  s.picture_colour = "displacement";
  snprintf(path, sizeof path, "%s/picture-noref.png", work);
  CHECK(run_picture_write(&m, NULL, path, NULL) == DOLINE_OK);
  CHECK(is_png(path));
  run_picture_ref_destroy(ref);
  dem_destroy(sim);
  return check_report("test_run_picture");
}
