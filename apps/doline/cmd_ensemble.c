/* doline ensemble SUITE: the tasks of a suite file (case x depth x seed, ensemble.h), over MPI
 * ranks when started by mpirun, one after another otherwise; a summary of every task and the
 * mean and standard deviation over seeds. A rerun does only the tasks that are missing or
 * failed (issue 9 item 3). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ensemble.h"

const char cmd_ensemble_summary[] = "run a suite of cases x depths x seeds (over MPI ranks with mpirun)";

static void usage(FILE *f)
{
  fprintf(f,
          "usage: doline ensemble [--no-mpi] [--list] SUITE\n"
          "       mpirun -np N doline ensemble SUITE\n"
          "Runs every task (case x depth x seed) of the suite file SUITE:\n"
          "  [suite]\n"
          "  cases = a.ini, b.ini      ; case files, relative to the suite file\n"
          "  depths = 20 m, 30 m       ; optional: override [void] depth\n"
          "  seeds = 1..3              ; optional: override [case] seed (lists and ranges)\n"
          "  directory = out           ; optional: where task directories and the summary go\n"
          "  name = NAME               ; optional\n"
          "  set = patch.depth = 70 m  ; optional: SECTION.KEY = VALUE for every task (commas\n"
          "                            ; between items; not void.depth or case.seed)\n"
          "Each task runs like `doline run [--set ITEM...] --set void.depth=D --set case.seed=S CASE`\n"
          "into DIRECTORY/STEM[-dDm][-sS]. Under mpirun rank 0 hands tasks to the other ranks as they\n"
          "become free (N ranks: N - 1 run tasks); without it (or with --no-mpi) the tasks run one\n"
          "after another. Tasks whose run.h5 says status \"ok\" for the same case text are not run\n"
          "again. Summary: DIRECTORY/summary.h5, summary.csv, summary-stats.csv.\n"
          "To stop a long suite cleanly: touch DIRECTORY/STOP; the running tasks finish, no new\n"
          "one starts, the rest are listed as not run; remove STOP and run again to go on.\n"
          "  --list     print the tasks and whether each is done, run nothing\n"
          "Exit status: 0 every task ok, 1 some task failed or not run, 2 bad suite, usage, or a\n"
          "DIRECTORY/STOP left from an earlier run while tasks are to do.\n");
}

typedef struct progress_ctx {
  const ens_suite *s;
  size_t done, total;
  doline_progress *pg;
} progress_ctx;

static void report(const ens_outcome *o, void *ctx)
{
  progress_ctx *p = ctx;
  const ens_task *t = &p->s->tasks[o->task];
  p->done++;
  if (o->status == RUN_OK)
    doline_log_info("task %zu/%zu %s (rank %d): ok in %.2f s, Uy above the cavity %.4f mm, peak subsidence %.4f mm",
                    p->done, p->total, t->dir, o->rank, o->wall, 1e3 * o->res[0], 1e3 * o->res[1]);
  else
    doline_log_warn("task %zu/%zu %s (rank %d): failed (exit status %d): %s", p->done, p->total, t->dir, o->rank,
                    o->status, o->message);
  doline_progress_update(p->pg, (long long)p->done);
}

int cmd_ensemble(int argc, char **argv)
{
  int no_mpi = 0, list = 0;
  const char *suite_path = NULL;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      usage(stdout);
      return 0;
    }
    if (!strcmp(a, "--no-mpi"))
      no_mpi = 1;
    else if (!strcmp(a, "--list"))
      list = 1;
    else if (a[0] == '-' && a[1]) {
      fprintf(stderr, "doline ensemble: unknown option %s (see --help)\n", a);
      return 2;
    } else if (suite_path) {
      fprintf(stderr, "doline ensemble: one suite file at a time ('%s' and '%s')\n", suite_path, a);
      return 2;
    } else
      suite_path = a;
  }
  if (!suite_path) {
    fprintf(stderr, "doline ensemble: no SUITE file given (see --help)\n");
    return 2;
  }
  int rank = 0, size = 1;
  if (!no_mpi && !list)
    ens_mpi_start(&argc, &argv, &rank, &size);

  ens_suite *s = NULL;
  if (ens_suite_load(suite_path, &s)) {
    if (rank == 0)
      fprintf(stderr, "doline ensemble: %s\n", doline_errmsg());
    ens_mpi_stop();
    return 2;
  }
  if (rank > 0) {
    int go = ens_mpi_bcast_flag(0);
    if (go)
      ens_mpi_worker(s, rank);
    ens_suite_destroy(s);
    ens_mpi_stop();
    return 0;
  }

  /* Rank 0: the output directory, what is done already, then the tasks. */
  int st = 0;
  ens_outcome *out = calloc(s->ntasks ? s->ntasks : 1, sizeof *out);
  size_t *pending = calloc(s->ntasks ? s->ntasks : 1, sizeof *pending), npending = 0;
  if (!out || !pending) {
    fprintf(stderr, "doline ensemble: out of memory\n");
    st = 1;
  } else if (!list && run_mkdirs(s->directory)) {
    fprintf(stderr, "doline ensemble: %s\n", doline_errmsg());
    st = 1;
  }
  for (size_t t = 0; t < s->ntasks && !st; t++) {
    out[t].task = -1;
    if (!ens_task_done(s, t, &out[t]))
      pending[npending++] = t;
  }
  if (!list && !st && npending > 0 && ens_stop_requested(s)) {
    fprintf(stderr, "doline ensemble: %s/STOP exists (a stop asked of an earlier run); remove it to run the %zu "
            "tasks to do\n", s->directory, npending);
    st = 2;
  }
  if (list && !st) {
    for (size_t t = 0; t < s->ntasks; t++) {
      char what[96] = "";
      if (out[t].task == (int)t)
        printf("%zu %s done\n", t, s->tasks[t].dir);
      else if (ens_task_resumable(s, t, what, sizeof what))
        printf("%zu %s to do, from its checkpoint (%s)\n", t, s->tasks[t].dir, what);
      else
        printf("%zu %s to do\n", t, s->tasks[t].dir);
    }
    printf("%zu tasks, %zu to do", s->ntasks, npending);
    for (size_t i = 0; i < s->nsets; i++)
      printf("%s%s.%s = %s", i ? ", " : "; every task with ", s->sets[i].section, s->sets[i].key, s->sets[i].value);
    printf("\n");
    free(out);
    free(pending);
    ens_suite_destroy(s);
    return 0;
  }
  int go = ens_mpi_bcast_flag(!st);
  if (go) {
    char where[64];
    if (size > 1)
      snprintf(where, sizeof where, "on %d worker rank%s", size - 1, size > 2 ? "s" : "");
    else
      snprintf(where, sizeof where, "one after another");
    doline_log_info("ensemble %s: %zu tasks (cases x depths x seeds = %zu x %zu x %zu), %zu done before, %zu to run %s",
                    s->name, s->ntasks, s->ncases, s->ndepths ? s->ndepths : 1, s->nseeds ? s->nseeds : 1,
                    s->ntasks - npending, npending, where);
    progress_ctx pc = {s, 0, npending, NULL};
    if (doline_progress_create("ensemble", (long long)npending, &pc.pg) == DOLINE_OK) {
      doline_progress_set_interval(pc.pg, -1, 60);
      doline_progress_set_unit(pc.pg, "task");
    }
    if (size > 1)
      ens_mpi_master(s, pending, npending, size, out, report, &pc);
    else
      ens_run_serial(s, pending, npending, out, report, &pc);
    doline_progress_finish(pc.pg, (long long)pc.done);
    doline_progress_destroy(pc.pg);
    size_t nok = 0, nran = 0, nnot = 0;
    const int stop = ens_stop_requested(s);
    for (size_t t = 0; t < s->ntasks; t++) {
      if (out[t].task != (int)t) { /* not handed out (STOP), or no outcome came back (a rank died) */
        memset(&out[t], 0, sizeof out[t]);
        out[t].task = (int)t;
        out[t].status = stop ? ENS_NOT_RUN : RUN_FAILED;
        out[t].rank = -1;
        for (int k = 0; k < RUN_NRESULTS; k++)
          out[t].res[k] = NAN;
        snprintf(out[t].message, sizeof out[t].message, "%s",
                 stop ? "DIRECTORY/STOP stopped the hand-out of tasks" : "no outcome received for this task");
      }
      nok += out[t].status == RUN_OK;
      nran += out[t].ran;
      nnot += out[t].status == ENS_NOT_RUN;
    }
    if (ens_write_summary(s, out, size)) {
      fprintf(stderr, "doline ensemble: summary: %s\n", doline_errmsg());
      st = 1;
    } else {
      char notrun[96] = "";
      if (nnot)
        snprintf(notrun, sizeof notrun, ", %zu not run (%s/STOP)", nnot, s->directory);
      printf("ensemble %s: %zu tasks: %zu ok, %zu failed%s; %zu run now, %zu done before\n", s->name, s->ntasks, nok,
             s->ntasks - nok - nnot, notrun, nran, s->ntasks - nran - nnot);
      for (size_t t = 0; t < s->ntasks; t++)
        if (out[t].status != RUN_OK)
          printf("  %s: %s: %s\n", out[t].status == ENS_NOT_RUN ? "not run" : "failed", s->tasks[t].dir,
                 out[t].message);
      printf("summary: %s/summary.h5, summary.csv, summary-stats.csv\n", s->directory);
      st = nok == s->ntasks ? 0 : 1;
    }
  }
  free(out);
  free(pending);
  ens_suite_destroy(s);
  ens_mpi_stop();
  return st;
}
