/* doline run, mode bem, end to end: the Table 1 benchmark case reproduces bem-bench's
 * computation (bem_benchmark_surface, the same BEM), the run file holds the case text, the
 * build version, times, the status and the /profile table with units (read back through
 * doline_h5_*), the CSV has bem-bench's columns, and `doline run` without a case runs the
 * built-in copy of cases/quickstart-bem.ini.
 *   test_run_bem DOLINE_BIN WORKDIR */
#include "run_test.h"

#include "doline/bem.h"
#include "doline/bem_analytic.h"

static const char *header =
    "x,ux_bem,uy_bem,ux_kirsch,uy_kirsch,ux_mindlin,uy_mindlin,"
    "dux_bem,duy_bem,dux_kirsch,duy_kirsch,dux_mindlin,duy_mindlin\n";

int main(int argc, char **argv)
{
  if (argc < 3)
    return 2;
  const char *bin = argv[1], *work = argv[2], *src = getenv("DOLINE_SOURCE_DIR");
  if (!src) {
    fprintf(stderr, "DOLINE_SOURCE_DIR is not set\n");
    return 2;
  }
  char casefile[2048], dir[2048], file[2300];
  snprintf(casefile, sizeof casefile, "%s/cases/benchmark-cavity-bem.ini", src);
  CHECK(sh("rm -rf '%s' && mkdir -p '%s'", work, work) == 0);
  CHECK(sh("'%s' run --quiet --output '%s/out' '%s'", bin, work, casefile) == 0);
  CHECK(strstr(out_buf, "benchmark-cavity-bem: ok") != NULL);
  snprintf(dir, sizeof dir, "%s/out/benchmark-cavity-bem", work);
  snprintf(file, sizeof file, "%s/run.h5", dir);

  /* The run file documents itself. */
  char *text = slurp(casefile), *stored = NULL;
  doline_h5 *h = NULL;
  CHECK(doline_h5_open(file, 0, &h) == DOLINE_OK);
  CHECK(doline_h5_get_case_text(h, &stored) == DOLINE_OK);
  CHECK(text && stored && !strcmp(text, stored));
  const char *attrs[] = {"status",   "doline_version", "build_features", "start_time",
                         "end_time", "wall_time",      "mode",           "doline_revision"};
  char *v[8] = {0};
  for (int i = 0; i < 8; i++)
    CHECK(doline_h5_get_attr(h, "/", attrs[i], &v[i]) == DOLINE_OK);
  CHECK(v[0] && !strcmp(v[0], "ok"));
  CHECK(v[1] && !strcmp(v[1], doline_version()));
  CHECK(v[3] && strlen(v[3]) == 20 && v[3][10] == 'T' && v[3][19] == 'Z'); /* ISO 8601 UTC */
  CHECK(v[4] && strcmp(v[4], v[3]) >= 0);
  CHECK(v[6] && !strcmp(v[6], "bem"));
  CHECK(v[7] && !strcmp(v[7], doline_revision()) && *v[7]);
  size_t ncol = 0, nrow = 0;
  CHECK(doline_h5_table_size(h, "/profile", &ncol, &nrow) == DOLINE_OK);
  CHECK(ncol == 13 && nrow == 401); /* x = -200, -199, ..., 200 m */
  char *unit = NULL;
  CHECK(doline_h5_get_attr(h, "/profile/uy_bem", "unit", &unit) == DOLINE_OK);
  CHECK(unit && !strcmp(unit, "m"));
  free(unit);
  double *x = NULL, *uy = NULL, *ux = NULL, *uyk = NULL, *ax = NULL;
  size_t n = 0, n2 = 0, n3 = 0, n4 = 0, n5 = 0;
  CHECK(doline_h5_table_column(h, "/profile", "x", &x, &n) == DOLINE_OK);
  CHECK(doline_h5_table_column(h, "/profile", "uy_bem", &uy, &n2) == DOLINE_OK);
  CHECK(doline_h5_table_column(h, "/profile", "ux_bem", &ux, &n3) == DOLINE_OK);
  CHECK(doline_h5_table_column(h, "/profile", "uy_kirsch", &uyk, &n4) == DOLINE_OK);
  CHECK(doline_h5_table_column(h, "/results", "uy_axis", &ax, &n5) == DOLINE_OK);
  doline_h5_close(h);
  if (!(x && uy && ux && uyk && ax && n == 401 && n2 == n && n3 == n && n4 == n && n5 == 1))
    return check_report("test_run_bem");

  /* The same computation as bem-bench: bem_benchmark_surface with the Table 1 defaults
   * (which the case file restates). The case goes through the parser's unit conversions,
   * so allow 1e-6 relative (in practice the numbers agree to the last bit). */
  bem_benchmark_params p;
  bem_benchmark_defaults(&p);
  double xs[3] = {0.0, 20.0, 55.0}, uxr[3], uyr[3];
  CHECK(bem_benchmark_surface(&p, BEM_MODE_BOX, BEM_LOAD_GRAVITY, xs, 3, uxr, uyr, NULL) == DOLINE_OK);
  CHECK(x[200] == 0.0 && x[220] == 20.0 && x[255] == 55.0);
  CHECK_REL(uy[200], uyr[0], 1e-6);
  CHECK_REL(ux[220], uxr[1], 1e-6);
  CHECK_REL(uy[255], uyr[2], 1e-6);
  CHECK_REL(ax[0], uyr[0], 1e-6);
  /* DESIGN.md section 8 and bem-bench: Uy(0) = -0.0741 mm (gravity, box); to 4 digits. */
  CHECK_NEAR(1e3 * uy[200], -0.0741, 0.00005);
  printf("Uy(0) = %.6e m (bem_benchmark_surface %.6e m, rel. diff %.2e)\n", uy[200], uyr[0],
         fabs(uy[200] - uyr[0]) / fabs(uyr[0]));
  /* Kirsch full plane at the surface level: closed form, DESIGN.md section 8 (-0.218 mm). */
  bem_analytic_params ap;
  bem_analytic_params_default(&ap);
  double kx = 0.0, kux, kuy;
  CHECK(bem_analytic_kirsch_surface(&ap, 1, &kx, &kux, &kuy) == DOLINE_OK);
  CHECK_REL(uyk[200], kuy, 1e-12);
  CHECK_NEAR(1e3 * uyk[200], -0.218, 0.0005);

  /* CSV: bem-bench's header, the same numbers as the table. */
  snprintf(file, sizeof file, "%s/profile.csv", dir);
  char *csv = slurp(file);
  CHECK(csv && !strncmp(csv, header, strlen(header)));
  if (csv) {
    const char *row0 = csv + strlen(header);
    char *end;
    double x0 = strtod(row0, &end);
    CHECK(x0 == -200.0 && *end == ',');
  }
  CHECK(path_exists("%s/profile.png", dir));
  CHECK(path_exists("%s/run.log", dir));
  char logpath[2300];
  snprintf(logpath, sizeof logpath, "%s/run.log", dir);
  char *log = slurp(logpath);
  CHECK(log && strstr(log, "done in") && strstr(log, "benchmark-cavity-bem"));

  /* The uniform loading (Kirsch's assumption) through --set: -0.488 mm (DESIGN.md 8, 0.3 %). */
  CHECK(sh("'%s' run --quiet --set bem.load=uniform --output '%s/uniform' '%s'", bin, work, casefile) == 0);
  snprintf(file, sizeof file, "%s/uniform/benchmark-cavity-bem/run.h5", work);
  size_t nu = 0;
  double *uu = h5_column(file, "/results", "uy_axis", &nu);
  CHECK(uu && nu == 1);
  if (uu)
    CHECK_REL(uu[0], -0.488e-3, 0.01);
  char *st2 = h5_attr(file, "case"); /* the stored text is the overridden one */
  CHECK(st2 && strstr(st2, "load = uniform") && !strstr(st2, "load = gravity"));

  /* The BEM quick start by name, stored byte for byte (the built-in default is the hybrid
   * cases/quickstart.ini since issue 7: test_run_hybrid). */
  CHECK(sh("cd '%s' && '%s' run --quiet --output out '%s/cases/quickstart-bem.ini'", work, bin, src) == 0);
  snprintf(file, sizeof file, "%s/out/quickstart-bem/run.h5", work);
  char qs[2048];
  snprintf(qs, sizeof qs, "%s/cases/quickstart-bem.ini", src);
  char *qtext = slurp(qs), *qstored = h5_attr(file, "case"), *qstat = h5_attr(file, "status");
  CHECK(qtext && qstored && !strcmp(qtext, qstored));
  CHECK(qstat && !strcmp(qstat, "ok"));
  /* and the same file run by name gives the same numbers */
  CHECK(sh("'%s' run --quiet --output '%s/qs' '%s'", bin, work, qs) == 0);
  char file2[2300];
  snprintf(file2, sizeof file2, "%s/qs/quickstart-bem/run.h5", work);
  size_t q1 = 0, q2 = 0;
  double *a1 = h5_column(file, "/profile", "uy_bem", &q1), *a2 = h5_column(file2, "/profile", "uy_bem", &q2);
  CHECK(a1 && a2 && q1 == q2 && q1 > 0 && !memcmp(a1, a2, q1 * sizeof *a1));

  /* Layered ground through the multi-region BEM (bem_ground_model): the benchmark cut into two
   * layers of the same material must give the one-layer answer. The two meshes differ (graded
   * h = 2 m elements here, bem_benchmark_model's there), both converged to about 0.3 %
   * (DESIGN.md section 8): 0.5 % of Uy(0) and of the peak uplift. */
  char *bt = slurp(casefile);
  const char *one = "[layer.all]\nmaterial = benchmark\ntop = 0 m\nbottom = 400 m\n";
  char *at = bt ? strstr(bt, one) : NULL;
  CHECK(at != NULL);
  if (at) {
    char lay[2300];
    snprintf(lay, sizeof lay, "%s/two-layers.ini", work);
    FILE *f = fopen(lay, "w");
    CHECK(f != NULL);
    if (f) {
      fprintf(f, "%.*s[layer.top]\nmaterial = benchmark\ntop = 0 m\nbottom = 20 m\n\n"
                 "[layer.rest]\nmaterial = benchmark\ntop = 20 m\nbottom = 400 m\n%s",
              (int)(at - bt), bt, at + strlen(one));
      fclose(f);
    }
    CHECK(sh("'%s' run --quiet --output '%s/layers' '%s'", bin, work, lay) == 0);
    snprintf(file2, sizeof file2, "%s/layers/benchmark-cavity-bem/run.h5", work);
    doline_h5 *hl = NULL;
    size_t lc = 0, lr = 0, n6 = 0, n7 = 0;
    CHECK(doline_h5_open(file2, 0, &hl) == DOLINE_OK);
    CHECK(doline_h5_table_size(hl, "/profile", &lc, &lr) == DOLINE_OK && lc == 5 && lr == 401);
    doline_h5_close(hl);
    double *la = h5_column(file2, "/results", "uy_axis", &n6), *lu = h5_column(file2, "/results", "peak_uplift", &n7);
    snprintf(file, sizeof file, "%s/run.h5", dir);
    double *bu = h5_column(file, "/results", "peak_uplift", &n7);
    CHECK(la && lu && bu);
    if (la && lu && bu) {
      CHECK_REL(la[0], uyr[0], 5e-3);
      CHECK_REL(lu[0], bu[0], 5e-3);
      printf("two layers: Uy(0) %.6e m (one layer %.6e), peak uplift %.6e m (%.6e)\n", la[0], uyr[0], lu[0], bu[0]);
    }
    free(la);
    free(lu);
    free(bu);
  }
  free(bt);

  free(a1);
  free(a2);
  free(qtext);
  free(qstored);
  free(qstat);
  free(st2);
  free(uu);
  free(log);
  free(csv);
  free(x);
  free(uy);
  free(ux);
  free(uyk);
  free(ax);
  for (int i = 0; i < 8; i++)
    free(v[i]);
  free(text);
  free(stored);
  return check_report("test_run_bem");
}
