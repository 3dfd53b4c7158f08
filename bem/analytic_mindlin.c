/* Mindlin's problem (Mindlin 1940, "Stress distribution around a tunnel", Trans. ASCE
 * 105) with the complex-variable displacement solution of Verruijt & Booker (2000),
 * "Complex variable solution of Mindlin's problem of an excavated tunnel", and the
 * conformal map of Verruijt (1997), "A complex variable solution for a deforming circular
 * tunnel in an elastic half-plane", IJNAMG 21.
 *
 * Total state = (1) geostatic stress syy0 = rho g y, sxx0 = K0 syy0 (in equilibrium with
 * gravity, zero traction on y = 0), plus the excavation-induced perturbation, which has
 * no body force, a free surface and the tunnel traction t = -sigma0 . n. That traction
 * has the net upward resultant W = rho g pi r^2 (the weight of the removed material), so
 * the perturbation is split into
 * (2) Melan's solution for the force (0, W) at the tunnel centre (analytic_elastic.c),
 *     which carries the whole resultant and the logarithmic far field, and
 * (3) a self-equilibrated remainder: free surface, tunnel traction -sigma0.n minus the
 *     Melan traction, represented by Laurent series on the annulus alpha < |zeta| < 1.
 * Paper B3 names the same three partial solutions.
 *
 * Conformal map (Verruijt 1997, eq. 2): z = omega(zeta) = -i a (1 + zeta)/(1 - zeta),
 * a = h (1 - alpha^2)/(1 + alpha^2), r/h = 2 alpha/(1 + alpha^2), so |zeta| = 1 is the
 * surface y = 0 (zeta = 1 at infinity) and |zeta| = alpha the tunnel wall.
 *
 * The remainder's boundary condition (Muskhelishvili 1953, section 41, in zeta:
 * phi(zeta) + omega(zeta)/conj(omega'(zeta)) conj(phi'(zeta)) + conj(psi(zeta)) =
 * i integral t ds + const on each boundary) is imposed by least squares at collocation
 * points on both circles; with the series truncated at N terms of each sign this is the
 * truncated version of Verruijt's coefficient recursion. One constant (the difference
 * of the integration constants of the two boundaries) is an extra unknown; psi's
 * constant term is fixed to 0 (a rigid translation). */
#include "doline/bem_analytic.h"
#include "doline/error.h"

#include "analytic_potentials.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>

struct bem_analytic_mindlin {
  bem_analytic_params p;
  int N;
  double G, kappa;
  double alpha, a;   /* annulus inner radius, map scale (m) */
  double S;          /* scale of the traction integrals, rho g h r (N/m) */
  double W;          /* weight of the removed material, N/m */
  double complex *ca, *cb, *cc, *cd; /* phi: a_k zeta^k, b_k (alpha/zeta)^k; psi: c_k, d_k */
  double complex gamma;  /* integration constant of the tunnel wall, N/m */
  double complex uref2G; /* 2 G u at the fixed point */
  double bc_residual;
};

static double complex omega(const bem_analytic_mindlin *m, double complex zeta)
{
  return -I * m->a * (1 + zeta) / (1 - zeta);
}

/* omega(zeta) / conj(omega'(zeta)) = -(1 + zeta)(1 - conj zeta)^2 / (2 (1 - zeta)) */
static double complex wfac(double complex zeta)
{
  double complex q = 1 - conj(zeta);
  return -(1 + zeta) * q * q / (2 * (1 - zeta));
}

/* Traction integral i int t ds of the perturbation on the tunnel wall at angle t about
 * the centre, body on the left (clockwise), with t = -sigma0.n_body = sigma0.e_r:
 * tx + i ty = rho g (-h + r sin t)(K0 cos t + i sin t), ds = -r dt, so
 * F(t) = -i r rho g int_0^t (-h + r sin s)(K0 cos s + i sin s) ds. The secular term
 * rho g r^2 t / 2 (the resultant W) matches Melan's i A (1 + kappa) t. */
static double complex f_total(const bem_analytic_params *p, double t)
{
  double h = p->depth, r = p->radius, K = p->K0;
  double s = sin(t), c = cos(t);
  double complex Gt = -h * K * s + I * h * c + 0.5 * r * K * s * s +
                      I * r * (0.5 * t - 0.25 * sin(2 * t));
  return -I * r * p->rho * p->g * Gt;
}

