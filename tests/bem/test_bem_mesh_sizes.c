/* The mesh-size controls ([bem] element_size, far_element_size): each one changes the mesh it
 * names, and refining it converges, so a user who refines sees a different, better mesh.
 *  1. the one-layer benchmark box (bem_benchmark_surface, Table 1): h_far 10 m and 5 m put more
 *     unknowns than the default grading (width/20 on the surface, height/8 on the sides) and the
 *     surface Uy, Ux at x = 0, 20, 55, 150 m move by less than 0.1 % of the peak |Uy| between
 *     them; h_near 1 m likewise against the default min(r/3, depth/10) = 1.67 m;
 *  2. the layered ground box (bem_ground_model, the same ground, one layer): h_far 10 m against
 *     the default width/20 = 20 m: more unknowns, the same surface to 0.1 % of the peak;
 *  3. sizes the mesh cannot hold are refused (h_far that puts > 4096 elements on the bottom,
 *     negative sizes), nothing built;
 *  4. bem_segment_grading (the benchmark's graded segments) covers its length with its last
 *     element, its grade being its largest size over the first.
 * The tolerance: measured changes are 0.006-0.025 % of the peak (printed); 0.1 % keeps a
 * margin of 4 while a size that did not reach the mesh (no change at all) or a broken grading
 * (a change of the order of the discretisation error, ~1 %) fails. */
#include "check.h"
#include "doline/bem.h"
#include "doline/error.h"

#include <math.h>
#include <stdio.h>

enum { NX = 4 };
static const double xs[NX] = {0.0, 20.0, 55.0, 150.0};

static int box(double h_near, double h_far, double *ux, double *uy, size_t *nunk)
{
  bem_benchmark_params p;
  bem_benchmark_defaults(&p);
  p.h_near = h_near;
  p.h_far = h_far;
  bem_info info = {0};
  int rc = bem_benchmark_surface(&p, BEM_MODE_BOX, BEM_LOAD_GRAVITY, xs, NX, ux, uy, &info);
  if (rc)
    fprintf(stderr, "h_near %g, h_far %g: %s\n", h_near, h_far, doline_errmsg());
  *nunk = info.nunknowns;
  printf("box h_near %4.2g h_far %4.2g: %zu unknowns, Uy(0) %.5f Ux(20) %.5f Uy(55) %.5f Uy(150) %.5f mm\n", h_near,
         h_far, *nunk, 1e3 * uy[0], 1e3 * ux[1], 1e3 * uy[2], 1e3 * uy[3]);
  return rc;
}

static double diff(const double *a, const double *b, const double *c, const double *d)
{
  double m = 0.0;
  for (int i = 0; i < NX; i++)
    m = fmax(m, fmax(fabs(a[i] - b[i]), fabs(c[i] - d[i])));
  return m;
}

static int ground(double h_far, double *uy, size_t *nunk)
{
  bem_ground gd;
  bem_ground_defaults(&gd);
  gd.has_cavity = 1;
  gd.cavity_y = -35.0;
  gd.cavity_r = 5.0;
  gd.h_far = h_far;
  bem_model *m = NULL;
  bem_solution *s = NULL;
  int rc = bem_ground_model(&gd, &m, NULL);
  if (!rc)
    rc = bem_solve(m, &s);
  if (!rc) {
    bem_info info;
    bem_solution_info(s, &info);
    *nunk = info.nunknowns;
    for (int i = 0; i < NX; i++) {
      double xy[2] = {xs[i], 0.0}, u[2] = {0.0, 0.0};
      bem_solution_displacement(s, -1, 1, xy, u);
      uy[i] = u[1];
    }
    printf("ground h_far %4.2g: %zu unknowns, Uy(0) %.5f Uy(55) %.5f Uy(150) %.5f mm\n", h_far, *nunk, 1e3 * uy[0],
           1e3 * uy[2], 1e3 * uy[3]);
  } else {
    fprintf(stderr, "ground h_far %g: %s\n", h_far, doline_errmsg());
  }
  bem_solution_destroy(s);
  bem_model_destroy(m);
  return rc;
}

