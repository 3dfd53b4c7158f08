/* Particle snapshots in HDF5 and their XDMF sidecar (see doline/dem_output.h). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "doline/dem_output.h"

/* Index of id in the ascending array ids[n], or -1. */
static int find_id(const int *ids, int n, int id)
{
  int lo = 0, hi = n - 1;
  while (lo <= hi) {
    int mid = lo + (hi - lo) / 2;
    if (ids[mid] == id)
      return mid;
    if (ids[mid] < id)
      lo = mid + 1;
    else
      hi = mid - 1;
  }
  return -1;
}

typedef struct snap_buf {
  int *ids;
  int64_t *i64;
  double *a, *b, *pair;
  dem_bond_info *bonds;
} snap_buf;

static void snap_free(snap_buf *s)
{
  free(s->ids);
  free(s->i64);
  free(s->a);
  free(s->b);
  free(s->pair);
  free(s->bonds);
}

static int write_pair(doline_h5 *h, const char *g, const char *name, size_t n, const double *a,
                      const double *b, double *pair, const char *unit)
{
  char path[512];
  snprintf(path, sizeof path, "%s/%s", g, name);
  for (size_t i = 0; i < n; i++) {
    pair[2 * i] = a[i];
    pair[2 * i + 1] = b[i];
  }
  size_t dims[2] = {n, 2};
  return doline_h5_write_double(h, path, 2, dims, pair, unit);
}

static int write_field(doline_h5 *h, const dem_sim *sim, const char *g, const char *name,
                       dem_field f, const snap_buf *s, size_t n, const char *unit)
{
  char path[512];
  snprintf(path, sizeof path, "%s/%s", g, name);
  int rc = dem_get_field(sim, f, (int)n, s->ids, s->a);
  if (!rc)
    rc = doline_h5_write_double(h, path, 1, &n, s->a, unit);
  return rc;
}

static int write_pair_fields(doline_h5 *h, const dem_sim *sim, const char *g, const char *name,
                             dem_field fa, dem_field fb, snap_buf *s, size_t n, const char *unit)
{
  int rc = dem_get_field(sim, fa, (int)n, s->ids, s->a);
  if (!rc)
    rc = dem_get_field(sim, fb, (int)n, s->ids, s->b);
  if (!rc)
    rc = write_pair(h, g, name, n, s->a, s->b, s->pair, unit);
  return rc;
}

static int write_bonds(doline_h5 *h, const char *g, snap_buf *s, size_t n, int nb)
{
  char path[512];
  size_t m = (size_t)nb, d2[2] = {m, 2}, d3[2] = {m, 3};
  int64_t *rows = malloc((2 * m + 1) * sizeof *rows);
  double *f = malloc((3 * m + 1) * sizeof *f), *sig = malloc((m + 1) * sizeof *sig);
  int rc = rows && f && sig ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "snapshot: no memory for %d bonds", nb);
  for (size_t k = 0; k < m && !rc; k++) {
    int ra = find_id(s->ids, (int)n, s->bonds[k].id_a), rb = find_id(s->ids, (int)n, s->bonds[k].id_b);
    if (ra < 0 || rb < 0)
      rc = doline_error(DOLINE_EINVAL, "snapshot: bond %d-%d names a missing particle", s->bonds[k].id_a,
                        s->bonds[k].id_b);
    rows[2 * k] = ra;
    rows[2 * k + 1] = rb;
    f[3 * k] = s->bonds[k].fn;
    f[3 * k + 1] = s->bonds[k].fs;
    f[3 * k + 2] = s->bonds[k].moment;
    sig[k] = s->bonds[k].sigma;
  }
  if (!rc) {
    snprintf(path, sizeof path, "%s/bonds", g);
    rc = doline_h5_write_int64(h, path, 2, d2, rows, "1");
  }
  if (!rc) {
    snprintf(path, sizeof path, "%s/bond_force", g);
    rc = doline_h5_write_double(h, path, 2, d3, f, "N, N, N m");
  }
  if (!rc) {
    snprintf(path, sizeof path, "%s/bond_sigma", g);
    rc = doline_h5_write_double(h, path, 1, &m, sig, "Pa");
  }
  free(rows);
  free(f);
  free(sig);
  return rc;
}

