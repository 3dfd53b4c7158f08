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
 *        the reference is taken (the box walls' friction against the column's rebound).
 * options (anywhere): --csv DIR   write DIR/SOLVER.csv, the surface line (x0, ux, uy) of each
 *                                 solver, with its times in a '#' header line;
 *                     --ref FILE  take the reference profile from FILE (such a CSV, e.g. the
 *                                 dynamic relaxation to 1e-8, which costs 25 CPU minutes) instead
 *                                 of running the dynamic solver; its CPU time gives the speed-up;
 *                     --iterations N, --persist P, --static-ratio R, --reuse U, --accel M,
 *                     --relax-steps S: dem_static_opts of the static solvers (dem_static.h);
 *                     --damping A: the local damping of the dynamics (another relaxation path). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <errno.h>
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

typedef struct result result;
struct result {
  const char *name;
  int rc;
  double wall, cpu, ratio;
  int64_t steps;
  int iterations, nfactor; /* static steps, factorisations */
  int nsurf;
  double *ux, *uy, *x0; /* surface line: reference abscissa and displacement */
};

/* The profile's error against the reference after every static step (--ref given). */
typedef struct monitor {
  const struct result *ref;
  const dem_tracker *surf;
  double xc, c0;
  struct result *cur;
} monitor;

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

/* Max |dUy| of a against the reference over |x - xc| <= 100 m, the reference's peak
 * subsidence there (both smoothed over +-2 mean diameters of the reference's line). */
static double profile_error(const result *a, const result *R, double xc, double *peak_out, double *w_out)
{
  double lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k < R->nsurf; k++) {
    lo = fmin(lo, R->x0[k]);
    hi = fmax(hi, R->x0[k]);
  }
  const double w = 4 * (hi - lo) / (R->nsurf > 1 ? R->nsurf - 1 : 1) / 2;
  double peak = 0, dmax = 0;
  for (double x = fmax(lo, xc - 100); x <= fmin(hi, xc + 100); x += 1.0) {
    peak = fmax(peak, -smooth(R, x, w));
    double d = fabs(smooth(a, x, w) - smooth(R, x, w));
    if (isfinite(d))
      dmax = fmax(dmax, d);
  }
  if (peak_out)
    *peak_out = peak;
  if (w_out)
    *w_out = w;
  return dmax;
}

static void step_monitor(const dem_sim *sim, int step, const dem_static_report *rep, void *ctx)
{
  monitor *m = ctx;
  if (dem_tracker_get(m->surf, sim, NULL, NULL, m->cur->ux, m->cur->uy, NULL))
    return;
  double peak, w, d = profile_error(m->cur, m->ref, m->xc, &peak, &w);
  printf("  step %d: %.1f s CPU, ratio %.3e, opened %d, closed %d, slip changed %d, max |dUy| %.2f %% of the "
         "peak, Uy(xc) %.4f mm\n", step, cpu_now() - m->c0, rep->ratio_after, rep->nopened, rep->nclosed,
         rep->nslip_changed, 100 * d / peak, 1e3 * smooth(m->cur, m->xc, w));
  fflush(stdout);
}

