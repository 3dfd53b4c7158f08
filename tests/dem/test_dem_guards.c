/* Guards of the DEM engine's state (review of 2026-12-25), each against what it protects:
 *   - a non-finite position is refused by the neighbour rebuild (it became a cell index);
 *   - the setters refuse non-finite velocities and forces, and dem_set_field writes nothing
 *     when one of its values is bad;
 *   - a material added after bonding leaves the existing bonds' properties theirs;
 *   - under density scaling a disk with no neighbour does not jump g dt^2 (dt = 1 s) in a step;
 *   - bonds formed by annealing lower the automatic time step to the criterion the next
 *     rebuild computes (dt = safety min sqrt(m / k));
 *   - dem_bonds_install with a gap above gs bonds a pair that closed in since the last rebuild;
 *   - the snapshot loader refuses an ID map that points outside the particles;
 *   - the wall contacts' strain energy is 1/2 kn overlap^2, without the dashpot's force. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "doline/dem.h"
#include "doline/io.h"

static dem_sim *make(dem_material *m, int *mi)
{
  dem_sim *s = NULL;
  CHECK(dem_create(&s) == DOLINE_OK && dem_material_add(s, m, mi) == DOLINE_OK);
  return s;
}

static void nan_position(void)
{
  /* two free disks on one centre: the contact normal is 0/0, the forces and then the
   * positions NaN; the cycle stops on it, and a later rebuild says so instead of indexing */
  dem_material m;
  dem_material_default(&m);
  int mi;
  dem_sim *s = make(&m, &mi);
  for (int k = 0; k < 6; k++)
    CHECK(dem_particle_add(s, 1.1 * k, 0, 0.5, mi, NULL) == DOLINE_OK);
  CHECK(dem_particle_add(s, 0, 0, 0.5, mi, NULL) == DOLINE_OK);
  CHECK(dem_set_blowup_limit(s, -1.0) == DOLINE_OK); /* the non-finite test only */
  CHECK(dem_cycle(s, 3) == DOLINE_ENUMERIC);
  double x = 0.0;
  int id = 6;
  CHECK(dem_get_field(s, DEM_X, 1, &id, &x) == DOLINE_OK && !isfinite(x));
  CHECK(dem_set_timestep(s, 0.0) == DOLINE_OK); /* marks the state dirty: the next call rebuilds */
  double dt = 0.0;
  CHECK(dem_timestep(s, &dt) == DOLINE_ENUMERIC);
  CHECK(strstr(doline_errmsg(), "position not finite") != NULL);
  dem_destroy(s);
}

static void setters(void)
{
  dem_material m;
  dem_material_default(&m);
  int mi, a, b;
  dem_sim *s = make(&m, &mi);
  CHECK(dem_particle_add(s, 0, 0, 0.5, mi, &a) == DOLINE_OK && dem_particle_add(s, 2, 0, 0.5, mi, &b) == DOLINE_OK);
  CHECK(dem_particle_set_velocity(s, a, NAN, 0, 0) == DOLINE_EINVAL);
  CHECK(dem_particle_set_velocity(s, a, 0, 0, INFINITY) == DOLINE_EINVAL);
  CHECK(dem_particle_apply(s, a, 0, NAN, 0) == DOLINE_EINVAL);
  dem_wall w = {-5, -1, 5, -1, 0, 0, 5e9, 0, 2.5, 0.5};
  int wi = -1;
  CHECK(dem_wall_add(s, &w, &wi) == DOLINE_OK);
  CHECK(dem_wall_set_velocity(s, wi, NAN, 0) == DOLINE_EINVAL);
  w.vy = INFINITY;
  CHECK(dem_wall_add(s, &w, NULL) == DOLINE_EINVAL);
  /* a bad second radius: neither radius changes */
  int ids[2] = {a, b};
  double r[2] = {0.7, -1.0}, got[2] = {0, 0};
  CHECK(dem_set_field(s, DEM_RADIUS, 2, ids, r) == DOLINE_EINVAL);
  CHECK(dem_get_field(s, DEM_RADIUS, 2, ids, got) == DOLINE_OK && got[0] == 0.5 && got[1] == 0.5);
  r[1] = NAN;
  CHECK(dem_set_field(s, DEM_RADIUS, 2, NULL, r) == DOLINE_EINVAL);
  CHECK(dem_get_field(s, DEM_RADIUS, 2, ids, got) == DOLINE_OK && got[0] == 0.5 && got[1] == 0.5);
  dem_destroy(s);
}

/* Pulls a bonded pair of `strong` disks apart to an opening whose bond stress lies far above
 * the weak material's strength and far below the strong one's; returns the breaks. */