int main(void)
{
  double ux0[NX], uy0[NX], ux1[NX], uy1[NX], ux2[NX], uy2[NX], ux3[NX], uy3[NX];
  size_t n0 = 0, n1 = 0, n2 = 0, n3 = 0;
  CHECK(box(0, 0, ux0, uy0, &n0) == DOLINE_OK);
  CHECK(box(0, 10, ux1, uy1, &n1) == DOLINE_OK);
  CHECK(box(0, 5, ux2, uy2, &n2) == DOLINE_OK);
  CHECK(box(1, 0, ux3, uy3, &n3) == DOLINE_OK);
  /* the peak |Uy| of the benchmark box is at the uplift flank, 0.1675 mm (DESIGN.md 8) */
  const double peak = 0.1675e-3;
  CHECK(n1 > n0 && n2 > n1 && n3 > n0);
  double d01 = diff(ux0, ux1, uy0, uy1), d12 = diff(ux1, ux2, uy1, uy2), d03 = diff(ux0, ux3, uy0, uy3);
  printf("max change: default -> h_far 10 m %.3g %%, 10 -> 5 m %.3g %%, h_near 1.67 -> 1 m %.3g %% of the peak\n",
         100 * d01 / peak, 100 * d12 / peak, 100 * d03 / peak);
  CHECK(d12 < 0.001 * peak);
  CHECK(d01 < 0.001 * peak);
  CHECK(d03 < 0.001 * peak);
  CHECK(d12 > 0.0 && d03 > 0.0); /* the sizes reach the mesh */

  double g0[NX], g1[NX];
  size_t m0 = 0, m1 = 0;
  CHECK(ground(0, g0, &m0) == DOLINE_OK);
  CHECK(ground(10, g1, &m1) == DOLINE_OK);
  double dg = 0.0;
  for (int i = 0; i < NX; i++)
    dg = fmax(dg, fabs(g0[i] - g1[i]));
  printf("ground: default -> h_far 10 m: %zu -> %zu unknowns, max change %.3g %% of the peak\n", m0, m1,
         100 * dg / peak);
  CHECK(m1 > m0);
  CHECK(dg < 0.001 * peak && dg > 0.0);

  /* refused: too fine a far size for the bottom, negative sizes */
  double ux[NX] = {0}, uy[NX] = {0};
  size_t nn = 0;
  CHECK(box(0, 0.05, ux, uy, &nn) == DOLINE_ERANGE);
  CHECK(box(-1, 0, ux, uy, &nn) == DOLINE_ERANGE);

  /* 4. bem_segment_grading: sizes h0 q^k (q = 1.15) capped at hmax cover L with the last
   * element; the grade is the largest size over h0 */
  const double cases[3][3] = {{100.0, 1.0, 10.0}, {50.0, 2.0, 2.0}, {0.5, 1.0, 4.0}};
  for (int c = 0; c < 3; c++) {
    const double L = cases[c][0], h0 = cases[c][1], hmax = cases[c][2];
    size_t ne = 0;
    double grade = 0.0, sum = 0.0, last = 0.0, h = h0;
    bem_segment_grading(L, h0, hmax, &ne, &grade);
    for (size_t k = 0; k < ne; k++) {
      last = h;
      sum += h;
      if (h * 1.15 <= hmax)
        h *= 1.15;
    }
    printf("grading L %g h0 %g hmax %g: %zu elements covering %.4g m, grade %.6g (largest %.6g m)\n", L, h0, hmax, ne,
           sum, grade, last);
    CHECK(ne >= 1 && sum >= L && sum - last < L);
    CHECK_REL(grade, last / h0, 1e-12);
    CHECK(grade * h0 <= hmax * (1 + 1e-12));
  }
  return check_report("test_bem_mesh_sizes");
}
