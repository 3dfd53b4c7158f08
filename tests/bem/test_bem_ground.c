/* Layered ground builder (bem_ground_model) and the multi-region operator.
 *  1. one layer with the benchmark cavity reproduces DESIGN.md section 8 (2 %);
 *  2. the same ground cut into three layers of identical material gives the same surface
 *     profile (two discretisations of one problem: 0.3 % of the peak);
 *  3. three different layers (the paper's alluvium / mud / alluvium order, 0-13-42 m) with a
 *     patch |x| <= 20 m down to 50 m meshed as regions: the patch solved with the layered far
 *     field condensed into the operator (raw K) equals the multi-region solve (1e-8 of the
 *     peak), and the operator's geostatic load carries the patch weight, layer by layer:
 *     sum rho_k g A_k (1e-9, exact quadrature of a piecewise-linear stress). */
#include "check.h"
#include "doline/bem.h"
#include "doline/error.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static double surface_uy(const bem_solution *s, double x)
{
  double xy[2] = {x, 0.0}, u[2] = {0.0, 0.0};
  bem_solution_displacement(s, -1, 1, xy, u);
  return u[1];
}

int main(void)
{
  bem_ground gd;
  bem_ground_defaults(&gd);
  gd.has_cavity = 1;
  gd.cavity_x = 0.0;
  gd.cavity_y = -35.0;
  gd.cavity_r = 5.0;
  bem_model *m1 = NULL, *m3 = NULL;
  bem_solution *s1 = NULL, *s3 = NULL;
  bem_ground_info inf;
  int rc = bem_ground_model(&gd, &m1, &inf);
  if (!rc) rc = bem_solve(m1, &s1);
  CHECK(rc == DOLINE_OK);
  if (rc) {
    fprintf(stderr, "%s\n", doline_errmsg());
    return 1;
  }
  double uy0 = surface_uy(s1, 0.0), uy55 = surface_uy(s1, 55.0), uy150 = surface_uy(s1, 150.0);
  printf("one layer: Uy(0) %.4f  Uy(55) %.4f  Uy(150) %.4f mm\n", uy0 * 1e3, uy55 * 1e3, uy150 * 1e3);
  CHECK_REL(uy0, -0.074e-3, 0.02);
  CHECK_REL(uy55, 0.167e-3, 0.02);
  CHECK_REL(uy150, 0.054e-3, 0.02);

  gd.nlayers = 3;
  gd.y_bottom[0] = -13.0;
  gd.y_bottom[1] = -42.0;
  gd.mat[1] = gd.mat[2] = gd.mat[0];
  rc = bem_ground_model(&gd, &m3, &inf);
  if (!rc) rc = bem_solve(m3, &s3);
  CHECK(rc == DOLINE_OK);
  double d = 0.0;
  for (int i = 0; i <= 20; i++) {
    double x = 10.0 * i;
    d = fmax(d, fabs(surface_uy(s3, x) - surface_uy(s1, x)));
  }
  printf("three identical layers (%zu regions): max surface difference %.3e of the peak\n", inf.nfar, d / fabs(uy0));
  CHECK(d < 0.003 * fabs(uy0));
  bem_solution_destroy(s1);
  bem_solution_destroy(s3);
  bem_model_destroy(m1);
  bem_model_destroy(m3);

  /* 3. different layers with a meshed patch */
  gd.mat[0] = (bem_material){3e9, 0.3, 2000.0, 0.4};
  gd.mat[1] = (bem_material){1e9, 0.35, 1800.0, 0.6};
  gd.mat[2] = (bem_material){5e9, 0.3, 2100.0, 0.4};
  gd.has_patch = 1;
  gd.patch_x0 = -20.0;
  gd.patch_x1 = 20.0;
  gd.patch_y0 = -50.0;
  gd.mesh_patch = 1;
  bem_model *m = NULL;
  bem_solution *full = NULL, *cond = NULL;
  bem_operator *op = NULL;
  rc = bem_ground_model(&gd, &m, &inf);
  if (!rc) rc = bem_solve(m, &full);
  if (!rc) rc = bem_operator_create_set(m, inf.nfar, inf.far, &op);
  if (!rc) rc = bem_solve_condensed_set(m, inf.npatch, inf.patch, op, 0, &cond);
  CHECK(rc == DOLINE_OK);
  if (rc) {
    fprintf(stderr, "%s\n", doline_errmsg());
    return 1;
  }
  printf("layered with patch: %zu far-field and %zu patch regions, %zu interface parts, operator %zu dofs "
         "(%.3f s, asymmetry %.3e)\n", inf.nfar, inf.npatch, inf.ninterface, bem_operator_size(op),
         bem_operator_time(op), bem_operator_asymmetry(op));
  double peak = fabs(surface_uy(full, 0.0)), dd = 0.0;
  for (size_t k = 0; k < bem_model_nparts(m); k++) {
    size_t nn = bem_model_part_nodes(m, (int)k);
    double *ua = malloc(2 * nn * sizeof(double)), *ub = malloc(2 * nn * sizeof(double));
    bem_solution_part(full, (int)k, ua, NULL);
    bem_solution_part(cond, (int)k, ub, NULL);
    /* only parts of the patch carry values in the condensed solution */
    int inpatch = 0;
    for (size_t i = 0; i < inf.ninterface; i++)
      inpatch |= inf.interface[i] == (int)k;
    if (k == (size_t)inf.cavity_part)
      inpatch = 1;
    if (inpatch)
      for (size_t i = 0; i < 2 * nn; i++)
        dd = fmax(dd, fabs(ua[i] - ub[i]));
    free(ua);
    free(ub);
  }
  printf("peak subsidence %.4f mm; condensed vs multi-region: %.3e of the peak\n", -peak * 1e3, dd / peak);
  CHECK(dd < 1e-8 * peak);
  const double *f0 = bem_operator_load(op);
  double Fy = 0.0;
  for (size_t i = 0; i < bem_operator_size(op) / 2; i++)
    Fy += f0[2 * i + 1];
  double Wp = gd.g * 40.0 * (gd.mat[0].rho * 13.0 + gd.mat[1].rho * 29.0 + gd.mat[2].rho * 8.0);
  printf("operator geostatic load %.6g N/m, patch weight %.6g N/m\n", Fy, Wp);
  CHECK_REL(Fy, Wp, 1e-9);
  bem_solution_destroy(full);
  bem_solution_destroy(cond);
  bem_operator_destroy(op);
  bem_model_destroy(m);
  return check_report("test_bem_ground");
}
