/* Cavity geometry, collapse onset and the destabilised zone (doline/dem_sinkhole.h; paper 2.3,
 * 3.4, DESIGN 3). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "doline/dem_measure.h"
#include "doline/dem_sinkhole.h"
#include "doline/error.h"

enum { C_BLOCKED = 1, C_COVERED = 2, C_SKY = 4, C_ERODED = 8, C_CAVITY = 16 };

/* The cell index floor(v), clamped to [-1, n] so that far points cannot overflow an int. */
static int cell_of(double v, int n)
{
  v = floor(v);
  return !(v >= -1.0) ? -1 : v > (double)n ? n : (int)v; /* NaN: -1 */
}

typedef struct cand {
  double d; /* distance to the seed point, m */
  int cell;
} cand;

static int cand_cmp(const void *a, const void *b)
{
  const cand *x = a, *y = b;
  return x->d < y->d ? -1 : x->d > y->d ? 1 : (x->cell > y->cell) - (x->cell < y->cell);
}

/* Floods the open cells (4-connected) from c, marking them C_ERODED and listing them in
 * queue; *open is set when the component touches the sky. Returns the number of cells. */
static size_t flood(unsigned char *g, int nx, int ny, int c, int *queue, int *open)
{
  size_t qh = 0, qt = 0;
  *open = 0;
  g[c] |= C_ERODED;
  queue[qt++] = c;
  while (qh < qt) {
    int k = queue[qh++], i = k % nx, j = k / nx;
    const int ni[4] = {i - 1, i + 1, i, i}, nj[4] = {j, j, j - 1, j + 1};
    for (int q = 0; q < 4; q++) {
      if (ni[q] < 0 || nj[q] < 0 || ni[q] >= nx || nj[q] >= ny)
        continue;
      int d = nj[q] * nx + ni[q];
      if (g[d] & C_SKY) {
        *open = 1;
        continue;
      }
      if (g[d] & (C_BLOCKED | C_ERODED))
        continue;
      g[d] |= C_ERODED;
      queue[qt++] = d;
    }
  }
  return qt;
}

