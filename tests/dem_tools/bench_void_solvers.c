/* The excavation increment of a settled, bonded assembly solved three ways, side by side
 * (issue 10 items 2 and 3): M1 (delete the particles whose centre lies in the circle) and
 * then the equilibrium by dynamic relaxation (`dynamic`), by the CHOLMOD static step alone
 * (`static`) and by the static step followed by dynamic relaxation (`static+dynamic`), each
 * on its own copy of the same state, read from a doline run checkpoint (its "sim" section,
 * e.g. RUNDIR/checkpoint.ck of `doline run cases/benchmark-cavity.ini`, stage assembly).
 * Prints, per solver, the wall and CPU time, the steps and the final solve ratio, and the
 * surface Uy profile's largest difference from the dynamic one in percent of the dynamic
 * peak subsidence (the surface particle line, one bin per mean diameter, averaged over +-2
 * mean diameters as doline run does). For bench/RESULTS.md; not a test.
 * usage: bench_void_solvers CHECKPOINT XC YC RADIUS [RATIO [MAX_STEPS [SOLVERS [WALL_MU]]]]
 *        XC, YC: the circle's centre (m, the sim's coordinates); RATIO (1e-6), MAX_STEPS
 *        (2000000); SOLVERS: a subset of "dsc" (dynamic, static, static+dynamic; default all);
 *        WALL_MU: set every wall's friction to this and re-equilibrate (the same solver) before
 *        the reference is taken (the box walls' friction against the column's rebound). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "doline/dem.h"
#include "doline/dem_measure.h"
#include "doline/dem_static.h"
#include "doline/io.h"

static double wall_now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double cpu_now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct result {
  const char *name;
  int rc;
  double wall, cpu, ratio;
  int64_t steps;
  int nsurf;
  double *ux, *uy, *x0; /* surface line: reference abscissa and displacement */
} result;

/* Triangular-weighted average of the surface particles' uy within +-w of x. */
static double smooth(const result *r, double x, double w)
{
  double sw = 0, s = 0;
  for (int k = 0; k < r->nsurf; k++) {
    double d = fabs(r->x0[k] - x);
    if (d < w && isfinite(r->uy[k])) {
      sw += 1 - d / w;
      s += (1 - d / w) * r->uy[k];
    }
  }
  return sw > 0 ? s / sw : NAN;
}

static int run_one(const void *snap, size_t n, dem_solver solver, const char *name, double xc, double yc,
                   double radius, double ratio, int64_t max_steps, double wall_mu, result *r)
{
  memset(r, 0, sizeof *r);
  r->name = name;
  dem_sim *sim = NULL;
  int rc = dem_snapshot_read_mem(&sim, snap, n, "sim");
  if (rc)
    return rc;
  if (wall_mu >= 0) {
    dem_wall w;
    for (int k = 0; !rc && dem_wall_get(sim, k, &w) == DOLINE_OK; k++)
      rc = dem_wall_set_friction(sim, k, wall_mu);
    doline_error_clear();
    dem_static_opts o;
    dem_static_opts_default(&o);
    if (!rc)
      rc = dem_equilibrate(sim, solver, &o, ratio, max_steps, NULL);
    if (rc == DOLINE_ENOCONV || (solver == DEM_SOLVER_STATIC && rc == DOLINE_OK)) {
      doline_error_clear();
      rc = DOLINE_OK;
    }
    printf("%s: wall friction %g, re-equilibrated: ratio %.3g\n", name, wall_mu, dem_solve_ratio(sim));
    if (rc) {
      dem_destroy(sim);
      return rc;
    }
  }
  double xmin = INFINITY, xmax = -INFINITY, rmean = 0;
  int np = dem_particle_count(sim);
  int *ids = malloc(sizeof(int) * (size_t)np);
  double *x = malloc(sizeof(double) * (size_t)np), *y = malloc(sizeof(double) * (size_t)np);
  double *rad = malloc(sizeof(double) * (size_t)np);
  if (!ids || !x || !y || !rad) {
    rc = DOLINE_ENOMEM;
    goto out;
  }
  if ((rc = dem_particle_ids(sim, ids)) || (rc = dem_get_field(sim, DEM_X, np, NULL, x)) ||
      (rc = dem_get_field(sim, DEM_Y, np, NULL, y)) || (rc = dem_get_field(sim, DEM_RADIUS, np, NULL, rad)))
    goto out;
  for (int i = 0; i < np; i++) {
    xmin = fmin(xmin, x[i]);
    xmax = fmax(xmax, x[i]);
    rmean += rad[i] / np;
  }
  dem_tracker *surf = NULL;
  int nbins = (int)floor((xmax - xmin) / (2 * rmean));
  if ((rc = dem_tracker_create_surface(sim, xmin, xmax, nbins, &surf)))
    goto out;
  r->nsurf = dem_tracker_size(surf);
  r->x0 = malloc(sizeof(double) * (size_t)r->nsurf);
  double *y0 = malloc(sizeof(double) * (size_t)r->nsurf);
  r->ux = malloc(sizeof(double) * (size_t)r->nsurf);
  r->uy = malloc(sizeof(double) * (size_t)r->nsurf);
  dem_tracker_reference(surf, r->x0, y0);
  free(y0);
  int nd = 0;
  for (int i = 0; i < np; i++)
    if (hypot(x[i] - xc, y[i] - yc) < radius)
      ids[nd++] = ids[i];
  double t0 = wall_now(), c0 = cpu_now();
  if (!(rc = dem_particles_delete(sim, nd, ids))) {
    dem_static_opts o;
    dem_static_opts_default(&o);
    dem_static_report rep;
    rc = dem_equilibrate(sim, solver, &o, ratio, max_steps, &rep);
    r->steps = rep.dyn_steps;
    r->ratio = rep.dyn_ratio;
    if (solver == DEM_SOLVER_STATIC)
      r->ratio = dem_solve_ratio(sim);
    if (rc == DOLINE_ENOCONV || (solver == DEM_SOLVER_STATIC && rc == DOLINE_OK)) {
      doline_error_clear();
      rc = DOLINE_OK;
    }
  }
  r->wall = wall_now() - t0;
  r->cpu = cpu_now() - c0;
  printf("%s: deleted %d particles of %d; %s\n", name, nd, np, rc ? doline_errmsg() : "ok");
  if (!rc)
    rc = dem_tracker_get(surf, sim, NULL, NULL, r->ux, r->uy, NULL);
  dem_tracker_destroy(surf);
out:
  r->rc = rc;
  free(ids), free(x), free(y), free(rad);
  dem_destroy(sim);
  return rc;
}

