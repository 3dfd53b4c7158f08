/* doline ensemble end to end (issue 9 item 3).
 *   test_ensemble DOLINE_BIN WORKDIR [mpi]
 * Without "mpi": the tasks run one after another (`doline ensemble` outside mpirun). With
 * "mpi": under `mpirun --allow-run-as-root -np 2` (and once with -np 3, two workers);
 * skipped (status 77) when mpirun is missing or the build has no MPI.
 * 1. 6 tasks (2 cases x 3 seeds): every number of the summary is bitwise the number of the
 *    same task run alone with `doline run --set case.seed=S`, and so are the profiles; the
 *    mean over seeds equals the value and the standard deviation is 0 (the BEM ignores the
 *    seed, which only selects DEM assemblies).
 * 2. A suite with a depth that puts the cavity above the surface: that task is marked failed
 *    with its message, the others succeed; a rerun runs only the failed task; after fixing
 *    the suite the rerun runs only the fixed task; a run file left "running" (a killed run)
 *    is rerun alone; a DIRECTORY/STOP file keeps it from starting tasks.
 * 3. 6 mode-dem tasks (a small bonded box, 2 depths x 3 seeds): bitwise the single runs, and
 *    the seeds give different results (spread > 0).
 * 0. (without "mpi") The shipped Dead Sea suite files hold the 28 tasks (5 at 20 m,
 *    5 at 40 m in their own patch, 6 x 3 seeds at 30 m) in 28 distinct directories. */
#include "run_test.h"

static const char *bin, *work, *src;
static int mpi;
static char launcher[512];

static const char *res_cols[5] = {"uy_axis", "peak_subsidence", "x_peak_subsidence", "peak_uplift", "peak_ux"};

static void write_file(const char *path, const char *text)
{
  FILE *f = fopen(path, "w");
  CHECK(f != NULL);
  if (f) {
    fputs(text, f);
    fclose(f);
  }
}

static int ensemble(const char *suite, const char *np)
{
  if (mpi)
    return sh("%s -np %s '%s' ensemble '%s'", launcher, np, bin, suite);
  return sh("'%s' ensemble '%s'", bin, suite);
}

/* Writes the suite file and runs it: 1 when it was refused as bad input (status 2) with `want`
 * in its output. */
static int refused(const char *suite, const char *text, const char *want)
{
  write_file(suite, text);
  return sh("'%s' ensemble '%s'", bin, suite) == 2 && strstr(out_buf, want) != NULL;
}

/* Column of the summary's /tasks table. */
static double *col(const char *dir, const char *name, size_t *n)
{
  char f[4200];
  snprintf(f, sizeof f, "%s/summary.h5", dir);
  return h5_column(f, "/tasks", name, n);
}

static char **strings(const char *dir, const char *name, size_t *n)
{
  char f[4200];
  snprintf(f, sizeof f, "%s/summary.h5", dir);
  doline_h5 *h = NULL;
  char **s = NULL;
  *n = 0;
  if (doline_h5_open(f, 0, &h) || doline_h5_read_strings(h, name, &s, n))
    fprintf(stderr, "%s %s: %s\n", f, name, doline_errmsg());
  doline_h5_close(h);
  return s;
}

