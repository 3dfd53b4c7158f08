/* doline run --resume (issue 9 item 1): a mode-dem run killed with SIGKILL in the middle (after
 * its assembly checkpoint exists, while the void is being equilibrated) and resumed gives the same final
 * results and surface profile as an uninterrupted run of the same case, bit for bit (the DEM
 * state is restored exactly and every later step is deterministic: the engine's sums are in a
 * fixed order whatever the thread count, and the static solver runs with one BLAS thread).
 * The kill comes once the checkpoint exists and the run's log shows the void stage has begun.
 * Then a blow-up during a resumed run (the checkpoint doctored to 40 x the stable time step):
 * the run fails with the diagnostic in the log and the run file (status failed), and the last
 * good checkpoint stays. Subrosion growth in mode dem and in mode hybrid, killed after the
 * checkpoint of round 2 and resumed, gives the uninterrupted run's rounds and profiles (hybrid:
 * the checkpoint carries the coupling's state; its /hybrid record is the same too). Finally
 * --resume of a directory without a usable checkpoint is a clean bad-input error. And a run
 * killed while its box settles (stage settling) resumes the settling and ends as the whole run.
 * usage: test_run_resume DOLINE WORKDIR */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "doline/case.h"
#include "doline/dem.h"
#include "run_test.h"

#define NAME "benchmark-cavity-coarse"

static const char *doline;
static char casefile[1024];

/* The case made smaller for the test (about half the particles of the coarse benchmark). */
static const char *const sets[] = {"domain.width=56m", "domain.height=40m", "layer.all.bottom=40m", "void.depth=14m",
                                   "void.radius=3.5m"};
#define NSETS (sizeof sets / sizeof sets[0])

static pid_t spawn(const char *const *args, const char *log)
{
  fflush(stdout);
  fflush(stderr);
  pid_t pid = fork();
  if (pid == 0) {
    FILE *f = freopen(log, "w", stdout);
    if (f)
      dup2(fileno(stdout), 2);
    execv(doline, (char *const *)args);
    _exit(127);
  }
  return pid;
}

static int wait_status(pid_t pid)
{
  int st = 0;
  if (waitpid(pid, &st, 0) < 0)
    return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : (WIFSIGNALED(st) ? 128 + WTERMSIG(st) : -1);
}

/* Waits (polling every 5 ms, at most timeout s) until `must_exist` (NULL: no condition)
 * exists and the run's log holds `needle`, then kills the run with SIGKILL; a run that ended
 * first fails the test (it was to be killed in the middle, not after the end). */
static void kill_when_logged(pid_t pid, const char *runlog, const char *needle, const char *must_exist,
                             double timeout)
{
  struct timespec t0;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  int alive = 1, st = 0;
  for (;;) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    if ((double)(t.tv_sec - t0.tv_sec) + 1e-9 * (double)(t.tv_nsec - t0.tv_nsec) > timeout)
      break;
    struct stat sb;
    if (!must_exist || stat(must_exist, &sb) == 0) {
      char *l = slurp(runlog);
      int go = l && strstr(l, needle);
      free(l);
      if (go)
        break;
    }
    if (waitpid(pid, &st, WNOHANG) == pid) {
      alive = 0;
      break;
    }
    nanosleep(&(struct timespec){0, 5000000L}, NULL);
  }
  CHECK(alive);
  if (alive) {
    kill(pid, SIGKILL);
    CHECK(wait_status(pid) == 128 + SIGKILL);
  }
}

/* doline run --quiet --output ROOT [--set ...] [--set EXTRA] CASE */
static pid_t start_run(const char *root, const char *log, const char *extra)
{
  const char *args[32];
  int n = 0;
  args[n++] = doline;
  args[n++] = "run";
  args[n++] = "--quiet";
  args[n++] = "--output";
  args[n++] = root;
  for (size_t k = 0; k < NSETS; k++) {
    args[n++] = "--set";
    args[n++] = sets[k];
  }
  if (extra) {
    args[n++] = "--set";
    args[n++] = extra;
  }
  args[n++] = casefile;
  args[n] = NULL;
  return spawn(args, log);
}

