/* HDF5 snapshots read back exactly what the engine holds; the XDMF sidecar names every
 * dataset with its true dimensions. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "doline/dem_output.h"

int main(void)
{
  char dir[] = "/tmp/doline-snapXXXXXX";
  if (!mkdtemp(dir))
    return 1;
  char h5path[256], xpath[256];
  snprintf(h5path, sizeof h5path, "%s/run.h5", dir);
  snprintf(xpath, sizeof xpath, "%s/run.xdmf", dir);

  /* A bonded row of 6 touching disks, the last ones displaced and spinning. */
  dem_sim *sim = NULL;
  dem_material mat;
  dem_material_default(&mat);
  int m, ids[6];
  CHECK(dem_create(&sim) == DOLINE_OK && dem_material_add(sim, &mat, &m) == DOLINE_OK);
  for (int i = 0; i < 6; i++)
    CHECK(dem_particle_add(sim, 0.64 * i, 0.0, 0.32, m, &ids[i]) == DOLINE_OK);
  int nb = 0;
  CHECK(dem_bonds_install(sim, 1e-3, &nb) == DOLINE_OK);
  CHECK(nb == 5);
  double x0[6], y0[6];
  for (int i = 0; i < 6; i++) {
    x0[i] = 0.64 * i;
    y0[i] = 0.0;
  }
  CHECK(dem_particle_set_velocity(sim, ids[5], 0.0, 1e-3, 0.01) == DOLINE_OK);
  CHECK(dem_cycle(sim, 20) == DOLINE_OK);

  doline_h5 *h = NULL;
  CHECK(doline_h5_create(h5path, &h) == DOLINE_OK);
  dem_snapshot_ref ref = {6, ids, x0, y0};
  CHECK(dem_h5_write_snapshot(sim, h, "/snapshots/000001", &ref) == DOLINE_OK);
  CHECK(dem_h5_write_snapshot(sim, h, "/snapshots/000001", NULL) == DOLINE_EINVAL);
  const char *groups[1] = {"/snapshots/000001"};
  CHECK(dem_xdmf_write(h, "run.h5", xpath, groups, 1) == DOLINE_OK);
  CHECK(doline_h5_close(h) == DOLINE_OK);

  /* Read back: positions, displacements, radii and bonds equal the engine's state. */
  CHECK(doline_h5_open(h5path, 0, &h) == DOLINE_OK);
  double *xy = NULL, *u = NULL, *rad = NULL, *bf = NULL;
  int64_t *id = NULL, *bonds = NULL;
  int rank;
  size_t dims[2];
  CHECK(doline_h5_read_double(h, "/snapshots/000001/xy", &rank, dims, &xy) == DOLINE_OK);
  CHECK(rank == 2 && dims[0] == 6 && dims[1] == 2);
  CHECK(doline_h5_read_double(h, "/snapshots/000001/displacement", NULL, NULL, &u) == DOLINE_OK);
  CHECK(doline_h5_read_double(h, "/snapshots/000001/radius", NULL, NULL, &rad) == DOLINE_OK);
  CHECK(doline_h5_read_int64(h, "/snapshots/000001/id", NULL, NULL, &id) == DOLINE_OK);
  CHECK(doline_h5_read_int64(h, "/snapshots/000001/bonds", &rank, dims, &bonds) == DOLINE_OK);
  CHECK(rank == 2 && dims[0] == 5 && dims[1] == 2);
  CHECK(doline_h5_read_double(h, "/snapshots/000001/bond_force", &rank, dims, &bf) == DOLINE_OK);
  double err = 0;
  for (int i = 0; i < 6 && xy && u && rad && id; i++) {
    dem_particle p;
    CHECK(dem_particle_get(sim, (int)id[i], &p) == DOLINE_OK);
    err = fmax(err, fabs(xy[2 * i] - p.x) + fabs(xy[2 * i + 1] - p.y) + fabs(rad[i] - p.r));
    err = fmax(err, fabs(u[2 * i] - (p.x - x0[i])) + fabs(u[2 * i + 1] - (p.y - y0[i])));
  }
  CHECK(err == 0.0); /* stored bit for bit */
  CHECK(u && fabs(u[11]) > 0); /* the last disk moved */
  dem_bond_info bi[5];
  int got = 0;
  CHECK(dem_bonds_get(sim, bi, 5, &got) == DOLINE_OK && got == 5);
  for (int k = 0; k < got && bonds && bf && id; k++) {
    CHECK(id[bonds[2 * k]] == bi[k].id_a && id[bonds[2 * k + 1]] == bi[k].id_b);
    CHECK(bf[3 * k] == bi[k].fn && bf[3 * k + 2] == bi[k].moment);
  }
  char *t = NULL;
  CHECK(doline_h5_get_attr(h, "/snapshots/000001", "time", &t) == DOLINE_OK);
  CHECK(t && fabs(atof(t) - dem_time(sim)) <= 1e-15 * dem_time(sim));
  free(t);
  free(xy); free(u); free(rad); free(bf); free(id); free(bonds);
  doline_h5_close(h);

  /* The XDMF names the datasets with the stored shapes. */
  FILE *f = fopen(xpath, "r");
  char buf[16384] = {0};
  CHECK(f != NULL);
  if (f) {
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
  }
  CHECK(strstr(buf, "<Xdmf Version=\"3.0\">") != NULL);
  CHECK(strstr(buf, "Dimensions=\"6 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">run.h5:/snapshots/000001/xy") != NULL);
  CHECK(strstr(buf, "TopologyType=\"Polyline\" NumberOfElements=\"5\" NodesPerElement=\"2\"") != NULL);
  CHECK(strstr(buf, "run.h5:/snapshots/000001/displacement") != NULL);
  CHECK(strstr(buf, "</Xdmf>") != NULL);
  dem_destroy(sim);
  unlink(h5path);
  unlink(xpath);
  rmdir(dir);
  return check_report("test_dem_snapshot_h5");
}