/* Melan part: boundary function phi + z conj(phi') + conj(psi) at z. */
static double complex f_melan(const bem_analytic_mindlin *m, double complex z)
{
  ana_pot q;
  ana_melan_pot(m->kappa, m->p.depth, 0, m->W, z, &q);
  return q.phi + z * conj(q.Phi) + conj(q.psi);
}

/* Remainder potentials and their zeta derivatives at zeta. */
typedef struct series_val {
  double complex f, f1, f2; /* phi, phi', phi'' (d/dzeta) */
  double complex g, g1;     /* psi, psi' */
} series_val;

static void series_eval(const bem_analytic_mindlin *m, double complex zeta, series_val *v)
{
  int N = m->N;
  double complex zi = 1 / zeta, q = m->alpha * zi;
  double complex pk = 1, qk = 1; /* zeta^k, (alpha/zeta)^k */
  v->f = m->ca[0];
  v->f1 = v->f2 = 0;
  v->g = v->g1 = 0;
  for (int k = 1; k <= N; k++) {
    double complex pkm = pk; /* zeta^(k-1) */
    pk *= zeta;
    qk *= q;
    double dk = k;
    /* positive powers */
    v->f += m->ca[k] * pk;
    v->f1 += m->ca[k] * dk * pkm;
    if (k >= 2)
      v->f2 += m->ca[k] * dk * (dk - 1) * pkm * zi;
    v->g += m->cc[k] * pk;
    v->g1 += m->cc[k] * dk * pkm;
    /* negative powers: d/dzeta (alpha/zeta)^k = -k (alpha/zeta)^k / zeta */
    v->f += m->cb[k] * qk;
    v->f1 += -m->cb[k] * dk * qk * zi;
    v->f2 += m->cb[k] * dk * (dk + 1) * qk * zi * zi;
    v->g += m->cd[k] * qk;
    v->g1 += -m->cd[k] * dk * qk * zi;
  }
}

/* Remainder potentials in z at zeta (z = omega(zeta)). */
static void series_pot(const bem_analytic_mindlin *m, double complex zeta, ana_pot *p)
{
  series_val v;
  series_eval(m, zeta, &v);
  double complex om = 1 - zeta;
  double complex w1 = -2 * I * m->a / (om * om); /* omega' */
  p->phi = v.f;
  p->psi = v.g;
  p->Phi = v.f1 / w1;
  /* d/dz (phi'/omega') = (phi'' - phi' omega''/omega') / omega'^2, omega''/omega' = 2/(1-zeta) */
  p->dPhi = (v.f2 - 2 * v.f1 / om) / (w1 * w1);
  p->Psi = v.g1 / w1;
}

/* Boundary function of the remainder at zeta: phi + W conj(phi') + conj(psi). */
static double complex series_bc(const bem_analytic_mindlin *m, double complex zeta)
{
  series_val v;
  series_eval(m, zeta, &v);
  return v.f + wfac(zeta) * conj(v.f1) + conj(v.g);
}

/* Boundary data of the remainder on circle `hole` (0 surface, 1 tunnel) at zeta. */
static double complex bc_data(const bem_analytic_mindlin *m, double complex zeta, int hole)
{
  if (!hole)
    return 0;
  double complex z = omega(m, zeta);
  double t = atan2(cimag(z) + m->p.depth, creal(z)); /* same branch as Melan's clog */
  return f_total(&m->p, t) - f_melan(m, z);
}

