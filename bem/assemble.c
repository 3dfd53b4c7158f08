/* Collocation assembly of the dense BEM system and its LAPACK solve.
 *
 * For a region R and a collocation node P of its boundary (Brebbia & Dominguez 1992, 2-D elastostatics chapter):
 *   c(P) u(P) + sum_e int_e T u dG = sum_e int_e U t dG
 * discretised with the quadratic shape functions. The block of P itself (c + CPV int T N_P)
 * comes from the rigid-body identity: a translation of the region gives zero traction, so
 *   H_PP = - sum_{k != P} H_Pk              (bounded region)
 *   H_PP = - sum_{k != P} H_Pk + I          (unbounded region: the circle at infinity
 *                                            contributes -I for a rigid translation),
 * which avoids the Cauchy principal value and the free term c altogether.
 * Each node has a local frame Q (identity, or (n, s) on rollers); in it, each component of u
 * and t is either given or an unknown. Parts shared by two regions carry u and t unknowns
 * (t in the convention of the region on the part's left, the other region sees -t). */
#include "bem_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void dgesv_(const int *n, const int *nrhs, double *a, const int *lda, int *ipiv, double *b,
            const int *ldb, int *info);

int bem_lu_solve(int n, double *A, int nrhs, double *B, int ldb)
{
  int *ipiv = malloc((size_t)(n > 0 ? n : 1) * sizeof(int)), info = 0;
  if (!ipiv)
    return doline_error(DOLINE_ENOMEM, "out of memory for the LU pivots (n = %d)", n);
  dgesv_(&n, &nrhs, A, &n, ipiv, B, &ldb, &info);
  free(ipiv);
  if (info > 0)
    return doline_error(DOLINE_ESINGULAR, "BEM system is singular (zero pivot %d of %d): "
                        "is the model fixed against rigid motion?", info, n);
  if (info < 0)
    return doline_error(DOLINE_EINVAL, "dgesv: argument %d invalid", -info);
  return DOLINE_OK;
}

void bem_system_free(bem_system *s)
{
  free(s->A);
  free(s->b);
  free(s->Q);
  free(s->ui);
  free(s->ti);
  free(s->uv);
  free(s->tv);
  free(s->part_of);
  free(s->active_node);
  memset(s, 0, sizeof *s);
}

/* Adds H u - tsgn G t of node `node` to the two rows at `row`. */
static void scatter(bem_system *s, int row, int tsgn, size_t node, const double Hb[2][2],
                    const double Gb[2][2])
{
  const double *Q = s->Q + 4 * node;
  size_t ld = (size_t)s->nrow;
  for (int c = 0; c < 2; c++) {
    double ex = Q[2 * c], ey = Q[2 * c + 1];
    double hq[2] = {Hb[0][0] * ex + Hb[0][1] * ey, Hb[1][0] * ex + Hb[1][1] * ey};
    int ui = s->ui[2 * node + c];
    if (ui >= 0) {
      s->A[(size_t)ui * ld + (size_t)row] += hq[0];
      s->A[(size_t)ui * ld + (size_t)row + 1] += hq[1];
    } else {
      double v = s->uv[2 * node + c];
      s->b[row] -= hq[0] * v;
      s->b[row + 1] -= hq[1] * v;
    }
    if (!Gb)
      continue;
    double gq[2] = {tsgn * (Gb[0][0] * ex + Gb[0][1] * ey), tsgn * (Gb[1][0] * ex + Gb[1][1] * ey)};
    int ti = s->ti[2 * node + c];
    if (ti >= 0) {
      s->A[(size_t)ti * ld + (size_t)row] -= gq[0];
      s->A[(size_t)ti * ld + (size_t)row + 1] -= gq[1];
    } else {
      double v = s->tv[2 * node + c];
      s->b[row] += gq[0] * v;
      s->b[row + 1] += gq[1] * v;
    }
  }
}

