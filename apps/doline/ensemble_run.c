/* Tasks of an ensemble: run one in-process, tell whether one is done, write the summary. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ensemble.h"
#include "run_model.h"

static void outcome_from_report(const run_report *rep, int rank, size_t t, ens_outcome *o)
{
  memset(o, 0, sizeof *o);
  o->task = (int)t;
  o->status = rep->status;
  o->ran = 1;
  o->rank = rank;
  o->wall = rep->wall;
  o->have_results = rep->have_results;
  o->seed = rep->res.seed;
  if (rep->have_results)
    run_results_to_row(&rep->res, o->res);
  else
    for (int k = 0; k < RUN_NRESULTS; k++)
      o->res[k] = NAN;
  snprintf(o->message, sizeof o->message, "%s", rep->status == RUN_OK ? "" : rep->message);
}

/* 1 when the task's directory holds a checkpoint of the task's own case (the effective text,
 * seed and depth included): a run killed before it finished (a session's end, a lost node),
 * which the task continues from (doline run --resume: bit for bit the uninterrupted run)
 * instead of starting again. *what gets "stage S, round N". */
static int resumable_req(const ens_task *k, const run_request *rq, char *what, size_t nwhat)
{
  char *want = NULL, *path = NULL, *text = NULL;
  run_checkpoint ck;
  memset(&ck, 0, sizeof ck);
  int ok = run_case_text(rq, &want, NULL) == DOLINE_OK && run_checkpoint_read(k->dir, &ck) == DOLINE_OK &&
           run_model_blob_case(ck.model, ck.model_size, &path, &text) == DOLINE_OK && !strcmp(text, want);
  if (ok)
    snprintf(what, nwhat, "stage %s, round %lld", ck.stage, ck.round);
  run_checkpoint_free(&ck);
  free(want), free(path), free(text);
  doline_error_clear();
  return ok;
}

int ens_task_resumable(const ens_suite *s, size_t t, char *what, size_t nwhat)
{
  run_request rq;
  ens_task_request(s, &s->tasks[t], &rq);
  return resumable_req(&s->tasks[t], &rq, what, nwhat);
}

void ens_run_task(const ens_suite *s, size_t t, int rank, ens_outcome *o)
{
  run_request rq;
  ens_task_request(s, &s->tasks[t], &rq);
  char what[96] = "";
  int resume = resumable_req(&s->tasks[t], &rq, what, sizeof what);
  if (resume)
    doline_log_info("task %zu (%s): continuing from its checkpoint (%s)", t, s->tasks[t].dir, what);
  /* The task's log lines go to its run.log only; the ensemble reports one line per task. */
  FILE *devnull = fopen("/dev/null", "w");
  if (devnull)
    doline_log_set_stream(devnull);
  run_report rep;
  if (resume) {
    run_request rr = rq;
    rr.resume_dir = s->tasks[t].dir;
    run_execute(&rr, &rep);
  }
  /* a checkpoint that cannot be resumed after all (bad input: unreadable, another build's
   * stage) is no reason to fail the task: it runs from the start */
  if (!resume || rep.status == RUN_BAD_INPUT)
    run_execute(&rq, &rep);
  doline_log_set_stream(NULL);
  if (devnull)
    fclose(devnull);
  outcome_from_report(&rep, rank, t, o);
}

int ens_task_done(const ens_suite *s, size_t t, ens_outcome *o)
{
  const ens_task *k = &s->tasks[t];
  run_request rq;
  ens_task_request(s, k, &rq);
  char *want = NULL;
  double wall = NAN;
  run_results res = {0};
  int done = run_case_text(&rq, &want, NULL) == DOLINE_OK && run_file_done(k->dir, want, &wall, &res);
  doline_error_clear();
  if (done) {
    memset(o, 0, sizeof *o);
    o->task = (int)t;
    o->status = RUN_OK;
    o->ran = 0;
    o->rank = -1;
    o->wall = wall;
    o->have_results = 1;
    o->seed = res.seed;
    run_results_to_row(&res, o->res);
  }
  free(want);
  return done;
}

int ens_stop_requested(const ens_suite *s)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/STOP", s->directory);
  return access(path, F_OK) == 0;
}

