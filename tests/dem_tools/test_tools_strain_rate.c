/* Strain rate by least squares (paper B5.2) recovers an imposed affine velocity field
 * v = v0 + L x exactly (to round-off) on a random particle cloud, including spin; particles
 * outside the circle with other velocities do not enter. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_measure.h"

int main(void)
{
  dem_sim *s;
  dem_material m;
  dem_material_default(&m);
  if (dem_create(&s) || dem_material_add(s, &m, NULL))
    return 1;
  const double L[2][2] = {{1.5e-3, -4e-3}, {2.5e-3, -7e-4}}, v0[2] = {0.3, -0.2};
  unsigned st = 12345;
  for (int k = 0; k < 400; k++) {
    st = st * 1103515245u + 12345u;
    double x = 20.0 * ((st >> 8) & 0xffff) / 65536.0;
    st = st * 1103515245u + 12345u;
    double y = 20.0 * ((st >> 8) & 0xffff) / 65536.0;
    int id;
    dem_particle_add(s, x, y, 0.1, 0, &id);
    double dx = x - 10, dy = y - 10, out = dx * dx + dy * dy > 36.0;
    /* outside the circle: arbitrary velocities that must not matter */
    double vx = out ? 5.0 * sin(k) : v0[0] + L[0][0] * x + L[0][1] * y;
    double vy = out ? 3.0 * cos(k) : v0[1] + L[1][0] * x + L[1][1] * y;
    dem_particle_set_velocity(s, id, vx, vy, 0.0);
  }
  dem_mcircle mc;
  CHECK(dem_measure_circle(s, 10, 10, 6, &mc) == DOLINE_OK);
  printf("%d particles in the circle: rate %.15g %.15g %.15g spin %.15g\n", mc.nparticles, mc.dxx,
         mc.dyy, mc.dxy, mc.spin);
  CHECK(mc.nparticles > 50);
  CHECK_NEAR(mc.dxx, L[0][0], 1e-14);
  CHECK_NEAR(mc.dyy, L[1][1], 1e-14);
  CHECK_NEAR(mc.dxy, 0.5 * (L[0][1] + L[1][0]), 1e-14);
  CHECK_NEAR(mc.spin, 0.5 * (L[1][0] - L[0][1]), 1e-14);
  dem_destroy(s);
  return check_report("test_tools_strain_rate");
}
