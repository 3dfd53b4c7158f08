/* Kirsch: the benchmark cavity (r 5 m, centre 35 m deep) under the uniform initial stress of
 * its centre (p = rho g h, K0 p), excavated with t = -sigma0 . n.
 *  1. full plane (only the cavity meshed): displacements and total stresses between r and 5r
 *     within 0.2 % of the Kirsch maximum (|u| at the wall, |sigma| at the wall = (3-K) p);
 *  2. a 200 r x 200 r box around the cavity, all sides fixed: within 2 %;
 *  3. the benchmark's box mode (free top, roller sides, fixed bottom; bem_benchmark_model)
 *     with a 200 r x 200 r box and the cavity at its centre (h = 100 r): within 2 %.
 * The truncation error is of the order of the Kirsch displacement at the box boundary,
 * ~ u_wall a / (100 a) = 1 % of the wall value, hence 2 %; stresses are far better. */
#include "check.h"
#include "doline/bem.h"
#include "doline/error.h"
#include "kirsch_ref.h"

#include <math.h>
#include <stdio.h>

static const double R = 5.0, H = 35.0, E = 5e9, NU = 0.39, K0 = 0.26, RHO = 2100.0, G = 9.81;

static int build(int box, size_t ne, bem_model **out)
{
  bem_model *m = NULL;
  int rc = bem_model_create(&m), reg = -1, cav = -1;
  bem_material mat = {E, NU, RHO, K0};
  bem_geostatic gs = {.loading = BEM_LOAD_UNIFORM, .g = G, .y_surface = 0.0, .nlayers = 1,
                      .y_bottom = {-HUGE_VAL}, .rho = {RHO}, .K0 = {K0}, .x_ref = 0.0, .y_ref = -H};
  if (!rc) rc = bem_model_add_region(m, &mat, !box, &reg);
  if (!rc) rc = bem_model_set_geostatic(m, &gs);
  if (!rc) rc = bem_model_add_circle(m, BEM_BC_TRACTION, 0.0, -H, R, ne, -1, &cav);
  if (!rc) rc = bem_model_attach(m, reg, cav, 1);
  if (!rc) rc = bem_model_set_excavated(m, cav, 1);
  if (!rc && box) {
    const double hw = 100.0 * R;
    const bem_bc bc[4] = {BEM_BC_DISPLACEMENT, BEM_BC_DISPLACEMENT, BEM_BC_DISPLACEMENT, BEM_BC_DISPLACEMENT};
    const size_t nb[4] = {24, 24, 24, 24};
    rc = bem_model_add_box(m, reg, -hw, -H - hw, hw, -H + hw, bc, nb, NULL);
  }
  *out = m;
  return rc;
}

/* Max errors of u and total stress over a polar grid r..5r around (0, -hc), relative to the
 * Kirsch maxima for the overburden p = rho g hc. */
static void compare(const bem_solution *sol, double hc, double *eu, double *es)
{
  double p = RHO * G * hc, umax = 0.0, u0[2], s0[3];
  kirsch_ref(p, K0, E, NU, R, 0.0, R, u0, s0);
  umax = hypot(u0[0], u0[1]); /* crown closure is the largest |u| (K0 < 1) */
  double smax = (3.0 - K0) * p;
  *eu = *es = 0.0;
  for (int i = 0; i <= 8; i++)
    for (int j = 0; j < 24; j++) {
      double rr = R * (1.0 + 4.0 * i / 8.0), th = 2.0 * M_PI * (j + 0.37) / 24.0;
      double xy[2] = {rr * cos(th), -hc + rr * sin(th)}, u[2], s[3], uk[2], sk[3];
      if (bem_solution_displacement(sol, 0, 1, xy, u) || bem_solution_stress(sol, 0, 1, xy, 1, s)) {
        fprintf(stderr, "eval: %s\n", doline_errmsg());
        *eu = *es = HUGE_VAL;
        return;
      }
      kirsch_ref(p, K0, E, NU, R, xy[0], xy[1] + hc, uk, sk);
      double du = hypot(u[0] - uk[0], u[1] - uk[1]) / umax;
      double ds = fmax(fmax(fabs(s[0] - sk[0]), fabs(s[1] - sk[1])), fabs(s[2] - sk[2])) / smax;
      if (du > *eu) *eu = du;
      if (ds > *es) *es = ds;
    }
}

int main(void)
{
  for (int box = 0; box < 3; box++) {
    bem_model *m = NULL;
    bem_solution *sol = NULL;
    int rc;
    if (box < 2) {
      rc = build(box, 64, &m);
    } else {
      /* benchmark box mode: surface y = 0, cavity centre (0, -100 r) */
      bem_benchmark_params bp;
      bem_benchmark_defaults(&bp);
      bp.width = bp.height = 200.0 * R;
      bp.depth = 100.0 * R;
      int surf;
      rc = bem_benchmark_model(&bp, BEM_MODE_BOX, BEM_LOAD_UNIFORM, &m, &surf);
    }
    if (!rc) rc = bem_solve(m, &sol);
    CHECK(rc == DOLINE_OK);
    if (rc) {
      fprintf(stderr, "%s\n", doline_errmsg());
      return 1;
    }
    double eu, es;
    compare(sol, box < 2 ? H : 100.0 * R, &eu, &es);
    bem_info info;
    bem_solution_info(sol, &info);
    printf("%s: 64 elements on the cavity, %zu unknowns: max u error %.3e, max stress error %.3e "
           "(relative to the Kirsch maxima)\n",
           box == 0 ? "full plane" : box == 1 ? "box 200r, fixed sides" : "benchmark box mode 200r, h = 100r",
           info.nunknowns, eu, es);
    double tol = box ? 0.02 : 0.002;
    CHECK(eu < tol);
    CHECK(es < tol);
    bem_solution_destroy(sol);
    bem_model_destroy(m);
  }
  return check_report("test_bem_kirsch");
}