static void part1(void)
{
  char suite[4200], dir[4000], text[8192];
  snprintf(dir, sizeof dir, "%s/ens6", work);
  snprintf(suite, sizeof suite, "%s/six.ini", work);
  snprintf(text, sizeof text,
           "; 2 cases x 3 seeds\n[suite]\nname = six\ncases = %s/cases/benchmark-cavity-bem.ini, %s/cases/quickstart-bem.ini\n"
           "seeds = 1..3\ndirectory = ens6\n",
           src, src);
  write_file(suite, text);
  CHECK(ensemble(suite, "2") == 0);
  CHECK(strstr(out_buf, "ensemble six: 6 tasks: 6 ok, 0 failed; 6 run now, 0 done before") != NULL);

  size_t n = 0, m = 0;
  double *st = col(dir, "exit_status", &n), *ran = col(dir, "ran", &m), *rank = col(dir, "rank", &m);
  CHECK(n == 6 && m == 6 && st && ran && rank);
  for (size_t t = 0; t < n && st && ran && rank; t++) {
    CHECK(st[t] == 0 && ran[t] == 1);
    CHECK(mpi ? rank[t] == 1 : rank[t] == 0); /* -np 2: rank 1 is the only worker */
  }
  size_t ns = 0;
  char **status = strings(dir, "/task_status", &ns), **tdir = strings(dir, "/task_dir", &ns);
  CHECK(ns == 6 && status && tdir);
  for (size_t t = 0; t < ns && status; t++)
    CHECK(!strcmp(status[t], "ok"));

  /* The same tasks one by one with doline run. */
  const char *cases[2] = {"benchmark-cavity-bem", "quickstart-bem"};
  double *sum[5];
  for (int k = 0; k < 5; k++)
    sum[k] = col(dir, res_cols[k], &n);
  int mismatches = 0;
  for (size_t t = 0; t < 6; t++) {
    int c = (int)(t / 3), seed = (int)(t % 3) + 1;
    CHECK(sh("'%s' run --quiet --set case.seed=%d --output '%s/one/%zu' '%s/cases/%s.ini'", bin, seed, work, t, src,
             cases[c]) == 0);
    char f[4200], g[8400];
    snprintf(f, sizeof f, "%s/one/%zu/%s/run.h5", work, t, cases[c]);
    for (int k = 0; k < 5; k++) {
      size_t one = 0;
      double *v = h5_column(f, "/results", res_cols[k], &one);
      CHECK(v && one == 1 && sum[k]);
      if (v && one == 1 && sum[k] && !same_bits(v[0], sum[k][t])) {
        mismatches++;
        fprintf(stderr, "task %zu %s: summary %.17g, doline run %.17g\n", t, res_cols[k], sum[k][t], v[0]);
      }
      free(v);
    }
    /* and the whole profile of the task's run file */
    if (tdir) {
      snprintf(g, sizeof g, "%s/run.h5", tdir[t]);
      size_t a = 0, b = 0;
      double *pa = h5_column(f, "/profile", "uy_bem", &a), *pb = h5_column(g, "/profile", "uy_bem", &b);
      CHECK(pa && pb && a == b && a > 0 && !memcmp(pa, pb, a * sizeof *pa));
      free(pa);
      free(pb);
      char *cs = h5_attr(g, "seed");
      CHECK(cs && atoi(cs) == seed);
      free(cs);
    }
  }
  CHECK(mismatches == 0);
  printf("6 tasks: summary numbers bitwise equal to single runs (%d mismatches)\n", mismatches);

  /* Mean and standard deviation over the seeds. */
  char f[4400];
  snprintf(f, sizeof f, "%s/summary.h5", dir);
  size_t g = 0;
  double *mean = h5_column(f, "/stats", "uy_axis_mean", &g), *sd = h5_column(f, "/stats", "uy_axis_sd", &g),
         *ok = h5_column(f, "/stats", "ok", &g);
  CHECK(g == 2 && mean && sd && ok && sum[0]);
  for (size_t i = 0; i < g && mean && sd && ok && sum[0]; i++) {
    CHECK(ok[i] == 3);
    CHECK(same_bits(mean[i], sum[0][3 * i]));
    CHECK(sd[i] == 0.0);
  }
  CHECK(sum[0] && fabs(sum[0][0] * 1e3 - (-0.0741)) < 0.00005); /* the benchmark's Uy(0) */
  snprintf(f, sizeof f, "%s/summary.csv", dir);
  char *csv = slurp(f);
  CHECK(csv && !strncmp(csv, "task,case,case_file,depth,seed,status,", 38));
  CHECK(csv && strstr(csv, ",ok,0,1,"));

  /* A rerun finds everything done. */
  CHECK(ensemble(suite, "2") == 0);
  CHECK(strstr(out_buf, "6 tasks: 6 ok, 0 failed; 0 run now, 6 done before") != NULL);
  double *wall2 = NULL;
  for (int k = 0; k < 5; k++) {
    size_t n2 = 0;
    double *v = col(dir, res_cols[k], &n2);
    CHECK(v && n2 == 6 && sum[k] && !memcmp(v, sum[k], 6 * sizeof *v)); /* read back from the run files */
    free(v);
  }
  free(wall2);

  if (mpi) { /* two workers: the same numbers, whichever rank ran a task */
    snprintf(text, sizeof text,
             "[suite]\nname = six3\ncases = %s/cases/benchmark-cavity-bem.ini, %s/cases/quickstart-bem.ini\n"
             "seeds = 1..3\ndirectory = ens6-np3\n",
             src, src);
    snprintf(suite, sizeof suite, "%s/six3.ini", work);
    write_file(suite, text);
    CHECK(ensemble(suite, "3") == 0);
    snprintf(dir, sizeof dir, "%s/ens6-np3", work);
    size_t n3 = 0;
    double *r3 = col(dir, "rank", &n3);
    int by[3] = {0, 0, 0};
    for (size_t t = 0; r3 && t < n3; t++)
      if (r3[t] >= 0 && r3[t] < 3)
        by[(int)r3[t]]++;
    printf("-np 3: tasks run by rank 1: %d, rank 2: %d\n", by[1], by[2]);
    CHECK(by[0] == 0 && by[1] + by[2] == 6);
    for (int k = 0; k < 5; k++) {
      size_t n2 = 0;
      double *v = col(dir, res_cols[k], &n2);
      CHECK(v && n2 == 6 && sum[k] && !memcmp(v, sum[k], 6 * sizeof *v));
      free(v);
    }
    free(r3);
  }
  for (int k = 0; k < 5; k++)
    free(sum[k]);
  free(mean);
  free(sd);
  free(ok);
  free(csv);
  free(st);
  free(ran);
  free(rank);
  doline_h5_free_strings(status, ns);
  doline_h5_free_strings(tdir, ns);
}