int dem_cavity_measure(const dem_sim *sim, const dem_cavity_params *p, dem_cavity *out)
{
  memset(out, 0, sizeof *out);
  out->x_top = out->y_surface_above = out->roof = NAN;
  if (!sim || !p || !(p->x1 > p->x0) || !(p->y1 > p->y0) || !(p->cell > 0.0) ||
      !(p->probe >= 0.0) || !(p->seed_radius >= 0.0) ||
      !isfinite(p->x0 + p->x1 + p->y0 + p->y1 + p->probe + p->seed_radius + p->seed_x + p->seed_y))
    return doline_error(DOLINE_EINVAL,
                        "dem: cavity window [%g, %g] x [%g, %g] m, cell %g m > 0, probe %g m >= 0, "
                        "seed (%g, %g) m, seed radius %g m >= 0, all finite",
                        p ? p->x0 : NAN, p ? p->x1 : NAN, p ? p->y0 : NAN, p ? p->y1 : NAN,
                        p ? p->cell : NAN, p ? p->probe : NAN, p ? p->seed_x : NAN,
                        p ? p->seed_y : NAN, p ? p->seed_radius : NAN);
  const double h = p->cell, rp = p->probe;
  double fnx = ceil((p->x1 - p->x0) / h), fny = ceil((p->y1 - p->y0) / h);
  if (fnx * fny > 64e6)
    return doline_error(DOLINE_EINVAL, "dem: cavity grid of %.0f x %.0f cells is too large (cell %g m)",
                        fnx, fny, h);
  const int nx = (int)fnx, ny = (int)fny;
  const int np = dem_particle_count(sim);
  unsigned char *g = calloc((size_t)nx * (size_t)ny, 1);
  double *prof = malloc(sizeof(double) * (size_t)nx);
  double *px = malloc(sizeof(double) * (size_t)(np + 1)), *py = malloc(sizeof(double) * (size_t)(np + 1)),
         *pr = malloc(sizeof(double) * (size_t)(np + 1));
  int *queue = malloc(sizeof(int) * (size_t)nx * (size_t)ny);
  int rc = DOLINE_OK;
  if (!g || !prof || !px || !py || !pr || !queue) {
    rc = doline_error(DOLINE_ENOMEM, "dem: cannot allocate the cavity grid (%d x %d)", nx, ny);
    goto out;
  }
  if (np > 0 && ((rc = dem_get_field(sim, DEM_X, np, NULL, px)) ||
                 (rc = dem_get_field(sim, DEM_Y, np, NULL, py)) ||
                 (rc = dem_get_field(sim, DEM_RADIUS, np, NULL, pr))))
    goto out;
  /* the column tops: the same bins as the grid columns */
  if ((rc = dem_surface_profile(sim, p->x0, p->x0 + nx * h, nx, prof)))
    goto out;
  for (int i = 0; i < nx; i++)
    for (int j = 0; j < ny; j++) {
      double yc = p->y0 + (j + 0.5) * h;
      if (!isfinite(prof[i]) || yc > prof[i])
        g[(size_t)j * nx + i] |= C_SKY;
    }
  /* disks: covered (inside) and blocked (within R + rp) */
  for (int k = 0; k < np; k++) {
    double rb = pr[k] + rp;
    int i0 = cell_of((px[k] - rb - p->x0) / h, nx), i1 = cell_of((px[k] + rb - p->x0) / h, nx);
    int j0 = cell_of((py[k] - rb - p->y0) / h, ny), j1 = cell_of((py[k] + rb - p->y0) / h, ny);
    if (i1 < 0 || j1 < 0 || i0 >= nx || j0 >= ny)
      continue;
    if (i0 < 0) i0 = 0;
    if (j0 < 0) j0 = 0;
    if (i1 >= nx) i1 = nx - 1;
    if (j1 >= ny) j1 = ny - 1;
    double r2 = pr[k] * pr[k], rb2 = rb * rb;
    for (int j = j0; j <= j1; j++) {
      double dy = p->y0 + (j + 0.5) * h - py[k];
      for (int i = i0; i <= i1; i++) {
        double dx = p->x0 + (i + 0.5) * h - px[k], d2 = dx * dx + dy * dy;
        unsigned char *c = &g[(size_t)j * nx + i];
        if (d2 < rb2)
          *c |= C_BLOCKED;
        if (d2 < r2)
          *c |= C_COVERED;
      }
    }
  }
  /* seed: of the open components with a cell within seed_radius of the seed point, the
   * largest (ties: the one nearest the point). Nearest alone picks a pore of the rubble when
   * the zone has shrunk back under a fallen roof while the cavity above is within reach.
   * The candidates go in order of distance, so a component is flooded from its nearest cell. */
  int seed = -1;
  {
    const double sr = p->seed_radius;
    int i0 = cell_of((p->seed_x - sr - p->x0) / h, nx), i1 = cell_of((p->seed_x + sr - p->x0) / h, nx);
    int j0 = cell_of((p->seed_y - sr - p->y0) / h, ny), j1 = cell_of((p->seed_y + sr - p->y0) / h, ny);
    i0 = i0 < 0 ? 0 : i0, j0 = j0 < 0 ? 0 : j0;
    i1 = i1 >= nx ? nx - 1 : i1, j1 = j1 >= ny ? ny - 1 : j1;
    /* two passes: the open cells in reach are counted, then listed (few of the box's cells) */
    size_t ncand = 0, cap = 0;
    cand *cl = NULL;
    for (int pass = 0; pass < 2; pass++) {
      if (pass) {
        cl = malloc(sizeof(cand) * (cap ? cap : 1));
        if (!cl) {
          rc = doline_error(DOLINE_ENOMEM, "dem: cannot allocate %zu cavity seed cells", cap);
          goto out;
        }
      }
      for (int j = j0; j <= j1; j++)
        for (int i = i0; i <= i1; i++) {
          const int c = j * nx + i;
          if (g[c] & (C_BLOCKED | C_SKY))
            continue;
          double d = hypot(p->x0 + (i + 0.5) * h - p->seed_x, p->y0 + (j + 0.5) * h - p->seed_y);
          if (!(d <= sr))
            continue;
          if (pass)
            cl[ncand++] = (cand){d, c};
          else
            cap++;
        }
    }
    qsort(cl, ncand, sizeof(cand), cand_cmp);
    size_t best_n = 0;
    for (size_t k = 0; k < ncand; k++) {
      if (g[cl[k].cell] & C_ERODED)
        continue;
      int open;
      size_t n = flood(g, nx, ny, cl[k].cell, queue, &open);
      if (n > best_n)
        best_n = n, seed = cl[k].cell;
    }
    free(cl);
  }
  if (seed < 0)
    goto out;
  out->found = 1;
  /* the chosen component again, from a clean slate: its cells into the queue */
  for (size_t q = 0; q < (size_t)nx * (size_t)ny; q++)
    g[q] &= (unsigned char)~C_ERODED;
  size_t qt = flood(g, nx, ny, seed, queue, &out->open);
  /* dilation by rp: the cells within rp of an eroded cell, outside every disk and below the sky */
  int m = (int)ceil(rp / h);
  double rp2 = (rp + 1e-12) * (rp + 1e-12);
  for (size_t q = 0; q < qt; q++) {
    int c = queue[q], i = c % nx, j = c / nx;
    for (int dj = -m; dj <= m; dj++)
      for (int di = -m; di <= m; di++) {
        int ii = i + di, jj = j + dj;
        if (ii < 0 || jj < 0 || ii >= nx || jj >= ny || (double)(di * di + dj * dj) * h * h > rp2)
          continue;
        unsigned char *cc = &g[(size_t)jj * nx + ii];
        if (!(*cc & (C_COVERED | C_SKY)))
          *cc |= C_CAVITY;
      }
  }
  int imin = nx, imax = -1, jmin = ny, jmax = -1, itop = -1, cells = 0;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++)
      if (g[(size_t)j * nx + i] & C_CAVITY) {
        cells++;
        if (i < imin) imin = i;
        if (i > imax) imax = i;
        if (j < jmin) jmin = j;
        if (j >= jmax) {
          /* the highest row; among its cells the one nearest the seed's x */
          if (j > jmax || fabs(p->x0 + (i + 0.5) * h - p->seed_x) < fabs(p->x0 + (itop + 0.5) * h - p->seed_x))
            itop = i;
          jmax = j;
        }
      }
  out->cells = cells;
  out->area = cells * h * h;
  if (cells > 0) {
    out->x_left = p->x0 + imin * h;
    out->x_right = p->x0 + (imax + 1) * h;
    out->y_bottom = p->y0 + jmin * h;
    out->y_top = p->y0 + (jmax + 1) * h;
    out->width = out->x_right - out->x_left;
    out->height = out->y_top - out->y_bottom;
    out->x_top = p->x0 + (itop + 0.5) * h;
    out->y_surface_above = prof[itop];
    out->roof = isfinite(prof[itop]) ? prof[itop] - out->y_top : NAN;
  }
