/* The band-to-interface transfer matrix P by moving least squares (see doline/coupling.h). */
#include <math.h>
#include <stdlib.h>

#include "doline/coupling.h"

struct cpl_transfer {
  size_t n_nodes, n_band;
  size_t *band;     /* band particle -> index in the caller's particle array */
  size_t *row_ptr;  /* CSR of P: rows = nodes, columns = band particles */
  size_t *col;
  double *val;
  size_t n_forced;      /* band particles there only by their forced flag */
  size_t n_enlarged;    /* nodes whose automatic support had to grow */
  double max_growth;    /* largest growth factor of an automatic support */
};

/* Distance from point p to segment a-b. */
static double seg_dist(const double *a, const double *b, double px, double py)
{
  double ex = b[0] - a[0], ey = b[1] - a[1];
  double l2 = ex * ex + ey * ey;
  double t = l2 > 0 ? ((px - a[0]) * ex + (py - a[1]) * ey) / l2 : 0.0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  double dx = px - a[0] - t * ex, dy = py - a[1] - t * ey;
  return sqrt(dx * dx + dy * dy);
}

static double seg_len(const double *xy, size_t i, size_t j)
{
  return hypot(xy[2 * j] - xy[2 * i], xy[2 * j + 1] - xy[2 * i + 1]);
}

void cpl_transfer_destroy(cpl_transfer *t)
{
  if (!t)
    return;
  free(t->band);
  free(t->row_ptr);
  free(t->col);
  free(t->val);
  free(t);
}

/* Selects the particles within band_width of the polyline, and the forced ones. */
static int select_band(cpl_transfer *t, const double *node_xy, size_t n_nodes,
                       const double *part_xy, size_t n_part, double band, const unsigned char *forced)
{
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (size_t n = 0; n < n_nodes; n++)
    for (int k = 0; k < 2; k++) {
      lo[k] = fmin(lo[k], node_xy[2 * n + k] - band);
      hi[k] = fmax(hi[k], node_xy[2 * n + k] + band);
    }
  t->band = malloc((n_part ? n_part : 1) * sizeof *t->band);
  if (!t->band)
    return doline_error(DOLINE_ENOMEM, "cpl_transfer_create: no memory for %zu particles", n_part);
  for (size_t p = 0; p < n_part; p++) {
    double px = part_xy[2 * p], py = part_xy[2 * p + 1];
    int near = 0;
    if (px >= lo[0] && px <= hi[0] && py >= lo[1] && py <= hi[1])
      for (size_t s = 0; s + 1 < n_nodes && !near; s++)
        near = seg_dist(node_xy + 2 * s, node_xy + 2 * s + 2, px, py) <= band;
    if (near || (forced && forced[p]))
      t->band[t->n_band++] = p;
    t->n_forced += !near && forced && forced[p];
  }
  return DOLINE_OK;
}

/* Fills row n of P: weights w_p q_p^T M^{-1} e1 with q = (1, dx/rho, dy/rho). */
static int fit_node(cpl_transfer *t, const double *node_xy, size_t n, const double *part_xy,
                    double rho, size_t *nnz, size_t *cap)
{
  const double xn = node_xy[2 * n], yn = node_xy[2 * n + 1];
  double M[3][3] = {{0}};
  size_t first = *nnz, count = 0;
  for (size_t b = 0; b < t->n_band; b++) {
    const double *p = part_xy + 2 * t->band[b];
    double dx = (p[0] - xn) / rho, dy = (p[1] - yn) / rho;
    double r = sqrt(dx * dx + dy * dy);
    if (r >= 1.0)
      continue;
    double w = (1.0 - r) * (1.0 - r), q[3] = {1.0, dx, dy};
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        M[i][j] += w * q[i] * q[j];
    if (*nnz == *cap) {
      size_t nc = 2 * *cap;
      size_t *c2 = realloc(t->col, nc * sizeof *c2);
      if (!c2)
        return doline_error(DOLINE_ENOMEM, "cpl_transfer_create: no memory");
      t->col = c2;
      double *v2 = realloc(t->val, nc * sizeof *v2);
      if (!v2)
        return doline_error(DOLINE_ENOMEM, "cpl_transfer_create: no memory");
      t->val = v2;
      *cap = nc;
    }
    t->col[*nnz] = b;
    t->val[*nnz] = w;
    (*nnz)++;
    count++;
  }
  /* The weighted covariance of the positions shows whether a linear fit is determined. */
  double sw = M[0][0];
  double cxx = 0, cyy = 0, cxy = 0;
  if (count >= 3) {
    double mx = M[0][1] / sw, my = M[0][2] / sw;
    cxx = M[1][1] / sw - mx * mx;
    cyy = M[2][2] / sw - my * my;
    cxy = M[1][2] / sw - mx * my;
  }
  double tr = cxx + cyy, det = cxx * cyy - cxy * cxy;
  double disc = sqrt(fmax(0.0, tr * tr / 4 - det));
  double lmax = tr / 2 + disc, lmin = tr / 2 - disc;
  if (count < 3 || !(lmin > 1e-4 * lmax))
    return doline_error(DOLINE_EINVAL,
                        "cpl_transfer_create: interface node %zu at (%g, %g) m has %zu band "
                        "particles within %g m%s; widen the band or the support radius",
                        n, xn, yn, count, rho, count >= 3 ? " and they are nearly collinear" : "");
  /* c = M^{-1} e1 by cofactors (M is symmetric positive definite here). */
  double c0 = M[1][1] * M[2][2] - M[1][2] * M[2][1];
  double c1 = -(M[1][0] * M[2][2] - M[1][2] * M[2][0]);
  double c2 = M[1][0] * M[2][1] - M[1][1] * M[2][0];
  double dm = M[0][0] * c0 + M[0][1] * c1 + M[0][2] * c2;
  double a[3] = {c0 / dm, c1 / dm, c2 / dm};
  for (size_t k = first; k < *nnz; k++) {
    const double *p = part_xy + 2 * t->band[t->col[k]];
    double q[3] = {1.0, (p[0] - xn) / rho, (p[1] - yn) / rho};
    t->val[k] *= a[0] * q[0] + a[1] * q[1] + a[2] * q[2];
  }
  return DOLINE_OK;
}