static void check_ran(const char *dir, const double *want, size_t nt)
{
  size_t n = 0;
  double *ran = col(dir, "ran", &n);
  CHECK(ran && n == nt);
  for (size_t t = 0; ran && t < n && t < nt; t++)
    CHECK(ran[t] == want[t]);
  free(ran);
}

static void part2(void)
{
  char suite[4200], dir[4000], text[8192];
  snprintf(dir, sizeof dir, "%s/ensfail", work);
  snprintf(suite, sizeof suite, "%s/fail.ini", work);
  snprintf(text, sizeof text, "[suite]\ncases = %s/cases/benchmark-cavity-bem.ini\ndepths = 30 m, 3 m, 40 m\nseeds = 1\ndirectory = ensfail\n", src);
  write_file(suite, text);
  CHECK(ensemble(suite, "2") == 1);
  CHECK(strstr(out_buf, "3 tasks: 2 ok, 1 failed; 3 run now, 0 done before") != NULL);
  CHECK(strstr(out_buf, "failed: ") && strstr(out_buf, "benchmark-cavity-bem-d3m-s1: ") &&
        strstr(out_buf, "[void] radius: a circle of 5 m at 3 m depth cuts the surface"));
  size_t n = 0, ns = 0;
  double *st = col(dir, "exit_status", &n), *depth = col(dir, "depth", &n);
  char **status = strings(dir, "/task_status", &ns), **msg = strings(dir, "/task_message", &ns);
  CHECK(n == 3 && ns == 3 && st && depth && status && msg);
  if (n == 3 && ns == 3 && st && depth && status && msg) {
    CHECK(st[0] == 0 && st[1] == 2 && st[2] == 0);
    CHECK(depth[0] == 30 && depth[1] == 3 && depth[2] == 40);
    CHECK(!strcmp(status[0], "ok") && !strcmp(status[1], "failed") && !strcmp(status[2], "ok"));
    CHECK(!msg[0][0] && strstr(msg[1], "cuts the surface") && !msg[2][0]);
  }
  CHECK(!path_exists("%s/benchmark-cavity-bem-d3m-s1", dir)); /* bad input: no output */
  doline_h5_free_strings(status, ns);
  doline_h5_free_strings(msg, ns);
  free(st);
  free(depth);

  /* Rerun as it is: only the failed task runs (and fails again). */
  CHECK(ensemble(suite, "2") == 1);
  CHECK(strstr(out_buf, "3 tasks: 2 ok, 1 failed; 1 run now, 2 done before") != NULL);
  check_ran(dir, (const double[]){0, 1, 0}, 3);

  /* Fix the suite: only the fixed task runs. */
  snprintf(text, sizeof text, "[suite]\ncases = %s/cases/benchmark-cavity-bem.ini\ndepths = 30 m, 35 m, 40 m\nseeds = 1\ndirectory = ensfail\n", src);
  write_file(suite, text);
  CHECK(ensemble(suite, "2") == 0);
  CHECK(strstr(out_buf, "3 tasks: 3 ok, 0 failed; 1 run now, 2 done before") != NULL);
  check_ran(dir, (const double[]){0, 1, 0}, 3);
  double *uy = col(dir, "uy_axis", &n);
  CHECK(uy && n == 3 && fabs(1e3 * uy[1] - (-0.0741)) < 0.00005); /* the benchmark again */
  free(uy);

  /* A run killed midway leaves status "running": the rerun runs that task alone. */
  char f[4300];
  snprintf(f, sizeof f, "%s/benchmark-cavity-bem-d30m-s1/run.h5", dir);
  doline_h5 *h = NULL;
  CHECK(doline_h5_open(f, 1, &h) == DOLINE_OK && doline_h5_set_attr(h, "/", "status", "running") == DOLINE_OK);
  doline_h5_close(h);
  CHECK(ensemble(suite, "2") == 0);
  CHECK(strstr(out_buf, "3 tasks: 3 ok, 0 failed; 1 run now, 2 done before") != NULL);
  check_ran(dir, (const double[]){1, 0, 0}, 3);

  /* A changed case (here: the suite points at a copy with another radius) reruns its tasks. */
  char copy[4300];
  snprintf(copy, sizeof copy, "%s/benchmark-cavity-bem.ini", work);
  CHECK(sh("sed 's/^radius = 5 m/radius = 4 m/' '%s/cases/benchmark-cavity-bem.ini' > '%s'", src, copy) == 0);
  snprintf(text, sizeof text, "[suite]\ncases = %s\ndepths = 30 m, 35 m, 40 m\nseeds = 1\ndirectory = ensfail\n", copy);
  write_file(suite, text);
  CHECK(ensemble(suite, "2") == 0);
  CHECK(strstr(out_buf, "3 tasks: 3 ok, 0 failed; 3 run now, 0 done before") != NULL);

  /* `set`: the original case with void.radius = 4 m in the suite gives bitwise the edited
   * copy's results, and --list names the override. */
  char setsuite[4200];
  snprintf(setsuite, sizeof setsuite, "%s/set.ini", work);
  snprintf(text, sizeof text,
           "[suite]\ncases = %s/cases/benchmark-cavity-bem.ini\ndepths = 30 m, 35 m, 40 m\nseeds = 1\n"
           "directory = ensset\nset = void.radius = 4 m ; as the copy\n",
           src);
  write_file(setsuite, text);
  CHECK(sh("'%s' ensemble --list '%s'", bin, setsuite) == 0);
  CHECK(strstr(out_buf, "3 tasks, 3 to do; every task with void.radius = 4 m") != NULL);
  CHECK(ensemble(setsuite, "2") == 0);
  CHECK(strstr(out_buf, "3 tasks: 3 ok, 0 failed; 3 run now, 0 done before") != NULL);
  {
    char sdir[4100];
    snprintf(sdir, sizeof sdir, "%s/ensset", work);
    size_t a = 0, b = 0;
    double *u_copy = col(dir, "uy_axis", &a), *u_set = col(sdir, "uy_axis", &b);
    CHECK(u_copy && u_set && a == 3 && b == 3);
    for (size_t t = 0; u_copy && u_set && t < a && t < b; t++)
      CHECK(same_bits(u_copy[t], u_set[t]) && u_set[t] < 0);
    free(u_copy);
    free(u_set);
  }

  /* DIRECTORY/STOP: with tasks to do the ensemble refuses to start (status 2, nothing run);
   * removed, it runs them. */
  CHECK(sh("sed 's/^radius = 5 m/radius = 4.5 m/' '%s/cases/benchmark-cavity-bem.ini' > '%s'", src, copy) == 0);
  CHECK(sh("touch '%s/STOP'", dir) == 0);
  CHECK(ensemble(suite, "2") == 2);
  CHECK(strstr(out_buf, "ensfail/STOP exists") != NULL && strstr(out_buf, "remove it to run the 3 tasks to do"));
  CHECK(sh("rm '%s/STOP'", dir) == 0);
  CHECK(ensemble(suite, "2") == 0);
  CHECK(strstr(out_buf, "3 tasks: 3 ok, 0 failed; 3 run now, 0 done before") != NULL);

  /* A bad suite: status 2, one line. */
  snprintf(text, sizeof text, "[suite]\ncases = %s\ndepths = 30 m, deep\n", copy);
  CHECK(refused(suite, text, "fail.ini:3: [suite] depths: 'deep' is not a length"));
  CHECK(refused(suite, "[suite]\ncase = a.ini\n",
                "fail.ini:2: [suite] case: unknown key; allowed: name, cases, depths, seeds, directory, set"));
  /* blanks inside the header and around the key and value are not part of them */
  CHECK(refused(suite, "  [ suite ]  \n\t case \t =  a.ini  ; why\n",
                "fail.ini:2: [suite] case: unknown key; allowed: name"));
  CHECK(refused(suite, "[suite]\nname =  \t \n", "fail.ini:2: [suite] name: missing value"));
  CHECK(refused(suite, "[ suites ]\n", "fail.ini:1: [suites]: unknown section; allowed: [suite]"));
  /* bad `set` items: errors of the suite file, nothing run */
  snprintf(text, sizeof text, "[suite]\ncases = %s\ndirectory = ensbad\nset = void.radius = 4 m, void.radus = 3 m\n", copy);
  CHECK(refused(suite, text, "fail.ini:4: [suite] set: ") && strstr(out_buf, "benchmark-cavity-bem.ini does not take it: ") &&
        strstr(out_buf, "[void] radus: unknown key (did you mean 'radius'?)"));
  snprintf(text, sizeof text, "[suite]\ncases = %s\ndirectory = ensbad\nset = void.radius = -4 m\n", copy);
  CHECK(refused(suite, text, "fail.ini:4: [suite] set: ") && strstr(out_buf, "[void] radius: -4 m is out of range"));
  snprintf(text, sizeof text, "[suite]\ncases = %s\ndirectory = ensbad\nset = case.seed = 4\n", copy);
  CHECK(refused(suite, text, "fail.ini:4: [suite] set: 'case.seed = 4' is set by the suite's seeds; allowed: other keys"));
  snprintf(text, sizeof text, "[suite]\ncases = %s\ndirectory = ensbad\nset = void radius = 4 m\n", copy);
  CHECK(refused(suite, text, "fail.ini:4: [suite] set: 'void radius = 4 m' is not SECTION.KEY = VALUE"));
  CHECK(!path_exists("%s/ensbad", work));
}