static int resume(const char *dir, const char *log)
{
  const char *args[] = {doline, "run", "--quiet", "--resume", dir, NULL};
  return wait_status(spawn(args, log));
}

/* Every column of a table of two run files, bitwise, but skip (wall-clock timings, which
 * differ between any two runs). */
static int same_table(const char *fa, const char *fb, const char *table, const char *skip, size_t *rows)
{
  doline_h5 *a = NULL, *b = NULL;
  int ok = doline_h5_open(fa, 0, &a) == DOLINE_OK && doline_h5_open(fb, 0, &b) == DOLINE_OK;
  size_t nc = 0, nr = 0, nc2 = 0, nr2 = 0;
  ok = ok && doline_h5_table_size(a, table, &nc, &nr) == DOLINE_OK &&
       doline_h5_table_size(b, table, &nc2, &nr2) == DOLINE_OK && nc == nc2 && nr == nr2 && nr > 0;
  char *cols = NULL;
  if (ok)
    ok = doline_h5_get_attr(a, table, "columns", &cols) == DOLINE_OK;
  for (char *c = cols ? strtok(cols, ",") : NULL; ok && c; c = strtok(NULL, ",")) {
    if (skip && !strcmp(c, skip))
      continue;
    double *x = NULL, *y = NULL;
    size_t n1 = 0, n2 = 0;
    ok = doline_h5_table_column(a, table, c, &x, &n1) == DOLINE_OK &&
         doline_h5_table_column(b, table, c, &y, &n2) == DOLINE_OK && n1 == n2 &&
         memcmp(x, y, sizeof(double) * n1) == 0;
    if (!ok)
      fprintf(stderr, "  %s column %s differs\n", table, c);
    free(x);
    free(y);
  }
  free(cols);
  doline_h5_close(a);
  doline_h5_close(b);
  if (rows)
    *rows = nr;
  return ok;
}