static int solve_series(bem_analytic_mindlin *m)
{
  int N = m->N;
  int nphi = 2 * N + 1, npsi = 2 * N;
  int ncol = 2 * (nphi + npsi) + 2;
  int M = 4 * (N + 4); /* points per circle: a 2x overdetermined least-squares fit */
  int nrow = 4 * M;
  doline_gsl_begin(); /* a failed allocation or solve returns here (doline/error.h) */
  gsl_matrix *A = gsl_matrix_calloc(nrow, ncol);
  gsl_vector *b = gsl_vector_alloc(nrow);
  gsl_vector *x = gsl_vector_alloc(ncol);
  gsl_vector *res = gsl_vector_alloc(nrow);
  gsl_vector *tau = gsl_vector_alloc(ncol);
  if (!A || !b || !x || !res || !tau) {
    gsl_matrix_free(A);
    gsl_vector_free(b);
    gsl_vector_free(x);
    gsl_vector_free(res);
    gsl_vector_free(tau);
    doline_gsl_end();
    return doline_error(DOLINE_ENOMEM, "Mindlin series: cannot allocate %d x %d system", nrow,
                        ncol);
  }
  for (int hole = 0; hole < 2; hole++) {
    double rho = hole ? m->alpha : 1.0;
    for (int j = 0; j < M; j++) {
      double th = 2 * M_PI * (j + 0.5) / M; /* offset: never at zeta = 1 (infinity) */
      double complex zeta = rho * cexp(I * th);
      double complex zi = 1 / zeta, q = m->alpha * zi, W = wfac(zeta);
      int row = 2 * (hole * M + j);
      int col = 0;
      /* phi basis: zeta^k (k = 0..N), then (alpha/zeta)^k (k = 1..N) */
      for (int s = 0; s < 2; s++) {
        for (int k = (s ? 1 : 0); k <= N; k++) {
          double complex e, e1;
          if (!s) {
            e = cpow(zeta, k);
            e1 = k ? k * cpow(zeta, k - 1) : 0;
          } else {
            e = cpow(q, k);
            e1 = -k * e * zi;
          }
          double complex cr = e + W * conj(e1);          /* coefficient 1 */
          double complex ci = I * e - I * W * conj(e1);  /* coefficient i */
          gsl_matrix_set(A, row, col, creal(cr));
          gsl_matrix_set(A, row + 1, col, cimag(cr));
          gsl_matrix_set(A, row, col + 1, creal(ci));
          gsl_matrix_set(A, row + 1, col + 1, cimag(ci));
          col += 2;
        }
      }
      /* psi basis: zeta^k (k = 1..N), (alpha/zeta)^k (k = 1..N); enters as conj(c e) */
      for (int s = 0; s < 2; s++) {
        for (int k = 1; k <= N; k++) {
          double complex e = s ? cpow(q, k) : cpow(zeta, k);
          double complex cr = conj(e), ci = -I * conj(e);
          gsl_matrix_set(A, row, col, creal(cr));
          gsl_matrix_set(A, row + 1, col, cimag(cr));
          gsl_matrix_set(A, row, col + 1, creal(ci));
          gsl_matrix_set(A, row + 1, col + 1, cimag(ci));
          col += 2;
        }
      }
      /* gamma: the tunnel wall's integration constant */
      if (hole) {
        gsl_matrix_set(A, row, col, -1);
        gsl_matrix_set(A, row + 1, col + 1, -1);
      }
      double complex d = bc_data(m, zeta, hole) / m->S;
      gsl_vector_set(b, row, creal(d));
      gsl_vector_set(b, row + 1, cimag(d));
    }
  }
  int st = gsl_linalg_QR_decomp(A, tau);
  if (!st)
    st = gsl_linalg_QR_lssolve(A, tau, b, x, res);
  int rc = doline_gsl_end();
  if (st || rc) {
    rc = doline_error(DOLINE_ESINGULAR, "Mindlin series: least-squares solve failed (%s)",
                      gsl_strerror(st ? st : GSL_FAILURE));
  } else {
    int col = 0;
    for (int s = 0; s < 2; s++)
      for (int k = (s ? 1 : 0); k <= N; k++, col += 2) {
        double complex v = m->S * (gsl_vector_get(x, col) + I * gsl_vector_get(x, col + 1));
        if (s)
          m->cb[k] = v;
        else
          m->ca[k] = v;
      }
    for (int s = 0; s < 2; s++)
      for (int k = 1; k <= N; k++, col += 2) {
        double complex v = m->S * (gsl_vector_get(x, col) + I * gsl_vector_get(x, col + 1));
        if (s)
          m->cd[k] = v;
        else
          m->cc[k] = v;
      }
    m->gamma = m->S * (gsl_vector_get(x, col) + I * gsl_vector_get(x, col + 1));
    for (int i = 0; i < ncol; i++)
      if (!isfinite(gsl_vector_get(x, i)))
        rc = doline_error(DOLINE_ENUMERIC, "Mindlin series: non-finite coefficients");
  }
  gsl_matrix_free(A);
  gsl_vector_free(b);
  gsl_vector_free(x);
  gsl_vector_free(res);
  gsl_vector_free(tau);
  return rc;
}

/* Largest boundary misfit on fine grids (not the collocation points) of both circles,
 * relative to S. */
static double bc_misfit(const bem_analytic_mindlin *m)
{
  int M = 16 * (m->N + 4);
  double worst = 0;
  for (int hole = 0; hole < 2; hole++) {
    double rho = hole ? m->alpha : 1.0;
    for (int j = 0; j < M; j++) {
      double complex zeta = rho * cexp(I * 2 * M_PI * (j + 0.25) / M);
      double complex e = series_bc(m, zeta) - (hole ? m->gamma : 0) - bc_data(m, zeta, hole);
      double d = cabs(e) / m->S;
      if (d > worst)
        worst = d;
    }
  }
  return worst;
}

