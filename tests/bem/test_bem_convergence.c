/* Convergence under refinement: Kirsch full-plane problem (uniform initial stress of the
 * benchmark cavity centre) on 8, 16, 32, 64 quadratic elements; the max displacement error
 * over r..5r and the max wall-stress error must fall at least like h^2.
 * Quadratic elements with quadratic geometry interpolate u to O(h^3) and the collocation
 * BEM on a smooth closed curve is observed to converge at O(h^3..h^4); we assert a fitted
 * slope >= 1.8: the 0.2 margin covers the pre-asymptotic coarsest mesh (8 elements on a
 * circle, where the geometry error is still a visible share) in a least-squares fit. */
#include "check.h"
#include "doline/bem.h"
#include "doline/error.h"
#include "kirsch_ref.h"

#include <math.h>
#include <stdio.h>

static const double R = 5.0, H = 35.0, E = 5e9, NU = 0.39, K0 = 0.26, RHO = 2100.0, G = 9.81;

static double slope(const double *h, const double *e, int n)
{
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; i++) {
    double x = log(h[i]), y = log(e[i]);
    sx += x; sy += y; sxx += x * x; sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

int main(void)
{
  const size_t nes[4] = {8, 16, 32, 64};
  double h[4], eu[4], es[4];
  double p = RHO * G * H, u0[2], s0[3];
  kirsch_ref(p, K0, E, NU, R, 0.0, R, u0, s0);
  double umax = hypot(u0[0], u0[1]), smax = (3.0 - K0) * p;
  for (int k = 0; k < 4; k++) {
    bem_model *m = NULL;
    bem_solution *sol = NULL;
    int reg = -1, cav = -1;
    bem_material mat = {E, NU, RHO, K0};
    bem_geostatic gs = {.loading = BEM_LOAD_UNIFORM, .g = G, .y_surface = 0.0, .nlayers = 1,
                        .y_bottom = {-HUGE_VAL}, .rho = {RHO}, .K0 = {K0}, .x_ref = 0.0, .y_ref = -H};
    int rc = bem_model_create(&m);
    if (!rc) rc = bem_model_add_region(m, &mat, 1, &reg);
    if (!rc) rc = bem_model_set_geostatic(m, &gs);
    if (!rc) rc = bem_model_add_circle(m, BEM_BC_TRACTION, 0.0, -H, R, nes[k], -1, &cav);
    if (!rc) rc = bem_model_attach(m, reg, cav, 1);
    if (!rc) rc = bem_model_set_excavated(m, cav, 1);
    if (!rc) rc = bem_solve(m, &sol);
    CHECK(rc == DOLINE_OK);
    if (rc) {
      fprintf(stderr, "%s\n", doline_errmsg());
      return 1;
    }
    h[k] = 2.0 * M_PI * R / (double)nes[k];
    eu[k] = es[k] = 0.0;
    for (int i = 0; i <= 4; i++)
      for (int j = 0; j < 36; j++) {
        double rr = R * (1.0 + i), th = 2.0 * M_PI * (j + 0.21) / 36.0;
        double xy[2] = {rr * cos(th), -H + rr * sin(th)}, u[2], s[3], uk[2], sk[3];
        bem_solution_displacement(sol, 0, 1, xy, u);
        kirsch_ref(p, K0, E, NU, R, xy[0], xy[1] + H, uk, sk);
        double d = hypot(u[0] - uk[0], u[1] - uk[1]) / umax;
        if (d > eu[k]) eu[k] = d;
        if (i == 0) {
          bem_solution_stress(sol, 0, 1, xy, 1, s);
          double ds = fmax(fmax(fabs(s[0] - sk[0]), fabs(s[1] - sk[1])), fabs(s[2] - sk[2])) / smax;
          if (ds > es[k]) es[k] = ds;
        }
      }
    printf("ne %2zu  h %.3f m: u error %.3e, wall stress error %.3e\n", nes[k], h[k], eu[k], es[k]);
    bem_solution_destroy(sol);
    bem_model_destroy(m);
  }
  double su = slope(h, eu, 4), ss = slope(h, es, 4);
  printf("fitted slopes: displacement %.2f, stress %.2f (asserted >= 1.8)\n", su, ss);
  CHECK(su >= 1.8);
  CHECK(ss >= 1.8);
  for (int k = 1; k < 4; k++)
    CHECK(eu[k] < eu[k - 1]);
  return check_report("test_bem_convergence");
}
