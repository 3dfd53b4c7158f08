/* Interface (Steklov-Poincare) operator of a far-field region and the condensed solve.
 *
 * The far field's BEM system with the interface displacements u_I moved to the right-hand
 * side, A x = b - A_I u_I, is solved for b and for every unit u_I at once (one LU, n + 1
 * right-hand sides). The interface tractions give t = t0 + S u_I (S: the discrete Dirichlet-
 * to-Neumann map). Nodal forces follow from the consistent traction-to-force ("mass") matrix
 * M_ij = int N_i N_j ds of the quadratic interface elements: F = M t (so that the work F.u
 * equals int t.u ds for the interpolated fields), hence K = M S. The continuous operator is
 * symmetric (Betti); the collocation BEM's is not exactly, so K is symmetrised and the
 * relative asymmetry ||K - K^T||_F / ||K||_F reported (it falls with refinement). */
#include "bem_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct bem_operator {
  size_t n, nnodes;
  unsigned char *set; /* regions of the far field */
  size_t nregions;
  double escale;      /* a modulus of the far field (row scaling of the condensed solve) */
  double *K, *Kraw, *M, *f0, *f0p, *xy;
  size_t *gnode;   /* global node id of interface node i */
  bem_model *model; /* copy, for probes */
  bem_system sys;   /* dof map of the far-field system (matrix freed) */
  double *X;        /* N x (n + 1): solution for the loads and each unit u_I */
  int *tsgn;       /* sign of the far-field traction w.r.t. the stored convention */
  double asym, time;
};

void bem_operator_destroy(bem_operator *op)
{
  if (!op)
    return;
  free(op->K);
  free(op->Kraw);
  free(op->M);
  free(op->f0);
  free(op->f0p);
  free(op->xy);
  free(op->gnode);
  free(op->tsgn);
  free(op->set);
  free(op->X);
  bem_system_free(&op->sys);
  bem_model_destroy(op->model);
  free(op);
}

size_t bem_operator_size(const bem_operator *op) { return op ? op->n : 0; }
const double *bem_operator_K(const bem_operator *op) { return op ? op->K : NULL; }
const double *bem_operator_K_raw(const bem_operator *op) { return op ? op->Kraw : NULL; }
const double *bem_operator_M(const bem_operator *op) { return op ? op->M : NULL; }
const double *bem_operator_load(const bem_operator *op) { return op ? op->f0 : NULL; }
const double *bem_operator_load_perturbation(const bem_operator *op) { return op ? op->f0p : NULL; }
const double *bem_operator_nodes(const bem_operator *op) { return op ? op->xy : NULL; }
double bem_operator_asymmetry(const bem_operator *op) { return op ? op->asym : 0.0; }
double bem_operator_time(const bem_operator *op) { return op ? op->time : 0.0; }

int bem_operator_forces(const bem_operator *op, const double *u, double *f)
{
  if (!op || !u || !f)
    return doline_error(DOLINE_EINVAL, "bem_operator_forces: NULL argument");
  for (size_t i = 0; i < op->n; i++) {
    double s = op->f0[i];
    const double *row = op->K + i * op->n;
    for (size_t j = 0; j < op->n; j++)
      s -= row[j] * u[j];
    f[i] = s;
  }
  return DOLINE_OK;
}

/* An interface part of a region set: an INTERFACE part with exactly one of its regions in
 * the set (a part between two regions of the set is an internal layer interface). Returns
 * that region or -1. */
static int iface_region(const bem_part *p, const unsigned char *set)
{
  if (p->bc != BEM_BC_INTERFACE)
    return -1;
  int in0 = p->region[0] >= 0 && set[p->region[0]], in1 = p->region[1] >= 0 && set[p->region[1]];
  if (in0 == in1)
    return -1;
  return in0 ? p->region[0] : p->region[1];
}

static int side_of(const bem_part *p, int region)
{
  return p->region[0] == region ? p->side[0] : p->side[1];
}

static int make_set(const bem_model *m, size_t nreg, const int *regions, unsigned char **out)
{
  if (!regions || nreg == 0)
    return doline_error(DOLINE_EINVAL, "empty region set");
  unsigned char *set = calloc(m->nregions, 1);
  if (!set)
    return doline_error(DOLINE_ENOMEM, "out of memory");
  for (size_t i = 0; i < nreg; i++) {
    if (regions[i] < 0 || (size_t)regions[i] >= m->nregions) {
      free(set);
      return doline_error(DOLINE_EINVAL, "no region %d", regions[i]);
    }
    set[regions[i]] = 1;
  }
  *out = set;
  return DOLINE_OK;
}