/* 3. DEM tasks, where the seed matters: a small bonded box (mode dem, ~150 disks, R 0.6-1.0 m,
 *    a 2 m cavity) at 2 depths x 3 seeds. Every task's results are bitwise those of the same
 *    task run alone (the engine is deterministic for any thread count), and the seeds give
 *    different assemblies, so the spread over seeds is not zero. */
static const char tiny_dem[] =
    "[case]\nname = tiny-dem\nmode = dem\nsolver = dynamic\nseed = 1\n"
    "[domain]\nwidth = 24 m\nheight = 16 m\n"
    "[material.b1]\ndensity = 2500 kg/m^3\nradius_min = 0.6 m\nradius_max = 1.0 m\ncontact_modulus = 5 GPa\n"
    "bond_modulus = 5 GPa\ntensile_strength = 1000 MPa\ncohesion = 1000 MPa\nfriction_angle = 30 deg\n"
    "[layer.all]\nmaterial = b1\ntop = 0 m\nbottom = 16 m\n"
    "[void]\nmethod = M1\nshape = circle\ndepth = 7 m\nradius = 2 m\n"
    "[equilibrium]\nsettle_ratio = 1e-5\nround_ratio = 1e-6\n[output]\npictures = false\n";

static void part3(void)
{
  char suite[4200], dir[4000], cas[3900], text[8192];
  snprintf(cas, sizeof cas, "%s/tiny-dem.ini", work);
  write_file(cas, tiny_dem);
  snprintf(suite, sizeof suite, "%s/dem6.ini", work);
  snprintf(text, sizeof text, "[suite]\nname = dem6\ncases = %s\ndepths = 6 m, 7 m\nseeds = 1..3\ndirectory = ensdem\n", cas);
  write_file(suite, text);
  snprintf(dir, sizeof dir, "%s/ensdem", work);
  CHECK(ensemble(suite, "2") == 0);
  CHECK(strstr(out_buf, "ensemble dem6: 6 tasks: 6 ok, 0 failed; 6 run now, 0 done before") != NULL);
  size_t n = 0;
  double *sum[5], *dep = col(dir, "depth", &n), *seed = col(dir, "seed", &n);
  for (int k = 0; k < 5; k++)
    sum[k] = col(dir, res_cols[k], &n);
  CHECK(n == 6 && dep && seed);
  int mismatches = 0;
  for (size_t t = 0; t < n && dep && seed; t++) {
    CHECK(sh("'%s' run --quiet --set case.seed=%d --set void.depth=%gm --output '%s/demone/%zu' '%s'", bin,
             (int)seed[t], dep[t], work, t, cas) == 0);
    char f[4400];
    snprintf(f, sizeof f, "%s/demone/%zu/tiny-dem/run.h5", work, t);
    for (int k = 0; k < 5; k++) {
      size_t one = 0;
      double *v = h5_column(f, "/results", res_cols[k], &one);
      CHECK(v && one == 1 && sum[k]);
      if (v && one == 1 && sum[k] && !same_bits(v[0], sum[k][t])) {
        mismatches++;
        fprintf(stderr, "dem task %zu %s: summary %.17g, doline run %.17g\n", t, res_cols[k], sum[k][t], v[0]);
      }
      free(v);
    }
  }
  CHECK(mismatches == 0);
  /* The seeds differ: at each depth the three Uy above the cavity are not all the same. */
  for (int d = 0; d < 2 && sum[0] && n == 6; d++) {
    double a = NAN, b = NAN, c = NAN;
    int k = 0;
    for (size_t t = 0; t < n; t++)
      if (dep[t] == (d ? 7.0 : 6.0)) {
        if (k == 0) a = sum[0][t];
        else if (k == 1) b = sum[0][t];
        else c = sum[0][t];
        k++;
      }
    CHECK(k == 3 && isfinite(a) && isfinite(b) && isfinite(c) && !(a == b && b == c));
    printf("dem tasks at %g m: Uy above the cavity %.4g, %.4g, %.4g mm (seeds 1-3)\n", d ? 7.0 : 6.0, 1e3 * a,
           1e3 * b, 1e3 * c);
  }
  char f[4400];
  snprintf(f, sizeof f, "%s/summary.h5", dir);
  size_t g = 0;
  double *sd = h5_column(f, "/stats", "uy_axis_sd", &g);
  CHECK(sd && g == 2);
  for (size_t i = 0; sd && i < g; i++)
    CHECK(sd[i] > 0);
  printf("6 dem tasks: summary numbers bitwise equal to single runs (%d mismatches)\n", mismatches);
  for (int k = 0; k < 5; k++)
    free(sum[k]);
  free(dep);
  free(seed);
  free(sd);
}