static int run_one(const void *snap, size_t n, dem_solver solver, const char *name, double xc, double yc,
                   double radius, double ratio, int64_t max_steps, double wall_mu, const dem_static_opts *sopt,
                   double damping, const result *ref, result *r)
{
  memset(r, 0, sizeof *r);
  r->name = name;
  dem_sim *sim = NULL;
  int rc = dem_snapshot_read_mem(&sim, snap, n, "sim");
  if (rc)
    return rc;
  if (damping >= 0 && (rc = dem_set_damping(sim, damping))) {
    dem_destroy(sim);
    return rc;
  }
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
    dem_static_report rep;
    dem_static_opts o = *sopt;
    monitor mon = {ref, surf, xc, c0, r};
    if (ref) {
      o.step_hook = step_monitor;
      o.step_hook_ctx = &mon;
    }
    rc = dem_equilibrate(sim, solver, &o, ratio, max_steps, &rep);
    r->iterations = rep.iterations;
    r->nfactor = rep.nfactor;
    if (solver != DEM_SOLVER_DYNAMIC) {
      printf("%s: static steps %d, factorisations %d, dynamic steps %lld; ratio after the steps:", name,
             rep.iterations, rep.nfactor, (long long)rep.dyn_steps);
      for (int k = 0; k < rep.iterations && k < 8; k++)
        printf(" %.2e", rep.ratio_steps[k]);
      printf("; last step: opened %d, closed %d, slip changed %d, sliding %d; wall s: assembly %.1f, "
             "analysis %.1f, factorisation %.1f, solves %.1f, apply %.1f\n", rep.nopened, rep.nclosed,
             rep.nslip_changed, rep.nslip, rep.t_assemble, rep.t_analyze, rep.t_factorize, rep.t_solve,
             rep.t_apply);
    }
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

/* The surface line of one solver: a '#' line with its figures, then x0,ux,uy per particle. */
static int write_csv(const char *dir, const result *r)
{
  char path[4096];
  snprintf(path, sizeof path, "%s/%s.csv", dir, r->name);
  FILE *f = fopen(path, "w");
  if (!f) {
    fprintf(stderr, "%s: %s\n", path, strerror(errno));
    return 1;
  }
  fprintf(f, "# solver %s wall %.3f cpu %.3f steps %lld ratio %.6g iterations %d factorisations %d\n", r->name,
          r->wall, r->cpu, (long long)r->steps, r->ratio, r->iterations, r->nfactor);
  fprintf(f, "x0,ux,uy\n");
  for (int k = 0; k < r->nsurf; k++)
    fprintf(f, "%.17g,%.17g,%.17g\n", r->x0[k], r->ux[k], r->uy[k]);
  fclose(f);
  printf("wrote %s\n", path);
  return 0;
}

static int read_csv(const char *path, result *r)
{
  memset(r, 0, sizeof *r);
  FILE *f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "%s: %s\n", path, strerror(errno));
    return 1;
  }
  char line[1024];
  int cap = 0;
  long long steps = 0;
  static char name[256];
  snprintf(name, sizeof name, "reference");
  while (fgets(line, sizeof line, f)) {
    double a, b, c;
    if (line[0] == '#') {
      char nm[200];
      if (sscanf(line, "# solver %199s wall %lf cpu %lf steps %lld ratio %lf", nm, &r->wall, &r->cpu, &steps,
                 &r->ratio) == 5)
        snprintf(name, sizeof name, "%s (%s)", nm, path);
      continue;
    }
    if (sscanf(line, "%lf,%lf,%lf", &a, &b, &c) != 3)
      continue;
    if (r->nsurf == cap) {
      cap = cap ? 2 * cap : 1024;
      r->x0 = realloc(r->x0, sizeof(double) * (size_t)cap);
      r->ux = realloc(r->ux, sizeof(double) * (size_t)cap);
      r->uy = realloc(r->uy, sizeof(double) * (size_t)cap);
      if (!r->x0 || !r->ux || !r->uy) {
        fclose(f);
        return 1;
      }
    }
    r->x0[r->nsurf] = a, r->ux[r->nsurf] = b, r->uy[r->nsurf] = c;
    r->nsurf++;
  }
  fclose(f);
  r->steps = steps;
  r->name = name;
  return r->nsurf > 0 ? 0 : 1;
}

