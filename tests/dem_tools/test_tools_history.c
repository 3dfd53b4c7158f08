/* Histories (named columns, a row per call), trackers (markers, the surface particle line,
 * displacements, deleted particles; a loose grain on a bonded ground skipped), extensometer
 * strain, the topographic profile: each against values set by hand. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_measure.h"

int main(void)
{
  dem_history *h;
  CHECK(dem_history_create(&h) == DOLINE_OK);
  const char *n1[] = {"step", "ratio"}, *n2[] = {"ratio", "uy"};
  double v1[] = {10, 1e-3}, v2[] = {2e-4, -0.5};
  for (int k = 0; k < 100; k++) {
    v1[0] = k;
    CHECK(dem_history_append(h, 2, n1, v1) == DOLINE_OK);
  }
  CHECK(dem_history_append(h, 2, n2, v2) == DOLINE_OK);
  CHECK(dem_history_rows(h) == 101 && dem_history_columns(h) == 3);
  const double *st = dem_history_column(h, "step"), *uy = dem_history_column(h, "uy");
  const double *ra = dem_history_column(h, "ratio");
  CHECK(st && uy && ra);
  CHECK(st[99] == 99 && isnan(st[100]) && isnan(uy[0]) && uy[100] == -0.5 && ra[100] == 2e-4);
  CHECK(dem_history_column(h, "nope") == NULL);
  const char *dup[] = {"a", "a"};
  CHECK(dem_history_append(h, 2, dup, v1) == DOLINE_EINVAL);
  dem_history_destroy(h);

  dem_sim *s;
  dem_material m;
  dem_material_default(&m);
  dem_create(&s);
  dem_material_add(s, &m, NULL);
  int id[6];
  /* a row of disks, one higher at x = 2 */
  for (int k = 0; k < 5; k++)
    dem_particle_add(s, 1.0 * k, k == 2 ? 1.0 : 0.5, 0.5, 0, &id[k]);
  dem_particle_add(s, 2.0, 0.0, 0.5, 0, &id[5]);
  double prof[5];
  CHECK(dem_surface_profile(s, -0.5, 4.5, 5, prof) == DOLINE_OK);
  CHECK_NEAR(prof[0], 1.0, 1e-12);
  CHECK_NEAR(prof[2], 1.5, 1e-12);
  {
    /* heights at points in any order: on the raised disk's flank, between two disks, outside */
    double hx[4] = {2.3, 0.5, -2.0, 0.0}, hy[4];
    CHECK(dem_surface_height(s, 4, hx, hy) == DOLINE_OK);
    CHECK_NEAR(hy[0], 1.0 + sqrt(0.25 - 0.09), 1e-12); /* disk at (2, 1), R 0.5 */
    CHECK_NEAR(hy[1], 0.5, 1e-12);                      /* where the disks at x 0 and 1 touch */
    CHECK(isnan(hy[2]));
    CHECK_NEAR(hy[3], 1.0, 1e-12);
    for (int k = 0; k < 5; k++) { /* the bin centres give dem_surface_profile's values */
      double xk = (double)k, yk;
      CHECK(dem_surface_height(s, 1, &xk, &yk) == DOLINE_OK);
      CHECK_NEAR(yk, prof[k], 1e-12);
    }
  }
  dem_tracker *line;
  CHECK(dem_tracker_create_surface(s, -0.5, 4.5, 5, &line) == DOLINE_OK);
  CHECK(dem_tracker_ids(line)[2] == id[2] && dem_tracker_size(line) == 5);
  dem_particle_set_position(s, id[2], 2.1, 0.7, 0.0);
  double ux[5], uyy[5];
  int gone = 0;
  dem_particles_delete(s, 1, &id[4]);
  CHECK(dem_tracker_get(line, s, NULL, NULL, ux, uyy, &gone) == DOLINE_OK);
  CHECK_NEAR(ux[2], 0.1, 1e-12);
  CHECK_NEAR(uyy[2], -0.3, 1e-12);
  CHECK(gone == 1 && isnan(uyy[4]));
  {
    /* the deformed free surface: the raised disk of bin 2 (now at (2.1, 0.7)) deleted, its slot's
     * uy is the ground's drop above its reference x = 2.1: from its own top 1.2 to the flank of
     * the disk under it, sqrt(0.25 - 0.01) */
    double top0[5], uxs[5], uys[5];
    dem_tracker_reset(line, s);
    CHECK(dem_tracker_surface_tops(line, s, top0) == DOLINE_OK);
    CHECK_NEAR(top0[2], 1.2, 1e-12);
    dem_particles_delete(s, 1, &id[2]);
    CHECK(dem_tracker_get_surface(line, s, top0, uxs, uys, &gone) == DOLINE_OK);
    CHECK(gone == 2 && isnan(uxs[2]) && isnan(uys[4]));
    CHECK_NEAR(uys[2], sqrt(0.24) - 1.2, 1e-12);
    CHECK_NEAR(uys[0], 0.0, 1e-12);
    double nx = NAN, ny = 0.0; /* an empty slot's NAN abscissa gives NAN */
    CHECK(dem_surface_height(s, 1, &nx, &ny) == DOLINE_OK && isnan(ny));
  }
  dem_tracker_destroy(line);
  dem_tracker *mk;
  double pts[2] = {0.1, 0.45};
  CHECK(dem_tracker_create_near(s, 1, pts, &mk) == DOLINE_OK);
  CHECK(dem_tracker_ids(mk)[0] == id[0]);
  dem_tracker_destroy(mk);
  dem_extensometer e;
  CHECK(dem_extensometer_init(s, id[0], id[1], &e) == DOLINE_OK);
  dem_particle_set_position(s, id[1], 1.02, 0.5, 0.0);
  double eps, len;
  CHECK(dem_extensometer_strain(s, &e, &eps, &len) == DOLINE_OK);
  CHECK_NEAR(eps, 0.02, 1e-12);
  CHECK_NEAR(len, 0.02, 1e-12);
  CHECK(dem_extensometer_strain(s, &(dem_extensometer){id[0], id[4], 1, 1, 0}, &eps, NULL) ==
        DOLINE_EINVAL);
  dem_destroy(s);

  /* the surface line over a bonded ground skips a loose (unbonded) grain on top: a bonded
   * row of touching disks, one more disk set on the middle one after the bonding (the
   * unbonded row checked above kept its highest disk, the raised one) */
  {
    dem_sim *g;
    dem_create(&g);
    dem_material_add(g, &m, NULL);
    int row[5], loose = -1, nb = 0;
    for (int k = 0; k < 5; k++)
      dem_particle_add(g, 1.0 * k, 0.5, 0.5, 0, &row[k]);
    dem_set_gap(g, 1e-6);
    CHECK(dem_bonds_install(g, -1.0, &nb) == DOLINE_OK && nb == 4);
    dem_particle_add(g, 2.0, 1.5, 0.5, 0, &loose);
    int nbond[6];
    CHECK(dem_particle_bond_counts(g, 6, nbond) == DOLINE_OK); /* ascending IDs: the row, then the loose disk */
    CHECK(nbond[0] == 1 && nbond[1] == 2 && nbond[2] == 2 && nbond[3] == 2 && nbond[4] == 1 && nbond[5] == 0);
    CHECK(dem_particle_bond_counts(g, 5, nbond) == DOLINE_EINVAL);
    dem_tracker *gl;
    CHECK(dem_tracker_create_surface(g, -0.5, 4.5, 5, &gl) == DOLINE_OK);
    printf("surface line over a bonded row with a loose disk on bin 2: bin 2 tracks %d (row %d, loose %d)\n",
           dem_tracker_ids(gl)[2], row[2], loose);
    CHECK(dem_tracker_ids(gl)[2] == row[2]);
    CHECK(dem_tracker_ids(gl)[0] == row[0] && dem_tracker_ids(gl)[4] == row[4]);
    dem_tracker_destroy(gl);
    dem_destroy(g);
  }
  return check_report("test_tools_history");
}