out:
  free(g), free(prof), free(px), free(py), free(pr), free(queue);
  return rc;
}

double dem_motion_max(const double *ux0, const double *uy0, const double *ux1, const double *uy1,
                      int n, int down_only)
{
  double m = 0.0;
  for (int i = 0; i < n; i++) {
    double dx = ux1[i] - ux0[i], dy = uy1[i] - uy0[i];
    if (!isfinite(dx) || !isfinite(dy))
      continue;
    double v = down_only ? fmax(0.0, -dy) : hypot(dx, dy);
    if (v > m)
      m = v;
  }
  return m;
}

int dem_collapse_onset(const double *surface, const double *subsurface, int n, double threshold)
{
  for (int k = 0; k < n; k++)
    if (surface[k] > threshold && subsurface[k] > threshold)
      return k;
  return -1;
}

double dem_destabilised_width(const double *x, const double *y, const double *umag, int n,
                              double y_lo, double y_hi, double threshold, double xc, double bin,
                              double *x_left, double *x_right)
{
  *x_left = *x_right = xc;
  if (!(bin > 0.0) || n <= 0)
    return 0.0;
  double xmin = INFINITY, xmax = -INFINITY;
  for (int i = 0; i < n; i++)
    if (isfinite(x[i]) && isfinite(y[i]) && isfinite(umag[i]) && umag[i] > threshold &&
        y[i] >= y_lo && y[i] <= y_hi) {
      xmin = fmin(xmin, x[i]);
      xmax = fmax(xmax, x[i]);
    }
  if (!(xmax >= xmin))
    return 0.0;
  /* bins on a grid anchored at xc, so the axis sits in the middle of bin k0 */
  double lo = fmin(xmin, xc), hi = fmax(xmax, xc);
  int kl = (int)floor((lo - xc) / bin + 0.5), kh = (int)floor((hi - xc) / bin + 0.5);
  int nb = kh - kl + 1;
  unsigned char *mk = calloc((size_t)nb, 1);
  if (!mk)
    return 0.0;
  for (int i = 0; i < n; i++)
    if (isfinite(x[i]) && isfinite(y[i]) && isfinite(umag[i]) && umag[i] > threshold &&
        y[i] >= y_lo && y[i] <= y_hi) {
      int k = (int)floor((x[i] - xc) / bin + 0.5) - kl;
      if (k >= 0 && k < nb)
        mk[k] = 1;
    }
  int k0 = -kl, best = -1;
  for (int k = 0; k < nb; k++)
    if (mk[k] && (best < 0 || abs(k - k0) < abs(best - k0)))
      best = k;
  int a = best, b = best;
  while (a > 0 && mk[a - 1])
    a--;
  while (b < nb - 1 && mk[b + 1])
    b++;
  free(mk);
  *x_left = xc + (a + kl - 0.5) * bin;
  *x_right = xc + (b + kl + 0.5) * bin;
  return *x_right - *x_left;
}