int main(int argc, char **argv)
{
  const char *csv_dir = NULL, *ref_path = NULL;
  double damping = -1.0;
  dem_static_opts sopt;
  dem_static_opts_default(&sopt);
  { /* options out of the positional arguments */
    int m = 1;
    for (int a = 1; a < argc; a++) {
      if (!strncmp(argv[a], "--", 2) && a + 1 < argc) {
        const char *k = argv[a] + 2, *v = argv[++a];
        if (!strcmp(k, "csv"))
          csv_dir = v;
        else if (!strcmp(k, "ref"))
          ref_path = v;
        else if (!strcmp(k, "iterations"))
          sopt.iterations = atoi(v);
        else if (!strcmp(k, "persist"))
          sopt.persist = atoi(v);
        else if (!strcmp(k, "static-ratio"))
          sopt.ratio = atof(v);
        else if (!strcmp(k, "reuse"))
          sopt.reuse = atoi(v);
        else if (!strcmp(k, "accel"))
          sopt.accel = atoi(v);
        else if (!strcmp(k, "relax-steps"))
          sopt.relax_steps = atoi(v);
        else if (!strcmp(k, "damping"))
          damping = atof(v);
        else {
          fprintf(stderr, "unknown option --%s\n", k);
          return 2;
        }
        continue;
      }
      argv[m++] = argv[a];
    }
    argc = m;
  }
  if (argc < 5) {
    fprintf(stderr, "usage: %s CHECKPOINT XC YC RADIUS [RATIO [MAX_STEPS [SOLVERS [WALL_MU]]]] [--csv DIR] [--ref FILE] "
                    "[--iterations N] [--persist P] [--static-ratio R] [--reuse U] [--accel M] [--relax-steps S] "
                    "[--damping A] (see the header of bench_void_solvers.c)\n", argv[0]);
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
  result res[3], refres;
  int have[3] = {0};
  if (ref_path && read_csv(ref_path, &refres)) {
    fprintf(stderr, "%s: no profile read\n", ref_path);
    return 1;
  }
  for (int q = 0; q < 3; q++) {
    int k = run_order[q];
    if (!strchr(which, sol[k].key))
      continue;
    if (run_one(snap, n, sol[k].s, sol[k].name, xc, yc, radius, ratio, max_steps, wall_mu, &sopt, damping, ref_path ? &refres : NULL, &res[k])) {
      fprintf(stderr, "%s: %s\n", sol[k].name, doline_errmsg());
      continue;
    }
    have[k] = 1;
    printf("%s: %.1f s wall, %.1f s CPU, %lld dynamic steps, %d static steps, %d factorisations, final ratio "
           "%.3g\n", sol[k].name, res[k].wall, res[k].cpu, (long long)res[k].steps, res[k].iterations,
           res[k].nfactor, res[k].ratio);
    fflush(stdout);
    if (csv_dir && write_csv(csv_dir, &res[k]))
      return 1;
  }
  /* the reference: a profile read with --ref, else the dynamic relaxation when it ran, else the
   * first that did */
  int ref = have[0] ? 0 : have[2] ? 2 : 1;
  const result *R = &res[ref];
  if (ref_path) {
    R = &refres;
  } else if (!have[ref]) {
    return 1;
  }
  double w = 0, lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k < R->nsurf; k++) {
    lo = fmin(lo, R->x0[k]);
    hi = fmax(hi, R->x0[k]);
  }
  w = 4 * (hi - lo) / (R->nsurf > 1 ? R->nsurf - 1 : 1) / 2; /* +-2 mean diameters */
  double peak = 0;
  for (double x = fmax(lo, xc - 100); x <= fmin(hi, xc + 100); x += 1.0)
    peak = fmax(peak, -smooth(R, x, w));
  printf("\n| solver | wall s | CPU s | dynamic steps | static steps | factorisations | final ratio | Uy above the cavity mm | max |dUy| vs %s (|x - xc| <= 100 m) | CPU speed-up vs it |\n",
         R->name);
  printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (int k = 0; k < 3; k++) {
    if (!have[k])
      continue;
    double dmax = 0;
    for (double x = fmax(lo, xc - 100); x <= fmin(hi, xc + 100); x += 1.0) {
      double d = fabs(smooth(&res[k], x, w) - smooth(R, x, w));
      if (isfinite(d))
        dmax = fmax(dmax, d);
    }
    printf("| %s | %.1f | %.1f | %lld | %d | %d | %.3g | %.4f | %.4f mm = %.2f %% of the peak subsidence %.4f mm "
           "(Uy there %.4f mm) | %.1f x |\n",
           sol[k].name, res[k].wall, res[k].cpu, (long long)res[k].steps, res[k].iterations, res[k].nfactor,
           res[k].ratio, 1e3 * smooth(&res[k], xc, w), 1e3 * dmax, peak > 0 ? 100 * dmax / peak : NAN, 1e3 * peak,
           1e3 * smooth(R, xc, w), res[k].cpu > 0 ? R->cpu / res[k].cpu : NAN);
  }
  for (int k = 0; k < 3; k++)
    if (have[k])
      free(res[k].x0), free(res[k].ux), free(res[k].uy);
  if (ref_path)
    free(refres.x0), free(refres.ux), free(refres.uy);
  doline_ckpt_destroy(f);
  return 0;
}