int bem_operator_create(const bem_model *m, int region, bem_operator **out)
{
  return bem_operator_create_set(m, 1, &region, out);
}

int bem_operator_create_set(const bem_model *m, size_t nreg, const int *regions, bem_operator **out)
{
  if (!m || !out)
    return doline_error(DOLINE_EINVAL, "bem_operator_create: NULL argument");
  double t0 = doline_clock_seconds();
  unsigned char *set = NULL;
  int rc = make_set(m, nreg, regions, &set);
  if (rc)
    return rc;
  size_t nI = 0;
  for (size_t ip = 0; ip < m->nparts; ip++)
    if (iface_region(&m->parts[ip], set) >= 0)
      nI += m->parts[ip].np;
  if (nI == 0) {
    free(set);
    return doline_error(DOLINE_EINVAL, "the far-field region(s) have no INTERFACE part of their own");
  }
  bem_operator *op = calloc(1, sizeof *op);
  if (!op) {
    free(set);
    return doline_error(DOLINE_ENOMEM, "out of memory for the interface operator");
  }
  size_t n = 2 * nI;
  op->n = n;
  op->nnodes = nI;
  op->set = set;
  op->nregions = m->nregions;
  op->escale = m->regions[regions[0]].mat.E;
  op->K = calloc(n * n, sizeof(double));
  op->Kraw = calloc(n * n, sizeof(double));
  op->M = calloc(n * n, sizeof(double));
  op->f0 = calloc(n, sizeof(double));
  op->f0p = calloc(n, sizeof(double));
  op->xy = calloc(n, sizeof(double));
  op->gnode = calloc(nI, sizeof(size_t));
  op->tsgn = calloc(nI, sizeof(int));
  double *t0v = calloc(n, sizeof(double));
  if (!op->K || !op->Kraw || !op->M || !op->f0 || !op->f0p || !op->xy || !op->gnode || !op->tsgn || !t0v) {
    free(t0v);
    bem_operator_destroy(op);
    return doline_error(DOLINE_ENOMEM, "out of memory for a %zu x %zu interface operator", n, n);
  }
  size_t k = 0;
  for (size_t ip = 0; ip < m->nparts; ip++) {
    const bem_part *p = &m->parts[ip];
    int region = iface_region(p, set);
    if (region < 0)
      continue;
    int ts = bem_part_tsign(p, region);
    for (size_t i = 0; i < p->np; i++, k++) {
      op->gnode[k] = p->node0 + i;
      op->tsgn[k] = ts;
      op->xy[2 * k] = p->cxy[2 * i];
      op->xy[2 * k + 1] = p->cxy[2 * i + 1];
    }
  }
  bem_system sys;
  rc = bem_system_build(m, set, BEM_IFACE_COLUMNS, 0, &sys);
  if (rc) {
    free(t0v);
    bem_operator_destroy(op);
    return rc;
  }
  if ((size_t)sys.nextra_col != n) {
    bem_system_free(&sys);
    free(t0v);
    bem_operator_destroy(op);
    return doline_error(DOLINE_EINVAL, "interface operator: %d interface columns for %zu dofs", sys.nextra_col, n);
  }
  size_t N = (size_t)sys.nunk, nrhs = n + 1;
  double *B = malloc(N * nrhs * sizeof(double));
  if (!B) {
    bem_system_free(&sys);
    free(t0v);
    bem_operator_destroy(op);
    return doline_error(DOLINE_ENOMEM, "out of memory for %zu right-hand sides", nrhs);
  }
  memcpy(B, sys.b, N * sizeof(double));
  for (size_t j = 0; j < n; j++)
    for (size_t r = 0; r < N; r++)
      B[(j + 1) * N + r] = -sys.A[(N + j) * N + r];
  rc = bem_lu_solve((int)N, sys.A, (int)nrhs, B, (int)N);
  if (rc) {
    free(B);
    bem_system_free(&sys);
    free(t0v);
    bem_operator_destroy(op);
    return rc;
  }
  /* S[a][b] = far-field traction dof a for unit u_I dof b; t0 for b = load column. */
  double *S = malloc(n * n * sizeof(double));
  if (!S) {
    free(B);
    bem_system_free(&sys);
    free(t0v);
    bem_operator_destroy(op);
    return doline_error(DOLINE_ENOMEM, "out of memory");
  }
  for (size_t a = 0; a < n; a++) {
    size_t g = op->gnode[a / 2];
    int ti = sys.ti[2 * g + a % 2];
    double sg = op->tsgn[a / 2];
    t0v[a] = sg * B[ti];
    for (size_t b = 0; b < n; b++)
      S[a * n + b] = sg * B[(b + 1) * N + (size_t)ti];
  }
  /* keep the solutions and the dof map for bem_operator_probe */
  op->X = B;
  free(sys.A);
  free(sys.b);
  sys.A = sys.b = NULL;
  op->sys = sys;
  rc = bem_model_copy(m, &op->model);
  if (rc) {
    free(S);
    free(t0v);
    bem_operator_destroy(op);
    return rc;
  }
  /* Consistent matrix M and geostatic nodal forces, element by element (12-point Gauss). */
  bem_quad q;
  if ((rc = bem_quad_init(&q))) {
    free(S);
    free(t0v);
    bem_operator_destroy(op);
    return rc;
  }
  size_t base = 0;
  for (size_t ip = 0; ip < m->nparts; ip++) {
    const bem_part *p = &m->parts[ip];
    int region = iface_region(p, set);
    if (region < 0)
      continue;
    int sd = side_of(p, region);
    for (size_t ie = 0; ie < p->ne; ie++) {
      bem_elem e;
      bem_elem_get(m, (int)ip, ie, sd, &e);
      for (int gq = 0; gq < q.n[3]; gq++) {
        double xi = q.x[3][gq], N3[3], x, y, dx, dy;
        bem_elem_geom(&e, xi, &x, &y, &dx, &dy);
        bem_elem_shape(&e, xi, N3);
        double J = hypot(dx, dy), wj = q.w[3][gq] * J;
        double nx = sd * dy / J, ny = -sd * dx / J, s0[3] = {0.0, 0.0, 0.0};
        if (m->has_gs)
          bem_geostatic_stress(&m->gs, x, y, s0);
        double tg[2] = {s0[0] * nx + s0[2] * ny, s0[2] * nx + s0[1] * ny};
        for (int a = 0; a < 3; a++) {
          size_t ia = base + e.ip[a];
          for (int b = 0; b < 3; b++) {
            size_t ib = base + e.ip[b];
            double v = wj * N3[a] * N3[b];
            op->M[(2 * ia) * n + 2 * ib] += v;
            op->M[(2 * ia + 1) * n + 2 * ib + 1] += v;
          }
          /* the far field pushes on the inside with -sigma0 . n_out */
          op->f0[2 * ia] -= wj * N3[a] * tg[0];
          op->f0[2 * ia + 1] -= wj * N3[a] * tg[1];
        }
      }
    }
    base += p->np;
  }
  /* K = M S, f0p = -M t0 */
  for (size_t a = 0; a < n; a++) {
    double *kr = op->Kraw + a * n;
    const double *mr = op->M + a * n;
    double fp = 0.0;
    for (size_t c = 0; c < n; c++) {
      double mv = mr[c];
      if (mv == 0.0)
        continue;
      fp -= mv * t0v[c];
      const double *sr = S + c * n;
      for (size_t b = 0; b < n; b++)
        kr[b] += mv * sr[b];
    }
    op->f0p[a] = fp;
    op->f0[a] += fp;
  }
  double num = 0.0, den = 0.0;
  for (size_t a = 0; a < n; a++)
    for (size_t b = 0; b < n; b++) {
      double kab = op->Kraw[a * n + b], kba = op->Kraw[b * n + a];
      op->K[a * n + b] = 0.5 * (kab + kba);
      num += (kab - kba) * (kab - kba);
      den += kab * kab;
    }
  op->asym = den > 0.0 ? sqrt(num / den) : 0.0;
  free(S);
  free(t0v);
  op->time = doline_clock_seconds() - t0;
  *out = op;
  return DOLINE_OK;
}

