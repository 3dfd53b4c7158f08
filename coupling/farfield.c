/* The far field of the hybrid: the BEM box minus the DEM patch, its interface operator K,
 * the interface polyline for the transfer, and the far-field surface for a given u_I
 * (doline/coupling.h, "The hybrid driver"). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "doline/coupling.h"
#include "doline/io.h"

struct cpl_farfield {
  bem_ground gd;
  bem_model *model;
  bem_ground_info info;
  bem_operator *op;
  size_t m;            /* interface nodes */
  size_t nparts;       /* interface parts of the operator, id order */
  int *parts;
  size_t *part_off;    /* first operator node of each part */
  double *poly;        /* 2 m: node positions in polyline order */
  int *order;          /* polyline position -> operator node */
  double *vbuf;        /* scratch: values of one part */
  double t_build;
};

void cpl_farfield_destroy(cpl_farfield *ff)
{
  if (!ff)
    return;
  bem_operator_destroy(ff->op);
  bem_model_destroy(ff->model);
  free(ff->parts);
  free(ff->part_off);
  free(ff->poly);
  free(ff->order);
  free(ff->vbuf);
  free(ff);
}

/* Arclength along the U-shaped interface: down the left side, along the bottom, up the right. */
static double poly_s(const bem_ground *gd, double x, double y)
{
  double D = -gd->patch_y0, W = gd->patch_x1 - gd->patch_x0, tol = 1e-6 * (D + W);
  if (fabs(x - gd->patch_x0) < tol && y > gd->patch_y0 + tol)
    return -y;
  if (fabs(x - gd->patch_x1) < tol && y > gd->patch_y0 + tol)
    return D + W + (y - gd->patch_y0);
  return D + (x - gd->patch_x0);
}

typedef struct skey {
  double s;
  int node;
} skey;

static int cmp_skey(const void *a, const void *b)
{
  double x = ((const skey *)a)->s, y = ((const skey *)b)->s;
  return x < y ? -1 : x > y ? 1 : 0;
}

