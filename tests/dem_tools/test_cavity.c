/* Cavity geometry (dem_cavity_measure) of a known deleted half-ellipse in a hexagonal packing of
 * touching disks, the opening of a cavity to the surface, an intact packing (no cavity), and
 * the collapse-onset and destabilised-zone helpers on synthetic motions (doline/dem_sinkhole.h).
 * Pure geometry: no cycling. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_assembly.h"
#include "doline/dem_sinkhole.h"

#define R 0.3 /* disk radius, m */

/* Hexagonal packing of touching disks in [-w/2, w/2] x [-h, 0]; the top row's tops at ~0. */
static dem_sim *hexpack(double w, double h, double *ytop)
{
  dem_sim *s;
  dem_material m;
  dem_material_default(&m);
  if (dem_create(&s) || dem_material_add(s, &m, NULL))
    return NULL;
  double dy = R * sqrt(3.0);
  int ny = (int)(h / dy), nx = (int)(w / (2 * R));
  *ytop = -INFINITY;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      double x = -w / 2 + R + 2 * R * i + (j % 2 ? R : 0.0), y = -h + R + dy * j;
      if (x > w / 2 - R)
        continue;
      if (dem_particle_add(s, x, y, R, 0, NULL))
        return NULL;
      if (y + R > *ytop)
        *ytop = y + R;
    }
  return s;
}

static dem_cavity_params window(double yf)
{
  dem_cavity_params p = {0};
  p.x0 = -15, p.x1 = 15, p.y0 = yf - 5, p.y1 = 1;
  p.cell = 0.25 * R * 0.8; /* 0.06 m */
  p.probe = 0.5 * R * 0.8; /* half the smallest radius of a Table B1 range scaled to R */
  p.seed_x = 0, p.seed_y = yf + 0.5;
  p.seed_radius = 2.0;
  return p;
}

