/* Layered ground box builder: horizontal layers, an optional patch cut out at the surface
 * (the hybrid's DEM patch) and an optional cavity.
 *
 * The box is cut into a grid of cells by the layer bottoms, the patch bottom and the patch
 * sides. Each cell is far field (a layer), patch, or outside; far-field cells of one layer
 * that touch form one region (likewise patch cells when the patch is meshed). Every cell
 * edge between two different regions, or between a region and the outside / an unmeshed
 * patch, becomes one part, so corners and junctions are always part ends (semi-
 * discontinuous nodes there). Orientation: a part runs +x (horizontal) or +y (vertical);
 * the cell above / to the left of it lies on its left (side +1). */
#define _POSIX_C_SOURCE 200809L
#include "bem_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define OUTSIDE (-2)
#define UNMESHED (-1)

void bem_ground_defaults(bem_ground *gd)
{
  if (!gd)
    return;
  memset(gd, 0, sizeof *gd);
  gd->width = 400.0;
  gd->height = 400.0;
  gd->nlayers = 1;
  gd->y_bottom[0] = -400.0;
  gd->mat[0] = (bem_material){5e9, 0.39, 2100.0, 0.26};
  gd->g = 9.81;
  gd->loading = BEM_LOAD_GRAVITY;
  gd->h = 2.0;
  gd->cavity_elements = 64;
}

typedef struct gctx {
  const bem_ground *gd;
  double fx0, fx1, fy0, fy1; /* focus box */
  double h, hmax;
} gctx;

static double size_at(const gctx *c, double x, double y)
{
  double dx = x < c->fx0 ? c->fx0 - x : x > c->fx1 ? x - c->fx1 : 0.0;
  double dy = y < c->fy0 ? c->fy0 - y : y > c->fy1 ? y - c->fy1 : 0.0;
  double s = c->h + 0.2 * hypot(dx, dy);
  return s < c->hmax ? s : c->hmax;
}

/* Straight part from a to b with element sizes from size_at (equidistributed 1/size). */
static int graded_segment(bem_model *m, const gctx *c, bem_bc bc, double ax, double ay, double bx,
                          double by, int *id)
{
  enum { NT = 2048 };
  double L = hypot(bx - ax, by - ay);
  double *cum = malloc((NT + 1) * sizeof(double));
  if (!cum)
    return doline_error(DOLINE_ENOMEM, "out of memory meshing a segment");
  cum[0] = 0.0;
  for (int i = 0; i < NT; i++) {
    double t = (i + 0.5) / NT;
    cum[i + 1] = cum[i] + (L / NT) / size_at(c, ax + t * (bx - ax), ay + t * (by - ay));
  }
  size_t ne = (size_t)ceil(cum[NT] - 1e-9);
  if (ne < 1) ne = 1;
  size_t np = 2 * ne + 1;
  double *xy = malloc(2 * np * sizeof(double)), *s = malloc((ne + 1) * sizeof(double));
  if (!xy || !s) {
    free(cum);
    free(xy);
    free(s);
    return doline_error(DOLINE_ENOMEM, "out of memory meshing a segment");
  }
  int j = 0;
  for (size_t k = 0; k <= ne; k++) {
    double target = cum[NT] * (double)k / (double)ne;
    while (j < NT && cum[j + 1] < target) j++;
    double f = j < NT && cum[j + 1] > cum[j] ? (target - cum[j]) / (cum[j + 1] - cum[j]) : 0.0;
    s[k] = (j + f) / NT;
  }
  s[0] = 0.0;
  s[ne] = 1.0;
  for (size_t k = 0; k <= ne; k++) {
    xy[4 * k] = ax + s[k] * (bx - ax);
    xy[4 * k + 1] = ay + s[k] * (by - ay);
    if (k < ne) {
      double t = 0.5 * (s[k] + s[k + 1]);
      xy[4 * k + 2] = ax + t * (bx - ax);
      xy[4 * k + 3] = ay + t * (by - ay);
    }
  }
  int rc = bem_model_add_part(m, bc, 0, np, xy, NULL, id);
  free(cum);
  free(xy);
  free(s);
  return rc;
}