int bem_solve_condensed(const bem_model *m, int region, const bem_operator *op, int symmetric,
                        bem_solution **out)
{
  return bem_solve_condensed_set(m, 1, &region, op, symmetric, out);
}

int bem_solve_condensed_set(const bem_model *m, size_t nreg, const int *regions, const bem_operator *op,
                            int symmetric, bem_solution **out)
{
  if (!m || !op || !out)
    return doline_error(DOLINE_EINVAL, "bem_solve_condensed: NULL argument");
  if (op->nregions != m->nregions)
    return doline_error(DOLINE_EINVAL, "bem_solve_condensed: the operator was built from another model");
  unsigned char *active = NULL;
  int rc = make_set(m, nreg, regions, &active);
  if (rc)
    return rc;
  for (size_t r = 0; r < m->nregions; r++)
    if (active[r] && op->set[r]) {
      free(active);
      return doline_error(DOLINE_EINVAL, "bem_solve_condensed: region %zu belongs to the operator's far field", r);
    }
  /* The interface nodes of the set must be exactly the operator's. */
  size_t k = 0;
  for (size_t ip = 0; ip < m->nparts; ip++) {
    const bem_part *p = &m->parts[ip];
    if (iface_region(p, active) < 0)
      continue;
    for (size_t i = 0; i < p->np; i++, k++)
      if (k >= op->nnodes || op->gnode[k] != p->node0 + i) {
        free(active);
        return doline_error(DOLINE_EINVAL, "bem_solve_condensed: the interface of the regions does not match "
                            "the operator's (node %zu)", k);
      }
  }
  if (k != op->nnodes) {
    free(active);
    return doline_error(DOLINE_EINVAL, "bem_solve_condensed: %zu interface nodes, the operator has %zu", k,
                        op->nnodes);
  }
  bem_system sys;
  rc = bem_system_build(m, active, BEM_IFACE_BOTH, (int)op->n, &sys);
  free(active);
  if (rc)
    return rc;
  double t1 = doline_clock_seconds();
  size_t ld = (size_t)sys.nrow, n = op->n;
  const double *K = symmetric ? op->K : op->Kraw;
  /* rows: (M t_far - K u_I) / E = -f0p / E, t_far = sign_far * t_stored. Scaling by the
   * modulus puts these rows on the scale of the BEM rows (H ~ 1, G ~ length / E), which
   * keeps partial pivoting well behaved. */
  double sc = 1.0 / op->escale;
  for (size_t a = 0; a < n; a++) {
    size_t row = (size_t)sys.nbem + a;
    for (size_t b = 0; b < n; b++) {
      size_t g = op->gnode[b / 2];
      int ti = sys.ti[2 * g + b % 2], ui = sys.ui[2 * g + b % 2];
      sys.A[(size_t)ti * ld + row] += sc * op->M[a * n + b] * op->tsgn[b / 2];
      sys.A[(size_t)ui * ld + row] -= sc * K[a * n + b];
    }
    sys.b[row] = -sc * op->f0p[a];
  }
  return bem_system_solve_finish(m, &sys, t1, out);
}