int dem_h5_write_snapshot(const dem_sim *sim, doline_h5 *h, const char *group,
                          const dem_snapshot_ref *ref)
{
  if (!sim || !h || !group)
    return doline_error(DOLINE_EINVAL, "dem_h5_write_snapshot: NULL argument");
  if (doline_h5_exists(h, group) == 1)
    return doline_error(DOLINE_EINVAL, "dem_h5_write_snapshot: group %s exists already", group);
  int np = dem_particle_count(sim), nb = dem_bond_count(sim);
  size_t n = (size_t)np, cap = n ? n : 1;
  snap_buf s = {0};
  s.ids = malloc(cap * sizeof *s.ids);
  s.i64 = malloc(cap * sizeof *s.i64);
  s.a = malloc(cap * sizeof *s.a);
  s.b = malloc(cap * sizeof *s.b);
  s.pair = malloc(2 * cap * sizeof *s.pair);
  s.bonds = malloc((size_t)(nb ? nb : 1) * sizeof *s.bonds);
  int rc = s.ids && s.i64 && s.a && s.b && s.pair && s.bonds
               ? DOLINE_OK
               : doline_error(DOLINE_ENOMEM, "dem_h5_write_snapshot: no memory for %d particles", np);
  if (!rc)
    rc = dem_particle_ids(sim, s.ids);
  if (!rc)
    rc = doline_h5_create_group(h, group);
  char path[512];
  if (!rc) {
    for (size_t i = 0; i < n; i++)
      s.i64[i] = s.ids[i];
    snprintf(path, sizeof path, "%s/id", group);
    rc = doline_h5_write_int64(h, path, 1, &n, s.i64, "1");
  }
  if (!rc)
    rc = write_pair_fields(h, sim, group, "xy", DEM_X, DEM_Y, &s, n, "m");
  if (!rc)
    rc = write_pair_fields(h, sim, group, "v", DEM_VX, DEM_VY, &s, n, "m/s");
  if (!rc)
    rc = write_field(h, sim, group, "theta", DEM_THETA, &s, n, "rad");
  if (!rc)
    rc = write_field(h, sim, group, "omega", DEM_OMEGA, &s, n, "rad/s");
  if (!rc)
    rc = write_field(h, sim, group, "radius", DEM_RADIUS, &s, n, "m");
  for (size_t i = 0; i < n && !rc; i++) {
    dem_particle p;
    rc = dem_particle_get(sim, s.ids[i], &p);
    s.i64[i] = p.material;
  }
  if (!rc) {
    snprintf(path, sizeof path, "%s/material", group);
    rc = doline_h5_write_int64(h, path, 1, &n, s.i64, "1");
  }
  if (!rc && ref) {
    rc = dem_get_field(sim, DEM_X, np, s.ids, s.a);
    if (!rc)
      rc = dem_get_field(sim, DEM_Y, np, s.ids, s.b);
    for (size_t i = 0; i < n && !rc; i++) {
      int k = find_id(ref->ids, ref->n, s.ids[i]);
      s.a[i] = k < 0 ? NAN : s.a[i] - ref->x[k];
      s.b[i] = k < 0 ? NAN : s.b[i] - ref->y[k];
    }
    if (!rc)
      rc = write_pair(h, group, "displacement", n, s.a, s.b, s.pair, "m");
  }
  int got = 0;
  if (!rc)
    rc = dem_bonds_get(sim, s.bonds, nb, &got);
  if (!rc)
    rc = write_bonds(h, group, &s, n, got);
  char val[64];
  if (!rc) {
    snprintf(val, sizeof val, "%.17g", dem_time(sim));
    rc = doline_h5_set_attr(h, group, "time", val);
  }
  if (!rc) {
    snprintf(val, sizeof val, "%lld", (long long)dem_step(sim));
    rc = doline_h5_set_attr(h, group, "step", val);
  }
  if (!rc) {
    snprintf(val, sizeof val, "%d", np);
    rc = doline_h5_set_attr(h, group, "particles", val);
  }
  if (!rc) {
    snprintf(val, sizeof val, "%d", got);
    rc = doline_h5_set_attr(h, group, "bonds", val);
  }
  snap_free(&s);
  return rc;
}

/* One <DataItem> of an HDF5 dataset. */
static void data_item(FILE *f, const char *h5, const char *g, const char *name, size_t rows,
                      size_t cols, const char *type)
{
  if (cols > 1)
    fprintf(f, "        <DataItem Dimensions=\"%zu %zu\" NumberType=\"%s\" Precision=\"8\" Format=\"HDF\">%s:%s/%s</DataItem>\n",
            rows, cols, type, h5, g, name);
  else
    fprintf(f, "        <DataItem Dimensions=\"%zu\" NumberType=\"%s\" Precision=\"8\" Format=\"HDF\">%s:%s/%s</DataItem>\n",
            rows, type, h5, g, name);
}

