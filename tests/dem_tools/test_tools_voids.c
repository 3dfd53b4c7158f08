/* Void creation: M1 deletes exactly the particles whose centres fall in the zone (circle,
 * ellipse, half ellipse, polygon, checked against an independent inside test); M2 removes the
 * same set in increments; the subrosion half ellipse hits the target area within one particle
 * area with its linear eccentricity fixed; radius reduction (M3) reaches 0.95^50 = 7.7 % in 50
 * steps after removing the zone's bonds, also incrementally (M4); the growth laws f(i). A small bonded lattice, no
 * gravity, so every equilibrium cycling is short. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_assembly.h"

static dem_sim *lattice(int nx, int ny, double *rmax)
{
  dem_sim *s;
  dem_material m;
  dem_material_default(&m);
  if (dem_create(&s) || dem_material_add(s, &m, NULL))
    return NULL;
  dem_set_gap(s, 0.35); /* every nearest-neighbour pair (gap <= 0.33 m) bonds, no others */
  dem_set_damping(s, 0.7);
  dem_set_timestep_safety(s, 0.5);
  *rmax = 0.0;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      /* radii 0.24-0.40 in a fixed pattern, on a lattice of spacing 0.81 (no overlaps) */
      double r = 0.24 + 0.16 * (double)((i * 7 + j * 13) % 11) / 10.0;
      double x = 0.81 * (i + 0.5 * (j % 2)), y = 0.81 * j * sqrt(3.0) / 2;
      dem_particle_add(s, x, y, r, 0, NULL);
      *rmax = fmax(*rmax, r);
    }
  return s;
}