/* Adds coef * (value of local component c of u (what = 0) or t (what = 1) of node g) to the
 * response row (R over the n interface dofs, r0 the constant part). */
static void add_dof(const bem_operator *op, size_t g, int what, int c, double coef, double *R, double *r0)
{
  const bem_system *s = &op->sys;
  int idx = what ? s->ti[2 * g + c] : s->ui[2 * g + c];
  size_t N = (size_t)s->nunk, n = op->n;
  if (idx < 0) {
    *r0 += coef * (what ? s->tv[2 * g + c] : s->uv[2 * g + c]);
  } else if (idx < s->nunk) {
    *r0 += coef * op->X[idx];
    for (size_t b = 0; b < n; b++)
      R[b] += coef * op->X[(b + 1) * N + (size_t)idx];
  } else {
    R[idx - s->nunk] += coef; /* an interface displacement itself */
  }
}

/* Adds the response of global component i of the displacement to nodal quantity
 * (node g, global component j) with weight w. */
static void add_global(const bem_operator *op, size_t g, int what, int j, double w, double *R, double *r0)
{
  const double *Q = op->sys.Q + 4 * g;
  for (int c = 0; c < 2; c++) {
    double qjc = Q[2 * c + j]; /* global component j of local axis c */
    if (qjc != 0.0)
      add_dof(op, g, what, c, w * qjc, R, r0);
  }
}