static int check(const bem_ground *gd)
{
  if (!(gd->width > 0.0) || !(gd->height > 0.0))
    return doline_error(DOLINE_ERANGE, "ground: box %g m x %g m must be non-empty", gd->width, gd->height);
  if (gd->nlayers < 1 || gd->nlayers > BEM_MAX_LAYERS)
    return doline_error(DOLINE_ERANGE, "ground: %zu layers, need 1..%d", gd->nlayers, BEM_MAX_LAYERS);
  double top = 0.0;
  for (size_t k = 0; k + 1 < gd->nlayers; k++) {
    if (!(gd->y_bottom[k] < top) || !(gd->y_bottom[k] > -gd->height))
      return doline_error(DOLINE_ERANGE, "ground: layer %zu bottom %g m must lie between %g m and the box bottom %g m",
                          k, gd->y_bottom[k], top, -gd->height);
    top = gd->y_bottom[k];
  }
  if (gd->has_patch) {
    if (!(gd->patch_x0 < gd->patch_x1) || !(gd->patch_x0 > -0.5 * gd->width) || !(gd->patch_x1 < 0.5 * gd->width))
      return doline_error(DOLINE_ERANGE, "ground: patch x range [%g, %g] m must lie inside the box", gd->patch_x0,
                          gd->patch_x1);
    if (!(gd->patch_y0 < 0.0) || !(gd->patch_y0 > -gd->height))
      return doline_error(DOLINE_ERANGE, "ground: patch bottom %g m must lie inside the box", gd->patch_y0);
  }
  if (gd->has_cavity && !(gd->cavity_r > 0.0))
    return doline_error(DOLINE_ERANGE, "ground: cavity radius %g m must be > 0", gd->cavity_r);
  if (!(gd->h >= 0.0))
    return doline_error(DOLINE_ERANGE, "ground: element size %g m must be >= 0", gd->h);
  return DOLINE_OK;
}

static int cmp_desc(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? 1 : x > y ? -1 : 0;
}

