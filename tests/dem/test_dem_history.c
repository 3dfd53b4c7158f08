/* Contact shear history and bond state are keyed by the stable particle-ID pair, so they
 * survive neighbour rebuilds (with re-sorting of the particle arrays) and deletions.
 * A disk pressed onto another and sheared builds up a shear force; deleting unrelated
 * particles (which compacts and re-sorts the arrays) must leave that force, the bond state
 * and the IDs' data untouched, bit for bit. Also: the step cap of cycle-to-equilibrium
 * reports DOLINE_ENOCONV. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "doline/dem.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int far_right(const dem_particle *p, void *ctx)
{
  (void)ctx;
  return p->x > 50.0;
}

int main(void)
{
  dem_sim *s;
  dem_create(&s);
  dem_material m;
  dem_material_default(&m);
  m.damp_n = 0.0;
  m.friction = 0.5;
  int mat;
  dem_material_add(s, &m, &mat);
  dem_set_gap(s, 1e-3);
  /* unrelated particles first, so that the pair of interest moves in the arrays */
  for (int k = 0; k < 40; k++)
    dem_particle_add(s, 100.0 - 2.5 * k, 5.0, 0.5, mat, NULL);
  int a, b, c, d;
  dem_particle_add(s, 0.0, 0.0, 0.5, mat, &a);
  dem_particle_add(s, 0.999, 0.0, 0.5, mat, &b); /* 1 mm overlap */
  dem_particle_add(s, -3.0, 0.0, 0.5, mat, &c);
  dem_particle_add(s, -3.0 + 1.0005, 0.0, 0.5, mat, &d); /* 0.5 mm gap: bondable */
  dem_particle_fix(s, a, DEM_FIX_ALL);
  dem_particle_fix(s, b, DEM_FIX_ALL);
  dem_particle_fix(s, c, DEM_FIX_ALL);
  dem_particle_fix(s, d, DEM_FIX_ALL);
  CHECK(dem_bond_add(s, c, d) == DOLINE_OK);
  dem_particle_set_velocity(s, b, 0.0, 1e-3, 0.0);
  dem_particle_set_velocity(s, d, 0.0, 1e-3, 0.0);
  dem_cycle(s, 50);

  dem_contact_info ci[64], cj[64];
  dem_bond_info bi, bj;
  int nc, nc2, nb;
  dem_contacts_get(s, ci, 64, &nc);
  dem_bonds_get(s, &bi, 1, &nb);
  CHECK(nc == 1 && nb == 1);
  CHECK(ci[0].fs != 0.0 && bi.fs != 0.0);
  int rb = dem_neighbor_rebuilds(s), ndel = 0;
  CHECK(dem_particles_delete_if(s, far_right, NULL, &ndel) == DOLINE_OK);
  CHECK(ndel == 20);
  /* state read right after the deletion is the same, bit for bit */
  dem_contacts_get(s, cj, 64, &nc2);
  dem_bonds_get(s, &bj, 1, &nb);
  CHECK(nc2 == 1 && ci[0].id_a == cj[0].id_a && ci[0].id_b == cj[0].id_b);
  CHECK(memcmp(&ci[0].x, &cj[0].x, 6 * sizeof(double)) == 0); /* x, y, nx, ny, fn, fs */
  CHECK(memcmp(&bi, &bj, sizeof bi) == 0);
  /* and it continues from there after the rebuild the deletion forced */
  double fs0 = cj[0].fs, dt;
  dem_timestep(s, &dt);
  dem_cycle(s, 1);
  CHECK(dem_neighbor_rebuilds(s) > rb);
  dem_contacts_get(s, cj, 64, &nc2);
  double ks = 2.0 * 0.5 * m.emod / 1.0 / m.kratio;
  CHECK_REL(cj[0].fs, fs0 - ks * 1e-3 * dt, 1e-9); /* one more increment, not a restart */
  printf("shear force %.9e N kept across deletion and rebuild; next %.9e N\n", fs0, cj[0].fs);
  CHECK(dem_particle_count(s) == 24);
  dem_particle q;
  CHECK(dem_particle_get(s, 5, &q) != DOLINE_OK); /* a deleted ID is gone ... */
  CHECK(dem_particle_get(s, b, &q) == DOLINE_OK && q.x == 0.999); /* ... the others kept */

  /* time step: dt = safety sqrt(m / k_tran) (k_tran = kn + ks per contact, bonds likewise) */
  dem_set_timestep(s, 0.0);
  dem_timestep(s, &dt);
  CHECK(dt > 0.0 && dt < 1e-3);

  /* equilibrium cap: a free disk under gravity is far from balance for 20 steps */
  dem_particle_fix(s, b, 0);
  dem_set_gravity(s, 0.0, -9.81);
  double ratio;
  int rc = dem_cycle_to_equilibrium(s, 1e-30, 20, &ratio);
  printf("capped equilibrium: status %d (%s), ratio %.3e\n", rc, doline_errmsg(), ratio);
  CHECK(rc == DOLINE_ENOCONV);
  CHECK(strstr(doline_errmsg(), "solve ratio") != NULL);
  dem_destroy(s);

  return check_report("test_dem_history");
}