int main(void)
{
  double ytop;
  dem_sim *s = hexpack(40, 30, &ytop);
  CHECK(s != NULL);
  if (!s)
    return check_report("test_cavity");

  /* intact packing: the largest pore of touching disks (inscribed radius 0.155 R) takes no
   * probe of 0.12 m, so there is no cavity */
  double yf = ytop - 20.0;
  dem_cavity_params p = window(yf);
  dem_cavity c;
  CHECK(dem_cavity_measure(s, &p, &c) == DOLINE_OK);
  CHECK(c.found == 0);
  CHECK(c.cells == 0);

  /* a half-ellipse of 30 m^2 particle area removed (e = 2.64 m, dome up) */
  dem_subrosion_result sr;
  CHECK(dem_subrosion_step(s, 0.0, yf, 2.64, 1, 30.0, &sr) == DOLINE_OK);
  double a = sr.a, b = sr.b;
  printf("removed %d particles, %.2f m^2: a = %.3f m, b = %.3f m\n", sr.removed, sr.area, a, b);
  CHECK(dem_cavity_measure(s, &p, &c) == DOLINE_OK);
  printf("cavity: found %d open %d area %.2f m^2 width %.3f height %.3f [%.3f, %.3f] x [%.3f, %.3f] roof %.3f\n",
         c.found, c.open, c.area, c.width, c.height, c.x_left, c.x_right, c.y_bottom, c.y_top, c.roof);
  CHECK(c.found == 1);
  CHECK(c.open == 0);
  /* the void is the zone minus the parts of disks whose centres lie just outside it: its
   * extents are the zone's within one radius (plus a cell) inside, and never beyond the zone
   * by more than a cell (the disks outside are intact) */
  double tol = R + p.cell;
  CHECK_NEAR(c.height, b, tol);
  CHECK_NEAR(c.width, 2 * a, 2 * tol);
  CHECK_NEAR(c.y_bottom, yf, tol);
  CHECK_NEAR(c.y_top, yf + b, tol);
  /* the overburden above the crown: the surface profile there (disk tops: between ytop - R
   * at a contact and ytop over a centre) minus the cavity top */
  CHECK(c.y_surface_above <= ytop + 1e-9 && c.y_surface_above >= ytop - R);
  CHECK_NEAR(c.roof, c.y_surface_above - c.y_top, 1e-9);
  CHECK_NEAR(c.roof, ytop - yf - b, 2 * tol);
  CHECK_NEAR(c.x_top, 0.0, a);
  /* empty area: the half-ellipse area less the rims of the cut disks; the removed particle
   * area is the packing fraction (0.907) of the zone, the void is the zone minus the
   * protruding caps, so it lies between 0.6 and 1.0 of the half-ellipse */
  double zone = 0.5 * M_PI * a * b;
  CHECK(c.area <= 1.0 * zone && c.area >= 0.6 * zone);
  CHECK(c.area > sr.area * 0.6);

  double area_closed = c.area;
  /* a one-disk pore 1.5 m below the floor, nearer to the seed point than the cavity: the
   * cavity is the largest void within the seed radius, not the nearest (a pore of the rubble
   * under a fallen roof must not hide the cavity above it) */
  {
    int n = dem_particle_count(s), *ids = malloc(sizeof(int) * (size_t)n), pore = -1;
    double *x = malloc(sizeof(double) * (size_t)n), *y = malloc(sizeof(double) * (size_t)n);
    dem_particle_ids(s, ids);
    dem_get_field(s, DEM_X, n, NULL, x);
    dem_get_field(s, DEM_Y, n, NULL, y);
    double best = INFINITY;
    for (int i = 0; i < n; i++)
      if (hypot(x[i], y[i] - (yf - 1.5)) < best)
        best = hypot(x[i], y[i] - (yf - 1.5)), pore = ids[i];
    CHECK(dem_particles_delete(s, 1, &pore) == DOLINE_OK);
    free(ids), free(x), free(y);
    dem_cavity_params lo = p;
    lo.seed_y = yf - 1.5, lo.seed_radius = 4.0;
    CHECK(dem_cavity_measure(s, &lo, &c) == DOLINE_OK);
    printf("pore below the cavity: area %.2f m^2 (cavity %.2f)\n", c.area, area_closed);
    CHECK(c.found == 1);
    CHECK_NEAR(c.area, area_closed, 1e-9); /* the cavity, nothing of the pore */
    lo.seed_radius = 1.0; /* the pore alone in reach */
    CHECK(dem_cavity_measure(s, &lo, &c) == DOLINE_OK);
    CHECK(c.found == 1 && c.area < 0.5);
  }
  /* a seed outside every void (5 m beside the cavity, 2 m seed radius): no cavity */
  dem_cavity_params q = p;
  q.seed_x = 10.0;
  CHECK(dem_cavity_measure(s, &q, &c) == DOLINE_OK);
  CHECK(c.found == 0);

  /* a 1.5 m wide chimney from the crown to the surface: the cavity is open */
  {
    int n = dem_particle_count(s);
    int *ids = malloc(sizeof(int) * (size_t)n), *del = malloc(sizeof(int) * (size_t)n), nd = 0;
    double *x = malloc(sizeof(double) * (size_t)n), *y = malloc(sizeof(double) * (size_t)n);
    dem_particle_ids(s, ids);
    dem_get_field(s, DEM_X, n, NULL, x);
    dem_get_field(s, DEM_Y, n, NULL, y);
    for (int i = 0; i < n; i++)
      if (fabs(x[i]) < 0.75 && y[i] > yf + b - 0.5)
        del[nd++] = ids[i];
    CHECK(dem_particles_delete(s, nd, del) == DOLINE_OK);
    free(ids), free(del), free(x), free(y);
    CHECK(dem_cavity_measure(s, &p, &c) == DOLINE_OK);
    CHECK(c.found == 1);
    CHECK(c.open == 1);
    /* the columns of the chimney are sky down to the cavity floor (the profile is the highest
     * disk top), so what is left of the cavity are its flanks: less area than before */
    printf("open cavity: area %.2f m^2, top %.3f m\n", c.area, c.y_top);
    CHECK(c.area < area_closed);
  }

  /* bad input */
  dem_cavity_params bad = p;
  bad.cell = 0;
  CHECK(dem_cavity_measure(s, &bad, &c) == DOLINE_EINVAL);
  bad = p, bad.probe = INFINITY;
  CHECK(dem_cavity_measure(s, &bad, &c) == DOLINE_EINVAL);
  bad = p, bad.seed_y = NAN;
  CHECK(dem_cavity_measure(s, &bad, &c) == DOLINE_EINVAL);
  bad = p, bad.seed_x = 1e30, bad.seed_radius = 1e30; /* far and huge: the indices clamp, no overflow */
  CHECK(dem_cavity_measure(s, &bad, &c) == DOLINE_OK);
  dem_destroy(s);

  /* motions: increments of synthetic displacement fields; NAN (deleted) skipped */
  {
    double ux0[4] = {0, 0, 0, NAN}, uy0[4] = {0, -0.1, 0, 0};
    double ux1[4] = {0.03, 0, 0, 5}, uy1[4] = {-0.04, -0.16, 0.2, 5};
    CHECK_NEAR(dem_motion_max(ux0, uy0, ux1, uy1, 4, 0), 0.2, 1e-15);
    CHECK_NEAR(dem_motion_max(ux0, uy0, ux1, uy1, 4, 1), 0.06, 1e-15);
    CHECK_NEAR(dem_motion_max(ux0, uy0, ux1, uy1, 0, 0), 0.0, 0.0);
  }
  /* collapse onset: the subsurface moves from round 2, the surface from round 4; a round with
   * only the surface moving (round 1) is not the onset */
  {
    double surf[7] = {0.001, 0.08, 0.01, 0.02, 0.06, 0.3, 0.1};
    double sub[7] = {0.002, 0.01, 0.07, 0.2, 0.3, 0.4, 0.1};
    CHECK(dem_collapse_onset(surf, sub, 7, 0.05) == 4);
    CHECK(dem_collapse_onset(surf, sub, 4, 0.05) == -1);
    CHECK(dem_collapse_onset(surf, sub, 7, 0.5) == -1);
  }
  /* destabilised width: umag = A exp(-x^2 / 2 s^2) on a row of points every 0.1 m; the zone
   * above threshold t is |x| < s sqrt(2 ln(A/t)); bins of 0.5 m resolve it within one bin;
   * a separate moving patch at x = 30 m (a gap of stable bins) is not part of it, nor are
   * points outside the band */
  {
    enum { N = 801 };
    double x[N + 2], y[N + 2], u[N + 2];
    const double A = 1.0, sg = 6.0, t = 0.05;
    for (int i = 0; i < N; i++) {
      x[i] = -40 + 0.1 * i;
      y[i] = -10;
      u[i] = A * exp(-x[i] * x[i] / (2 * sg * sg));
      if (x[i] > 29 && x[i] < 31)
        u[i] = 1.0;
    }
    x[N] = 15, y[N] = -30, u[N] = 1.0;       /* below the band */
    x[N + 1] = NAN, y[N + 1] = -10, u[N + 1] = 1.0;
    double xl, xr;
    double wd = dem_destabilised_width(x, y, u, N + 2, -12, -8, t, 0.0, 0.5, &xl, &xr);
    double want = 2 * sg * sqrt(2 * log(A / t));
    printf("destabilised width %.3f m (exact %.3f m) [%.2f, %.2f]\n", wd, want, xl, xr);
    CHECK_NEAR(wd, want, 2 * 0.5);
    CHECK_NEAR(xl, -want / 2, 0.5);
    CHECK_NEAR(xr, want / 2, 0.5);
    /* threshold above every value: nothing */
    CHECK(dem_destabilised_width(x, y, u, N, -12, -8, 2.0, 0.0, 0.5, &xl, &xr) == 0.0);
  }
  return check_report("test_cavity");
}
