/* Quadratic boundary elements: geometry, shape functions and their integration.
 *
 * Geometry is the quadratic through the element's three points at xi = -1, 0, 1. The
 * functional (collocation) nodes sit at xi = -1, 0, 1, except at the ends of an open part,
 * where the end node moves to -+(1 - BEM_DISC) (semi-discontinuous element, Becker,
 * "The Boundary Element Method in Engineering", 1992), and the shape functions are the
 * Lagrange polynomials through the functional nodes.
 *
 * Quadrature (standard practice, cf. Becker 1992, Brebbia & Dominguez 1992):
 *  - regular: Gauss-Legendre with recursive bisection until every piece is at least 1.5
 *    piece lengths from the source, 4 / 6 / 8 points by distance (error < 1e-11 relative
 *    from the Bernstein-ellipse estimate rho^-2n);
 *  - singular (source at a functional node): the element is split at the source and each
 *    side is integrated on pieces graded geometrically towards it (ratio 0.3, 12 points
 *    each, 26 levels), which integrates ln r and the bounded T N_k products to ~1e-12;
 *    the strongly singular T block of the source node itself is left to the rigid-body
 *    identity (assemble.c). */
#include "bem_internal.h"

#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdatomic.h>
#include <string.h>
#include <threads.h>

/* The Gauss-Legendre rules are computed once (GSL) and copied to each caller: bem_quad_init
 * runs per interior point in eval.c. A failed first computation (no memory) is tried again by
 * the next call. */
static once_flag quad_once = ONCE_FLAG_INIT;
static mtx_t quad_lock;
static atomic_int quad_ready;
static bem_quad quad_table;

static void quad_lock_init(void) { mtx_init(&quad_lock, mtx_plain); }

static int quad_compute(bem_quad *q)
{
  static const int ns[BEM_NQ] = {4, 6, 8, 12};
  doline_gsl_begin();
  for (int t = 0; t < BEM_NQ; t++) {
    q->n[t] = ns[t];
    gsl_integration_glfixed_table *tab = gsl_integration_glfixed_table_alloc((size_t)ns[t]);
    if (!tab) {
      doline_gsl_end();
      return doline_error(DOLINE_ENOMEM, "bem: cannot allocate the %d-point Gauss table", ns[t]);
    }
    for (int i = 0; i < ns[t]; i++)
      gsl_integration_glfixed_point(-1.0, 1.0, (size_t)i, &q->x[t][i], &q->w[t][i], tab);
    gsl_integration_glfixed_table_free(tab);
  }
  return doline_gsl_end();
}

int bem_quad_init(bem_quad *q)
{
  if (!atomic_load_explicit(&quad_ready, memory_order_acquire)) {
    call_once(&quad_once, quad_lock_init);
    mtx_lock(&quad_lock);
    int rc = DOLINE_OK;
    if (!atomic_load_explicit(&quad_ready, memory_order_relaxed) && !(rc = quad_compute(&quad_table)))
      atomic_store_explicit(&quad_ready, 1, memory_order_release);
    mtx_unlock(&quad_lock);
    if (rc)
      return rc;
  }
  *q = quad_table;
  return DOLINE_OK;
}

void bem_elem_geom(const bem_elem *e, double xi, double *x, double *y, double *dx, double *dy)
{
  double L0 = 0.5 * xi * (xi - 1.0), L1 = 1.0 - xi * xi, L2 = 0.5 * xi * (xi + 1.0);
  double d0 = xi - 0.5, d1 = -2.0 * xi, d2 = xi + 0.5;
  *x = L0 * e->gx[0] + L1 * e->gx[1] + L2 * e->gx[2];
  *y = L0 * e->gy[0] + L1 * e->gy[1] + L2 * e->gy[2];
  *dx = d0 * e->gx[0] + d1 * e->gx[1] + d2 * e->gx[2];
  *dy = d0 * e->gy[0] + d1 * e->gy[1] + d2 * e->gy[2];
}

void bem_elem_shape(const bem_elem *e, double xi, double N[3])
{
  const double *a = e->xi;
  N[0] = (xi - a[1]) * (xi - a[2]) / ((a[0] - a[1]) * (a[0] - a[2]));
  N[1] = (xi - a[0]) * (xi - a[2]) / ((a[1] - a[0]) * (a[1] - a[2]));
  N[2] = (xi - a[0]) * (xi - a[1]) / ((a[2] - a[0]) * (a[2] - a[1]));
}

void bem_elem_dshape(const bem_elem *e, double xi, double dN[3])
{
  const double *a = e->xi;
  dN[0] = (2.0 * xi - a[1] - a[2]) / ((a[0] - a[1]) * (a[0] - a[2]));
  dN[1] = (2.0 * xi - a[0] - a[2]) / ((a[1] - a[0]) * (a[1] - a[2]));
  dN[2] = (2.0 * xi - a[0] - a[1]) / ((a[2] - a[0]) * (a[2] - a[1]));
}