static int pull_pair(int add_after)
{
  dem_material weak, strong;
  dem_material_default(&weak);
  dem_material_default(&strong);
  weak.pb_ten = weak.pb_coh = 1e3; /* Pa */
  strong.pb_ten = strong.pb_coh = 1e9;
  int m0, m1, a, b, nb = 0;
  dem_sim *s = make(&weak, &m0);
  CHECK(dem_material_add(s, &strong, &m1) == DOLINE_OK);
  CHECK(dem_set_gap(s, 1e-3) == DOLINE_OK && dem_set_damping(s, 0.0) == DOLINE_OK);
  CHECK(dem_particle_add(s, 0.0, 0.0, 0.5, m1, &a) == DOLINE_OK && dem_particle_add(s, 1.0, 0.0, 0.5, m1, &b) == DOLINE_OK);
  CHECK(dem_bonds_install(s, -1, &nb) == DOLINE_OK && nb == 1);
  CHECK(dem_cycle(s, 1) == DOLINE_OK);
  if (add_after) {
    dem_material third;
    dem_material_default(&third);
    CHECK(dem_material_add(s, &third, NULL) == DOLINE_OK);
  }
  CHECK(dem_particle_fix(s, a, DEM_FIX_ALL) == DOLINE_OK && dem_particle_fix(s, b, DEM_FIX_ALL) == DOLINE_OK);
  CHECK(dem_particle_set_velocity(s, a, -1e-3, 0, 0) == DOLINE_OK);
  CHECK(dem_particle_set_velocity(s, b, 1e-3, 0, 0) == DOLINE_OK);
  double dt = 0.0;
  CHECK(dem_timestep(s, &dt) == DOLINE_OK);
  /* opening 2e-6 m: sigma ~ kbn u = 5e9 / 1 x 2e-6 = 1e4 Pa, 10 x weak, 1e-5 x strong */
  CHECK(dem_cycle(s, (int64_t)(2e-6 / 2e-3 / dt) + 1) == DOLINE_OK);
  int breaks = dem_breaks_count(s);
  dem_destroy(s);
  return breaks;
}

static void material_after_bonds(void)
{
  CHECK(pull_pair(0) == 0);
  CHECK(pull_pair(1) == 0); /* was 1: the bond read the weak pair's row of the new table */
}

static void density_scaling_free_disk(void)
{
  dem_material m;
  dem_material_default(&m);
  int mi, a, b;
  dem_sim *s = make(&m, &mi);
  CHECK(dem_set_gravity(s, 0, -9.81) == DOLINE_OK && dem_set_damping(s, 0.7) == DOLINE_OK);
  CHECK(dem_set_density_scaling(s, 1) == DOLINE_OK);
  dem_wall w = {-10, 0, 10, 0, 0, 0, 5e9, 0, 2.5, 0.5};
  CHECK(dem_wall_add(s, &w, NULL) == DOLINE_OK);
  CHECK(dem_particle_add(s, 0.0, 0.3, 0.3, mi, &a) == DOLINE_OK); /* on the floor */
  CHECK(dem_particle_add(s, 0.0, 2.0, 0.3, mi, &b) == DOLINE_OK); /* 1.4 m above it, alone */
  CHECK(dem_cycle(s, 3) == DOLINE_OK);
  dem_particle pb;
  CHECK(dem_particle_get(s, b, &pb) == DOLINE_OK);
  /* with its real mass it fell g dt^2 = 9.8 m in the first step; a self-contact's mass
   * moves it by g m / (k f^2) per step squared, here < 1e-6 m */
  CHECK(fabs(pb.y - 2.0) < 0.01 * 0.3);
  dem_destroy(s);
}

static void anneal_time_step(void)
{
  dem_material m;
  dem_material_default(&m);
  m.anneal = 1;
  int mi;
  dem_sim *s = make(&m, &mi);
  CHECK(dem_set_damping(s, 0.7) == DOLINE_OK);
  for (int k = 0; k < 10; k++) { /* a row of touching disks, fixed: no motion, no rebuild */
    int id;
    CHECK(dem_particle_add(s, 0.999 * k, 0, 0.5, mi, &id) == DOLINE_OK);
    CHECK(dem_particle_fix(s, id, DEM_FIX_ALL) == DOLINE_OK);
  }
  double dt0 = 0, dt1 = 0, dt2 = 0;
  CHECK(dem_timestep(s, &dt0) == DOLINE_OK);
  const int rb = dem_neighbor_rebuilds(s);
  CHECK(dem_cycle(s, 5) == DOLINE_OK && dem_bond_count(s) == 9);
  CHECK(dem_neighbor_rebuilds(s) == rb);
  CHECK(dem_timestep(s, &dt1) == DOLINE_OK);
  CHECK(dem_set_timestep(s, 0.0) == DOLINE_OK); /* marks the state dirty: a rebuild recomputes */
  CHECK(dem_timestep(s, &dt2) == DOLINE_OK);
  fprintf(stderr, "  annealing: dt %.6g s before, %.6g s after, %.6g s recomputed\n", dt0, dt1, dt2);
  CHECK(dt1 < dt0 && fabs(dt1 / dt2 - 1.0) < 1e-12); /* was dt1 = dt0 = 1.414 x dt2 */
  dem_destroy(s);
}

