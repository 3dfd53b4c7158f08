/* The benchmark numbers of DESIGN.md section 8 (paper Fig. 5 setup: box 400 m x 400 m, free
 * top, roller sides, fixed bottom, E 5 GPa, nu 0.39, K0 0.26, rho 2100, g 9.81, r 5 m at 35 m).
 * Reference: an independent constant-element BEM converged to about 0.3 %; we ask 2 % (the
 * reference's own 0.3 % plus margin for our discretisation, which test_bem_convergence shows
 * is far smaller). Box displacements are ABSOLUTE (the box bottom is fixed).
 *   gravity: Uy(0) = -0.074 mm, Uy(55) = +0.167 mm, Ux(20) = -0.079 mm, Uy(150) = +0.054 mm
 *   uniform: Uy(0) = -0.488 mm
 * Also: the full-plane uniform case is Kirsch's, Uy(0) = -0.218 mm (closed form in
 * kirsch_ref.h, within 0.2 %), and the gravity cavity traction has the net upward resultant
 * rho g pi r^2 (the removed weight), balanced by the reaction of the fixed bottom. */
#include "check.h"
#include "doline/bem.h"
#include "doline/error.h"
#include "kirsch_ref.h"

#include <math.h>
#include <stdio.h>

int main(void)
{
  bem_benchmark_params p;
  bem_benchmark_defaults(&p);
  double x[4] = {0.0, 20.0, 55.0, 150.0}, ux[4], uy[4];
  bem_info info;
  int rc = bem_benchmark_surface(&p, BEM_MODE_BOX, BEM_LOAD_GRAVITY, x, 4, ux, uy, &info);
  CHECK(rc == DOLINE_OK);
  if (rc) {
    fprintf(stderr, "%s\n", doline_errmsg());
    return 1;
  }
  printf("box, gravity (%zu unknowns, assembly %.3f s, solve+eval %.3f s):\n"
         "  Uy(0) %.4f mm  Ux(20) %.4f mm  Uy(55) %.4f mm  Uy(150) %.4f mm\n",
         info.nunknowns, info.t_assemble, info.t_solve, uy[0] * 1e3, ux[1] * 1e3, uy[2] * 1e3, uy[3] * 1e3);
  CHECK_REL(uy[0], -0.074e-3, 0.02);
  CHECK_REL(ux[1], -0.079e-3, 0.02);
  CHECK_REL(uy[2], 0.167e-3, 0.02);
  CHECK_REL(uy[3], 0.054e-3, 0.02);
  CHECK_NEAR(ux[0], 0.0, 1e-9); /* symmetry */
  /* dU helper: U(x + dx/2) - U(x - dx/2) from the same solve */
  double xd[2] = {20.0, 55.0}, dux[2], duy[2], xp[4] = {19.5, 20.5, 54.5, 55.5}, uxp[4], uyp[4];
  rc = bem_benchmark_surface_diff(&p, BEM_MODE_BOX, BEM_LOAD_GRAVITY, xd, 2, 1.0, dux, duy);
  if (!rc) rc = bem_benchmark_surface(&p, BEM_MODE_BOX, BEM_LOAD_GRAVITY, xp, 4, uxp, uyp, NULL);
  CHECK(rc == DOLINE_OK);
  CHECK_NEAR(dux[0], uxp[1] - uxp[0], 1e-15);
  CHECK_NEAR(duy[1], uyp[3] - uyp[2], 1e-15);

  rc = bem_benchmark_surface(&p, BEM_MODE_BOX, BEM_LOAD_UNIFORM, x, 4, ux, uy, NULL);
  CHECK(rc == DOLINE_OK);
  printf("box, uniform: Uy(0) %.4f mm  Uy(150) %.4f mm\n", uy[0] * 1e3, uy[3] * 1e3);
  CHECK_REL(uy[0], -0.488e-3, 0.02);

  rc = bem_benchmark_surface(&p, BEM_MODE_FULLPLANE, BEM_LOAD_UNIFORM, x, 4, ux, uy, NULL);
  CHECK(rc == DOLINE_OK);
  double uk[2], sk[3];
  kirsch_ref(p.rho * p.g * p.depth, p.K0, p.E, p.nu, p.radius, 0.0, p.depth, uk, sk);
  printf("full plane, uniform: Uy(0) %.4f mm (Kirsch %.4f mm)\n", uy[0] * 1e3, uk[1] * 1e3);
  CHECK_REL(uy[0], uk[1], 0.002);
  CHECK_REL(uy[0], -0.218e-3, 0.01);

  /* Equilibrium of the perturbation: cavity resultant = removed weight, upward; the fixed
   * bottom takes it all (roller sides carry no shear, the top is free). Quadrature and
   * discretisation error of the nodal tractions: 1e-3 is ample. */
  bem_model *m = NULL;
  int surf;
  rc = bem_benchmark_model(&p, BEM_MODE_BOX, BEM_LOAD_GRAVITY, &m, &surf);
  bem_solution *sol = NULL;
  if (!rc) rc = bem_solve(m, &sol);
  CHECK(rc == DOLINE_OK);
  if (!rc) {
    double W = p.rho * p.g * M_PI * p.radius * p.radius, Fc[2], Fb[2];
    bem_solution_resultant(sol, 0, Fc); /* part 0: the cavity */
    bem_solution_resultant(sol, 1, Fb); /* part 1: the bottom */
    printf("cavity resultant (%.4g, %.4g) N/m, removed weight %.4g N/m; bottom reaction (%.4g, %.4g) N/m\n",
           Fc[0], Fc[1], W, Fb[0], Fb[1]);
    CHECK_REL(Fc[1], W, 1e-6);
    CHECK_NEAR(Fc[0], 0.0, 1e-6 * W);
    CHECK_REL(Fb[1], -W, 1e-3);
  }
  bem_solution_destroy(sol);
  bem_model_destroy(m);
  return check_report("test_bem_benchmark");
}