void ens_run_serial(const ens_suite *s, const size_t *pending, size_t npending, ens_outcome *out,
                    void (*report)(const ens_outcome *o, void *ctx), void *ctx)
{
  for (size_t i = 0; i < npending && !ens_stop_requested(s); i++) {
    ens_run_task(s, pending[i], 0, &out[pending[i]]);
    if (report)
      report(&out[pending[i]], ctx);
  }
}

/* ---------------------------------------------------------------- summary */

static double task_depth(const ens_suite *s, const ens_outcome *o)
{
  const ens_task *k = &s->tasks[o->task];
  return k->has_depth ? k->depth : o->have_results ? o->res[5] : NAN;
}

static long long task_seed(const ens_suite *s, const ens_outcome *o)
{
  const ens_task *k = &s->tasks[o->task];
  return k->has_seed ? k->seed : o->have_results ? o->seed : -1;
}

static const char *status_word(int st) { return st == RUN_OK ? "ok" : st == ENS_NOT_RUN ? "not run" : "failed"; }

/* CSV field: quoted when it holds a comma, quote or line break. */
static void csv_str(FILE *f, const char *v)
{
  if (!strpbrk(v, ",\"\n\r")) {
    fputs(v, f);
    return;
  }
  fputc('"', f);
  for (; *v; v++) {
    if (*v == '"')
      fputc('"', f);
    fputc(*v == '\n' || *v == '\r' ? ' ' : *v, f);
  }
  fputc('"', f);
}

/* Numbers print with 17 significant digits so that the CSV reads back bitwise. */
static void csv_num(FILE *f, double v)
{
  if (isnan(v))
    fputs(",nan", f);
  else
    fprintf(f, ",%.17g", v);
}

enum { S_UY, S_PEAK, S_UPLIFT, S_UX, NSTAT };
static const int stat_col[NSTAT] = {0, 1, 3, 4}; /* columns of run_results rows */
static const char *const stat_name[NSTAT] = {"uy_axis", "peak_subsidence", "peak_uplift", "peak_ux"};

typedef struct group {
  size_t case_index, depth_index, n, nok;
  double depth;
  double mean[NSTAT], sd[NSTAT];
} group;

/* Mean and sample standard deviation (n - 1; NaN below two values) over the seeds. */
static void group_stats(const ens_suite *s, const ens_outcome *o, group *g, size_t ng)
{
  size_t ns = s->nseeds ? s->nseeds : 1, nd = s->ndepths ? s->ndepths : 1;
  for (size_t gi = 0; gi < ng; gi++) {
    group *G = &g[gi];
    memset(G, 0, sizeof *G);
    G->case_index = gi / nd;
    G->depth_index = gi % nd;
    G->depth = NAN;
    size_t t0 = gi * ns;
    for (int k = 0; k < NSTAT; k++) {
      double sum = 0, sq = 0;
      size_t n = 0;
      for (size_t q = 0; q < ns; q++) {
        const ens_outcome *x = &o[t0 + q];
        if (x->status != RUN_OK || !x->have_results)
          continue;
        sum += x->res[stat_col[k]];
        n++;
      }
      double mean = n ? sum / (double)n : NAN;
      for (size_t q = 0; q < ns; q++) {
        const ens_outcome *x = &o[t0 + q];
        if (x->status == RUN_OK && x->have_results)
          sq += (x->res[stat_col[k]] - mean) * (x->res[stat_col[k]] - mean);
      }
      G->mean[k] = mean;
      G->sd[k] = n >= 2 ? sqrt(sq / (double)(n - 1)) : NAN;
      G->nok = n;
    }
    G->n = ns;
    for (size_t q = 0; q < ns && isnan(G->depth); q++)
      G->depth = task_depth(s, &o[t0 + q]);
  }
}

