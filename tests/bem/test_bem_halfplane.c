/* Half-plane mode against Mindlin's gravity-loaded tunnel (Verruijt & Booker solution of
 * the analytical module), benchmark parameters, fixed point (0, -4h).
 * The half plane is truncated at +-S and depth S (free top, roller sides, fixed bottom).
 * Truncation changes the answer by a smooth field that is nearly a rigid shift near the
 * cavity (removed by the fixed point) plus O(1/S) terms, so:
 *  1. the surface profile converges like 1/S: the change from S to 2S halves (ratio in
 *     [1.6, 2.4]) for S = 4, 8, 16 km;
 *  2. at S = 16 km the profile |x| <= 200 m is within 2 % of the peak of Verruijt-Booker;
 *  3. total stresses on the cavity wall are within 1 % of Mindlin's (of the largest
 *     wall stress): local quantities, insensitive to the truncation;
 *  4. displacement differences dU do not depend on the fixed point (d/h = 4 vs 11.43). */
#include "check.h"
#include "doline/bem.h"
#include "doline/bem_analytic.h"
#include "doline/error.h"

#include <math.h>
#include <string.h>
#include <stdio.h>
#include <stdlib.h>

#define NX 21

int main(void)
{
  bem_benchmark_params p;
  bem_benchmark_defaults(&p);
  bem_analytic_params ap;
  bem_analytic_params_default(&ap);
  ap.fixed_depth = p.dh * p.depth;
  bem_analytic_mindlin *md = NULL;
  int rc = bem_analytic_mindlin_create(&ap, 0, &md);
  CHECK(rc == DOLINE_OK);
  if (rc) {
    fprintf(stderr, "%s\n", doline_errmsg());
    return 1;
  }
  double x[NX], mx[NX], my[NX], ux[3][NX], uy[3][NX];
  for (int i = 0; i < NX; i++)
    x[i] = 10.0 * i;
  bem_analytic_mindlin_surface(md, NX, x, mx, my);
  const double S[3] = {4000.0, 8000.0, 16000.0};
  for (int k = 0; k < 3; k++) {
    p.halfplane_size = S[k];
    rc = bem_benchmark_surface(&p, BEM_MODE_HALFPLANE, BEM_LOAD_GRAVITY, x, NX, ux[k], uy[k], NULL);
    CHECK(rc == DOLINE_OK);
    if (rc) {
      fprintf(stderr, "%s\n", doline_errmsg());
      return 1;
    }
  }
  double peak = fabs(my[0]), dS[2] = {0.0, 0.0}, dm = 0.0;
  for (int i = 0; i < NX; i++) {
    for (int k = 0; k < 2; k++)
      dS[k] = fmax(dS[k], fmax(fabs(ux[k + 1][i] - ux[k][i]), fabs(uy[k + 1][i] - uy[k][i])));
    dm = fmax(dm, fmax(fabs(ux[2][i] - mx[i]), fabs(uy[2][i] - my[i])));
  }
  printf("Uy(0): BEM S=4/8/16 km %.4f / %.4f / %.4f mm, Verruijt-Booker %.4f mm\n", uy[0][0] * 1e3,
         uy[1][0] * 1e3, uy[2][0] * 1e3, my[0] * 1e3);
  printf("change 4->8 km %.3e, 8->16 km %.3e of the peak (ratio %.2f); S=16 km vs Verruijt-Booker %.3e of the peak\n",
         dS[0] / peak, dS[1] / peak, dS[0] / dS[1], dm / peak);
  CHECK(dS[0] / dS[1] > 1.6 && dS[0] / dS[1] < 2.4);
  CHECK(dm < 0.02 * peak);

  /* wall stresses */
  bem_model *m = NULL;
  bem_solution *sol = NULL;
  int surf;
  rc = bem_benchmark_model(&p, BEM_MODE_HALFPLANE, BEM_LOAD_GRAVITY, &m, &surf);
  if (!rc) rc = bem_solve(m, &sol);
  CHECK(rc == DOLINE_OK);
  if (!rc) {
    size_t nn = bem_model_part_nodes(m, 0);
    double smax = 0.0, emax = 0.0;
    for (size_t i = 0; i < nn; i++) {
      double xy[2], s[3];
      bem_model_node(m, 0, i, xy, NULL);
      bem_solution_stress(sol, 0, 1, xy, 1, s);
      double dx = xy[0], dy = xy[1] + p.depth, f = 1.0 + 1e-9;
      bem_analytic_field a;
      if (bem_analytic_mindlin_eval(md, dx * f, -p.depth + dy * f, &a) != DOLINE_OK)
        continue;
      smax = fmax(smax, fmax(fabs(a.sxx), fabs(a.syy)));
      emax = fmax(emax, fmax(fmax(fabs(s[0] - a.sxx), fabs(s[1] - a.syy)), fabs(s[2] - a.sxy)));
    }
    printf("cavity wall: max stress error %.3e of the largest wall stress %.4g MPa\n", emax / smax, smax * 1e-6);
    CHECK(emax < 0.01 * smax);
  }
  bem_solution_destroy(sol);
  bem_model_destroy(m);

  /* differences do not depend on the fixed point */
  p.halfplane_size = 16000.0;
  double u4x[NX], u4y[NX], u11x[NX], u11y[NX], dd = 0.0;
  p.dh = 4.0;
  rc = bem_benchmark_surface(&p, BEM_MODE_HALFPLANE, BEM_LOAD_GRAVITY, x, NX, u4x, u4y, NULL);
  p.dh = 400.0 / 35.0;
  if (!rc) rc = bem_benchmark_surface(&p, BEM_MODE_HALFPLANE, BEM_LOAD_GRAVITY, x, NX, u11x, u11y, NULL);
  CHECK(rc == DOLINE_OK);
  for (int i = 1; i < NX; i++)
    dd = fmax(dd, fabs((u4y[i] - u4y[i - 1]) - (u11y[i] - u11y[i - 1])) + fabs((u4x[i] - u4x[i - 1]) - (u11x[i] - u11x[i - 1])));
  printf("d/h 4 vs 11.43: Uy(0) %.4f vs %.4f mm, largest change of a difference %.3e m\n", u4y[0] * 1e3, u11y[0] * 1e3, dd);
  CHECK(dd < 1e-12);
  /* a fixed point below the truncation (d = 35 km > S) or inside the cavity is refused: it was
   * read in the truncated mesh's region 0 and returned OK */
  p.dh = 1000.0;
  CHECK(bem_benchmark_surface(&p, BEM_MODE_HALFPLANE, BEM_LOAD_GRAVITY, x, NX, u4x, u4y, NULL) == DOLINE_ERANGE);
  p.dh = 1.05;
  CHECK(bem_benchmark_surface(&p, BEM_MODE_HALFPLANE, BEM_LOAD_GRAVITY, x, NX, u4x, u4y, NULL) == DOLINE_ERANGE);
  CHECK(strstr(doline_errmsg(), "inside the cavity") != NULL);
  bem_analytic_mindlin_destroy(md);
  return check_report("test_bem_halfplane");
}