int cpl_transfer_create(const double *node_xy, size_t n_nodes, const double *part_xy,
                        size_t n_part, const cpl_transfer_params *params, cpl_transfer **out)
{
  *out = NULL;
  if (!node_xy || !part_xy || !params || n_nodes < 2)
    return doline_error(DOLINE_EINVAL, "cpl_transfer_create: need at least 2 interface nodes and particle positions");
  if (!(params->band_width > 0) || !(params->support_radius >= 0))
    return doline_error(DOLINE_ERANGE, "cpl_transfer_create: band_width %g m must be > 0 and support_radius %g m >= 0",
                        params->band_width, params->support_radius);
  cpl_transfer *t = calloc(1, sizeof *t);
  if (!t)
    return doline_error(DOLINE_ENOMEM, "cpl_transfer_create: no memory");
  t->n_nodes = n_nodes;
  int rc = select_band(t, node_xy, n_nodes, part_xy, n_part, params->band_width, params->forced);
  size_t cap = 16 * n_nodes, nnz = 0;
  t->row_ptr = malloc((n_nodes + 1) * sizeof *t->row_ptr);
  t->col = malloc(cap * sizeof *t->col);
  t->val = malloc(cap * sizeof *t->val);
  if (rc == DOLINE_OK && (!t->row_ptr || !t->col || !t->val))
    rc = doline_error(DOLINE_ENOMEM, "cpl_transfer_create: no memory");
  t->max_growth = 1.0;
  for (size_t n = 0; rc == DOLINE_OK && n < n_nodes; n++) {
    double rho = params->support_radius;
    const int automatic = rho == 0;
    if (automatic) {
      double h = 0;
      if (n > 0)
        h = fmax(h, seg_len(node_xy, n - 1, n));
      if (n + 1 < n_nodes)
        h = fmax(h, seg_len(node_xy, n, n + 1));
      rho = 1.5 * fmax(h, params->band_width);
    }
    t->row_ptr[n] = nnz;
    rc = fit_node(t, node_xy, n, part_xy, rho, &nnz, &cap);
    /* An automatic support grows where the band is sparse (the top end of a side, where the
     * settled surface lies below the far field's ground): x 1.25 per try, up to 3.05 x. The
     * fit stays linear, so it extrapolates from the particles below. A support given by
     * the caller is kept. */
    double grow = 1.0;
    while (automatic && rc == DOLINE_EINVAL && grow < 3.0) {
      doline_error_clear();
      grow *= 1.25;
      nnz = t->row_ptr[n];
      rc = fit_node(t, node_xy, n, part_xy, grow * rho, &nnz, &cap);
    }
    if (grow > 1.0 && rc == DOLINE_OK) {
      t->n_enlarged++;
      t->max_growth = fmax(t->max_growth, grow);
    }
  }
  if (rc != DOLINE_OK) {
    cpl_transfer_destroy(t);
    return rc;
  }
  t->row_ptr[n_nodes] = nnz;
  *out = t;
  return DOLINE_OK;
}

size_t cpl_transfer_node_count(const cpl_transfer *t) { return t->n_nodes; }
size_t cpl_transfer_band_count(const cpl_transfer *t) { return t->n_band; }
size_t cpl_transfer_forced_count(const cpl_transfer *t) { return t->n_forced; }
const size_t *cpl_transfer_band_indices(const cpl_transfer *t) { return t->band; }
size_t cpl_transfer_nnz(const cpl_transfer *t) { return t->row_ptr[t->n_nodes]; }

size_t cpl_transfer_support_growth(const cpl_transfer *t, double *max_factor)
{
  if (max_factor)
    *max_factor = t->max_growth;
  return t->n_enlarged;
}

void cpl_transfer_gather(const cpl_transfer *t, const double *u_part, double *u_node)
{
  for (size_t n = 0; n < t->n_nodes; n++) {
    double ux = 0, uy = 0;
    for (size_t k = t->row_ptr[n]; k < t->row_ptr[n + 1]; k++) {
      size_t p = t->band[t->col[k]];
      ux += t->val[k] * u_part[2 * p];
      uy += t->val[k] * u_part[2 * p + 1];
    }
    u_node[2 * n] = ux;
    u_node[2 * n + 1] = uy;
  }
}

void cpl_transfer_scatter_add(const cpl_transfer *t, const double *f_node, double *f_part)
{
  for (size_t n = 0; n < t->n_nodes; n++)
    for (size_t k = t->row_ptr[n]; k < t->row_ptr[n + 1]; k++) {
      size_t p = t->band[t->col[k]];
      f_part[2 * p] += t->val[k] * f_node[2 * n];
      f_part[2 * p + 1] += t->val[k] * f_node[2 * n + 1];
    }
}