static double now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* An attribute of /hybrid equal in two run files (text compare: set_num's formatting). */
static int same_hybrid_attr(const char *fa, const char *fb, const char *name)
{
  doline_h5 *a = NULL, *b = NULL;
  char *va = NULL, *vb = NULL;
  int ok = doline_h5_open(fa, 0, &a) == DOLINE_OK && doline_h5_open(fb, 0, &b) == DOLINE_OK &&
           doline_h5_get_attr(a, "/hybrid", name, &va) == DOLINE_OK &&
           doline_h5_get_attr(b, "/hybrid", name, &vb) == DOLINE_OK && !strcmp(va, vb);
  if (!ok)
    fprintf(stderr, "  /hybrid %s: %s vs %s\n", name, va ? va : "-", vb ? vb : "-");
  free(va);
  free(vb);
  doline_h5_close(a);
  doline_h5_close(b);
  return ok;
}

/* Subrosion growth (the quick start made small, 6 rounds, a checkpoint every round) killed
 * after its checkpoint of round 2 and resumed: the rounds, every round's profile, the stages,
 * the results (mode hybrid: and the coupling's record in /hybrid) are the uninterrupted run's. */
static void growth_resume(const char *work, const char *src, int hybrid)
{
  const char *mode = hybrid ? "hybrid" : "dem";
  char gcase[1100], ga[2048], gb[2048], gda[2100], gdb[2100], log[2200], runlog[2200], raf[2200], rbf[2200];
  snprintf(gcase, sizeof gcase, "%s/cases/quickstart.ini", src ? src : ".");
  snprintf(ga, sizeof ga, "%s/growth-%s-whole", work, mode);
  snprintf(gb, sizeof gb, "%s/growth-%s-killed", work, mode);
  snprintf(gda, sizeof gda, "%s/growth-resume", ga);
  snprintf(gdb, sizeof gdb, "%s/growth-resume", gb);
  /* mode dem: a 30 m x 22 m box; mode hybrid: a 30 m x 22 m patch in the quick start's far field */
  static const char *const gsets[] = {
    "case.name=growth-resume", "domain.width=30m", "domain.height=22m", "layer.all.bottom=22m",
    "patch.width=30m", "patch.depth=22m", "patch.band_width=2.5m",
    "material.b1.radius_min=0.5m", "material.b1.radius_max=0.8m", "void.depth=12m", "void.area0=4m^2",
    "void.max_rounds=6", "output.checkpoint_rounds=1", "output.pictures=false", "output.snapshot_rounds=2"};
  const size_t ng = sizeof gsets / sizeof gsets[0];
  const char *args[64];
  pid_t pid;
  for (int pass = 0; pass < 2; pass++) {
    int n = 0;
    args[n++] = doline, args[n++] = "run", args[n++] = "--quiet", args[n++] = "--output";
    args[n++] = pass ? gb : ga;
    args[n++] = "--set", args[n++] = hybrid ? "case.mode=hybrid" : "case.mode=dem";
    for (size_t k = 0; k < ng; k++) {
      if (!hybrid && (!strncmp(gsets[k], "patch.", 6)))
        continue; /* no [patch] in mode dem */
      if (hybrid && (!strncmp(gsets[k], "domain.", 7) || !strncmp(gsets[k], "layer.", 6)))
        continue; /* the far field keeps the quick start's 400 m domain */
      args[n++] = "--set", args[n++] = gsets[k];
    }
    args[n++] = gcase;
    args[n] = NULL;
    snprintf(log, sizeof log, "%s/growth-%s-%d.out", work, mode, pass);
    pid = spawn(args, log);
    if (pass == 0) {
      CHECK(wait_status(pid) == 0);
      continue;
    }
    snprintf(runlog, sizeof runlog, "%s/run.log", gdb);
    kill_when_logged(pid, runlog, "checkpoint after round 2 ", NULL, 600);
  }
  snprintf(raf, sizeof raf, "%s/run.h5", gda);
  snprintf(rbf, sizeof rbf, "%s/run.h5", gdb);
  doline_h5 *h = NULL;
  size_t nc = 0, nr_killed = 0;
  if (doline_h5_open(rbf, 0, &h) == DOLINE_OK && doline_h5_table_size(h, "/rounds", &nc, &nr_killed) == DOLINE_OK)
    printf("%s growth run killed after %zu of 6 rounds\n", mode, nr_killed);
  doline_h5_close(h);
  CHECK(nr_killed >= 2 && nr_killed < 6);
  /* and a first resume killed as it began: the interrupted run's file set aside, its own new
   * run.h5 still empty. The resume below must keep the set-aside file (renaming this empty one
   * over it lost the snapshots of rounds 0 and 2, checked at the end) */
  {
    char aside[2300];
    snprintf(aside, sizeof aside, "%s/run.interrupted.h5", gdb);
    CHECK(rename(rbf, aside) == 0);
    doline_h5 *e = NULL;
    CHECK(doline_h5_create(rbf, &e) == DOLINE_OK && doline_h5_set_attr(e, "/", "status", "running") == DOLINE_OK);
    CHECK(doline_h5_close(e) == DOLINE_OK);
  }
  snprintf(log, sizeof log, "%s/growth-%s-resumed.out", work, mode);
  CHECK(resume(gdb, log) == 0);
  size_t nrows = 0;
  CHECK(same_table(raf, rbf, "/rounds", "wall", &nrows) && nrows == 6);
  CHECK(same_table(raf, rbf, "/results", NULL, NULL));
  CHECK(same_table(raf, rbf, "/stages", NULL, NULL));
  CHECK(same_table(raf, rbf, "/growth", NULL, NULL));
  if (hybrid) {
    /* the coupling went on from its checkpointed state: same steps, guard, edge and switch record */
    static const char *const names[] = {"coupled_steps", "band_breaks", "strain_events", "band_strain_max",
                                        "edge_jump_ux", "edge_jump_uy", "dt_coupled", "band_particles",
                                        "switch_surface_motion", "switch_settle_steps", "patch_weight", "guard"};
    int nsame = 0;
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
      nsame += same_hybrid_attr(raf, rbf, names[k]);
    CHECK(nsame == (int)(sizeof names / sizeof names[0]));
    char *log2 = NULL;
    snprintf(runlog, sizeof runlog, "%s/run.log", gdb);
    log2 = slurp(runlog);
    CHECK(log2 && strstr(log2, "far field built again for the resumed rounds"));
    free(log2);
  }
  doline_h5 *a = NULL, *b = NULL;
  CHECK(doline_h5_open(raf, 0, &a) == DOLINE_OK && doline_h5_open(rbf, 0, &b) == DOLINE_OK);
  int nsame = 0;
  for (int r = 1; r <= 6 && a && b; r++) {
    char pth[64];
    snprintf(pth, sizeof pth, "/profiles/r%04d", r);
    double *ua = NULL, *ub = NULL;
    size_t dma[2], dbb[2];
    int rka = 0, rkb = 0;
    if (doline_h5_read_double(a, pth, &rka, dma, &ua) == DOLINE_OK &&
        doline_h5_read_double(b, pth, &rkb, dbb, &ub) == DOLINE_OK && rka == 2 && rkb == 2 && dma[0] == dbb[0] &&
        dma[1] == dbb[1] && !memcmp(ua, ub, sizeof(double) * dma[0] * dma[1]))
      nsame++;
    free(ua);
    free(ub);
  }
  CHECK(nsame == 6);
  /* the snapshots of rounds 0 and 2 (before the checkpoint) came over from the old file */
  CHECK(b && doline_h5_exists(b, "/snapshots/000000") == 1 && doline_h5_exists(b, "/snapshots/000002") == 1 &&
        doline_h5_exists(b, "/snapshots/000004") == 1 && doline_h5_exists(b, "/snapshots/000006") == 1);
  doline_h5_close(a);
  doline_h5_close(b);
  char *gf = h5_attr(rbf, "resumed_from");
  CHECK(gf && strstr(gf, "stage growth, round "));
  printf("%s growth resumed from %s: /rounds (6 rows but the wall time), /profiles, /stages, /growth, /results%s bitwise\n",
         mode, gf ? gf : "?", hybrid ? ", /hybrid" : "");
  free(gf);
}

/* Text of a case with settings {section, key, value} applied, through the library's own text
 * override (the one `doline run --set` uses); NULL on an error. */
static char *case_with(const char *text, const char *const (*set)[3], size_t nset)
{
  char *t = text ? strdup(text) : NULL;
  for (size_t k = 0; t && k < nset; k++) {
    char *nt = NULL;
    if (doline_case_text_override(t, set[k][0], set[k][1], set[k][2], &nt) != DOLINE_OK)
      nt = NULL;
    free(t);
    t = nt;
  }
  return t;
}

/* 8. doline ensemble, killed while a task ran (after that task's checkpoint of round 2), and
 * run again: the task continues from its checkpoint and ends as the single uninterrupted run
 * of the same case (growth_resume's mode-dem run, whole_h5). */
static void ensemble_resume(const char *work, const char *src, const char *whole_h5)
{
  char qpath[1100], cpath[2200], spath[2200], tdir[2300], th5[2400], runlog[2400], log[2300];
  snprintf(qpath, sizeof qpath, "%s/cases/quickstart.ini", src ? src : ".");
  snprintf(cpath, sizeof cpath, "%s/ens-resume.ini", work);
  snprintf(spath, sizeof spath, "%s/ens-resume-suite.ini", work);
  /* growth_resume's case in mode dem as a file (a suite takes no --set) */
  static const char *const cs[][3] = {
    {"case", "name", "growth-resume"}, {"case", "mode", "dem"}, {"domain", "width", "30m"},
    {"domain", "height", "22m"}, {"layer.all", "bottom", "22m"}, {"material.b1", "radius_min", "0.5m"},
    {"material.b1", "radius_max", "0.8m"}, {"void", "depth", "12m"}, {"void", "area0", "4m^2"},
    {"void", "max_rounds", "6"}, {"output", "checkpoint_rounds", "1"}, {"output", "pictures", "false"},
    {"output", "snapshot_rounds", "2"}};
  char *q = slurp(qpath), *text = case_with(q, cs, sizeof cs / sizeof cs[0]);
  CHECK(text != NULL);
  FILE *f = fopen(cpath, "w");
  if (f && text)
    fputs(text, f);
  if (f)
    fclose(f);
  free(q), free(text);
  f = fopen(spath, "w");
  if (f) {
    fprintf(f, "[suite]\nname = ens-resume\ncases = %s\nseeds = 1\ndirectory = ens-resume-out\n", cpath);
    fclose(f);
  }
  snprintf(tdir, sizeof tdir, "%s/ens-resume-out/ens-resume-s1", work); /* the case file's name */
  snprintf(th5, sizeof th5, "%s/run.h5", tdir);
  snprintf(runlog, sizeof runlog, "%s/run.log", tdir);
  const char *args[] = {doline, "ensemble", spath, NULL};
  snprintf(log, sizeof log, "%s/ens-resume-0.out", work);
  pid_t pid = spawn(args, log);
  kill_when_logged(pid, runlog, "checkpoint after round 2 ", NULL, 600);
  char cmd[2600];
  snprintf(cmd, sizeof cmd, "'%s' ensemble --list '%s'", doline, spath);
  CHECK(run_prog(cmd, out_buf, sizeof out_buf) == 0 &&
        strstr(out_buf, "ens-resume-s1 to do, from its checkpoint (stage growth, round "));
  printf("--list after the kill: %s", out_buf);
  snprintf(log, sizeof log, "%s/ens-resume-1.out", work);
  CHECK(wait_status(spawn(args, log)) == 0);
  char *out = slurp(log);
  CHECK(out && strstr(out, "continuing from its checkpoint (stage growth, round "));
  size_t nrows = 0;
  CHECK(same_table(whole_h5, th5, "/rounds", "wall", &nrows) && nrows == 6);
  CHECK(same_table(whole_h5, th5, "/results", NULL, NULL));
  CHECK(same_table(whole_h5, th5, "/stages", NULL, NULL));
  char *rf = h5_attr(th5, "resumed_from"), *st = h5_attr(th5, "status");
  CHECK(rf && strstr(rf, "stage growth") && st && !strcmp(st, "ok"));
  printf("ensemble killed in its task and run again: the task resumed from %s; /rounds, /results, /stages = the "
         "single uninterrupted run bitwise\n", rf ? rf : "?");
  free(rf), free(st), free(out);
}

int main(int argc, char **argv)
{
  if (argc < 3) {
    fprintf(stderr, "usage: %s DOLINE WORKDIR\n", argv[0]);
    return 2;
  }
  doline = argv[1];
  const char *work = argv[2];
  const char *src = getenv("DOLINE_SOURCE_DIR");
  snprintf(casefile, sizeof casefile, "%s/cases/benchmark-cavity-coarse.ini", src ? src : ".");
  char cmd[4200];
  snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", work, work);
  if (system(cmd) != 0)
    return 1;
  char ra[2048], rb[2048], da[2100], db[2100], log[2200], ck[2200], prev[2200];
  snprintf(ra, sizeof ra, "%s/whole", work);
  snprintf(rb, sizeof rb, "%s/killed", work);
  snprintf(da, sizeof da, "%s/" NAME, ra);
  snprintf(db, sizeof db, "%s/" NAME, rb);
  snprintf(ck, sizeof ck, "%s/checkpoint.ck", db);
  snprintf(prev, sizeof prev, "%s/checkpoint.prev.ck", db);

  /* 1. the uninterrupted run */
  double t0 = now();
  snprintf(log, sizeof log, "%s/whole.out", work);
  int st = wait_status(start_run(ra, log, NULL));
  CHECK(st == 0);
  double t_whole = now() - t0;
  printf("uninterrupted run: exit %d in %.1f s\n", st, t_whole);

  /* 2. the same run, killed once its checkpoint exists and the void stage has begun */
  snprintf(log, sizeof log, "%s/killed.out", work);
  t0 = now();
  pid_t pid = start_run(rb, log, NULL);
  char runlog[2200];
  snprintf(runlog, sizeof runlog, "%s/run.log", db);
  /* once the checkpoint exists and the log says the bulk properties are measured (log lines
   * are flushed one by one): the void is being installed and equilibrated now */
  kill_when_logged(pid, runlog, "bulk at the cavity depth", ck, 3 * t_whole + 60);
  printf("killed at %.1f s\n", now() - t0);
  char rbf[2200], raf[2200];
  snprintf(raf, sizeof raf, "%s/run.h5", da);
  snprintf(rbf, sizeof rbf, "%s/run.h5", db);
  char *s0 = h5_attr(rbf, "status");
  CHECK(!s0 || strcmp(s0, "ok")); /* the killed run had not finished */
  free(s0);

  /* 3. resumed: the same results and profile, bit for bit */
  snprintf(log, sizeof log, "%s/resumed.out", work);
  t0 = now();
  st = resume(db, log);
  CHECK(st == 0);
  printf("resumed run: exit %d in %.1f s\n", st, now() - t0);
  size_t nprof = 0, nres = 0;
  CHECK(same_table(raf, rbf, "/results", NULL, &nres) && nres == 1);
  CHECK(same_table(raf, rbf, "/profile", NULL, &nprof) && nprof > 20);
  CHECK(same_table(raf, rbf, "/assembly", "seconds", NULL));
  printf("resumed = uninterrupted: /results, /profile (%zu points), /assembly (but its wall time) bitwise\n", nprof);
  char *sb = h5_attr(rbf, "status"), *rf = h5_attr(rbf, "resumed_from");
  CHECK(sb && !strcmp(sb, "ok"));
  CHECK(rf && strstr(rf, "checkpoint.ck") && strstr(rf, "stage assembly"));
  free(sb);
  free(rf);
  size_t na = 0, nb = 0;
  char pa[2200], pb[2200];
  snprintf(pa, sizeof pa, "%s/profile.csv", da);
  snprintf(pb, sizeof pb, "%s/profile.csv", db);
  char *ca = slurp_n(pa, &na), *cb = slurp_n(pb, &nb);
  CHECK(ca && cb && na == nb && !memcmp(ca, cb, na));
  free(ca);
  free(cb);
  snprintf(pa, sizeof pa, "%s/run.log", db);
  char *lg = slurp_n(pa, &na);
  CHECK(lg && strstr(lg, "resuming from ") && strstr(lg, "generating the DEM box")); /* both runs' lines */
  free(lg);

  /* 4. a blow-up in a resumed run: 40 x the stable step in the checkpoint's sim */
  doline_ckpt *f = NULL;
  CHECK(doline_ckpt_read(ck, &f) == DOLINE_OK);
  if (f) {
    const char *names[8];
    const void *data[8];
    size_t sizes[8], n = doline_ckpt_count(f);
    void *snap = NULL;
    for (size_t k = 0; k < n && k < 8; k++) {
      names[k] = doline_ckpt_name(f, k);
      CHECK(doline_ckpt_section(f, names[k], &data[k], &sizes[k]) == DOLINE_OK);
      if (!strcmp(names[k], "sim")) {
        dem_sim *sim = NULL;
        double dt = 0.0;
        CHECK(dem_snapshot_read_mem(&sim, data[k], sizes[k], "sim") == DOLINE_OK);
        CHECK(sim && dem_timestep(sim, &dt) == DOLINE_OK && dem_set_timestep(sim, 40.0 * dt) == DOLINE_OK);
        CHECK(dem_snapshot_write_mem(sim, &snap, &sizes[k]) == DOLINE_OK);
        data[k] = snap;
        dem_destroy(sim);
      }
    }
    CHECK(doline_ckpt_write(ck, n, names, data, sizes) == DOLINE_OK);
    free(snap);
    doline_ckpt_destroy(f);
  }
  size_t nck = 0;
  char *before = slurp_n(ck, &nck);
  /* the run as if killed before it ended (a finished run is not resumed: nothing to do) */
  {
    doline_h5 *h = NULL;
    CHECK(doline_h5_open(rbf, 1, &h) == DOLINE_OK && doline_h5_set_attr(h, "/", "status", "running") == DOLINE_OK);
    CHECK(doline_h5_close(h) == DOLINE_OK);
  }
  snprintf(log, sizeof log, "%s/blowup.out", work);
  st = resume(db, log);
  CHECK(st == 1);
  char *out = slurp_n(log, &na);
  CHECK(out && strstr(out, "blow-up at step") && strstr(out, "particle ID"));
  printf("blow-up: %s", out ? out : "(none)\n");
  free(out);
  snprintf(pa, sizeof pa, "%s/run.log", db);
  lg = slurp_n(pa, &na);
  CHECK(lg && strstr(lg, "run failed: ") && strstr(lg, "blow-up at step"));
  free(lg);
  char *sf = h5_attr(rbf, "status"), *msg = h5_attr(rbf, "message");
  CHECK(sf && !strcmp(sf, "failed") && msg && strstr(msg, "blow-up at step") && strstr(msg, "position ("));
  free(sf);
  free(msg);
  size_t nck2 = 0;
  char *after = slurp_n(ck, &nck2);
  CHECK(before && after && nck == nck2 && !memcmp(before, after, nck)); /* the checkpoint stays */
  free(before);
  free(after);
  CHECK(doline_ckpt_read(ck, &f) == DOLINE_OK);
  doline_ckpt_destroy(f);

  /* 7. killed while its box settles (a checkpoint of stage settling every 1000 steps) and
   * resumed: the generation goes on where it was, and the run ends as the uninterrupted one */
  {
    char rc_[2048], dc[2100], ckc[2200], rcf[2200];
    snprintf(rc_, sizeof rc_, "%s/killed-settling", work);
    snprintf(dc, sizeof dc, "%s/" NAME, rc_);
    snprintf(ckc, sizeof ckc, "%s/checkpoint.ck", dc);
    snprintf(rcf, sizeof rcf, "%s/run.h5", dc);
    snprintf(log, sizeof log, "%s/killed-settling.out", work);
    pid = start_run(rc_, log, "output.checkpoint_interval=1e-6s");
    snprintf(runlog, sizeof runlog, "%s/run.log", dc);
    kill_when_logged(pid, runlog, "(stage settling, 2000 steps", ckc, 3 * t_whole + 60);
    snprintf(log, sizeof log, "%s/resumed-settling.out", work);
    CHECK(resume(dc, log) == 0);
    size_t np2 = 0;
    CHECK(same_table(raf, rcf, "/results", NULL, NULL));
    CHECK(same_table(raf, rcf, "/profile", NULL, &np2) && np2 == nprof);
    CHECK(same_table(raf, rcf, "/assembly", "seconds", NULL));
    char *rs = h5_attr(rcf, "resumed_from");
    CHECK(rs && strstr(rs, "stage settling"));
    snprintf(pa, sizeof pa, "%s/run.log", dc);
    lg = slurp_n(pa, &na);
    CHECK(lg && strstr(lg, "continuing the settling of ") && strstr(lg, "(stage assembly)"));
    printf("killed in its settling, resumed from %s: /results, /profile, /assembly (but its wall time) bitwise\n",
           rs ? rs : "?");
    free(rs);
    free(lg);
  }

  /* 6. subrosion growth, killed after its checkpoint of round 2 and resumed: mode dem, then
   * mode hybrid (whose checkpoint carries the coupling's state) */
  growth_resume(work, src, 0);
  growth_resume(work, src, 1);
  char whole_h5[2200];
  snprintf(whole_h5, sizeof whole_h5, "%s/growth-dem-whole/growth-resume/run.h5", work);
  ensemble_resume(work, src, whole_h5);

  /* 5. nothing to resume */
  snprintf(pa, sizeof pa, "%s/empty", work);
  mkdir(pa, 0777);
  snprintf(log, sizeof log, "%s/nothing.out", work);
  st = resume(pa, log);
  CHECK(st == 2);
  out = slurp_n(log, &na);
  CHECK(out && strstr(out, "no usable checkpoint in ") && strstr(out, "checkpoint.prev.ck"));
  printf("nothing to resume: %s", out ? out : "(none)\n");
  free(out);
  return check_report("test_run_resume");
}