int main(int argc, char **argv)
{
  if (argc < 5) {
    fprintf(stderr, "usage: %s CHECKPOINT XC YC RADIUS [RATIO [MAX_STEPS [SOLVERS]]]\n", argv[0]);
    return 2;
  }
  double xc = atof(argv[2]), yc = atof(argv[3]), radius = atof(argv[4]);
  double ratio = argc > 5 ? atof(argv[5]) : 1e-6;
  int64_t max_steps = argc > 6 ? atoll(argv[6]) : 2000000;
  const char *which = argc > 7 ? argv[7] : "dsc";
  double wall_mu = argc > 8 ? atof(argv[8]) : -1.0;
  doline_ckpt *f = NULL;
  const void *snap = NULL;
  size_t n = 0;
  if (doline_ckpt_read(argv[1], &f) || doline_ckpt_section(f, "sim", &snap, &n)) {
    fprintf(stderr, "%s\n", doline_errmsg());
    return 1;
  }
  static const struct {
    char key;
    dem_solver s;
    const char *name;
  } sol[3] = {{'d', DEM_SOLVER_DYNAMIC, "dynamic"}, {'s', DEM_SOLVER_STATIC, "static"},
              {'c', DEM_SOLVER_STATIC_DYNAMIC, "static+dynamic"}};
  static const int run_order[3] = {1, 2, 0}; /* the quick ones first: their lines come early */
  result res[3];
  int have[3] = {0};
  for (int q = 0; q < 3; q++) {
    int k = run_order[q];
    if (!strchr(which, sol[k].key))
      continue;
    if (run_one(snap, n, sol[k].s, sol[k].name, xc, yc, radius, ratio, max_steps, wall_mu, &res[k])) {
      fprintf(stderr, "%s: %s\n", sol[k].name, doline_errmsg());
      continue;
    }
    have[k] = 1;
    printf("%s: %.1f s wall, %.1f s CPU, %lld dynamic steps, final ratio %.3g\n", sol[k].name, res[k].wall,
           res[k].cpu, (long long)res[k].steps, res[k].ratio);
    fflush(stdout);
  }
  /* the reference: the dynamic relaxation when it ran, else the first that did */
  int ref = have[0] ? 0 : have[2] ? 2 : 1;
  double w = 0, lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k < res[ref].nsurf; k++) {
    lo = fmin(lo, res[ref].x0[k]);
    hi = fmax(hi, res[ref].x0[k]);
  }
  w = 4 * (hi - lo) / (res[ref].nsurf > 1 ? res[ref].nsurf - 1 : 1) / 2; /* +-2 mean diameters */
  double peak = 0;
  for (double x = fmax(lo, xc - 100); x <= fmin(hi, xc + 100); x += 1.0)
    peak = fmax(peak, -smooth(&res[ref], x, w));
  printf("\n| solver | wall s | CPU s | steps | final ratio | Uy above the cavity mm | max |dUy| vs %s (|x - xc| <= 100 m) |\n",
         sol[ref].name);
  printf("|---|---|---|---|---|---|---|\n");
  for (int k = 0; k < 3; k++) {
    if (!have[k])
      continue;
    double dmax = 0;
    for (double x = fmax(lo, xc - 100); x <= fmin(hi, xc + 100); x += 1.0) {
      double d = fabs(smooth(&res[k], x, w) - smooth(&res[ref], x, w));
      if (isfinite(d))
        dmax = fmax(dmax, d);
    }
    printf("| %s | %.1f | %.1f | %lld | %.3g | %.4f | %.4f mm = %.2f %% of the peak subsidence %.4f mm |\n",
           sol[k].name, res[k].wall, res[k].cpu, (long long)res[k].steps, res[k].ratio,
           1e3 * smooth(&res[k], xc, w), 1e3 * dmax, peak > 0 ? 100 * dmax / peak : NAN, 1e3 * peak);
  }
  for (int k = 0; k < 3; k++)
    if (have[k])
      free(res[k].x0), free(res[k].ux), free(res[k].uy);
  doline_ckpt_destroy(f);
  return 0;
}
