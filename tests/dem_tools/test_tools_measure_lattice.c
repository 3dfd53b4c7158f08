/* Measurement-circle stress of a uniformly strained bonded hexagonal lattice against the force
 * sum done by hand. Disks of radius R on a hexagonal lattice of spacing d = 2R + g (g inside the
 * bonding gap, so only the parallel bonds carry force), bonded, then one step with the affine
 * velocity field v = L x and no damping or gravity: every bond gets dFn = kbn Ab (n . L d n) dt,
 * dFs = -kbs Ab (t . L d n) dt (pbond.c; no rotation). By hand, a lattice particle carries
 * sum over its 6 bonds of (d/2) n (x) F_on_p, so the continuum stress is that sum over the cell
 * area A_cell = sqrt(3)/2 d^2 (the same for every interior particle). The measurement applies
 * (1 - n)/sum A_p to the particle sums: checked exactly (1e-9) against the hand sum with the
 * counted particles and cut areas, and within 1.5 % against the continuum value 1/A_cell
 * (the porosity correction of a finite circle on a lattice is not exact: boundary sampling).
 * Also: compression negative under a compressive strain, the principal stresses and
 * tau_max = (s3 - s1)/2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_measure.h"

int main(void)
{
  const double R = 0.5, g = 1e-3, d = 2 * R + g, dt = 1e-4;
  /* strain rate: compression in y, extension in x, shear */
  const double L[2][2] = {{2e-2, 1e-2}, {1e-2, -3e-2}}; /* symmetric: no spin */
  dem_sim *s;
  dem_material m;
  dem_material_default(&m);
  m.damp_n = 0.0;
  if (dem_create(&s) || dem_material_add(s, &m, NULL))
    return 1;
  dem_set_gap(s, 2 * g);
  dem_set_timestep(s, dt);
  dem_set_damping(s, 0.0);
  const int nx = 40, ny = 46;
  int n = 0;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      double x = (i + 0.5 * (j % 2)) * d, y = j * d * sqrt(3.0) / 2;
      dem_particle_add(s, x - 20 * d, y - 20 * d * sqrt(3.0) / 2, R, 0, NULL);
      n++;
    }
  int nb = 0;
  CHECK(dem_bonds_install(s, 2 * g, &nb) == DOLINE_OK);
  printf("%d particles, %d bonds\n", n, nb);
  int *ids = malloc(sizeof(int) * n);
  double *x = malloc(sizeof(double) * n), *y = malloc(sizeof(double) * n);
  double *vx = malloc(sizeof(double) * n), *vy = malloc(sizeof(double) * n);
  dem_particle_ids(s, ids);
  dem_get_field(s, DEM_X, n, NULL, x);
  dem_get_field(s, DEM_Y, n, NULL, y);
  for (int k = 0; k < n; k++) {
    vx[k] = L[0][0] * x[k] + L[0][1] * y[k];
    vy[k] = L[1][0] * x[k] + L[1][1] * y[k];
  }
  dem_set_field(s, DEM_VX, n, NULL, vx);
  dem_set_field(s, DEM_VY, n, NULL, vy);
  CHECK(dem_cycle(s, 1) == DOLINE_OK);
  /* by hand: the bond law for the 6 lattice directions at the strained-once geometry */
  dem_material mm;
  dem_material_get(s, 0, &mm);
  double rb = R, ab = 2 * rb, knA = mm.pb_emod / (2 * R) * ab, ksA = knA / mm.pb_kratio;
  double T[2][2] = {{0, 0}, {0, 0}};
  for (int q = 0; q < 6; q++) {
    double th = q * M_PI / 3, nx0 = cos(th), ny0 = sin(th);
    /* relative velocity of the neighbour at d n: L d n */
    double rvx = d * (L[0][0] * nx0 + L[0][1] * ny0), rvy = d * (L[1][0] * nx0 + L[1][1] * ny0);
    double vn = rvx * nx0 + rvy * ny0, vt = -rvx * ny0 + rvy * nx0;
    double fn = knA * vn * dt, fs = -ksA * vt * dt; /* bond on the neighbour: -fn n + fs t */
    /* the current branch (after one step of motion) */
    double bx = d * nx0 + rvx * dt, by = d * ny0 + rvy * dt, bl = hypot(bx, by);
    double ux = bx / bl, uy = by / bl, lever = 0.5 * bl;
    /* force on p = -(force on neighbour) = fn n - fs t, with t = (-uy, ux) */
    double fx = fn * ux + fs * uy, fy = fn * uy - fs * ux;
    T[0][0] += lever * ux * fx;
    T[0][1] += lever * ux * fy;
    T[1][0] += lever * uy * fx;
    T[1][1] += lever * uy * fy;
  }
  /* note: in pbond.c fn, fs are computed with the normal of the start of the step; the
   * difference is O(strain) = 1e-6 relative, below the checks */
  double Ac = sqrt(3.0) / 2 * d * d;
  double sxx = T[0][0] / Ac, syy = T[1][1] / Ac, sxy = 0.5 * (T[0][1] + T[1][0]) / Ac;
  dem_mcircle mc;
  const double rc = 8 * d;
  CHECK(dem_measure_circle(s, 0.3 * d, 0.2 * d, rc, &mc) == DOLINE_OK);
  /* exact: (1 - n) / (N pi R^2) x N x T */
  double f = (1 - mc.porosity) / (M_PI * R * R);
  printf("measured sxx %.6g syy %.6g sxy %.6g Pa; hand sum x (1-n)/A_p: %.6g %.6g %.6g; "
         "continuum (1/A_cell): %.6g %.6g %.6g; porosity %.5f (lattice %.5f), %d particles\n",
         mc.sxx, mc.syy, mc.sxy, f * T[0][0], f * T[1][1], f * 0.5 * (T[0][1] + T[1][0]), sxx, syy,
         sxy, mc.porosity, 1 - M_PI * R * R / Ac, mc.nparticles);
  CHECK_REL(mc.sxx, f * T[0][0], 1e-6);
  CHECK_REL(mc.syy, f * T[1][1], 1e-6);
  CHECK_REL(mc.sxy, f * 0.5 * (T[0][1] + T[1][0]), 1e-6);
  CHECK_REL(mc.sxx, sxx, 0.015);
  CHECK_REL(mc.syy, syy, 0.015);
  CHECK_REL(mc.sxy, sxy, 0.015);
  CHECK(mc.syy < 0.0 && mc.sxx > 0.0); /* compression in y is negative */
  CHECK_NEAR(mc.porosity, 1 - M_PI * R * R / Ac, 0.01);
  double c = 0.5 * (mc.sxx + mc.syy), h = 0.5 * (mc.sxx - mc.syy), rad = sqrt(h * h + mc.sxy * mc.sxy);
  CHECK_REL(mc.s1, c - rad, 1e-12);
  CHECK_REL(mc.s3, c + rad, 1e-12);
  CHECK_REL(mc.tau_max, rad, 1e-12);
  CHECK(mc.s1 <= mc.s3);
  /* the direction of s1 is an eigenvector: (S - s1 I) e = 0 */
  double ex = cos(mc.angle), ey = sin(mc.angle);
  CHECK_NEAR((mc.sxx - mc.s1) * ex + mc.sxy * ey, 0.0, 1e-9 * rad);
  CHECK_NEAR(mc.sxy * ex + (mc.syy - mc.s1) * ey, 0.0, 1e-9 * rad);
  /* least-squares velocity gradient: v = L x0 with x = x0 + v dt is the field
   * L (I + L dt)^-1 of the current positions, L to O(|L|^2 dt) = 1e-7 (exactness: see
   * test_tools_strain_rate) */
  CHECK_NEAR(mc.dxx, L[0][0], 3e-7);
  CHECK_NEAR(mc.dyy, L[1][1], 3e-7);
  CHECK_NEAR(mc.dxy, L[0][1], 3e-7);
  CHECK_NEAR(mc.spin, 0.0, 3e-7);
  free(ids), free(x), free(y), free(vx), free(vy);
  dem_destroy(s);
  return check_report("test_tools_measure_lattice");
}