void bem_elem_get(const bem_model *m, int part, size_t ie, int sign, bem_elem *e)
{
  const bem_part *p = &m->parts[part];
  for (int k = 0; k < 3; k++) {
    size_t ip = 2 * ie + (size_t)k;
    if (p->closed)
      ip %= p->np;
    e->gx[k] = p->xy[2 * ip];
    e->gy[k] = p->xy[2 * ip + 1];
    e->ip[k] = ip;
    e->node[k] = p->node0 + ip;
    e->xi[k] = (double)k - 1.0;
  }
  if (!p->closed && ie == 0)
    e->xi[0] = -1.0 + BEM_DISC;
  if (!p->closed && ie + 1 == p->ne)
    e->xi[2] = 1.0 - BEM_DISC;
  e->part = part;
  e->sign = sign;
}

double bem_elem_length(const bem_elem *e)
{
  return hypot(e->gx[1] - e->gx[0], e->gy[1] - e->gy[0]) + hypot(e->gx[2] - e->gx[1], e->gy[2] - e->gy[1]);
}

double bem_elem_distance(const bem_elem *e, double px, double py, double *xi_closest)
{
  double best = HUGE_VAL, bxi = 0.0, x, y, dx, dy;
  for (int i = 0; i <= 16; i++) {
    double xi = -1.0 + i / 8.0;
    bem_elem_geom(e, xi, &x, &y, &dx, &dy);
    double d = hypot(x - px, y - py);
    if (d < best) {
      best = d;
      bxi = xi;
    }
  }
  /* Newton on f(xi) = (x - p) . x' = 0, kept inside [-1, 1]. */
  double nxi = bxi;
  for (int it = 0; it < 20; it++) {
    bem_elem_geom(e, nxi, &x, &y, &dx, &dy);
    double ddx = e->gx[0] - 2.0 * e->gx[1] + e->gx[2], ddy = e->gy[0] - 2.0 * e->gy[1] + e->gy[2];
    double f = (x - px) * dx + (y - py) * dy;
    double fp = dx * dx + dy * dy + (x - px) * ddx + (y - py) * ddy;
    if (fp <= 0.0)
      break;
    double step = f / fp;
    nxi -= step;
    if (nxi < -1.0) nxi = -1.0;
    if (nxi > 1.0) nxi = 1.0;
    if (fabs(step) < 1e-15)
      break;
  }
  bem_elem_geom(e, nxi, &x, &y, &dx, &dy);
  double d = hypot(x - px, y - py);
  if (d <= best) {
    best = d;
    bxi = nxi;
  }
  if (xi_closest)
    *xi_closest = bxi;
  return best;
}

typedef struct integ_ctx {
  const bem_kelvin *k;
  const bem_quad *q;
  const bem_elem *e;
  double px, py;
  int skip;          /* node whose H block is not integrated (-1 none) */
  int stress;        /* 0: G, H; 1: D, S stress kernels; 2: subtracted stress */
  double (*G)[6], (*H)[6];
  double (*Ds)[6], (*Ss)[6];
  const bem_subtract *sub;
  double *sig;
} integ_ctx;