static int cmp_int(const void *a, const void *b)
{
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

int cpl_farfield_create(const bem_ground *gd, cpl_farfield **out)
{
  if (!gd || !out)
    return doline_error(DOLINE_EINVAL, "cpl_farfield_create: NULL argument");
  *out = NULL;
  if (!gd->has_patch || gd->mesh_patch || gd->has_cavity)
    return doline_error(DOLINE_EINVAL, "cpl_farfield_create: the ground needs has_patch = 1, mesh_patch = 0 and "
                        "no cavity (the cavity is in the DEM patch)");
  double t0 = doline_clock_seconds();
  cpl_farfield *ff = calloc(1, sizeof *ff);
  if (!ff)
    return doline_error(DOLINE_ENOMEM, "cpl_farfield_create: no memory");
  ff->gd = *gd;
  int rc = bem_ground_model(gd, &ff->model, &ff->info);
  if (!rc)
    rc = bem_operator_create_set(ff->model, ff->info.nfar, ff->info.far, &ff->op);
  if (rc) {
    cpl_farfield_destroy(ff);
    return doline_error_prefix(rc, "cpl_farfield_create: ");
  }
  ff->m = bem_operator_size(ff->op) / 2;
  /* The operator's coupling surface: the interface parts in id order (bem.h). */
  ff->nparts = ff->info.ninterface;
  ff->parts = malloc((ff->nparts ? ff->nparts : 1) * sizeof *ff->parts);
  ff->part_off = malloc((ff->nparts + 1) * sizeof *ff->part_off);
  ff->poly = malloc(2 * ff->m * sizeof *ff->poly);
  ff->order = malloc(ff->m * sizeof *ff->order);
  skey *keys = malloc(ff->m * sizeof *keys);
  if (!ff->parts || !ff->part_off || !ff->poly || !ff->order || !keys) {
    free(keys);
    cpl_farfield_destroy(ff);
    return doline_error(DOLINE_ENOMEM, "cpl_farfield_create: no memory");
  }
  memcpy(ff->parts, ff->info.interface, ff->nparts * sizeof *ff->parts);
  qsort(ff->parts, ff->nparts, sizeof *ff->parts, cmp_int);
  size_t off = 0, maxn = 0;
  for (size_t k = 0; k < ff->nparts; k++) {
    ff->part_off[k] = off;
    size_t nn = bem_model_part_nodes(ff->model, ff->parts[k]);
    off += nn;
    maxn = nn > maxn ? nn : maxn;
  }
  ff->part_off[ff->nparts] = off;
  const double *nodes = bem_operator_nodes(ff->op);
  rc = off == ff->m ? DOLINE_OK
                    : doline_error(DOLINE_EINVAL, "cpl_farfield_create: interface parts have %zu nodes, the operator %zu",
                                   off, ff->m);
  for (size_t k = 0; k < ff->nparts && !rc; k++)
    for (size_t i = 0; i < ff->part_off[k + 1] - ff->part_off[k]; i++) {
      double xy[2], nrm[2];
      size_t g = ff->part_off[k] + i;
      bem_model_node(ff->model, ff->parts[k], i, xy, nrm);
      if (hypot(xy[0] - nodes[2 * g], xy[1] - nodes[2 * g + 1]) > 1e-9 * gd->width)
        rc = doline_error(DOLINE_EINVAL, "cpl_farfield_create: operator node %zu is not node %zu of part %d", g, i,
                          ff->parts[k]);
    }
  for (size_t g = 0; g < ff->m; g++) {
    keys[g].s = poly_s(gd, nodes[2 * g], nodes[2 * g + 1]);
    keys[g].node = (int)g;
  }
  qsort(keys, ff->m, sizeof *keys, cmp_skey);
  for (size_t k = 0; k < ff->m; k++) {
    ff->order[k] = keys[k].node;
    ff->poly[2 * k] = nodes[2 * keys[k].node];
    ff->poly[2 * k + 1] = nodes[2 * keys[k].node + 1];
  }
  free(keys);
  ff->vbuf = malloc(2 * (maxn ? maxn : 1) * sizeof *ff->vbuf);
  if (!rc && !ff->vbuf)
    rc = doline_error(DOLINE_ENOMEM, "cpl_farfield_create: no memory");
  if (rc) {
    cpl_farfield_destroy(ff);
    return rc;
  }
  ff->t_build = doline_clock_seconds() - t0;
  *out = ff;
  return DOLINE_OK;
}

size_t cpl_farfield_size(const cpl_farfield *ff) { return 2 * ff->m; }
size_t cpl_farfield_node_count(const cpl_farfield *ff) { return ff->m; }
double cpl_farfield_build_time(const cpl_farfield *ff) { return ff->t_build; }
const bem_operator *cpl_farfield_operator(const cpl_farfield *ff) { return ff->op; }
const bem_ground *cpl_farfield_ground(const cpl_farfield *ff) { return &ff->gd; }
const double *cpl_farfield_polyline(const cpl_farfield *ff) { return ff->poly; }
const int *cpl_farfield_polyline_order(const cpl_farfield *ff) { return ff->order; }

int cpl_farfield_surface(cpl_farfield *ff, const double *u_I, const double *x, size_t n, double *u)
{
  if (!ff || !u_I || (n && (!x || !u)))
    return doline_error(DOLINE_EINVAL, "cpl_farfield_surface: NULL argument");
  for (size_t i = 0; i < n; i++)
    if (x[i] > ff->gd.patch_x0 && x[i] < ff->gd.patch_x1)
      return doline_error(DOLINE_EINVAL, "cpl_farfield_surface: x = %g m lies inside the patch [%g, %g] m", x[i],
                          ff->gd.patch_x0, ff->gd.patch_x1);
  int rc = DOLINE_OK;
  for (size_t k = 0; k < ff->nparts && !rc; k++) {
    size_t nn = ff->part_off[k + 1] - ff->part_off[k];
    memcpy(ff->vbuf, u_I + 2 * ff->part_off[k], 2 * nn * sizeof *ff->vbuf);
    rc = bem_model_set_values(ff->model, ff->parts[k], ff->vbuf);
  }
  bem_solution *sol = NULL;
  if (!rc)
    rc = bem_solve(ff->model, &sol);
  double *xy = rc ? NULL : malloc(2 * (n ? n : 1) * sizeof *xy);
  if (!rc && !xy)
    rc = doline_error(DOLINE_ENOMEM, "cpl_farfield_surface: no memory");
  if (!rc) {
    for (size_t i = 0; i < n; i++) {
      xy[2 * i] = x[i];
      xy[2 * i + 1] = 0.0;
    }
    rc = bem_solution_displacement(sol, -1, n, xy, u);
  }
  free(xy);
  bem_solution_destroy(sol);
  return rc;
}
