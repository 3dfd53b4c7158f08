/* Geometry builders beyond the circle.
 *  1. Inglis: elliptical hole (semi-axes a = 10 m along x, b = 5 m) in a full plane under a
 *     uniform vertical stress -p (K0 = 0): sigma_yy(a, 0) = -p (1 + 2a/b) = -5p and
 *     sigma_xx(0, b) = +p (Inglis 1913; e.g. Jaeger, Cook & Zimmerman, Fundamentals of Rock
 *     Mechanics, sec. 8.10). 128 elements; 1 % (the tip radius b^2/a = 2.5 m is resolved
 *     by ~0.25 m elements, and the wall stress converges at ~h^2.7, test_bem_convergence).
 *  2. A half-ellipse (flat side down, the DEM subrosion shape) and a square (polyline with
 *     four corners) excavated under gravity in the benchmark box: the cavity traction's
 *     resultant is the removed weight rho g A, carried by the fixed bottom, and the surface
 *     above subsides. Equilibrium of the discretised tractions: 1e-3. */
#include "check.h"
#include "doline/bem.h"
#include "doline/error.h"

#include <math.h>
#include <stdio.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int box_with(int shape, double *area, bem_model **out, int cav[4], int *ncav, int *bottom)
{
  bem_model *m = NULL;
  int rc = bem_model_create(&m), reg = -1, ids[4];
  bem_material mat = {5e9, 0.39, 2100.0, 0.26};
  bem_geostatic gs = {.loading = BEM_LOAD_GRAVITY, .g = 9.81, .y_surface = 0.0, .nlayers = 1,
                      .y_bottom = {-HUGE_VAL}, .rho = {2100.0}, .K0 = {0.26}};
  const bem_bc bc[4] = {BEM_BC_DISPLACEMENT, BEM_BC_ROLLER, BEM_BC_TRACTION, BEM_BC_ROLLER};
  const size_t ne[4] = {16, 24, 80, 24};
  if (!rc) rc = bem_model_add_region(m, &mat, 0, &reg);
  if (!rc) rc = bem_model_set_geostatic(m, &gs);
  if (!rc) rc = bem_model_add_box(m, reg, -200.0, -400.0, 200.0, 0.0, bc, ne, ids);
  *bottom = ids[0];
  if (shape == 0) {
    /* half-ellipse: flat side at y = -38 m, half-width 4 m, height 6 m, clockwise (a hole) */
    if (!rc) rc = bem_model_add_half_ellipse(m, BEM_BC_TRACTION, 0.0, -38.0, 4.0, 6.0, 1, 32, 8, -1, cav);
    *ncav = 2;
    *area = 0.5 * M_PI * 4.0 * 6.0;
  } else {
    /* square 8 m x 8 m centred at (0, -35) m, clockwise */
    const double sq[8] = {-4.0, -31.0, 4.0, -31.0, 4.0, -39.0, -4.0, -39.0};
    if (!rc) rc = bem_model_add_polyline(m, BEM_BC_TRACTION, 4, sq, 1, 0.5, cav);
    *ncav = 4;
    *area = 64.0;
  }
  for (int k = 0; k < *ncav && !rc; k++) {
    rc = bem_model_attach(m, reg, cav[k], 1);
    if (!rc) rc = bem_model_set_excavated(m, cav[k], 1);
  }
  *out = m;
  return rc;
}

int main(void)
{
  /* 1. Inglis */
  const double p = 1e6, a = 10.0, b = 5.0;
  bem_model *m = NULL;
  bem_solution *s = NULL;
  int reg = -1, el = -1;
  bem_material mat = {5e9, 0.3, 0.0, 0.0};
  bem_geostatic gs = {.loading = BEM_LOAD_UNIFORM, .g = 1.0, .y_surface = 1e9, .nlayers = 1,
                      .y_bottom = {-HUGE_VAL}, .rho = {0.0}, .K0 = {0.0}, .x_ref = 0.0, .y_ref = 0.0};
  /* uniform sigma_yy = -p: rho g (y_surface - y_ref) = p with g = 1 */
  gs.rho[0] = p / gs.y_surface;
  int rc = bem_model_create(&m);
  if (!rc) rc = bem_model_add_region(m, &mat, 1, &reg);
  if (!rc) rc = bem_model_set_geostatic(m, &gs);
  if (!rc) rc = bem_model_add_ellipse(m, BEM_BC_TRACTION, 0.0, 0.0, a, b, 128, -1, &el);
  if (!rc) rc = bem_model_attach(m, reg, el, 1);
  if (!rc) rc = bem_model_set_excavated(m, el, 1);
  if (!rc) rc = bem_solve(m, &s);
  CHECK(rc == DOLINE_OK);
  if (rc) {
    fprintf(stderr, "%s\n", doline_errmsg());
    return 1;
  }
  double pts[4] = {a, 0.0, 0.0, b}, sg[6];
  rc = bem_solution_stress(s, 0, 2, pts, 1, sg);
  CHECK(rc == DOLINE_OK);
  printf("Inglis a/b = 2: sigma_yy(a,0) = %.5g p (exact -5), sigma_xx(0,b) = %.5g p (exact +1)\n", sg[1] / p, sg[3] / p);
  CHECK_REL(sg[1], -5.0 * p, 0.01);
  CHECK_NEAR(sg[3], p, 0.01 * 5.0 * p);
  bem_solution_destroy(s);
  bem_model_destroy(m);

  /* 2. half-ellipse and square cavities in the box */
  const char *name[2] = {"half-ellipse", "square"};
  for (int shape = 0; shape < 2; shape++) {
    int cav[4], ncav = 0, bottom = -1;
    double area = 0.0;
    m = NULL;
    s = NULL;
    rc = box_with(shape, &area, &m, cav, &ncav, &bottom);
    if (!rc) rc = bem_solve(m, &s);
    CHECK(rc == DOLINE_OK);
    if (rc) {
      fprintf(stderr, "%s\n", doline_errmsg());
      return 1;
    }
    double W = 2100.0 * 9.81 * area, Fc[2] = {0.0, 0.0}, Fb[2];
    for (int k = 0; k < ncav; k++) {
      double F[2];
      bem_solution_resultant(s, cav[k], F);
      Fc[0] += F[0];
      Fc[1] += F[1];
    }
    bem_solution_resultant(s, bottom, Fb);
    double xy[2] = {0.0, 0.0}, u[2];
    bem_solution_displacement(s, 0, 1, xy, u);
    printf("%s: cavity resultant (%.3g, %.6g) N/m, removed weight %.6g N/m, bottom reaction %.6g N/m, Uy(0) %.4f mm\n",
           name[shape], Fc[0], Fc[1], W, Fb[1], u[1] * 1e3);
    CHECK_REL(Fc[1], W, 1e-3);
    CHECK_NEAR(Fc[0], 0.0, 1e-3 * W);
    CHECK_REL(Fb[1], -W, 1e-3);
    CHECK(u[1] < 0.0);
    bem_solution_destroy(s);
    bem_model_destroy(m);
  }
  return check_report("test_bem_shapes");
}
