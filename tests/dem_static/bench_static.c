/* Issue 10, timings (label long): static solve of a bonded hexagonal lattice (square, radii
 * 0.24-0.3 m, bottom row fixed, gravity from rest) against dynamic relaxation to solve
 * ratio 1e-6 (local damping 0.7), for bench/RESULTS.md.
 *   bench_static [N ...] [--dyn-max M] [--threads T]
 * (defaults: 10000 50000 200000, dynamic for N <= 50000, 1 thread for the dynamics; the
 * static solve is serial: run with OPENBLAS_NUM_THREADS=1 for a like-for-like comparison)
 * Prints one line per size and stage; times are wall clock. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "doline/dem.h"
#include "doline/dem_static.h"
#include "static_util.h"

static double now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* CPU time of the process: with one thread (OPENBLAS_NUM_THREADS=1, --threads 1) it is the
 * wall time the run would take on an idle core, so it stays comparable on a loaded machine. */
static double cpu(void)
{
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int nthreads = 1;

static dem_sim *lattice(int side, int **ids_out)
{
  dem_sim *s;
  dem_create(&s);
  int mat = util_material(s);
  const double R = 0.3, gap = 1e-4, rvar = 0.2;
  int *ids = malloc(sizeof(int) * (size_t)side * side);
  util_lattice(s, mat, side, side, R, gap, rvar, 0.0, 0.0, ids);
  dem_set_gap(s, gap + 2 * R * rvar + 1e-6);
  dem_bonds_install(s, -1.0, NULL);
  for (int c = 0; c < side; c++)
    dem_particle_fix(s, ids[c], DEM_FIX_ALL);
  dem_set_gravity(s, 0.0, -9.81);
  dem_set_damping(s, 0.7);
  dem_set_threads(s, nthreads);
  *ids_out = ids;
  return s;
}

int main(int argc, char **argv)
{
  int sizes[16], ns = 0, dyn_max = 50000;
  for (int a = 1; a < argc; a++) {
    if (!strcmp(argv[a], "--dyn-max") && a + 1 < argc)
      dyn_max = atoi(argv[++a]);
    else if (!strcmp(argv[a], "--threads") && a + 1 < argc)
      nthreads = atoi(argv[++a]);
    else if (ns < 16)
      sizes[ns++] = atoi(argv[a]);
  }
  if (!ns) {
    sizes[0] = 10000, sizes[1] = 50000, sizes[2] = 200000;
    ns = 3;
  }
  for (int q = 0; q < ns; q++) {
    int side = (int)lround(sqrt((double)sizes[q])), n = side * side, *ids;
    double t0 = now(), c1 = cpu();
    dem_sim *s = lattice(side, &ids);
    double tbuild = now() - t0;
    double *x0 = malloc(sizeof(double) * n), *y0 = malloc(sizeof(double) * n);
    double *xs = malloc(sizeof(double) * n), *ys = malloc(sizeof(double) * n);
    dem_get_field(s, DEM_X, n, ids, x0);
    dem_get_field(s, DEM_Y, n, ids, y0);
    /* one linear static step (its breakdown), then on a fresh lattice the default solve
     * (re-linearised steps to ratio 1e-9), whose time is compared with the dynamics */
    dem_static_opts o;
    dem_static_opts_default(&o);
    o.iterations = 1;
    dem_static_report r;
    t0 = now();
    c1 = cpu();
    int rc = dem_static_solve(s, &o, &r);
    double t1 = now() - t0;
    c1 = cpu() - c1;
    if (rc) {
      fprintf(stderr, "static solve failed: %s\n", doline_errmsg());
      return 1;
    }
    printf("N %d: %d bonds, %d dofs, nnz(K) %lld, nnz(L) %lld; one static step %.3f s = assembly "
           "%.3f + ordering/analysis %.3f + factorisation %.3f + solve %.3f + apply/rebuild %.3f s; "
           "solve ratio after it %.2e (build of the lattice %.2f s); CPU %.3f s\n", n, r.nbonds,
           r.ndof, (long long)r.nnz, (long long)r.nnz_factor, t1, r.t_assemble, r.t_analyze,
           r.t_factorize, r.t_solve, r.t_apply, r.ratio_after, tbuild, c1);
    fflush(stdout);
    dem_destroy(s);
    free(ids);
    s = lattice(side, &ids);
    t0 = now();
    double c0 = cpu();
    rc = dem_static_solve(s, NULL, &r);
    double t2 = now() - t0, c2 = cpu() - c0;
    printf("N %d: default static solve (rc %d): %d steps, %d factorisation(s), %.3f s wall, %.3f s "
           "CPU, solve ratio %.2e (steps:", n, rc, r.iterations, r.nfactor, t2, c2, r.ratio_after);
    for (int k = 0; k < r.iterations && k < 8; k++)
      printf(" %.2e", r.ratio_steps[k]);
    printf("; contacts closed by the last step %d)\n", r.nclosed);
    fflush(stdout);
    dem_get_field(s, DEM_X, n, ids, xs);
    dem_get_field(s, DEM_Y, n, ids, ys);
    dem_destroy(s);
    if (n <= dyn_max) {
      s = lattice(side, &ids);
      double ratio = 0.0;
      t0 = now();
      c0 = cpu();
      rc = dem_cycle_to_equilibrium(s, 1e-6, 20000000, &ratio);
      double td = now() - t0, cd = cpu() - c0;
      double e = 0.0, m = 0.0;
      double *xd = malloc(sizeof(double) * n), *yd = malloc(sizeof(double) * n);
      dem_get_field(s, DEM_X, n, ids, xd);
      dem_get_field(s, DEM_Y, n, ids, yd);
      for (int k = 0; k < n; k++) {
        e = fmax(e, hypot((xd[k] - xs[k]), (yd[k] - ys[k])));
        m = fmax(m, hypot(xs[k] - x0[k], ys[k] - y0[k]));
      }
      printf("N %d: dynamic relaxation to ratio %.2e (rc %d): %lld steps, %.2f s wall, %.2f s CPU "
             "(%.3g particle-steps per CPU s); its displacement differs from the static one by "
             "%.2e of the max %.4e m; speed-up of the default static solve %.1f x (wall), %.1f x "
             "(CPU)\n", n, ratio, rc, (long long)dem_step(s), td, cd,
             (double)n * (double)dem_step(s) / cd, e / m, m, td / t2, cd / c2);
      fflush(stdout);
      free(xd);
      free(yd);
      dem_destroy(s);
    }
    free(ids);
    free(x0);
    free(y0);
    free(xs);
    free(ys);
  }
  return 0;
}
