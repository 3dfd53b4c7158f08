/* bem-bench: the standalone BEM benchmark of the paper's Fig. 5. The excavation-induced
 * surface displacements of the BEM (box, half plane or full plane; gravity or uniform
 * initial stress) beside the Kirsch full-plane and the Mindlin / Verruijt-Booker half-plane
 * solutions, as a summary, a CSV table and a four-panel PNG. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "doline/bem.h"
#include "doline/bem_analytic.h"
#include "doline/error.h"
#include "doline/io.h"
#include "options.h"
#include "report.h"

static void free_profiles(bench_profiles *pr)
{
  free(pr->x);
  for (int m = 0; m < NMODELS; m++) {
    free(pr->u[m]);
    free(pr->du[m]);
  }
}

static int compute(const bench_options *o, bench_profiles *pr, bem_info *info, double *t_analytic)
{
  size_t n = bem_profile_count(o->xmax, o->dx), np = 2 * n + 1;
  pr->n = n;
  pr->x = malloc(n * sizeof *pr->x);
  double *pts = malloc(np * sizeof *pts), *ux = malloc(np * sizeof *ux), *uy = malloc(np * sizeof *uy);
  int rc = pr->x && pts && ux && uy ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "no memory for %zu samples", n);
  for (int m = 0; m < NMODELS && !rc; m++) {
    pr->u[m] = malloc(2 * n * sizeof(double));
    pr->du[m] = malloc(2 * n * sizeof(double));
    if (!pr->u[m] || !pr->du[m])
      rc = doline_error(DOLINE_ENOMEM, "no memory for %zu samples", n);
  }
  if (!rc) {
    /* n = bem_profile_count(xmax, dx), as bem_profile_points counts them */
    (void)bem_profile_points(o->xmax, o->dx, o->mode == BEM_MODE_BOX ? 0.5 * o->p.width : HUGE_VAL, pts);
    for (size_t i = 0; i < n; i++)
      pr->x[i] = pts[i];
    rc = bem_benchmark_surface(&o->p, o->mode, o->load, pts, np, ux, uy, info);
  }
  if (!rc) {
    bem_profile_split(pts, ux, uy, n, o->dx, pr->u[MODEL_BEM], pr->du[MODEL_BEM]);
    double t0 = doline_clock_seconds();
    bem_analytic_params ap;
    bem_analytic_params_from_benchmark(&o->p, &ap);
    rc = bem_analytic_kirsch_surface(&ap, np, pts, ux, uy);
    if (!rc)
      bem_profile_split(pts, ux, uy, n, o->dx, pr->u[MODEL_KIRSCH], pr->du[MODEL_KIRSCH]);
    bem_analytic_mindlin *md = NULL;
    if (!rc)
      rc = bem_analytic_mindlin_create(&ap, 0, &md);
    if (!rc)
      rc = bem_analytic_mindlin_surface(md, np, pts, ux, uy);
    if (!rc)
      bem_profile_split(pts, ux, uy, n, o->dx, pr->u[MODEL_MINDLIN], pr->du[MODEL_MINDLIN]);
    bem_analytic_mindlin_destroy(md);
    *t_analytic = doline_clock_seconds() - t0;
  }
  free(pts);
  free(ux);
  free(uy);
  return rc;
}

/* Fails early, before the computation, when an output cannot be created. */
/* Before the run: the output can be written. A file this check creates is removed again, so
 * that a run that fails later leaves no empty output behind. */
static int check_writable(const char *path)
{
  if (!path)
    return 0;
  struct stat sb;
  const int existed = stat(path, &sb) == 0;
  FILE *f = fopen(path, "a");
  if (!f) {
    fprintf(stderr, "bem-bench: cannot write '%s'\n", path);
    return 2;
  }
  fclose(f);
  if (!existed)
    remove(path);
  return 0;
}

int main(int argc, char **argv)
{
  bench_options o;
  int st = bench_parse(argc, argv, &o);
  if (st)
    return st == 1 ? 0 : 2;
  if (check_writable(o.csv) || check_writable(o.png))
    return 2;
  double t0 = doline_clock_seconds(), t_an = 0;
  bench_profiles pr = {0};
  bem_info info = {0};
  int rc = compute(&o, &pr, &info, &t_an);
  if (!rc && o.csv)
    rc = bench_write_csv(o.csv, &pr);
  if (!rc && o.png)
    rc = bench_write_png(o.png, &o, &pr);
  if (rc) {
    fprintf(stderr, "bem-bench: %s\n", doline_errmsg());
    free_profiles(&pr);
    return rc == DOLINE_EINVAL || rc == DOLINE_ERANGE ? 2 : 1;
  }
  printf("bem-bench: r = %g m, h = %g m, E = %g Pa, nu = %g, K0 = %g, rho = %g kg/m^3, g = %g m/s^2\n",
         o.p.radius, o.p.depth, o.p.E, o.p.nu, o.p.K0, o.p.rho, o.p.g);
  printf("BEM: %s, %s loading, %d elements on the cavity, %zu unknowns; Mindlin fixed point at d = %g m\n",
         o.mode == BEM_MODE_BOX ? "box" : (o.mode == BEM_MODE_HALFPLANE ? "half plane" : "full plane"),
         o.load == BEM_LOAD_GRAVITY ? "gravity" : "uniform", o.p.elements, info.nunknowns, o.p.dh * o.p.depth);
  bench_print_summary(stdout, &o, &pr);
  printf("time: BEM assembly %.3f s, solve %.3f s, analytical %.3f s, total %.3f s\n", info.t_assemble,
         info.t_solve, t_an, doline_clock_seconds() - t0);
  if (o.csv)
    printf("wrote %s\n", o.csv);
  if (o.png)
    printf("wrote %s\n", o.png);
  free_profiles(&pr);
  return 0;
}
