/* Issue 4 test 8: one and two threads give bitwise identical states. Pair forces are
 * computed into per-pair arrays and gathered per particle in a fixed order, reductions are
 * summed per fixed block, so no result depends on the thread count. The run below exercises
 * neighbour rebuilds with cell sorting, walls with friction, dashpots, local damping, bonds
 * that break, deletion and the solve ratio. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "doline/dem.h"

#define NX 40
#define NY 30

static double lcg(uint64_t *st)
{
  *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*st >> 11) / 9007199254740992.0;
}

static int in_hole(const dem_particle *p, void *ctx)
{
  (void)ctx;
  double dx = p->x - 12.0, dy = p->y - 8.0;
  return dx * dx + dy * dy < 4.0;
}

static dem_sim *run(int threads, double *state, int *nstate, double *ratio)
{
  dem_sim *s;
  dem_create(&s);
  dem_set_threads(s, threads);
  dem_set_parallel_min(s, 0); /* threads even for this small system */
  dem_material m;
  dem_material_default(&m);
  m.pb_ten = 2e5; /* weak: some bonds break under their weight when the hole opens */
  m.pb_coh = 2e5;
  m.emod = 1e8;
  m.pb_emod = 1e8;
  int mat;
  dem_material_add(s, &m, &mat);
  dem_set_gravity(s, 0.0, -9.81);
  dem_set_damping(s, 0.3);
  dem_set_gap(s, 0.01);
  dem_wall w = {0, 0, 0, 0, 0, 0, 5e9, 0, 2.5, 0.3};
  w.x0 = -1; w.y0 = 0; w.x1 = 30; w.y1 = 0;
  dem_wall_add(s, &w, NULL);
  w.x0 = -0.5; w.y0 = -1; w.x1 = -0.5; w.y1 = 40;
  dem_wall_add(s, &w, NULL);
  w.x0 = 26; w.y0 = -1; w.x1 = 26; w.y1 = 40;
  dem_wall_add(s, &w, NULL);
  uint64_t st = 42;
  for (int j = 0; j < NY; j++)
    for (int i = 0; i < NX; i++) {
      double r = 0.24 + 0.06 * lcg(&st);
      dem_particle_add(s, 0.64 * i + 0.32 * (j & 1), 0.3 + 0.56 * j, r, mat, NULL);
    }
  dem_cycle(s, 1500);
  dem_bonds_install(s, -1.0, NULL);
  dem_cycle(s, 300);
  dem_particles_delete_if(s, in_hole, NULL, NULL);
  dem_cycle(s, 1500);
  *ratio = dem_solve_ratio(s);
  int n = dem_particle_count(s);
  const dem_field f[] = {DEM_X, DEM_Y, DEM_THETA, DEM_VX, DEM_VY, DEM_OMEGA, DEM_FX, DEM_FY};
  for (int k = 0; k < 8; k++)
    dem_get_field(s, f[k], n, NULL, state + (size_t)k * n);
  *nstate = 8 * n;
  return s;
}

int main(void)
{
  double *a = malloc(sizeof(double) * 8 * NX * NY), *b = malloc(sizeof(double) * 8 * NX * NY);
  int na, nb;
  double ra, rb;
  dem_sim *s1 = run(1, a, &na, &ra);
  dem_sim *s2 = run(2, b, &nb, &rb);
  CHECK(na == nb);
  CHECK(memcmp(a, b, sizeof(double) * (size_t)na) == 0);
  CHECK(memcmp(&ra, &rb, sizeof ra) == 0);
  CHECK(dem_breaks_count(s1) == dem_breaks_count(s2));
  CHECK(dem_bond_count(s1) == dem_bond_count(s2));
  CHECK(dem_neighbor_rebuilds(s1) > 2); /* the run did exercise sorting and rebuilds */
  printf("particles %d, bonds %d, breaks %d, rebuilds %d, ratio %.3e / %.3e\n", na / 8,
         dem_bond_count(s1), dem_breaks_count(s1), dem_neighbor_rebuilds(s1), ra, rb);
  dem_destroy(s1);
  dem_destroy(s2);
  free(a);
  free(b);
  return check_report("test_dem_threads");
}
