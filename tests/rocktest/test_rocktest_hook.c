/* The step hook of dem_cycle (dem_internal.h, used by the rock tests' wall servo): a hook
 * that moves a wall from the wall force after every step gives, in one dem_cycle call of n
 * steps, bit for bit the state of n calls of one step each followed by the same function,
 * and the solve ratio of the last step; it runs once per step and no more once removed. */
#include <math.h>
#include <string.h>

#include "../../dem/dem_internal.h"
#include "check.h"

typedef struct hk {
  int calls;
} hk;

/* a crude servo: the top wall moves down against a target force, its speed from the force error */
static void servo(dem_sim *s, void *ctx)
{
  hk *h = ctx;
  h->calls++;
  double fx, fy;
  dem_wall_force(s, 1, &fx, &fy);
  const double target = 2e6, v = 1e-9 * (fy - target);
  dem_wall_set_velocity(s, 1, 0.0, v > 0.01 ? 0.01 : (v < -0.01 ? -0.01 : v));
}

static dem_sim *build(void)
{
  dem_sim *s = NULL;
  CHECK(dem_create(&s) == DOLINE_OK);
  dem_material m;
  dem_material_default(&m);
  m.emod = m.pb_emod = 0.2e9;
  int mat = 0;
  CHECK(dem_material_add(s, &m, &mat) == DOLINE_OK);
  CHECK(dem_set_gravity(s, 0.0, -9.81) == DOLINE_OK);
  /* 8 x 6 disks of radius 0.3 m in touch, with a little jitter of the radii */
  for (int j = 0; j < 6; j++)
    for (int i = 0; i < 8; i++)
      CHECK(dem_particle_add(s, 0.3 + 0.6 * i, 0.3 + 0.6 * j, 0.3 - 0.01 * ((i * 7 + j * 3) % 4), mat, NULL) == DOLINE_OK);
  dem_wall w;
  memset(&w, 0, sizeof w);
  w.emod = 5e9;
  w.kratio = 2.5;
  w.friction = 0.01;
  const double seg[2][4] = {{-1, 0, 6, 0}, {-1, 3.6, 6, 3.6}};
  for (int k = 0; k < 2; k++) {
    w.x0 = seg[k][0], w.y0 = seg[k][1], w.x1 = seg[k][2], w.y1 = seg[k][3];
    CHECK(dem_wall_add(s, &w, NULL) == DOLINE_OK);
  }
  CHECK(dem_bonds_install(s, -1.0, NULL) == DOLINE_OK);
  return s;
}

int main(void)
{
  dem_sim *a = build(), *b = build();
  hk ha = {0}, hb = {0};
  const int n = 500;
  for (int k = 0; k < n; k++) {
    CHECK(dem_cycle(a, 1) == DOLINE_OK);
    servo(a, &ha);
  }
  dem_set_step_hook(b, servo, &hb);
  CHECK(dem_cycle(b, n) == DOLINE_OK);
  CHECK(ha.calls == n && hb.calls == n);
  const int np = dem_particle_count(a);
  CHECK(np == 48 && dem_particle_count(b) == np);
  double xa[48], xb[48], ya[48], yb[48];
  CHECK(dem_get_field(a, DEM_X, np, NULL, xa) == DOLINE_OK && dem_get_field(b, DEM_X, np, NULL, xb) == DOLINE_OK);
  CHECK(dem_get_field(a, DEM_Y, np, NULL, ya) == DOLINE_OK && dem_get_field(b, DEM_Y, np, NULL, yb) == DOLINE_OK);
  CHECK(memcmp(xa, xb, sizeof xa) == 0 && memcmp(ya, yb, sizeof ya) == 0);
  CHECK(a->wall[1].y0 == b->wall[1].y0 && a->wall[1].vy == b->wall[1].vy);
  CHECK(a->wall[1].y0 < 3.6); /* the hook did move the wall */
  CHECK(dem_solve_ratio(a) == dem_solve_ratio(b) && dem_solve_ratio(b) > 0.0);
  /* removed: no more calls */
  dem_set_step_hook(b, NULL, NULL);
  CHECK(dem_cycle(b, 10) == DOLINE_OK);
  CHECK(hb.calls == n);
  dem_destroy(a);
  dem_destroy(b);
  return check_report("test_rocktest_hook");
}