static void piece(integ_ctx *c, double a, double b, int t)
{
  const bem_quad *q = c->q;
  double h = 0.5 * (b - a), mid = 0.5 * (a + b);
  for (int g = 0; g < q->n[t]; g++) {
    double xi = mid + h * q->x[t][g], w = h * q->w[t][g];
    double x, y, dx, dy, N[3];
    bem_elem_geom(c->e, xi, &x, &y, &dx, &dy);
    double J = hypot(dx, dy), nx = c->e->sign * dy / J, ny = -c->e->sign * dx / J;
    bem_elem_shape(c->e, xi, N);
    double rx = x - c->px, ry = y - c->py;
    if (rx * rx + ry * ry == 0.0)
      continue;
    double wj = w * J;
    if (!c->stress) {
      double U[2][2], T[2][2];
      bem_kelvin_UT(c->k, rx, ry, nx, ny, U, T);
      for (int kk = 0; kk < 3; kk++) {
        double f = N[kk] * wj;
        for (int i = 0; i < 2; i++)
          for (int j = 0; j < 2; j++) {
            c->G[i][2 * kk + j] += U[i][j] * f;
            if (kk != c->skip)
              c->H[i][2 * kk + j] += T[i][j] * f;
          }
      }
    } else if (c->stress == 2) {
      /* D (t_h - t~) - S (u_h - u~), t~ = sigma~ n and u~ the linear field at x. */
      const bem_subtract *sb = c->sub;
      double D[2][3], S[2][3], dt[2], du[2];
      bem_kelvin_DS(c->k, rx, ry, nx, ny, D, S);
      double ex = x - sb->xb, ey = y - sb->yb;
      dt[0] = -(sb->s[0] * nx + sb->s[2] * ny);
      dt[1] = -(sb->s[2] * nx + sb->s[1] * ny);
      du[0] = -(sb->ub[0] + sb->gu[0][0] * ex + sb->gu[0][1] * ey);
      du[1] = -(sb->ub[1] + sb->gu[1][0] * ex + sb->gu[1][1] * ey);
      for (int kk = 0; kk < 3; kk++)
        for (int j = 0; j < 2; j++) {
          dt[j] += N[kk] * sb->te[kk][j];
          du[j] += N[kk] * sb->ue[kk][j];
        }
      for (int cc = 0; cc < 3; cc++)
        for (int j = 0; j < 2; j++)
          c->sig[cc] += (D[j][cc] * dt[j] - S[j][cc] * du[j]) * wj;
    } else {
      double D[2][3], S[2][3];
      bem_kelvin_DS(c->k, rx, ry, nx, ny, D, S);
      for (int kk = 0; kk < 3; kk++) {
        double f = N[kk] * wj;
        for (int cc = 0; cc < 3; cc++)
          for (int j = 0; j < 2; j++) {
            c->Ds[cc][2 * kk + j] += D[j][cc] * f;
            c->Ss[cc][2 * kk + j] += S[j][cc] * f;
          }
      }
    }
  }
}

static void adapt(integ_ctx *c, double a, double b, int depth)
{
  double x[3], y[3], dx, dy;
  bem_elem_geom(c->e, a, &x[0], &y[0], &dx, &dy);
  bem_elem_geom(c->e, 0.5 * (a + b), &x[1], &y[1], &dx, &dy);
  bem_elem_geom(c->e, b, &x[2], &y[2], &dx, &dy);
  double L = hypot(x[1] - x[0], y[1] - y[0]) + hypot(x[2] - x[1], y[2] - y[1]);
  double d = HUGE_VAL;
  for (int i = 0; i < 3; i++) {
    double di = hypot(x[i] - c->px, y[i] - c->py);
    if (di < d) d = di;
  }
  if (d < 1.5 * L && depth < 48) {
    double m = 0.5 * (a + b);
    adapt(c, a, m, depth + 1);
    adapt(c, m, b, depth + 1);
    return;
  }
  piece(c, a, b, d > 6.0 * L ? 0 : d > 3.0 * L ? 1 : 2);
}

/* Graded pieces from the singular point s towards the end e (either direction). */
static void graded(integ_ctx *c, double s, double e)
{
  const double ratio = 0.3;
  const int levels = 26;
  double len = e - s, f = 1.0;
  for (int l = 0; l < levels; l++) {
    double f2 = f * ratio;
    double a = s + len * f2, b = s + len * f;
    if (a < b) piece(c, a, b, 3); else piece(c, b, a, 3);
    f = f2;
  }
}

void bem_elem_integrate(const bem_kelvin *k, const bem_quad *q, const bem_elem *e, double px,
                        double py, int sing, double G[2][6], double H[2][6])
{
  memset(G, 0, sizeof(double) * 12);
  memset(H, 0, sizeof(double) * 12);
  integ_ctx c = {.k = k, .q = q, .e = e, .px = px, .py = py, .skip = sing, .stress = 0, .G = G, .H = H};
  if (sing < 0) {
    adapt(&c, -1.0, 1.0, 0);
    return;
  }
  double s = e->xi[sing];
  if (s > -1.0)
    graded(&c, s, -1.0);
  if (s < 1.0)
    graded(&c, s, 1.0);
}

void bem_elem_integrate_stress(const bem_kelvin *k, const bem_quad *q, const bem_elem *e,
                               double px, double py, double Ds[3][6], double Ss[3][6])
{
  memset(Ds, 0, sizeof(double) * 18);
  memset(Ss, 0, sizeof(double) * 18);
  integ_ctx c = {.k = k, .q = q, .e = e, .px = px, .py = py, .skip = -1, .stress = 1, .Ds = Ds, .Ss = Ss};
  adapt(&c, -1.0, 1.0, 0);
}

void bem_elem_integrate_stress_sub(const bem_kelvin *k, const bem_quad *q, const bem_elem *e,
                                   double px, double py, const bem_subtract *sub, double sig[3])
{
  integ_ctx c = {.k = k, .q = q, .e = e, .px = px, .py = py, .skip = -1, .stress = 2, .sub = sub, .sig = sig};
  adapt(&c, -1.0, 1.0, 0);
}
