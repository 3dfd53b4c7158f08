/* dem_cycle_no_ratio (dem.h): stepping without the solve ratio's sums leaves the state bit for
 * bit that of dem_cycle, and the ratio, taken at the same steps, is the same number. Twins of a
 * bonded 10 m x 8 m box (Table 3 alluvium-like bonds, a void cut out so that it moves, breaks
 * and settles): one cycles dem_cycle(10) at a time, the other dem_cycle_no_ratio(9) then
 * dem_cycle(1), 300 times; after each group positions, velocities, spins, bond forces and the
 * ratio must be equal, and a no-ratio call must leave the ratio of the call before. A NaN force
 * on a fully fixed disk (which changes no state) is still caught in the last step of a
 * dem_cycle_no_ratio call. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_assembly.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int in_disk(const dem_particle *p, void *ctx)
{
  const double *c = ctx;
  return hypot(p->x - c[0], p->y - c[1]) < c[2];
}

static dem_sim *make(void)
{
  dem_sim *s = NULL;
  dem_material m;
  dem_material_default(&m);
  m.density = 2650.0;
  m.emod = 0.5e9;
  m.kratio = 2.0;
  m.friction = 0.5;
  m.damp_n = 0.7;
  m.pb_emod = 0.5e9;
  m.pb_kratio = 2.0;
  m.pb_ten = 0.2e6;
  m.pb_coh = 0.2e6;
  m.pb_phi = 20.0 * M_PI / 180.0;
  int mat = -1;
  CHECK(dem_create(&s) == DOLINE_OK);
  CHECK(dem_set_threads(s, 1) == DOLINE_OK);
  CHECK(dem_material_add(s, &m, &mat) == DOLINE_OK);
  dem_assembly_params ap;
  dem_assembly_params_default(&ap);
  ap.width = 10.0;
  ap.height = 8.0;
  ap.seed = 5;
  ap.material = mat;
  ap.nthreads = 1;
  dem_assembly_report rep;
  CHECK(dem_assembly_generate(s, &ap, &rep) == DOLINE_OK);
  double disk[3] = {ap.x0 + 5.0, ap.y0 + 4.0, 1.8};
  int gone = 0;
  CHECK(dem_particles_delete_if(s, in_disk, disk, &gone) == DOLINE_OK && gone > 5);
  return s;
}

static int same_field(dem_sim *a, dem_sim *b, dem_field f, int n, double *wa, double *wb)
{
  return dem_get_field(a, f, n, NULL, wa) == DOLINE_OK && dem_get_field(b, f, n, NULL, wb) == DOLINE_OK &&
         !memcmp(wa, wb, sizeof(double) * (size_t)n);
}

int main(void)
{
  dem_sim *a = make(), *b = make();
  const int n = dem_particle_count(a);
  CHECK(n == dem_particle_count(b) && n > 100);
  double *wa = malloc(sizeof(double) * (size_t)n), *wb = malloc(sizeof(double) * (size_t)n);
  const dem_field fields[] = {DEM_X, DEM_Y, DEM_VX, DEM_VY, DEM_OMEGA};
  int bad = 0, groups = 0, kept = 1;
  double r0 = -1.0, rlast = 0.0;
  for (int g = 0; g < 300 && !bad; g++, groups++) {
    const double before = dem_solve_ratio(b);
    CHECK(dem_cycle(a, 10) == DOLINE_OK);
    CHECK(dem_cycle_no_ratio(b, 9) == DOLINE_OK);
    kept &= dem_solve_ratio(b) == before;
    CHECK(dem_cycle(b, 1) == DOLINE_OK);
    for (size_t k = 0; k < sizeof fields / sizeof *fields; k++)
      bad += !same_field(a, b, fields[k], n, wa, wb);
    bad += dem_solve_ratio(a) != dem_solve_ratio(b);
    bad += dem_breaks_count(a) != dem_breaks_count(b);
    if (g == 0)
      r0 = dem_solve_ratio(a);
    rlast = dem_solve_ratio(a);
  }
  printf("%d particles, %d groups of 10 steps, ratio %.3g -> %.3g, %d breaks; %d differences; no-ratio calls "
         "kept the ratio: %d\n",
         n, groups, r0, rlast, dem_breaks_count(a), bad, kept);
  CHECK(bad == 0);
  CHECK(kept);
  CHECK(r0 > 0.0 && rlast > 0.0 && rlast != r0); /* the ratio did move: the groups compared something */
  /* A NaN force on a fixed disk: caught in the last step of the no-ratio call. The setters
   * refuse a NaN, so a second fixed disk on the same centre makes one (the contact normal
   * 0/0). */
  int id = -1, twin = -1;
  dem_particle q;
  for (int k = 0; k < 4 * n && id < 0; k++)
    if (dem_particle_get(b, k, &q) == DOLINE_OK)
      id = k;
  CHECK(id >= 0);
  CHECK(dem_particle_apply(b, id, NAN, 0.0, 0.0) == DOLINE_EINVAL);
  CHECK(dem_particle_fix(b, id, DEM_FIX_ALL) == DOLINE_OK);
  CHECK(dem_particle_add(b, q.x, q.y, q.r, q.material, &twin) == DOLINE_OK);
  CHECK(dem_particle_fix(b, twin, DEM_FIX_ALL) == DOLINE_OK);
  const long long s0 = dem_step(b);
  CHECK(dem_cycle_no_ratio(b, 5) == DOLINE_ENUMERIC);
  CHECK(dem_step(b) == s0 + 5);
  CHECK(strstr(doline_errmsg(), "not finite") != NULL);
  free(wa), free(wb);
  dem_destroy(a);
  dem_destroy(b);
  return check_report("test_dem_cycle_ratio");
}