static void attribute(FILE *f, const char *h5, const char *g, const char *name, size_t n,
                      size_t cols, const char *type, const char *center)
{
  fprintf(f, "      <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"%s\">\n", name,
          cols == 1 ? "Scalar" : "Vector", center);
  data_item(f, h5, g, name, n, cols, type);
  fprintf(f, "      </Attribute>\n");
}

int dem_xdmf_write(doline_h5 *h, const char *h5_name, const char *xdmf_path,
                   const char *const *groups, size_t ngroups)
{
  if (!h || !h5_name || !xdmf_path || (!groups && ngroups))
    return doline_error(DOLINE_EINVAL, "dem_xdmf_write: NULL argument");
  doline_atomic *a = NULL;
  int rc = doline_atomic_begin(xdmf_path, &a, NULL);
  if (rc)
    return rc;
  FILE *f = doline_atomic_stream(a);
  fprintf(f, "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
             "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
  for (size_t s = 0; s < ngroups && !rc; s++) {
    const char *g = groups[s];
    int rank;
    size_t dims[2] = {0, 0}, bdims[2] = {0, 0};
    char *time = NULL;
    char path[512];
    snprintf(path, sizeof path, "%s/xy", g);
    rc = doline_h5_shape(h, path, &rank, dims);
    if (!rc) {
      snprintf(path, sizeof path, "%s/bonds", g);
      rc = doline_h5_shape(h, path, &rank, bdims);
    }
    if (!rc)
      rc = doline_h5_get_attr(h, g, "time", &time);
    if (rc)
      break;
    size_t n = dims[0];
    snprintf(path, sizeof path, "%s/displacement", g);
    int has_disp = doline_h5_exists(h, path) == 1;
    fprintf(f, "      <Grid Name=\"%s\" GridType=\"Tree\">\n        <Time Value=\"%s\"/>\n", g, time);
    free(time);
    fprintf(f, "    <Grid Name=\"disks\" GridType=\"Uniform\">\n"
               "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%zu\" NodesPerElement=\"1\"/>\n"
               "      <Geometry GeometryType=\"XY\">\n", n);
    data_item(f, h5_name, g, "xy", n, 2, "Float");
    fprintf(f, "      </Geometry>\n");
    attribute(f, h5_name, g, "id", n, 1, "Int", "Node");
    attribute(f, h5_name, g, "radius", n, 1, "Float", "Node");
    attribute(f, h5_name, g, "material", n, 1, "Int", "Node");
    attribute(f, h5_name, g, "theta", n, 1, "Float", "Node");
    attribute(f, h5_name, g, "omega", n, 1, "Float", "Node");
    attribute(f, h5_name, g, "v", n, 2, "Float", "Node");
    if (has_disp)
      attribute(f, h5_name, g, "displacement", n, 2, "Float", "Node");
    fprintf(f, "    </Grid>\n");
    if (bdims[0] > 0) {
      fprintf(f, "    <Grid Name=\"bonds\" GridType=\"Uniform\">\n"
                 "      <Topology TopologyType=\"Polyline\" NumberOfElements=\"%zu\" NodesPerElement=\"2\">\n",
              bdims[0]);
      data_item(f, h5_name, g, "bonds", bdims[0], 2, "Int");
      fprintf(f, "      </Topology>\n      <Geometry GeometryType=\"XY\">\n");
      data_item(f, h5_name, g, "xy", n, 2, "Float");
      fprintf(f, "      </Geometry>\n");
      attribute(f, h5_name, g, "bond_sigma", bdims[0], 1, "Float", "Cell");
      fprintf(f, "    </Grid>\n");
    }
    fprintf(f, "      </Grid>\n");
  }
  fprintf(f, "    </Grid>\n  </Domain>\n</Xdmf>\n");
  if ((fflush(f) != 0 || ferror(f)) && !rc)
    rc = doline_error(DOLINE_EIO, "dem_xdmf_write: error writing %s", xdmf_path);
  if (rc) {
    doline_atomic_abort(a);
    return rc;
  }
  return doline_atomic_commit(a);
}