static int write_csvs(const ens_suite *s, const ens_outcome *o, const group *g, size_t ng)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/summary.csv", s->directory);
  doline_atomic *a = NULL;
  int rc = doline_atomic_begin(path, &a, NULL);
  if (rc)
    return rc;
  FILE *f = doline_atomic_stream(a);
  fprintf(f, "task,case,case_file,depth,seed,status,exit_status,ran,rank,wall_time,uy_axis,peak_subsidence,"
             "x_peak_subsidence,peak_uplift,peak_ux,dir,message\n");
  for (size_t t = 0; t < s->ntasks; t++) {
    const ens_outcome *x = &o[t];
    fprintf(f, "%zu,", t);
    csv_str(f, s->case_stems[s->tasks[t].case_index]);
    fputc(',', f);
    csv_str(f, s->tasks[t].case_path);
    csv_num(f, task_depth(s, x));
    fprintf(f, ",%lld,%s,%d,%d,%d", task_seed(s, x), status_word(x->status), x->status, x->ran, x->rank);
    csv_num(f, x->wall);
    for (int k = 0; k < 5; k++)
      csv_num(f, x->res[k]);
    fputc(',', f);
    csv_str(f, s->tasks[t].dir);
    fputc(',', f);
    csv_str(f, x->message);
    fputc('\n', f);
  }
  rc = ferror(f) ? doline_error(DOLINE_EIO, "%s: write error", path) : DOLINE_OK;
  if (rc)
    doline_atomic_abort(a);
  else
    rc = doline_atomic_commit(a);
  if (rc)
    return rc;

  snprintf(path, sizeof path, "%s/summary-stats.csv", s->directory);
  if ((rc = doline_atomic_begin(path, &a, NULL)))
    return rc;
  f = doline_atomic_stream(a);
  fprintf(f, "case,depth,tasks,ok");
  for (int k = 0; k < NSTAT; k++)
    fprintf(f, ",%s_mean,%s_sd", stat_name[k], stat_name[k]);
  fputc('\n', f);
  for (size_t gi = 0; gi < ng; gi++) {
    csv_str(f, s->case_stems[g[gi].case_index]);
    csv_num(f, g[gi].depth);
    fprintf(f, ",%zu,%zu", g[gi].n, g[gi].nok);
    for (int k = 0; k < NSTAT; k++) {
      csv_num(f, g[gi].mean[k]);
      csv_num(f, g[gi].sd[k]);
    }
    fputc('\n', f);
  }
  rc = ferror(f) ? doline_error(DOLINE_EIO, "%s: write error", path) : DOLINE_OK;
  if (rc)
    doline_atomic_abort(a);
  else
    rc = doline_atomic_commit(a);
  return rc;
}