int bem_system_build(const bem_model *m, const unsigned char *active, bem_iface_mode mode,
                     int extra_rows, bem_system *s)
{
  double t0 = doline_clock_seconds();
  memset(s, 0, sizeof *s);
  size_t nn = bem_model_total_nodes(m);
  s->nnodes = nn;
  s->Q = calloc(4 * nn + 1, sizeof(double));
  s->ui = malloc((2 * nn + 1) * sizeof(int));
  s->ti = malloc((2 * nn + 1) * sizeof(int));
  s->uv = calloc(2 * nn + 1, sizeof(double));
  s->tv = calloc(2 * nn + 1, sizeof(double));
  s->part_of = malloc((nn + 1) * sizeof(int));
  s->active_node = calloc(nn + 1, 1);
  if (!s->Q || !s->ui || !s->ti || !s->uv || !s->tv || !s->part_of || !s->active_node) {
    bem_system_free(s);
    return doline_error(DOLINE_ENOMEM, "out of memory for the BEM dof map (%zu nodes)", nn);
  }
  int nunk = 0, nbem = 0;
  for (size_t ip = 0; ip < m->nparts; ip++) {
    const bem_part *p = &m->parts[ip];
    int na = 0;
    for (int k = 0; k < 2; k++)
      if (p->region[k] >= 0 && active[p->region[k]])
        na++;
    for (size_t i = 0; i < p->np; i++) {
      size_t g = p->node0 + i;
      s->part_of[g] = (int)ip;
      double *Q = s->Q + 4 * g;
      Q[0] = 1.0; Q[1] = 0.0; Q[2] = 0.0; Q[3] = 1.0;
      s->ui[2 * g] = s->ui[2 * g + 1] = s->ti[2 * g] = s->ti[2 * g + 1] = -1;
      if (!na)
        continue;
      s->active_node[g] = 1;
      switch (p->bc) {
      case BEM_BC_TRACTION: {
        double t[2];
        bem_part_traction_given(m, p, i, t);
        s->tv[2 * g] = t[0];
        s->tv[2 * g + 1] = t[1];
        s->ui[2 * g] = nunk++;
        s->ui[2 * g + 1] = nunk++;
        break;
      }
      case BEM_BC_DISPLACEMENT:
        s->uv[2 * g] = p->val[2 * i];
        s->uv[2 * g + 1] = p->val[2 * i + 1];
        s->ti[2 * g] = nunk++;
        s->ti[2 * g + 1] = nunk++;
        break;
      case BEM_BC_ROLLER: {
        double nx = p->nrm[2 * i], ny = p->nrm[2 * i + 1];
        Q[0] = nx; Q[1] = ny; Q[2] = -ny; Q[3] = nx;
        s->ti[2 * g] = nunk++;     /* t_n unknown, u_n = 0 */
        s->ui[2 * g + 1] = nunk++; /* u_s unknown, t_s = 0 */
        break;
      }
      case BEM_BC_INTERFACE:
        s->ti[2 * g] = nunk++;
        s->ti[2 * g + 1] = nunk++;
        if (na == 2 || mode == BEM_IFACE_BOTH) {
          s->ui[2 * g] = nunk++;
          s->ui[2 * g + 1] = nunk++;
        } else if (mode == BEM_IFACE_COLUMNS) {
          s->ui[2 * g] = s->ui[2 * g + 1] = -2;
        } else {
          s->uv[2 * g] = p->val[2 * i];
          s->uv[2 * g + 1] = p->val[2 * i + 1];
        }
        break;
      }
      nbem += 2 * na;
    }
  }
  int nextra = 0;
  for (size_t g = 0; g < 2 * nn; g++)
    if (s->ui[g] == -2)
      s->ui[g] = nunk + nextra++;
  s->nunk = nunk;
  s->nbem = nbem;
  s->nextra_col = nextra;
  s->nrow = nbem + extra_rows;
  if (s->nrow != nunk) {
    int nr = s->nrow;
    bem_system_free(s);
    return doline_error(DOLINE_EINVAL, "BEM model: %d equations for %d unknowns (is every part attached "
                        "to its region(s) and every INTERFACE part to at most two?)", nr, nunk);
  }
  if (nunk == 0) {
    bem_system_free(s);
    return doline_error(DOLINE_EINVAL, "BEM model has no unknowns");
  }
  s->A = calloc((size_t)s->nrow * (size_t)(nunk + nextra), sizeof(double));
  s->b = calloc((size_t)s->nrow, sizeof(double));
  if (!s->A || !s->b) {
    bem_system_free(s);
    return doline_error(DOLINE_ENOMEM, "out of memory for a %d x %d BEM matrix", nunk, nunk + nextra);
  }
  bem_quad q;
  int qrc = bem_quad_init(&q);
  if (qrc) {
    bem_system_free(s);
    return qrc;
  }
  int row = 0;
  for (size_t r = 0; r < m->nregions; r++) {
    if (!active[r])
      continue;
    bem_elem *el;
    size_t ne;
    int rc = bem_region_elements(m, (int)r, &el, &ne);
    if (rc) {
      bem_system_free(s);
      return rc;
    }
    bem_kelvin k;
    bem_kelvin_init(&k, m->regions[r].mat.E, m->regions[r].mat.nu);
    double cinf = m->regions[r].unbounded ? 1.0 : 0.0;
    for (size_t ip = 0; ip < m->nparts; ip++) {
      const bem_part *p = &m->parts[ip];
      if (p->region[0] != (int)r && p->region[1] != (int)r)
        continue;
      for (size_t i = 0; i < p->np; i++) {
        double px = p->cxy[2 * i], py = p->cxy[2 * i + 1];
        double sumH[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
        for (size_t ie = 0; ie < ne; ie++) {
          const bem_elem *e = &el[ie];
          int sing = -1;
          if (e->part == (int)ip)
            for (int kk = 0; kk < 3; kk++)
              if (e->ip[kk] == i)
                sing = kk;
          double G[2][6], H[2][6];
          bem_elem_integrate(&k, &q, e, px, py, sing, G, H);
          int tsgn = bem_part_tsign(&m->parts[e->part], (int)r);
          for (int kk = 0; kk < 3; kk++) {
            double Hb[2][2] = {{H[0][2 * kk], H[0][2 * kk + 1]}, {H[1][2 * kk], H[1][2 * kk + 1]}};
            double Gb[2][2] = {{G[0][2 * kk], G[0][2 * kk + 1]}, {G[1][2 * kk], G[1][2 * kk + 1]}};
            scatter(s, row, tsgn, e->node[kk], Hb, Gb);
            for (int a = 0; a < 2; a++)
              for (int b = 0; b < 2; b++)
                sumH[a][b] += Hb[a][b];
          }
        }
        double Hd[2][2] = {{cinf - sumH[0][0], -sumH[0][1]}, {-sumH[1][0], cinf - sumH[1][1]}};
        scatter(s, row, 1, p->node0 + i, Hd, NULL);
        row += 2;
      }
    }
    free(el);
  }
  s->t_assemble = doline_clock_seconds() - t0;
  return DOLINE_OK;
}

void bem_system_extract(const bem_system *s, const double *x, double *u, double *t)
{
  for (size_t g = 0; g < s->nnodes; g++) {
    const double *Q = s->Q + 4 * g;
    double ul[2], tl[2];
    for (int c = 0; c < 2; c++) {
      int ui = s->ui[2 * g + c], ti = s->ti[2 * g + c];
      ul[c] = (ui >= 0 && ui < s->nunk) ? x[ui] : s->uv[2 * g + c];
      tl[c] = ti >= 0 ? x[ti] : s->tv[2 * g + c];
    }
    u[2 * g] = Q[0] * ul[0] + Q[2] * ul[1];
    u[2 * g + 1] = Q[1] * ul[0] + Q[3] * ul[1];
    t[2 * g] = Q[0] * tl[0] + Q[2] * tl[1];
    t[2 * g + 1] = Q[1] * tl[0] + Q[3] * tl[1];
  }
}

int bem_solution_alloc(const bem_model *m, bem_solution **out)
{
  bem_solution *s = calloc(1, sizeof(bem_solution));
  if (!s)
    return doline_error(DOLINE_ENOMEM, "out of memory for a BEM solution");
  int rc = bem_model_copy(m, &s->own);
  if (rc) {
    free(s);
    return rc;
  }
  s->model = s->own;
  s->nnodes = bem_model_total_nodes(m);
  s->u = calloc(2 * s->nnodes + 1, sizeof(double));
  s->t = calloc(2 * s->nnodes + 1, sizeof(double));
  s->valid = calloc(s->nnodes + 1, 1);
  if (!s->u || !s->t || !s->valid) {
    bem_solution_destroy(s);
    return doline_error(DOLINE_ENOMEM, "out of memory for a BEM solution");
  }
  *out = s;
  return DOLINE_OK;
}

void bem_solution_destroy(bem_solution *s)
{
  if (!s)
    return;
  bem_model_destroy(s->own);
  free(s->u);
  free(s->t);
  free(s->valid);
  free(s);
}

void bem_solution_info(const bem_solution *s, bem_info *info)
{
  if (s && info)
    *info = s->info;
}

/* A bounded piece of the model (regions joined by shared parts) with no displacement
 * condition and rollers of a single direction can move rigidly: its BEM matrix is singular
 * in exact arithmetic, and LU would return round-off garbage instead of a zero pivot. */
static int check_fixed(const bem_model *m)
{
  size_t nr = m->nregions;
  int *comp = malloc(nr * sizeof(int));
  if (!comp)
    return doline_error(DOLINE_ENOMEM, "out of memory");
  for (size_t r = 0; r < nr; r++)
    comp[r] = (int)r;
  for (int changed = 1; changed;) {
    changed = 0;
    for (size_t ip = 0; ip < m->nparts; ip++) {
      const bem_part *p = &m->parts[ip];
      if (p->region[0] < 0 || p->region[1] < 0)
        continue;
      int a = comp[p->region[0]], b = comp[p->region[1]], c = a < b ? a : b;
      if (a != b) {
        for (size_t r = 0; r < nr; r++)
          if (comp[r] == a || comp[r] == b)
            comp[r] = c;
        changed = 1;
      }
    }
  }
  int rc = DOLINE_OK;
  for (size_t c = 0; c < nr && !rc; c++) {
    int present = 0, unbounded = 0, fixed = 0;
    double n0x = 0.0, n0y = 0.0, cross = 0.0;
    for (size_t r = 0; r < nr; r++)
      if (comp[r] == (int)c) {
        present = 1;
        unbounded |= m->regions[r].unbounded;
      }
    if (!present || unbounded)
      continue;
    for (size_t ip = 0; ip < m->nparts; ip++) {
      const bem_part *p = &m->parts[ip];
      if (p->region[0] < 0 || comp[p->region[0]] != (int)c)
        continue;
      if (p->bc == BEM_BC_DISPLACEMENT || (p->bc == BEM_BC_INTERFACE && p->region[1] < 0))
        fixed = 1;
      if (p->bc == BEM_BC_ROLLER)
        for (size_t i = 0; i < p->np; i++) {
          double nx = p->nrm[2 * i], ny = p->nrm[2 * i + 1];
          if (n0x == 0.0 && n0y == 0.0) {
            n0x = nx;
            n0y = ny;
          }
          cross = fmax(cross, fabs(n0x * ny - n0y * nx));
        }
    }
    if (!fixed && cross < 1e-3)
      rc = doline_error(DOLINE_ESINGULAR, "BEM model: region %zu (and those joined to it) has no displacement "
                        "condition and at most one roller direction, so it can move rigidly", c);
  }
  free(comp);
  return rc;
}

int bem_solve(const bem_model *m, bem_solution **out)
{
  if (!m || !out)
    return doline_error(DOLINE_EINVAL, "bem_solve: NULL argument");
  if (m->nregions == 0)
    return doline_error(DOLINE_EINVAL, "bem_solve: the model has no region");
  unsigned char *active = malloc(m->nregions);
  if (!active)
    return doline_error(DOLINE_ENOMEM, "out of memory");
  memset(active, 1, m->nregions);
  bem_system sys;
  int rc = bem_system_build(m, active, BEM_IFACE_GIVEN, 0, &sys);
  free(active);
  if (rc)
    return rc;
  rc = check_fixed(m);
  if (rc) {
    bem_system_free(&sys);
    return rc;
  }
  return bem_system_solve_finish(m, &sys, doline_clock_seconds(), out);
}

int bem_system_solve_finish(const bem_model *m, bem_system *sys, double t1, bem_solution **out)
{
  int rc = bem_lu_solve(sys->nunk, sys->A, 1, sys->b, sys->nrow);
  double t2 = doline_clock_seconds();
  bem_solution *sol = NULL;
  if (!rc)
    rc = bem_solution_alloc(m, &sol);
  if (rc) {
    bem_system_free(sys);
    return rc;
  }
  bem_system_extract(sys, sys->b, sol->u, sol->t);
  memcpy(sol->valid, sys->active_node, sys->nnodes);
  sol->info.nunknowns = (size_t)sys->nunk;
  sol->info.t_assemble = sys->t_assemble;
  sol->info.t_solve = t2 - t1;
  bem_system_free(sys);
  *out = sol;
  return DOLINE_OK;
}

int bem_solution_part(const bem_solution *s, int part, double *u, double *t)
{
  if (!s || part < 0 || (size_t)part >= s->model->nparts)
    return doline_error(DOLINE_EINVAL, "bem_solution_part: no part %d", part);
  const bem_part *p = &s->model->parts[part];
  if (u)
    memcpy(u, s->u + 2 * p->node0, 2 * p->np * sizeof(double));
  if (t)
    memcpy(t, s->t + 2 * p->node0, 2 * p->np * sizeof(double));
  return DOLINE_OK;
}

int bem_solution_resultant(const bem_solution *s, int part, double F[2])
{
  if (!s || !F || part < 0 || (size_t)part >= s->model->nparts)
    return doline_error(DOLINE_EINVAL, "bem_solution_resultant: no part %d", part);
  const bem_part *p = &s->model->parts[part];
  bem_quad q;
  int rc = bem_quad_init(&q);
  if (rc)
    return rc;
  F[0] = F[1] = 0.0;
  for (size_t ie = 0; ie < p->ne; ie++) {
    bem_elem e;
    bem_elem_get(s->model, part, ie, 1, &e);
    for (int g = 0; g < q.n[3]; g++) {
      double xi = q.x[3][g], N[3], x, y, dx, dy;
      bem_elem_geom(&e, xi, &x, &y, &dx, &dy);
      bem_elem_shape(&e, xi, N);
      double wj = q.w[3][g] * hypot(dx, dy);
      for (int k = 0; k < 3; k++) {
        F[0] += wj * N[k] * s->t[2 * e.node[k]];
        F[1] += wj * N[k] * s->t[2 * e.node[k] + 1];
      }
    }
  }
  return DOLINE_OK;
}