static void install_wide_gap(void)
{
  dem_material m;
  dem_material_default(&m);
  int mi, a, b, n = -1;
  dem_sim *s = make(&m, &mi);
  CHECK(dem_set_gap(s, 0.0) == DOLINE_OK && dem_set_skin(s, 0.1) == DOLINE_OK && dem_set_timestep(s, 1e-3) == DOLINE_OK);
  /* 0.14 m apart at the rebuild (not listed: gs + skin = 0.1), then 0.05 m: no rebuild is due */
  CHECK(dem_particle_add(s, 0.0, 0.0, 1.0, mi, &a) == DOLINE_OK && dem_particle_add(s, 2.14, 0.0, 1.0, mi, &b) == DOLINE_OK);
  CHECK(dem_cycle(s, 1) == DOLINE_OK);
  CHECK(dem_particle_set_velocity(s, a, 45.0, 0, 0) == DOLINE_OK && dem_particle_set_velocity(s, b, -45.0, 0, 0) == DOLINE_OK);
  CHECK(dem_cycle(s, 1) == DOLINE_OK);
  CHECK(dem_bonds_install(s, 0.1, &n) == DOLINE_OK && n == 1);
  dem_destroy(s);
}

static void snapshot_id_map(void)
{
  dem_material m;
  dem_material_default(&m);
  int mi;
  dem_sim *s = make(&m, &mi);
  for (int k = 0; k < 4; k++)
    CHECK(dem_particle_add(s, 3.0 * k, 0, 1.0, mi, NULL) == DOLINE_OK);
  CHECK(dem_cycle(s, 1) == DOLINE_OK);
  void *buf = NULL;
  size_t len = 0;
  CHECK(dem_snapshot_write_mem(s, &buf, &len) == DOLINE_OK);
  /* layout (dem/snapshot.c): magic 8, 18 int64, 13 doubles, e_kin_sync, then idx[next_id] */
  const size_t off = 8 + 18 * 8 + 13 * 8 + 8;
  const int bad[2] = {50000000, 0}; /* ID 0 past the particles; ID 1 onto ID 0's particle */
  for (int c = 0; buf && c < 2; c++) {
    unsigned char *b = malloc(len);
    memcpy(b, buf, len);
    memcpy(b + off + 4 * (size_t)c, &bad[c], 4);
    uint32_t crc = doline_crc32(0, b, len - 4);
    memcpy(b + len - 4, &crc, 4);
    dem_sim *t = (dem_sim *)1;
    CHECK(dem_snapshot_read_mem(&t, b, len, "crafted") == DOLINE_ECORRUPT && t == NULL);
    CHECK(strstr(doline_errmsg(), "ID map") != NULL);
    free(b);
  }
  dem_sim *t = NULL; /* the untouched one still loads */
  CHECK(dem_snapshot_read_mem(&t, buf, len, "good") == DOLINE_OK && dem_particle_count(t) == 4);
  dem_destroy(t);
  free(buf);
  dem_destroy(s);
}

static void wall_strain_energy(void)
{
  dem_material m;
  dem_material_default(&m);
  m.damp_n = 0.5;
  int mi, a;
  dem_sim *s = make(&m, &mi);
  dem_wall w = {-5, 0, 5, 0, 0, 0, 5e9, 0, 2.5, 0.0};
  int wi;
  CHECK(dem_wall_add(s, &w, &wi) == DOLINE_OK);
  CHECK(dem_particle_add(s, 0.0, 0.499, 0.5, mi, &a) == DOLINE_OK); /* 1 mm into the wall */
  CHECK(dem_particle_fix(s, a, DEM_FIX_ALL) == DOLINE_OK);
  CHECK(dem_particle_set_velocity(s, a, 0, -0.1, 0) == DOLINE_OK); /* pressing on: the dashpot acts */
  CHECK(dem_set_timestep(s, 1e-6) == DOLINE_OK);
  CHECK(dem_cycle(s, 1) == DOLINE_OK);
  dem_particle p;
  dem_energy e;
  CHECK(dem_particle_get(s, a, &p) == DOLINE_OK && dem_energies(s, &e) == DOLINE_OK);
  const double ov = 0.5 - p.y, kn = 2.0 * w.emod; /* dem_wall_kn: 2 E_w t */
  const double want = 0.5 * kn * ov * ov;
  fprintf(stderr, "  wall contact: strain energy %.6g J, 1/2 kn ov^2 %.6g J\n", e.strain_contact, want);
  CHECK(fabs(e.strain_contact - want) <= 1e-12 * want);
  dem_destroy(s);
}

int main(void)
{
  nan_position();
  setters();
  material_after_bonds();
  density_scaling_free_disk();
  anneal_time_step();
  install_wide_gap();
  snapshot_id_map();
  wall_strain_energy();
  return check_report("test_dem_guards");
}