/* Total potentials of the perturbation (Melan + remainder) at z. */
static void perturbation_pot(const bem_analytic_mindlin *m, double complex z, ana_pot *p)
{
  ana_pot q;
  ana_melan_pot(m->kappa, m->p.depth, 0, m->W, z, p);
  double complex zeta = (z + I * m->a) / (z - I * m->a);
  series_pot(m, zeta, &q);
  p->phi += q.phi;
  p->Phi += q.Phi;
  p->dPhi += q.dPhi;
  p->psi += q.psi;
  p->Psi += q.Psi;
}

static double complex disp2G(const bem_analytic_mindlin *m, double complex z)
{
  ana_pot p;
  perturbation_pot(m, z, &p);
  return ana_pot_disp2G(&p, m->kappa, z);
}

static int in_body(const bem_analytic_mindlin *m, double x, double y)
{
  return y <= 0 && hypot(x, y + m->p.depth) >= m->p.radius * (1 - 1e-12) && isfinite(x);
}

int bem_analytic_mindlin_create(const bem_analytic_params *p, int nterms,
                                bem_analytic_mindlin **out)
{
  *out = NULL;
  if (!(p->E > 0))
    return doline_error(DOLINE_EINVAL, "Young's modulus %g Pa must be > 0", p->E);
  if (!(p->nu >= 0 && p->nu < 0.5))
    return doline_error(DOLINE_EINVAL, "Poisson's ratio %g must be in [0, 0.5)", p->nu);
  if (!(p->radius > 0) || !(p->depth > p->radius))
    return doline_error(DOLINE_EINVAL, "tunnel radius %g m and depth %g m need 0 < r < h",
                        p->radius, p->depth);
  if (!(p->rho > 0 && p->g > 0) || !(p->K0 >= 0))
    return doline_error(DOLINE_EINVAL, "rho %g and g %g must be > 0, K0 %g >= 0", p->rho,
                        p->g, p->K0);
  if (!(p->fixed_depth > 0) || fabs(p->fixed_depth - p->depth) < p->radius)
    return doline_error(DOLINE_EINVAL,
                        "fixed-point depth %g m must be > 0 and outside the tunnel", p->fixed_depth);
  if (nterms == 0) {
    /* the Laurent terms decay as alpha^k (alpha = h/r - sqrt((h/r)^2 - 1)): enough for
     * alpha^N ~ 1e-14, at least 40 (h/r = 7: 40; h/r = 1.01: 229 instead of a 40-term
     * series that missed the crown stress's sign) */
    const double hr0 = p->depth / p->radius, al = hr0 - sqrt(hr0 * hr0 - 1);
    const double want = al > 0 && al < 1 ? ceil(log(1e-14) / log(al)) : 400;
    nterms = want < 40 ? 40 : want > 400 ? 400 : (int)want;
  }
  if (nterms < 4 || nterms > 400)
    return doline_error(DOLINE_EINVAL, "nterms %d must be in [4, 400]", nterms);
  bem_analytic_mindlin *m = calloc(1, sizeof *m);
  if (!m)
    return doline_error(DOLINE_ENOMEM, "Mindlin solution: out of memory");
  m->p = *p;
  m->N = nterms;
  m->G = p->E / (2 * (1 + p->nu));
  m->kappa = 3 - 4 * p->nu;
  double hr = p->depth / p->radius;
  m->alpha = hr - sqrt(hr * hr - 1); /* r/h = 2 alpha / (1 + alpha^2), alpha < 1 */
  m->a = p->depth * (1 - m->alpha * m->alpha) / (1 + m->alpha * m->alpha);
  m->S = p->rho * p->g * p->depth * p->radius;
  m->W = p->rho * p->g * M_PI * p->radius * p->radius;
  size_t n = (size_t)nterms + 1;
  m->ca = calloc(n, sizeof *m->ca);
  m->cb = calloc(n, sizeof *m->cb);
  m->cc = calloc(n, sizeof *m->cc);
  m->cd = calloc(n, sizeof *m->cd);
  if (!m->ca || !m->cb || !m->cc || !m->cd) {
    bem_analytic_mindlin_destroy(m);
    return doline_error(DOLINE_ENOMEM, "Mindlin solution: out of memory");
  }
  int rc = solve_series(m);
  if (rc) {
    bem_analytic_mindlin_destroy(m);
    return rc;
  }
  m->bc_residual = bc_misfit(m);
  m->uref2G = disp2G(m, -I * p->fixed_depth);
  if (!isfinite(m->bc_residual) || !isfinite(creal(m->uref2G)) || !isfinite(cimag(m->uref2G))) {
    bem_analytic_mindlin_destroy(m);
    return doline_error(DOLINE_ENUMERIC, "Mindlin solution: non-finite result");
  }
  /* a truncation too short for the tunnel's depth leaves a boundary misfit the caller would
   * not see (a 5e-2 misfit came with the crown stress of the wrong sign) */
  if (m->bc_residual > 1e-4) {
    const double res = m->bc_residual;
    bem_analytic_mindlin_destroy(m);
    return doline_error(DOLINE_ENUMERIC, "Mindlin series of %d terms misfits the boundary by %.2g of "
                        "rho g h r (at most 1e-4); use more terms (h/r = %g)", nterms, res,
                        p->depth / p->radius);
  }
  *out = m;
  return DOLINE_OK;
}