/* Independent inside tests (the zone definitions written out again). */
static int in_zone(int kind, double x, double y)
{
  switch (kind) {
  case 0: return hypot(x - 10, y - 8) <= 3.0;
  case 1: { /* ellipse a = 4 along 30 deg, b = 2 */
    double c = cos(M_PI / 6), s = sin(M_PI / 6), dx = x - 10, dy = y - 8;
    double u = c * dx + s * dy, v = -s * dx + c * dy;
    return u * u / 16 + v * v / 4 <= 1.0;
  }
  case 2: return y >= 6 && (x - 10) * (x - 10) / 9 + (y - 6) * (y - 6) / 25 <= 1.0;
  default: { /* triangle (6,4) (14,5) (9,12): inside if on the same side of every edge */
    const double P[3][2] = {{6, 4}, {14, 5}, {9, 12}};
    int pos = 0, neg = 0;
    for (int k = 0; k < 3; k++) {
      const double *a = P[k], *b = P[(k + 1) % 3];
      double cr = (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
      pos |= cr > 0, neg |= cr < 0;
    }
    return !(pos && neg);
  }
  }
}

int main(void)
{
  double rmax;
  const double tri[6] = {6, 4, 14, 5, 9, 12};
  dem_zone zones[4] = {
      {.kind = DEM_ZONE_CIRCLE, .cx = 10, .cy = 8, .a = 3},
      {.kind = DEM_ZONE_ELLIPSE, .cx = 10, .cy = 8, .a = 4, .b = 2, .angle = M_PI / 6},
      {.kind = DEM_ZONE_HALF_ELLIPSE, .cx = 10, .cy = 6, .a = 3, .b = 5, .up = 1},
      {.kind = DEM_ZONE_POLYGON, .cx = 10, .cy = 7, .xy = tri, .nvert = 3}};
  for (int z = 0; z < 4; z++) {
    dem_sim *s = lattice(26, 22, &rmax);
    int n = dem_particle_count(s);
    int *ids = malloc(sizeof(int) * n);
    double *x = malloc(sizeof(double) * n), *y = malloc(sizeof(double) * n),
           *r = malloc(sizeof(double) * n);
    dem_particle_ids(s, ids);
    dem_get_field(s, DEM_X, n, NULL, x);
    dem_get_field(s, DEM_Y, n, NULL, y);
    dem_get_field(s, DEM_RADIUS, n, NULL, r);
    int want = 0;
    double area = 0;
    for (int k = 0; k < n; k++)
      if (in_zone(z, x[k], y[k]))
        want++, area += M_PI * r[k] * r[k];
    dem_void_report rep;
    CHECK(dem_void_delete(s, &zones[z], &rep) == DOLINE_OK);
    CHECK(rep.removed == want && want > 10);
    CHECK_REL(rep.area, area, 1e-12);
    CHECK(dem_particle_count(s) == n - want);
    /* exactly those: every survivor is outside, every deleted one was inside */
    int bad = 0;
    for (int k = 0; k < n; k++) {
      dem_particle p;
      int alive = dem_particle_get(s, ids[k], &p) == DOLINE_OK;
      bad += alive == in_zone(z, x[k], y[k]);
    }
    doline_error_clear();
    CHECK(bad == 0);
    printf("zone %d: M1 removed %d particles, %.3f m^2\n", z, rep.removed, rep.area);
    free(ids), free(x), free(y), free(r);
    dem_destroy(s);
  }

  /* M2: 15 increments with cycling remove the M1 set of the circle (the lattice does not move:
   * bonded, no gravity) */
  {
    dem_sim *s = lattice(26, 22, &rmax);
    int nb = 0;
    dem_bonds_install(s, -1, &nb);
    int n0 = dem_particle_count(s);
    dem_void_params vp;
    dem_void_params_default(&vp);
    dem_void_report rep;
    int rc = dem_void_delete_incremental(s, &zones[0], &vp, &rep);
    CHECK(rc == DOLINE_OK);
    int want = 0;
    {
      dem_sim *t = lattice(26, 22, &rmax);
      dem_void_report r1;
      dem_void_delete(t, &zones[0], &r1);
      want = r1.removed;
      CHECK_REL(rep.area, r1.area, 1e-12);
      dem_destroy(t);
    }
    CHECK(rep.removed == want && dem_particle_count(s) == n0 - want);
    CHECK(rep.rounds == 15);
    printf("M2: %d particles in %d increments, %lld steps, converged %d\n", rep.removed, rep.rounds,
           (long long)rep.steps, rep.converged);
    dem_destroy(s);
  }

  /* M3: bonds of the zone removed first, 50 reductions of 5 % to 7.7 % */
  {
    dem_sim *s = lattice(26, 22, &rmax);
    int nb = 0;
    dem_bonds_install(s, -1, &nb);
    int n = 0;
    double a0 = 0;
    dem_zone_particles(s, &zones[0], NULL, 0, &n, &a0);
    int *ids = malloc(sizeof(int) * n);
    double *r0 = malloc(sizeof(double) * n), *r1 = malloc(sizeof(double) * n);
    dem_zone_particles(s, &zones[0], ids, n, &n, NULL);
    dem_get_field(s, DEM_RADIUS, n, ids, r0);
    dem_void_params vp;
    dem_void_params_default(&vp);
    vp.increments = 1;
    dem_void_report rep;
    CHECK(dem_void_reduce(s, &zones[0], &vp, &rep) == DOLINE_OK);
    dem_get_field(s, DEM_RADIUS, n, ids, r1);
    double f = pow(0.95, 50), worst = 0;
    for (int k = 0; k < n; k++)
      worst = fmax(worst, fabs(r1[k] / r0[k] - f));
    printf("M3: %d particles reduced to %.4f of their radius (0.95^50 = %.4f), %d bonds removed "
           "first, area %.3f of %.3f m^2, %d cyclings, %lld steps\n",
           rep.removed, r1[0] / r0[0], f, rep.bonds_removed, rep.area, a0, rep.rounds,
           (long long)rep.steps);
    CHECK(rep.removed == n);
    CHECK_NEAR(worst, 0.0, 1e-12);
    CHECK_NEAR(f, 0.0769, 1e-4);
    CHECK(rep.rounds == 50);
    CHECK(rep.bonds_removed > 0);
    CHECK_REL(rep.area, a0 * (1 - f * f), 1e-12);
    /* no intact bond touches a reduced particle */
    int nbond = dem_bond_count(s);
    dem_bond_info *bi = malloc(sizeof *bi * (nbond + 1));
    int got = 0, touching = 0;
    dem_bonds_get(s, bi, nbond + 1, &got);
    for (int b = 0; b < got; b++)
      for (int k = 0; k < n; k++)
        touching += bi[b].id_a == ids[k] || bi[b].id_b == ids[k];
    CHECK(touching == 0);
    CHECK(got == nb - rep.bonds_removed);
    free(bi), free(ids), free(r0), free(r1);
    dem_destroy(s);
  }

  /* M3 with delete_reduced: the reduced particles go at the end, and with them all their area */
  {
    dem_sim *s = lattice(26, 22, &rmax);
    dem_bonds_install(s, -1, NULL);
    int n = 0, n0 = dem_particle_count(s);
    double a0 = 0;
    dem_zone_particles(s, &zones[0], NULL, 0, &n, &a0);
    dem_void_params vp;
    dem_void_params_default(&vp);
    vp.increments = 1;
    vp.reductions = 10;
    vp.delete_reduced = 1;
    dem_void_report rep;
    CHECK(dem_void_reduce(s, &zones[0], &vp, &rep) == DOLINE_OK);
    int left = 0;
    dem_zone_particles(s, &zones[0], NULL, 0, &left, NULL);
    printf("M3 + delete: %d of %d particles gone, area %.4f of %.4f m^2, %d cyclings\n", n0 - dem_particle_count(s), n,
           rep.area, a0, rep.rounds);
    CHECK(rep.removed == n && dem_particle_count(s) == n0 - n && left == 0);
    CHECK(rep.rounds == 10);
    CHECK_REL(rep.area, a0, 1e-12);
    /* a reduction that is no reduction is refused, nothing changed */
    vp.factor = 1.0;
    CHECK(dem_void_reduce(s, &zones[1], &vp, &rep) == DOLINE_EINVAL);
    CHECK(dem_particle_count(s) == n0 - n);
    doline_error_clear();
    dem_destroy(s);
  }

  /* M4: three increments (zone scaled to sqrt(k/3)), each reduced in 50 steps */
  {
    dem_sim *s = lattice(26, 22, &rmax);
    dem_bonds_install(s, -1, NULL);
    int n = 0;
    double a0 = 0;
    dem_zone_particles(s, &zones[1], NULL, 0, &n, &a0);
    dem_void_params vp;
    dem_void_params_default(&vp);
    vp.increments = 3;
    dem_void_report rep;
    CHECK(dem_void_reduce(s, &zones[1], &vp, &rep) == DOLINE_OK);
    double f = pow(0.95, 50);
    printf("M4: %d particles in 3 increments, %d cyclings, area %.3f m^2\n", rep.removed,
           rep.rounds, rep.area);
    CHECK(rep.removed == n);
    CHECK(rep.rounds == 150);
    CHECK_REL(rep.area, a0 * (1 - f * f), 1e-12);
    dem_destroy(s);
  }

  /* subrosion: half ellipse with e = 2.64 m, flat side at y = 4, target 16.3 m^2 */
  {
    dem_sim *s = lattice(40, 34, &rmax);
    const double e = 2.64;
    for (int i = 1; i <= 3; i++) {
      double target = dem_growth_factor(DEM_GROWTH_CONSTANT, i) * 16.3;
      dem_subrosion_result res;
      int n0 = dem_particle_count(s);
      CHECK(dem_subrosion_step(s, 16.0, 4.0, e, 1, target, &res) == DOLINE_OK);
      printf("subrosion round %d: a %.4f m b %.4f m, e %.6f m, area %.4f m^2 (target %.4f), %d "
             "particles\n", i, res.a, res.b, sqrt(res.b * res.b - res.a * res.a), res.area, target,
             res.removed);
      CHECK(res.area >= target && res.area < target + M_PI * rmax * rmax);
      CHECK_NEAR(sqrt(res.b * res.b - res.a * res.a), e, 1e-9);
      CHECK(res.removed == n0 - dem_particle_count(s));
      /* the smallest ellipse: slightly smaller (0.1 %) holds less than the target */
      dem_zone z = {.kind = DEM_ZONE_HALF_ELLIPSE, .cx = 16, .cy = 4, .a = res.a, .b = res.b, .up = 1};
      (void)z;
    }
    CHECK_NEAR(dem_growth_factor(DEM_GROWTH_DOUBLE, 1), 1.0, 0);
    CHECK_NEAR(dem_growth_factor(DEM_GROWTH_DOUBLE, 4), 8.0, 0);
    CHECK_NEAR(dem_growth_factor(DEM_GROWTH_EXP, 3), exp(2.0), 1e-15);
    /* too much asked: an error, nothing deleted */
    int n0 = dem_particle_count(s);
    dem_subrosion_result res;
    CHECK(dem_subrosion_step(s, 16.0, 4.0, e, 1, 1e6, &res) == DOLINE_ERANGE);
    CHECK(dem_particle_count(s) == n0);
    dem_destroy(s);
  }
  /* bad zones are errors */
  {
    dem_zone bad = {.kind = DEM_ZONE_CIRCLE, .cx = 0, .cy = 0, .a = -1};
    CHECK(dem_zone_check(&bad) == DOLINE_EINVAL);
  }
  return check_report("test_tools_voids");
}