static void part0(void)
{
  static const struct {
    const char *file, *depth;
    size_t ntasks;
    const char *set;
  } suites[3] = {{"suite.ini", "-d20m-", 5, NULL},
                 {"suite-deep.ini", "-d40m-", 5, "; every task with patch.depth = 70 m, patch.width = 100 m"},
                 {"suite-middle.ini", "-d30m-", 18, NULL}};
  char dirs[28][600];
  size_t nd = 0;
  for (int k = 0; k < 3; k++) {
    CHECK(sh("'%s' ensemble --list '%s/cases/deadsea/%s'", bin, src, suites[k].file) == 0);
    char want[160];
    snprintf(want, sizeof want, "%zu tasks, ", suites[k].ntasks);
    CHECK(strstr(out_buf, want) != NULL);
    CHECK(suites[k].set ? strstr(out_buf, suites[k].set) != NULL : strstr(out_buf, "every task with") == NULL);
    size_t here = 0;
    for (const char *p = out_buf; *p;) {
      const char *e = strchr(p, '\n');
      size_t len = e ? (size_t)(e - p) : strlen(p);
      char line[700], dir[600];
      snprintf(line, sizeof line, "%.*s", (int)(len < 699 ? len : 699), p);
      unsigned t;
      if (sscanf(line, "%u %599s", &t, dir) == 2 && strstr(dir, "/cases/deadsea/")) {
        CHECK(strstr(dir, suites[k].depth) != NULL);
        for (size_t j = 0; j < nd; j++)
          CHECK(strcmp(dirs[j], dir) != 0);
        if (nd < 28)
          snprintf(dirs[nd++], sizeof dirs[0], "%s", dir);
        here++;
      }
      p += len + (e != NULL);
    }
    CHECK(here == suites[k].ntasks);
  }
  CHECK(nd == 28);
}

int main(int argc, char **argv)
{
  if (argc < 3)
    return 2;
  bin = argv[1];
  work = argv[2];
  mpi = argc > 3 && !strcmp(argv[3], "mpi");
  src = getenv("DOLINE_SOURCE_DIR");
  if (!src)
    return 2;
  if (mpi) {
    if (!strstr(doline_build_features(), "mpi")) {
      printf("this build has no MPI: skipped\n");
      return 77;
    }
    if (system("command -v mpirun >/dev/null 2>&1") != 0) {
      printf("mpirun not found: skipped\n");
      return 77;
    }
    snprintf(launcher, sizeof launcher, "mpirun --allow-run-as-root --oversubscribe");
  }
  CHECK(sh("rm -rf '%s' && mkdir -p '%s'", work, work) == 0);
  if (chdir(work) != 0)
    return 2;
  if (!mpi)
    part0();
  part1();
  part2();
  part3();
  return check_report(mpi ? "test_ensemble_mpi" : "test_ensemble");
}