void bem_analytic_mindlin_destroy(bem_analytic_mindlin *m)
{
  if (!m)
    return;
  free(m->ca);
  free(m->cb);
  free(m->cc);
  free(m->cd);
  free(m);
}

int bem_analytic_mindlin_eval_ref(const bem_analytic_mindlin *m, double x, double y,
                                  double xref, double yref, bem_analytic_field *out)
{
  if (!in_body(m, x, y) || !in_body(m, xref, yref))
    return doline_error(DOLINE_ERANGE, "point (%g, %g) or reference (%g, %g) m is not in the body",
                        x, y, xref, yref);
  double complex z = x + I * y;
  ana_pot p;
  perturbation_pot(m, z, &p);
  ana_pot_stress(&p, z, &out->sxx, &out->syy, &out->sxy);
  /* add the geostatic state (compression negative) */
  out->syy += m->p.rho * m->p.g * y;
  out->sxx += m->p.K0 * m->p.rho * m->p.g * y;
  double complex u = ana_pot_disp2G(&p, m->kappa, z);
  u -= (xref == 0 && yref == -m->p.fixed_depth) ? m->uref2G : disp2G(m, xref + I * yref);
  u /= 2 * m->G;
  out->ux = creal(u);
  out->uy = cimag(u);
  return DOLINE_OK;
}

int bem_analytic_mindlin_eval(const bem_analytic_mindlin *m, double x, double y,
                              bem_analytic_field *out)
{
  return bem_analytic_mindlin_eval_ref(m, x, y, 0, -m->p.fixed_depth, out);
}

int bem_analytic_mindlin_surface(const bem_analytic_mindlin *m, size_t n, const double *x,
                                 double *ux, double *uy)
{
  for (size_t i = 0; i < n; i++) {
    bem_analytic_field f;
    int rc = bem_analytic_mindlin_eval(m, x[i], 0, &f);
    if (rc)
      return rc;
    if (ux)
      ux[i] = f.ux;
    if (uy)
      uy[i] = f.uy;
  }
  return DOLINE_OK;
}

int bem_analytic_mindlin_surface_diff(const bem_analytic_mindlin *m, size_t n, const double *x,
                                      double dx, double *dux, double *duy)
{
  if (!(dx > 0))
    return doline_error(DOLINE_EINVAL, "sample spacing dx %g m must be > 0", dx);
  for (size_t i = 0; i < n; i++) {
    bem_analytic_field f;
    /* relative to the left sample itself: the fixed point drops out exactly */
    int rc = bem_analytic_mindlin_eval_ref(m, x[i] + 0.5 * dx, 0, x[i] - 0.5 * dx, 0, &f);
    if (rc)
      return rc;
    if (dux)
      dux[i] = f.ux;
    if (duy)
      duy[i] = f.uy;
  }
  return DOLINE_OK;
}

int bem_analytic_mindlin_info(const bem_analytic_mindlin *m, int *nterms, double *bc_residual,
                              double *coef)
{
  if (nterms)
    *nterms = m->N;
  if (bc_residual)
    *bc_residual = m->bc_residual;
  if (coef) {
    for (int k = 0; k <= m->N; k++) {
      double c = cabs(m->ca[k]);
      if (k) {
        c = fmax(c, cabs(m->cb[k]));
        c = fmax(c, cabs(m->cc[k]));
        c = fmax(c, cabs(m->cd[k]));
      }
      coef[k] = c / m->S;
    }
  }
  return DOLINE_OK;
}