static int write_h5(const ens_suite *s, const ens_outcome *o, const group *g, size_t ng, int nranks, const char *tmp)
{
  doline_h5 *h = NULL;
  int rc = doline_h5_create(tmp, &h);
  if (rc)
    return rc;
  char when[32], buf[64];
  run_utc_now(when);
  rc = doline_h5_set_attr(h, "/", "suite", s->text);
  if (!rc)
    rc = doline_h5_set_attr(h, "/", "suite_file", s->path);
  if (!rc)
    rc = doline_h5_set_attr(h, "/", "name", s->name);
  if (!rc)
    rc = doline_h5_set_attr(h, "/", "doline_version", doline_version());
  if (!rc)
    rc = doline_h5_set_attr(h, "/", "doline_revision", doline_revision());
  if (!rc)
    rc = doline_h5_set_attr(h, "/", "build_features", doline_build_features());
  if (!rc)
    rc = doline_h5_set_attr(h, "/", "time", when);
  snprintf(buf, sizeof buf, "%d", nranks);
  if (!rc)
    rc = doline_h5_set_attr(h, "/", "ranks", buf);

  static const char *const tnames[] = {"task", "case_index", "depth", "seed", "exit_status", "ran", "rank", "wall_time",
                                       "uy_axis", "peak_subsidence", "x_peak_subsidence", "peak_uplift", "peak_ux"};
  static const char *const tunits[] = {"1", "1", "m", "1", "1", "1", "1", "s", "m", "m", "m", "m", "m"};
  const size_t ntc = sizeof tnames / sizeof tnames[0];
  if (!rc)
    rc = doline_h5_table_create(h, "/tasks", ntc, tnames, tunits);
  if (!rc)
    rc = doline_h5_set_attr(h, "/tasks", "description",
                            "one row per task (case x depth x seed); exit_status 0 ok, 1 run failed, 2 bad input, -1 not run (DIRECTORY/STOP); ran 1: run "
                            "by this invocation, 0: done before; results of the BEM surface profile; strings in /task_*");
  for (size_t t = 0; t < s->ntasks && !rc; t++) {
    const ens_outcome *x = &o[t];
    double row[13] = {(double)t, (double)s->tasks[t].case_index, task_depth(s, x), (double)task_seed(s, x),
                      x->status, x->ran, x->rank, x->wall, x->res[0], x->res[1], x->res[2], x->res[3], x->res[4]};
    rc = doline_h5_table_append(h, "/tasks", row);
  }
  const char **sv = malloc((s->ntasks + ng + 1) * sizeof *sv);
  if (!sv && !rc)
    rc = doline_error(DOLINE_ENOMEM, "out of memory");
  for (int which = 0; which < 5 && !rc; which++) {
    static const char *const names[] = {"/task_case", "/task_case_file", "/task_status", "/task_message", "/task_dir"};
    for (size_t t = 0; t < s->ntasks; t++)
      sv[t] = which == 0 ? s->case_stems[s->tasks[t].case_index]
            : which == 1 ? s->tasks[t].case_path
            : which == 2 ? status_word(o[t].status)
            : which == 3 ? o[t].message
                         : s->tasks[t].dir;
    rc = doline_h5_write_strings(h, names[which], s->ntasks, sv);
  }

  const char *gnames[4 + 2 * NSTAT], *gunits[4 + 2 * NSTAT];
  char nb[2 * NSTAT][40];
  gnames[0] = "case_index"; gunits[0] = "1";
  gnames[1] = "depth"; gunits[1] = "m";
  gnames[2] = "tasks"; gunits[2] = "1";
  gnames[3] = "ok"; gunits[3] = "1";
  for (int k = 0; k < NSTAT; k++) {
    snprintf(nb[2 * k], sizeof nb[0], "%s_mean", stat_name[k]);
    snprintf(nb[2 * k + 1], sizeof nb[0], "%s_sd", stat_name[k]);
    gnames[4 + 2 * k] = nb[2 * k];
    gnames[5 + 2 * k] = nb[2 * k + 1];
    gunits[4 + 2 * k] = gunits[5 + 2 * k] = "m";
  }
  if (!rc)
    rc = doline_h5_table_create(h, "/stats", 4 + 2 * NSTAT, gnames, gunits);
  if (!rc)
    rc = doline_h5_set_attr(h, "/stats", "description",
                            "per case and depth: mean and sample standard deviation (n - 1; NaN below two) over the seeds "
                            "of the tasks that succeeded");
  for (size_t gi = 0; gi < ng && !rc; gi++) {
    double row[4 + 2 * NSTAT] = {(double)g[gi].case_index, g[gi].depth, (double)g[gi].n, (double)g[gi].nok};
    for (int k = 0; k < NSTAT; k++) {
      row[4 + 2 * k] = g[gi].mean[k];
      row[5 + 2 * k] = g[gi].sd[k];
    }
    rc = doline_h5_table_append(h, "/stats", row);
  }
  for (size_t gi = 0; gi < ng && sv; gi++)
    sv[gi] = s->case_stems[g[gi].case_index];
  if (!rc)
    rc = doline_h5_write_strings(h, "/stats_case", ng, sv);
  free(sv);
  int rc2 = doline_h5_close(h);
  return rc ? rc : rc2;
}

int ens_write_summary(const ens_suite *s, const ens_outcome *o, int nranks)
{
  size_t ng = s->ncases * (s->ndepths ? s->ndepths : 1);
  group *g = calloc(ng ? ng : 1, sizeof *g);
  if (!g)
    return doline_error(DOLINE_ENOMEM, "out of memory");
  group_stats(s, o, g, ng);
  int rc = write_csvs(s, o, g, ng);
  /* The HDF5 summary is written to a temporary file and renamed, like the CSVs. */
  char path[4200];
  snprintf(path, sizeof path, "%s/summary.h5", s->directory);
  doline_atomic *a = NULL;
  const char *tmp = NULL;
  if (!rc)
    rc = doline_atomic_begin(path, &a, &tmp);
  if (!rc) {
    rc = write_h5(s, o, g, ng, nranks, tmp);
    if (rc)
      doline_atomic_abort(a);
    else
      rc = doline_atomic_commit(a);
  }
  free(g);
  return rc;
}
