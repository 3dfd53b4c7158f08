/* API behaviour: argument checks and error codes with messages, no crash, no exit. */
#include "check.h"
#include "doline/bem.h"
#include "doline/error.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int main(void)
{
  bem_model *m = NULL;
  CHECK(bem_model_create(NULL) == DOLINE_EINVAL);
  CHECK(bem_model_create(&m) == DOLINE_OK);
  bem_material bad = {-1.0, 0.3, 0.0, 0.0}, mat = {1e9, 0.3, 2000.0, 0.5};
  int r = -1, p = -1, q = -1;
  CHECK(bem_model_add_region(m, &bad, 0, &r) == DOLINE_ERANGE);
  CHECK(strstr(doline_errmsg(), "Young") != NULL);
  bad.E = 1e9;
  bad.nu = 0.5;
  CHECK(bem_model_add_region(m, &bad, 0, &r) == DOLINE_ERANGE);
  CHECK(bem_model_add_region(m, &mat, 0, &r) == DOLINE_OK);
  double xy[6] = {0, 0, 1, 0, 2, 0};
  CHECK(bem_model_add_part(m, BEM_BC_TRACTION, 0, 2, xy, NULL, &p) == DOLINE_EINVAL); /* even count */
  CHECK(bem_model_add_part(m, BEM_BC_TRACTION, 1, 3, xy, NULL, &p) == DOLINE_EINVAL); /* closed, odd */
  double deg[6] = {0, 0, 0, 0, 0, 0};
  CHECK(bem_model_add_part(m, BEM_BC_TRACTION, 0, 3, deg, NULL, &p) == DOLINE_EINVAL); /* degenerate */
  CHECK(bem_model_add_circle(m, BEM_BC_TRACTION, 0, 0, -1.0, 8, -1, &p) == DOLINE_ERANGE);
  CHECK(bem_model_add_circle(m, BEM_BC_TRACTION, 0, 0, 1.0, 8, 0, &p) == DOLINE_EINVAL);
  CHECK(bem_model_add_segment(m, BEM_BC_TRACTION, 0, 0, 1, 0, 4, BEM_FINE_MIDDLE, 0.5, &p) == DOLINE_ERANGE);
  /* a disk with traction only: free to move rigidly */
  CHECK(bem_model_add_circle(m, BEM_BC_TRACTION, 0, 0, 1.0, 8, 1, &p) == DOLINE_OK);
  bem_solution *s = NULL;
  CHECK(bem_solve(m, &s) == DOLINE_EINVAL); /* not attached: equations != unknowns */
  CHECK(bem_model_attach(m, r, p, 1) == DOLINE_OK);
  CHECK(bem_model_attach(m, r, p, 1) == DOLINE_EINVAL); /* second region must be another, INTERFACE */
  CHECK(bem_solve(m, &s) == DOLINE_ESINGULAR);
  printf("rigid-body message: %s\n", doline_errmsg());
  CHECK(s == NULL);
  CHECK(bem_model_set_excavated(m, p, 1) == DOLINE_OK);
  CHECK(bem_operator_create(m, r, NULL) == DOLINE_EINVAL);
  bem_operator *op = NULL;
  CHECK(bem_operator_create(m, r, &op) == DOLINE_EINVAL); /* no interface */
  CHECK(op == NULL);
  bem_model_destroy(m);

  /* a fixed disk: solvable, evaluation outside is an error */
  m = NULL;
  CHECK(bem_model_create(&m) == DOLINE_OK);
  CHECK(bem_model_add_region(m, &mat, 0, &r) == DOLINE_OK);
  CHECK(bem_model_add_circle(m, BEM_BC_DISPLACEMENT, 0, 0, 1.0, 8, 1, &q) == DOLINE_OK);
  CHECK(bem_model_attach(m, r, q, 1) == DOLINE_OK);
  CHECK(bem_model_set_excavated(m, q, 1) == DOLINE_EINVAL); /* not a traction part */
  CHECK(bem_model_set_uniform(m, q, 1e-3, 0.0) == DOLINE_OK);
  CHECK(bem_solve(m, &s) == DOLINE_OK);
  double pt[2] = {3.0, 0.0}, u[2];
  CHECK(bem_solution_displacement(s, -1, 1, pt, u) == DOLINE_EINVAL);
  pt[0] = 0.3;
  CHECK(bem_solution_displacement(s, -1, 1, pt, u) == DOLINE_OK);
  /* rigid translation imposed on the boundary: the interior follows exactly */
  CHECK_NEAR(u[0], 1e-3, 1e-12);
  CHECK_NEAR(u[1], 0.0, 1e-12);
  double sg[3];
  CHECK(bem_solution_stress(s, -1, 1, pt, 0, sg) == DOLINE_OK);
  CHECK_NEAR(sg[0], 0.0, 1e-3); /* Pa: no stress from a translation */
  CHECK(bem_solution_part(s, 99, u, NULL) == DOLINE_EINVAL);
  bem_solution_destroy(s);
  bem_model_destroy(m);

  bem_benchmark_params bp;
  bem_benchmark_defaults(&bp);
  double x = 300.0, ux, uy;
  CHECK(bem_benchmark_surface(&bp, BEM_MODE_BOX, BEM_LOAD_GRAVITY, &x, 1, &ux, &uy, NULL) == DOLINE_ERANGE);
  bp.radius = 40.0;
  CHECK(bem_benchmark_surface(&bp, BEM_MODE_BOX, BEM_LOAD_GRAVITY, &x, 1, &ux, &uy, NULL) == DOLINE_ERANGE);
  printf("benchmark message: %s\n", doline_errmsg());
  bem_ground gd;
  bem_ground_defaults(&gd);
  gd.has_cavity = 1;
  gd.cavity_y = -2.0;
  gd.cavity_r = 5.0;
  CHECK(bem_ground_model(&gd, &m, NULL) == DOLINE_EUNSUP);
  /* profile samples: within +-xmax, centred, spaced dx (xmax 200 m, dx 2.4 m put the last at
   * 200.8 m, outside the 400 m box); a whole multiple keeps -xmax .. xmax */
  {
    double pts[2 * 401 + 1]; /* 2 n + 1 for the largest n below */
    size_t n = bem_profile_points(200.0, 2.4, 200.0, pts);
    CHECK(n == bem_profile_count(200.0, 2.4) && n == 167);
    CHECK(pts[0] >= -200.0 && pts[n - 1] <= 200.0 && fabs(pts[0] + pts[n - 1]) < 1e-9);
    CHECK(fabs(pts[1] - pts[0] - 2.4) < 1e-9 && fabs(pts[n + 1] - 0.5 * (pts[0] + pts[1])) < 1e-9);
    n = bem_profile_points(200.0, 1.0, 200.0, pts);
    CHECK(n == 401 && pts[0] == -200.0 && pts[n - 1] == 200.0);
    CHECK(bem_profile_count(0.3, 0.1) == 7); /* 6.000000000000001 or 5.999999999999999: 7 either way */
  }
  return check_report("test_bem_api");
}