int bem_operator_probe(const bem_operator *op, size_t npts, const double *xy, double *R, double *r0)
{
  if (!op || (npts && (!xy || !R || !r0)))
    return doline_error(DOLINE_EINVAL, "bem_operator_probe: NULL argument");
  const bem_model *m = op->model;
  size_t n = op->n;
  memset(R, 0, 2 * npts * n * sizeof(double));
  memset(r0, 0, 2 * npts * sizeof(double));
  bem_quad q;
  int rc = bem_quad_init(&q);
  if (rc)
    return rc;
  for (size_t p = 0; p < npts; p++) {
    double x = xy[2 * p], y = xy[2 * p + 1];
    double *Rx = R + 2 * p * n, *Ry = Rx + n;
    /* on a far-field boundary: interpolate the nodal displacements */
    int done = 0;
    for (size_t ip = 0; ip < m->nparts && !done; ip++) {
      const bem_part *pt = &m->parts[ip];
      int inset = (pt->region[0] >= 0 && op->set[pt->region[0]]) || (pt->region[1] >= 0 && op->set[pt->region[1]]);
      if (!inset)
        continue;
      for (size_t ie = 0; ie < pt->ne && !done; ie++) {
        bem_elem e;
        bem_elem_get(m, (int)ip, ie, 1, &e);
        double L = bem_elem_length(&e);
        if (hypot(x - e.gx[1], y - e.gy[1]) > 1.5 * L)
          continue;
        double xi, d = bem_elem_distance(&e, x, y, &xi);
        if (d > 1e-6 * L)
          continue;
        double N3[3];
        bem_elem_shape(&e, xi, N3);
        for (int k = 0; k < 3; k++)
          for (int j = 0; j < 2; j++)
            add_global(op, e.node[k], 0, j, N3[k], j ? Ry : Rx, &r0[2 * p + j]);
        done = 1;
      }
    }
    if (done)
      continue;
    /* interior: Somigliana, u_i = sum G_ij t_j - H_ij u_j over the region containing the point */
    int r = -1;
    for (size_t rr = 0; rr < m->nregions && r < 0; rr++) {
      if (!op->set[rr])
        continue;
      double w = 0.0;
      for (size_t ip = 0; ip < m->nparts; ip++) {
        const bem_part *pt = &m->parts[ip];
        for (int sd = 0; sd < 2; sd++) {
          if (pt->region[sd] != (int)rr)
            continue;
          size_t nseg = pt->closed ? pt->np : pt->np - 1;
          for (size_t i = 0; i < nseg; i++) {
            size_t j = (i + 1) % pt->np;
            double ax = pt->xy[2 * i] - x, ay = pt->xy[2 * i + 1] - y;
            double bx = pt->xy[2 * j] - x, by = pt->xy[2 * j + 1] - y;
            w += pt->side[sd] * atan2(ax * by - ay * bx, ax * bx + ay * by);
          }
        }
      }
      if (lround(w / (2.0 * M_PI)) + m->regions[rr].unbounded == 1)
        r = (int)rr;
    }
    if (r < 0)
      return doline_error(DOLINE_EINVAL, "bem_operator_probe: point (%g, %g) m is not in the far field", x, y);
    bem_elem *el;
    size_t ne;
    if ((rc = bem_region_elements(m, r, &el, &ne)))
      return rc;
    bem_kelvin k;
    bem_kelvin_init(&k, m->regions[r].mat.E, m->regions[r].mat.nu);
    for (size_t ie = 0; ie < ne; ie++) {
      const bem_elem *e = &el[ie];
      int tsgn = bem_part_tsign(&m->parts[e->part], r);
      double G[2][6], H[2][6];
      bem_elem_integrate(&k, &q, e, x, y, -1, G, H);
      for (int kk = 0; kk < 3; kk++)
        for (int j = 0; j < 2; j++)
          for (int i = 0; i < 2; i++) {
            double *Ri = i ? Ry : Rx, *ri = &r0[2 * p + i];
            add_global(op, e->node[kk], 1, j, tsgn * G[i][2 * kk + j], Ri, ri);
            add_global(op, e->node[kk], 0, j, -H[i][2 * kk + j], Ri, ri);
          }
    }
    free(el);
  }
  return DOLINE_OK;
}