int bem_ground_model(const bem_ground *gd, bem_model **out, bem_ground_info *info)
{
  if (!gd || !out)
    return doline_error(DOLINE_EINVAL, "bem_ground_model: NULL argument");
  int rc = check(gd);
  if (rc)
    return rc;
  double W2 = 0.5 * gd->width, H = gd->height;
  /* grid */
  double ys[BEM_MAX_LAYERS + 4], xs[4];
  int ny = 0, nx = 0;
  ys[ny++] = 0.0;
  for (size_t k = 0; k + 1 < gd->nlayers; k++)
    ys[ny++] = gd->y_bottom[k];
  if (gd->has_patch)
    ys[ny++] = gd->patch_y0;
  ys[ny++] = -H;
  qsort(ys, (size_t)ny, sizeof(double), cmp_desc);
  int u = 1;
  for (int i = 1; i < ny; i++)
    if (ys[i] < ys[u - 1] - 1e-9 * H)
      ys[u++] = ys[i];
  ny = u - 1; /* rows */
  xs[nx++] = -W2;
  if (gd->has_patch) {
    xs[nx++] = gd->patch_x0;
    xs[nx++] = gd->patch_x1;
  }
  xs[nx++] = W2;
  nx -= 1; /* columns */
  int layer[BEM_MAX_LAYERS + 4], reg[3][BEM_MAX_LAYERS + 4], patch[3][BEM_MAX_LAYERS + 4];
  for (int j = 0; j < ny; j++) {
    double ym = 0.5 * (ys[j] + ys[j + 1]);
    int k = 0;
    while (k + 1 < (int)gd->nlayers && ym < gd->y_bottom[k])
      k++;
    layer[j] = k;
    for (int i = 0; i < nx; i++) {
      patch[i][j] = gd->has_patch && i == 1 && ys[j + 1] >= gd->patch_y0 - 1e-9 * H;
      reg[i][j] = -3; /* unassigned */
    }
  }
  bem_model *m = NULL;
  rc = bem_model_create(&m);
  if (rc)
    return rc;
  bem_ground_info inf;
  memset(&inf, 0, sizeof inf);
  inf.cavity_part = inf.cavity_region = -1;
  /* flood fill: far-field pieces first, then patch pieces */
  for (int pass = 0; pass < 2 && !rc; pass++)
    for (int j0 = 0; j0 < ny && !rc; j0++)
      for (int i0 = 0; i0 < nx && !rc; i0++) {
        if (reg[i0][j0] != -3 || patch[i0][j0] != pass)
          continue;
        if (pass == 1 && !gd->mesh_patch) {
          reg[i0][j0] = UNMESHED;
          continue;
        }
        int id = -1;
        rc = bem_model_add_region(m, &gd->mat[layer[j0]], 0, &id);
        if (rc)
          break;
        if (pass == 0) inf.far[inf.nfar++] = id;
        else inf.patch[inf.npatch++] = id;
        int stack[3 * (BEM_MAX_LAYERS + 4)][2], sp = 0;
        stack[sp][0] = i0;
        stack[sp++][1] = j0;
        reg[i0][j0] = id;
        while (sp) {
          sp--;
          int i = stack[sp][0], j = stack[sp][1];
          const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
          for (int q = 0; q < 4; q++) {
            int a = i + d[q][0], b = j + d[q][1];
            if (a < 0 || a >= nx || b < 0 || b >= ny || reg[a][b] != -3)
              continue;
            if (patch[a][b] != pass || layer[b] != layer[j])
              continue;
            reg[a][b] = id;
            stack[sp][0] = a;
            stack[sp++][1] = b;
          }
        }
      }
  if (rc) {
    bem_model_destroy(m);
    return rc;
  }
  /* geostatic state from the layers */
  bem_geostatic gs;
  memset(&gs, 0, sizeof gs);
  gs.loading = gd->loading;
  gs.g = gd->g;
  gs.y_surface = 0.0;
  gs.nlayers = gd->nlayers;
  for (size_t k = 0; k < gd->nlayers; k++) {
    gs.y_bottom[k] = k + 1 == gd->nlayers ? -HUGE_VAL : gd->y_bottom[k];
    gs.rho[k] = gd->mat[k].rho;
    gs.K0[k] = gd->mat[k].K0;
  }
  gs.x_ref = gd->x_ref;
  gs.y_ref = gd->y_ref;
  rc = bem_model_set_geostatic(m, &gs);
  /* element sizes */
  gctx c = {.gd = gd, .h = gd->h > 0.0 ? gd->h : 2.0};
  c.hmax = fmax(c.h, gd->h_far > 0.0 ? gd->h_far : gd->width / 20.0);
  c.fx0 = HUGE_VAL; c.fx1 = -HUGE_VAL; c.fy0 = HUGE_VAL; c.fy1 = 0.0;
  if (gd->has_patch) {
    c.fx0 = gd->patch_x0; c.fx1 = gd->patch_x1; c.fy0 = gd->patch_y0;
  }
  if (gd->has_cavity) {
    c.fx0 = fmin(c.fx0, gd->cavity_x - gd->cavity_r);
    c.fx1 = fmax(c.fx1, gd->cavity_x + gd->cavity_r);
    c.fy0 = fmin(c.fy0, gd->cavity_y - gd->cavity_r);
  }
  if (!gd->has_patch && !gd->has_cavity) {
    c.fx0 = c.fx1 = 0.0; c.fy0 = 0.0;
  }
  /* horizontal edges (y = ys[j]) then vertical edges (x = xs[i]) */
  for (int dir = 0; dir < 2 && !rc; dir++) {
    int nlines = dir == 0 ? ny + 1 : nx + 1, nseg = dir == 0 ? nx : ny;
    for (int l = 0; l < nlines && !rc; l++)
      for (int s = 0; s < nseg && !rc; s++) {
        int ra, rb; /* left of forward (above / left cell), other */
        double ax, ay, bx, by;
        if (dir == 0) {
          ra = l > 0 ? reg[s][l - 1] : OUTSIDE;
          rb = l < ny ? reg[s][l] : OUTSIDE;
          ax = xs[s]; bx = xs[s + 1]; ay = by = ys[l];
        } else {
          ra = l > 0 ? reg[l - 1][s] : OUTSIDE;
          rb = l < nx ? reg[l][s] : OUTSIDE;
          ax = bx = xs[l]; ay = ys[s + 1]; by = ys[s];
        }
        if (ra == rb || (ra < 0 && rb < 0))
          continue;
        bem_bc bc;
        if (ra == OUTSIDE || rb == OUTSIDE) {
          if (dir == 0) bc = l == 0 ? BEM_BC_TRACTION : BEM_BC_DISPLACEMENT;
          else bc = BEM_BC_ROLLER;
        } else {
          bc = BEM_BC_INTERFACE;
        }
        int id = -1;
        if (ra >= 0) {
          rc = graded_segment(m, &c, bc, ax, ay, bx, by, &id);
          if (!rc) rc = bem_model_attach(m, ra, id, 1);
          if (!rc && rb >= 0) rc = bem_model_attach(m, rb, id, -1);
        } else {
          rc = graded_segment(m, &c, bc, bx, by, ax, ay, &id);
          if (!rc) rc = bem_model_attach(m, rb, id, 1);
        }
        if (rc)
          break;
        if (dir == 0 && l == 0 && inf.nsurface < 8)
          inf.surface[inf.nsurface++] = id;
        if (bc == BEM_BC_INTERFACE && inf.ninterface < BEM_GROUND_MAX_PARTS) {
          int pa = dir == 0 ? (l > 0 && patch[s][l - 1]) : (l > 0 && patch[l - 1][s]);
          int pb = dir == 0 ? (l < ny && patch[s][l]) : (l < nx && patch[l][s]);
          if (pa != pb)
            inf.interface[inf.ninterface++] = id;
        }
      }
  }
  if (!rc && gd->has_cavity) {
    int ci = -1, cj = -1;
    for (int i = 0; i < nx; i++)
      if (gd->cavity_x - gd->cavity_r > xs[i] && gd->cavity_x + gd->cavity_r < xs[i + 1])
        ci = i;
    for (int j = 0; j < ny; j++)
      if (gd->cavity_y + gd->cavity_r < ys[j] && gd->cavity_y - gd->cavity_r > ys[j + 1])
        cj = j;
    if (ci < 0 || cj < 0)
      rc = doline_error(DOLINE_EUNSUP, "ground: the cavity (%g, %g) m, r %g m must lie inside one layer and "
                        "entirely inside or outside the patch", gd->cavity_x, gd->cavity_y, gd->cavity_r);
    else if (reg[ci][cj] < 0)
      rc = doline_error(DOLINE_EUNSUP, "ground: the cavity lies in the patch, which is not meshed");
    else {
      size_t ne = gd->cavity_elements ? gd->cavity_elements : 64;
      rc = bem_model_add_circle(m, BEM_BC_TRACTION, gd->cavity_x, gd->cavity_y, gd->cavity_r, ne, -1,
                                &inf.cavity_part);
      if (!rc) rc = bem_model_attach(m, reg[ci][cj], inf.cavity_part, 1);
      if (!rc) rc = bem_model_set_excavated(m, inf.cavity_part, 1);
      inf.cavity_region = reg[ci][cj];
    }
  }
  if (rc) {
    bem_model_destroy(m);
    return rc;
  }
  if (info)
    *info = inf;
  *out = m;
  return DOLINE_OK;
}
