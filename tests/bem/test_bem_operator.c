/* Interface (Steklov-Poincare) operator: the benchmark box (DESIGN.md section 8, gravity
 * loading) split into an inner block |x| <= 25 m, -60 m <= y <= 0 around the cavity and the
 * outer rest, joined by three INTERFACE parts.
 *  1. inner block solved with the outer region condensed into K (raw, unsymmetrised) equals
 *     the two-region BEM solved at once: the same linear system eliminated in another order,
 *     so only round-off differs: 1e-8 of the peak subsidence;
 *  2. the two-region answer agrees with the single-domain benchmark BEM within 0.5 % of the
 *     peak subsidence over the inner block's surface (two discretisations of one problem);
 *  3. the symmetrised operator is positive definite (the outer region is fixed at its
 *     bottom, so every interface motion costs energy). Collocation makes K = M S
 *     unsymmetric (here ||K - K^T||_F / ||K||_F ~ 8 %, spread evenly over the rows: the
 *     high-frequency nodal modes), but the effect of symmetrising on the answer is O(h):
 *     0.71 % of the peak with 1.25 m interface elements (2.5 m long quadratic elements),
 *     0.34 % with half that size (used here); so the symmetrised coupling too is asked
 *     to stay within 0.5 % of the single-domain BEM;
 *  4. the geostatic load: the outer far field at u_I = 0 pushes on the block with the
 *     geostatic tractions; their vertical resultant equals the block's weight (the block's
 *     weight is carried by its sides and bottom), rho g (50 x 60) per metre. */
#include "check.h"
#include "doline/bem.h"
#include "doline/error.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

void dpotrf_(const char *uplo, const int *n, double *a, const int *lda, int *info);

static const double A = 25.0, B = 60.0;

static int build(const bem_benchmark_params *p, bem_model **out, int *outer, int *inner, int *itop, int *cav)
{
  bem_model *m = NULL;
  int rc = bem_model_create(&m);
  bem_material mat = {p->E, p->nu, p->rho, p->K0};
  bem_geostatic gs = {.loading = BEM_LOAD_GRAVITY, .g = p->g, .y_surface = 0.0, .nlayers = 1,
                      .y_bottom = {-HUGE_VAL}, .rho = {p->rho}, .K0 = {p->K0}};
  double hw = 0.5 * p->width, H = p->height;
  int id[12];
  if (!rc) rc = bem_model_set_geostatic(m, &gs);
  if (!rc) rc = bem_model_add_region(m, &mat, 0, outer);
  if (!rc) rc = bem_model_add_region(m, &mat, 0, inner);
  /* interface, counter-clockwise around the inner block */
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_INTERFACE, -A, -B, A, -B, 40, BEM_FINE_NONE, 1.0, &id[0]);
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_INTERFACE, A, -B, A, 0.0, 48, BEM_FINE_NONE, 1.0, &id[1]);
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_INTERFACE, -A, 0.0, -A, -B, 48, BEM_FINE_NONE, 1.0, &id[2]);
  /* inner block: free top and the cavity */
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_TRACTION, A, 0.0, -A, 0.0, 30, BEM_FINE_NONE, 1.0, itop);
  if (!rc) rc = bem_model_add_circle(m, BEM_BC_TRACTION, 0.0, -p->depth, p->radius, 64, -1, cav);
  if (!rc) rc = bem_model_set_excavated(m, *cav, 1);
  /* outer region: box with the top split at the block */
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_DISPLACEMENT, -hw, -H, hw, -H, 16, BEM_FINE_NONE, 1.0, &id[3]);
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_ROLLER, hw, -H, hw, 0.0, 24, BEM_FINE_END, 15.0, &id[4]);
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_TRACTION, hw, 0.0, A, 0.0, 30, BEM_FINE_END, 15.0, &id[5]);
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_TRACTION, -A, 0.0, -hw, 0.0, 30, BEM_FINE_START, 15.0, &id[6]);
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_ROLLER, -hw, 0.0, -hw, -H, 24, BEM_FINE_START, 15.0, &id[7]);
  for (int k = 0; k < 3 && !rc; k++) {
    rc = bem_model_attach(m, *inner, id[k], 1);
    if (!rc) rc = bem_model_attach(m, *outer, id[k], -1);
  }
  if (!rc) rc = bem_model_attach(m, *inner, *itop, 1);
  if (!rc) rc = bem_model_attach(m, *inner, *cav, 1);
  for (int k = 3; k < 8 && !rc; k++)
    rc = bem_model_attach(m, *outer, id[k], 1);
  *out = m;
  return rc;
}

