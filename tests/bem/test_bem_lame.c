/* Lame: pressurised circular hole in an infinite plane (full-plane mode, only the hole is
 * meshed). Closed form (plane strain, e.g. Timoshenko & Goodier sec. 30): for pressure p in a
 * hole of radius a, u_r(r) = p a^2 (1 + nu) / (E r), sigma_rr = -p a^2/r^2,
 * sigma_tt = +p a^2/r^2 (tension positive = compression negative convention). */
#include "check.h"
#include "doline/bem.h"
#include "doline/error.h"

#include <math.h>
#include <stdio.h>

static int build(size_t ne, double a, double p, double E, double nu, bem_model **out, int *hole)
{
  bem_model *m = NULL;
  int rc = bem_model_create(&m), reg = -1;
  bem_material mat = {E, nu, 0.0, 1.0};
  if (!rc) rc = bem_model_add_region(m, &mat, 1, &reg);
  if (!rc) rc = bem_model_add_circle(m, BEM_BC_TRACTION, 0.0, 0.0, a, ne, -1, hole);
  if (!rc) rc = bem_model_attach(m, reg, *hole, 1);
  if (rc) return rc;
  /* t = sigma . n with n pointing into the hole and sigma_rr = -p: t = +p r_hat. */
  size_t nn = bem_model_part_nodes(m, *hole);
  double v[2 * 256];
  for (size_t i = 0; i < nn; i++) {
    double xy[2];
    bem_model_node(m, *hole, i, xy, NULL);
    double r = hypot(xy[0], xy[1]);
    v[2 * i] = p * xy[0] / r;
    v[2 * i + 1] = p * xy[1] / r;
  }
  rc = bem_model_set_values(m, *hole, v);
  *out = m;
  return rc;
}

int main(void)
{
  const double a = 5.0, p = 1e6, E = 5e9, nu = 0.39;
  const double ur_wall = p * a * (1.0 + nu) / E;
  double err_prev = 0.0;
  size_t sizes[] = {8, 16, 32, 64};
  for (int s = 0; s < 4; s++) {
    bem_model *m = NULL;
    int hole = -1;
    CHECK(build(sizes[s], a, p, E, nu, &m, &hole) == DOLINE_OK);
    bem_solution *sol;
    int rc = bem_solve(m, &sol);
    CHECK(rc == DOLINE_OK);
    if (rc) {
      fprintf(stderr, "%s\n", doline_errmsg());
      return 1;
    }
    size_t nn = bem_model_part_nodes(m, hole);
    double u[2 * 256], emax = 0.0;
    bem_solution_part(sol, hole, u, NULL);
    for (size_t i = 0; i < nn; i++) {
      double xy[2];
      bem_model_node(m, hole, i, xy, NULL);
      double r = hypot(xy[0], xy[1]);
      double ur = (u[2 * i] * xy[0] + u[2 * i + 1] * xy[1]) / r;
      double ut = (-u[2 * i] * xy[1] + u[2 * i + 1] * xy[0]) / r;
      double e = fmax(fabs(ur - ur_wall), fabs(ut)) / ur_wall;
      if (e > emax) emax = e;
    }
    /* interior points between a and 5a */
    double imax = 0.0, smax = 0.0;
    for (int k = 0; k < 12; k++) {
      double r = a * (1.05 + 4.0 * k / 11.0), th = 0.3 + 0.5 * k;
      double xy[2] = {r * cos(th), r * sin(th)}, ui[2], sg[3];
      bem_solution_displacement(sol, 0, 1, xy, ui);
      bem_solution_stress(sol, 0, 1, xy, 0, sg);
      double urx = p * a * a * (1 + nu) / (E * r);
      double e = hypot(ui[0] - urx * cos(th), ui[1] - urx * sin(th)) / ur_wall;
      if (e > imax) imax = e;
      double srr = -p * a * a / (r * r), stt = -srr;
      double c = cos(th), sn = sin(th);
      double sxx = srr * c * c + stt * sn * sn, syy = srr * sn * sn + stt * c * c, sxy = (srr - stt) * sn * c;
      double es = fmax(fmax(fabs(sg[0] - sxx), fabs(sg[1] - syy)), fabs(sg[2] - sxy)) / p;
      if (es > smax) smax = es;
    }
    printf("ne %3zu: wall u error %.3e, interior u error %.3e, stress error %.3e (rel. to p)\n",
           sizes[s], emax, imax, smax);
    if (sizes[s] == 64) {
      CHECK(emax < 1e-3);
    }
    (void)err_prev;
    err_prev = emax;
    bem_solution_destroy(sol);
    bem_model_destroy(m);
  }
  return check_report("test_bem_lame");
}
