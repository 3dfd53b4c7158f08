/* Multi-region BEM: a two-layer column under a uniform surface load q, roller sides, fixed
 * bottom. Exact solution (uniaxial strain): sigma_yy = -q in both layers,
 * sigma_xx = nu_k/(1-nu_k) sigma_yy, u_x = 0, and u_y linear in each layer with slope
 * -q / M_k, M_k = E_k (1-nu_k) / ((1+nu_k)(1-2nu_k)) the constrained modulus, u_y = 0 at
 * the bottom. Quadratic elements contain this piecewise-linear field exactly, so the only
 * errors are quadrature and round-off: 1e-6 relative is asked (we see ~1e-9). */
#include "check.h"
#include "doline/bem.h"
#include "doline/error.h"

#include <math.h>
#include <stdio.h>

static const double W = 10.0, H1 = 6.0, H2 = 10.0, Q = 2e5;
static const double E1 = 2e8, NU1 = 0.3, E2 = 5e9, NU2 = 0.39;

static double Mc(double E, double nu) { return E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)); }

static void exact(double y, double u[2], double s[3])
{
  double yb = -(H1 + H2), yi = -H1, M1 = Mc(E1, NU1), M2 = Mc(E2, NU2);
  u[0] = 0.0;
  if (y <= yi) {
    u[1] = -Q * (y - yb) / M2;
    s[0] = NU2 / (1 - NU2) * -Q;
  } else {
    u[1] = -Q * H2 / M2 - Q * (y - yi) / M1;
    s[0] = NU1 / (1 - NU1) * -Q;
  }
  s[1] = -Q;
  s[2] = 0.0;
}

int main(void)
{
  bem_model *m = NULL;
  int up = -1, lo = -1, id[8];
  bem_material m1 = {E1, NU1, 1800.0, 0.5}, m2 = {E2, NU2, 2100.0, 0.26};
  double x0 = -0.5 * W, x1 = 0.5 * W, yi = -H1, yb = -(H1 + H2);
  int rc = bem_model_create(&m);
  if (!rc) rc = bem_model_add_region(m, &m1, 0, &up);
  if (!rc) rc = bem_model_add_region(m, &m2, 0, &lo);
  /* upper layer, counter-clockwise: interface (left -> right), right side, top, left side */
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_INTERFACE, x0, yi, x1, yi, 6, BEM_FINE_NONE, 1.0, &id[0]);
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_ROLLER, x1, yi, x1, 0.0, 4, BEM_FINE_NONE, 1.0, &id[1]);
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_TRACTION, x1, 0.0, x0, 0.0, 6, BEM_FINE_NONE, 1.0, &id[2]);
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_ROLLER, x0, 0.0, x0, yi, 4, BEM_FINE_NONE, 1.0, &id[3]);
  /* lower layer: bottom, right side, the interface seen from below (side -1), left side */
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_DISPLACEMENT, x0, yb, x1, yb, 6, BEM_FINE_NONE, 1.0, &id[4]);
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_ROLLER, x1, yb, x1, yi, 6, BEM_FINE_NONE, 1.0, &id[5]);
  if (!rc) rc = bem_model_add_segment(m, BEM_BC_ROLLER, x0, yi, x0, yb, 6, BEM_FINE_NONE, 1.0, &id[6]);
  for (int k = 0; k < 4 && !rc; k++)
    rc = bem_model_attach(m, up, id[k], 1);
  if (!rc) rc = bem_model_attach(m, lo, id[0], -1);
  for (int k = 4; k < 7 && !rc; k++)
    rc = bem_model_attach(m, lo, id[k], 1);
  if (!rc) rc = bem_model_set_uniform(m, id[2], 0.0, -Q);
  bem_solution *sol = NULL;
  if (!rc) rc = bem_solve(m, &sol);
  CHECK(rc == DOLINE_OK);
  if (rc) {
    fprintf(stderr, "%s\n", doline_errmsg());
    return 1;
  }
  double ue[2], se[3];
  exact(0.0, ue, se);
  double umax = fabs(ue[1]), eu = 0.0, es = 0.0;
  /* boundary nodes */
  for (int k = 0; k < 7; k++) {
    size_t nn = bem_model_part_nodes(m, id[k]);
    double u[2 * 64], t[2 * 64];
    bem_solution_part(sol, id[k], u, t);
    for (size_t i = 0; i < nn; i++) {
      double xy[2];
      bem_model_node(m, id[k], i, xy, NULL);
      exact(xy[1], ue, se);
      double d = fmax(fabs(u[2 * i] - ue[0]), fabs(u[2 * i + 1] - ue[1])) / umax;
      if (d > eu) eu = d;
    }
  }
  /* interface traction on the upper layer (normal -y): t = sigma . n = (0, +Q) */
  {
    size_t nn = bem_model_part_nodes(m, id[0]);
    double t[2 * 64];
    bem_solution_part(sol, id[0], NULL, t);
    for (size_t i = 0; i < nn; i++) {
      double d = fmax(fabs(t[2 * i]), fabs(t[2 * i + 1] - Q)) / Q;
      if (d > es) es = d;
    }
  }
  /* interior points of both layers */
  for (int i = 0; i < 9; i++)
    for (int j = 0; j < 5; j++) {
      double xy[2] = {x0 + W * (j + 0.5) / 5.0, yb + (H1 + H2) * (i + 0.5) / 9.0}, u[2], s[3];
      rc = bem_solution_displacement(sol, -1, 1, xy, u);
      if (!rc) rc = bem_solution_stress(sol, -1, 1, xy, 0, s);
      CHECK(rc == DOLINE_OK);
      exact(xy[1], ue, se);
      double d = fmax(fabs(u[0] - ue[0]), fabs(u[1] - ue[1])) / umax;
      if (d > eu) eu = d;
      d = fmax(fmax(fabs(s[0] - se[0]), fabs(s[1] - se[1])), fabs(s[2] - se[2])) / Q;
      if (d > es) es = d;
    }
  bem_info info;
  bem_solution_info(sol, &info);
  printf("two-layer column, %zu unknowns: max u error %.3e (rel. to surface settlement %.4g mm), "
         "max stress error %.3e (rel. to q)\n", info.nunknowns, eu, umax * 1e3, es);
  CHECK(eu < 1e-6);
  CHECK(es < 1e-6);
  bem_solution_destroy(sol);
  bem_model_destroy(m);
  return check_report("test_bem_layers");
}