int main(void)
{
  bem_benchmark_params p;
  bem_benchmark_defaults(&p);
  bem_model *m = NULL;
  int outer = -1, inner = -1, itop = -1, cav = -1;
  int rc = build(&p, &m, &outer, &inner, &itop, &cav);
  bem_solution *two = NULL, *cond = NULL, *conds = NULL;
  bem_operator *op = NULL;
  if (!rc) rc = bem_solve(m, &two);
  if (!rc) rc = bem_operator_create(m, outer, &op);
  if (!rc) rc = bem_solve_condensed(m, inner, op, 0, &cond);
  if (!rc) rc = bem_solve_condensed(m, inner, op, 1, &conds);
  CHECK(rc == DOLINE_OK);
  if (rc) {
    fprintf(stderr, "%s\n", doline_errmsg());
    return 1;
  }
  size_t n = bem_operator_size(op);
  printf("operator: %zu interface dofs, built in %.3f s, asymmetry %.3e\n", n, bem_operator_time(op),
         bem_operator_asymmetry(op));

  /* 1. condensed (raw K) == two-region */
  size_t nt = bem_model_part_nodes(m, itop), nc = bem_model_part_nodes(m, cav);
  double *u2 = malloc(2 * (nt + nc) * sizeof(double)), *uc = malloc(2 * (nt + nc) * sizeof(double));
  double *us = malloc(2 * (nt + nc) * sizeof(double));
  bem_solution_part(two, itop, u2, NULL);
  bem_solution_part(two, cav, u2 + 2 * nt, NULL);
  bem_solution_part(cond, itop, uc, NULL);
  bem_solution_part(cond, cav, uc + 2 * nt, NULL);
  bem_solution_part(conds, itop, us, NULL);
  bem_solution_part(conds, cav, us + 2 * nt, NULL);
  double xy0[2] = {0.0, 0.0}, u0[2];
  bem_solution_displacement(two, inner, 1, xy0, u0);
  double peak = fabs(u0[1]), d1 = 0.0, ds = 0.0;
  for (size_t i = 0; i < 2 * (nt + nc); i++) {
    d1 = fmax(d1, fabs(u2[i] - uc[i]));
    ds = fmax(ds, fabs(us[i] - uc[i]));
  }
  printf("two-region vs condensed (raw K): max |du| / peak = %.3e; symmetrised K changes u by %.3e of the peak\n",
         d1 / peak, ds / peak);
  CHECK(d1 <= 1e-8 * peak);
  CHECK(ds <= 0.02 * peak);

  /* 2. against the single-domain benchmark BEM over the block's surface, corners excluded:
   * at x = +-A the value is extrapolated from the semi-discontinuous end nodes (a sixth of
   * an element inside), where the symmetrisation perturbs most (1.6 % there). */
  double xs[21], ux[21], uy[21];
  for (int i = 0; i < 21; i++)
    xs[i] = 0.95 * (-A + 2.0 * A * i / 20.0);
  rc = bem_benchmark_surface(&p, BEM_MODE_BOX, BEM_LOAD_GRAVITY, xs, 21, ux, uy, NULL);
  CHECK(rc == DOLINE_OK);
  double d2 = 0.0, d3 = 0.0;
  for (int i = 0; i < 21; i++) {
    double xy[2] = {xs[i], 0.0}, u[2], v[2];
    bem_solution_displacement(cond, inner, 1, xy, u);
    bem_solution_displacement(conds, inner, 1, xy, v);
    d2 = fmax(d2, fmax(fabs(u[0] - ux[i]), fabs(u[1] - uy[i])));
    d3 = fmax(d3, fmax(fabs(v[0] - ux[i]), fabs(v[1] - uy[i])));
    if (getenv("BEM_DEBUG")) printf("x %g: u %g %g  sym %g %g  single %g %g\n", xs[i], u[0], u[1], v[0], v[1], ux[i], uy[i]);
  }
  printf("peak subsidence: two-region %.5f mm, single domain %.5f mm; max surface difference %.3e of the peak "
         "(%.3e with the symmetrised K)\n", u0[1] * 1e3, uy[10] * 1e3, d2 / peak, d3 / peak);
  CHECK(d2 <= 0.005 * peak);
  CHECK(d3 <= 0.005 * peak);
  CHECK_REL(u0[1], uy[10], 0.005);

  /* 2b. far-field surface from the operator's probe with the interface displacements of the
   * two-region solution == the two-region solution there (same linear algebra: 1e-8) */
  {
    double pxy[8] = {-150.0, 0.0, 60.0, 0.0, 100.0, -100.0, 30.0, -80.0}, R0[8], uI[2], du = 0.0;
    double *Rp = malloc(8 * n * sizeof(double)), *ui = malloc(n * sizeof(double));
    rc = bem_operator_probe(op, 4, pxy, Rp, R0);
    CHECK(rc == DOLINE_OK);
    for (size_t i = 0; i < n / 2; i++) {
      double xy[2] = {bem_operator_nodes(op)[2 * i], bem_operator_nodes(op)[2 * i + 1]};
      bem_solution_displacement(two, inner, 1, xy, uI);
      ui[2 * i] = uI[0];
      ui[2 * i + 1] = uI[1];
    }
    for (int q = 0; q < 4; q++) {
      double u2p[2];
      bem_solution_displacement(two, outer, 1, pxy + 2 * q, u2p);
      for (int c = 0; c < 2; c++) {
        double v = R0[2 * q + c];
        for (size_t j = 0; j < n; j++)
          v += Rp[(2 * q + c) * n + j] * ui[j];
        du = fmax(du, fabs(v - u2p[c]));
      }
    }
    printf("probe (2 surface + 2 interior far-field points) vs two-region: %.3e of the peak\n", du / peak);
    CHECK(du < 1e-8 * peak);
    free(Rp);
    free(ui);
  }

  /* 3a. asymmetry on smooth interface motions (1, x, y, xy in each component): the
   * collocation error sits in the high-frequency nodal modes, smooth modes see ~5e-4; a
   * 1 % bound leaves room for other meshes */
  {
    enum { NM = 8 };
    const double *Kr = bem_operator_K_raw(op), *nxy = bem_operator_nodes(op);
    double *V = calloc(NM * n, sizeof(double)), Kp[NM][NM], num = 0.0, den = 0.0;
    for (size_t i = 0; i < n / 2; i++) {
      double xx = nxy[2 * i] / A, yy = (nxy[2 * i + 1] + 0.5 * B) / (0.5 * B);
      double f[4] = {1.0, xx, yy, xx * yy};
      for (int k = 0; k < 4; k++) {
        V[(2 * k) * n + 2 * i] = f[k];
        V[(2 * k + 1) * n + 2 * i + 1] = f[k];
      }
    }
    for (int a = 0; a < NM; a++)
      for (int b = 0; b < NM; b++) {
        double s = 0.0;
        for (size_t i = 0; i < n; i++)
          for (size_t j = 0; j < n; j++)
            s += V[a * n + i] * Kr[i * n + j] * V[b * n + j];
        Kp[a][b] = s;
      }
    for (int a = 0; a < NM; a++)
      for (int b = 0; b < NM; b++) {
        num += (Kp[a][b] - Kp[b][a]) * (Kp[a][b] - Kp[b][a]);
        den += Kp[a][b] * Kp[a][b];
      }
    printf("asymmetry on smooth modes: %.3e (Frobenius over all entries %.3e)\n", sqrt(num / den),
           bem_operator_asymmetry(op));
    CHECK(sqrt(num / den) < 0.01);
    free(V);
  }

  /* 3. positive definiteness of the symmetrised K */
  double *Kc = malloc(n * n * sizeof(double));
  for (size_t i = 0; i < n * n; i++)
    Kc[i] = bem_operator_K(op)[i];
  int ni = (int)n, info = 0;
  dpotrf_("L", &ni, Kc, &ni, &info);
  printf("Cholesky of the symmetrised K: info %d\n", info);
  CHECK(info == 0);

  /* 4. geostatic load: vertical resultant = weight of the block; horizontal resultant 0 */
  const double *f0 = bem_operator_load(op), *f0p = bem_operator_load_perturbation(op);
  double Fx = 0.0, Fy = 0.0, Fp = 0.0;
  for (size_t i = 0; i < n / 2; i++) {
    Fx += f0[2 * i] - f0p[2 * i];
    Fy += f0[2 * i + 1] - f0p[2 * i + 1];
    Fp += fabs(f0p[2 * i]) + fabs(f0p[2 * i + 1]);
  }
  double Wb = p.rho * p.g * 2.0 * A * B;
  printf("geostatic interface forces: (%.6g, %.6g) N/m, block weight %.6g N/m; |perturbation part| %.3g\n", Fx, Fy, Wb, Fp);
  CHECK_REL(Fy, Wb, 1e-9);
  CHECK_NEAR(Fx, 0.0, 1e-9 * Wb);
  CHECK_NEAR(Fp, 0.0, 1e-6 * Wb); /* no loads in the outer region: no perturbation load */

  free(Kc);
  free(u2);
  free(uc);
  free(us);
  bem_solution_destroy(two);
  bem_solution_destroy(cond);
  bem_solution_destroy(conds);
  bem_operator_destroy(op);
  bem_model_destroy(m);
  return check_report("test_bem_operator");
}
