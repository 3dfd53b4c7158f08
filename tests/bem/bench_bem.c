/* BEM timings for bench/RESULTS.md (label long: not a timed test, it asserts nothing but
 * success). Prints wall-clock times of
 *   - the benchmark surface profile (box, default parameters, 401 points, gravity);
 *   - the same in half-plane and full-plane mode;
 *   - the interface operator of the benchmark far field around a patch [-40, 40] x [-60, 0] m
 *     meshed at h = 0.8 m (about 1000 interface unknowns), and one condensed solve.
 * Run: OPENBLAS_NUM_THREADS=1 build/tests/bem/bench_bem */
#include "doline/bem.h"
#include "doline/error.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void)
{
  struct timespec ts;
  timespec_get(&ts, TIME_UTC);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(void)
{
  bem_benchmark_params p;
  bem_benchmark_defaults(&p);
  enum { N = 401 };
  double x[N], ux[N], uy[N];
  for (int i = 0; i < N; i++)
    x[i] = -200.0 + i;
  const char *names[3] = {"box", "halfplane", "fullplane"};
  for (int mode = 0; mode < 3; mode++) {
    bem_info info;
    double t0 = now();
    int rc = bem_benchmark_surface(&p, (bem_mode)mode, BEM_LOAD_GRAVITY, x, N, ux, uy, &info);
    double t1 = now();
    if (rc) {
      fprintf(stderr, "bench_bem: %s\n", doline_errmsg());
      return 1;
    }
    printf("benchmark %-9s gravity: %5zu unknowns, assembly %.3f s, total %.3f s (401 surface points), Uy(0) %.4f mm\n",
           names[mode], info.nunknowns, info.t_assemble, t1 - t0, uy[200] * 1e3);
  }
  bem_ground gd;
  bem_ground_defaults(&gd);
  gd.has_patch = 1;
  gd.patch_x0 = -40.0;
  gd.patch_x1 = 40.0;
  gd.patch_y0 = -60.0;
  gd.h = 0.8;
  bem_model *m = NULL;
  bem_ground_info inf;
  bem_operator *op = NULL;
  double t0 = now();
  int rc = bem_ground_model(&gd, &m, &inf);
  if (!rc) rc = bem_operator_create_set(m, inf.nfar, inf.far, &op);
  double t1 = now();
  if (rc) {
    fprintf(stderr, "bench_bem: %s\n", doline_errmsg());
    return 1;
  }
  printf("interface operator: %zu interface unknowns, built in %.3f s (model + operator %.3f s), asymmetry %.3e\n",
         bem_operator_size(op), bem_operator_time(op), t1 - t0, bem_operator_asymmetry(op));
  bem_operator_destroy(op);
  bem_model_destroy(m);
  return 0;
}
