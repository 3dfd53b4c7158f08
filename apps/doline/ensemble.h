/* doline ensemble (issue 9 item 3): a suite file expands into tasks (case x depth x seed),
 * each run in-process through run_execute() into its own task directory; rank 0 of an MPI
 * job hands tasks out one at a time to whichever rank is free and writes the summary.
 *
 * Suite file (INI, one section):
 *   [suite]
 *   name = depth-sweep           ; optional, default: the suite file's name without .ini
 *   cases = a.ini, b.ini         ; required: case files, relative to the suite file
 *   depths = 20 m, 30 m, 40 m    ; optional: override [void] depth (units as in case files)
 *   seeds = 1, 2, 3              ; optional: override [case] seed; "1..5" is a range
 *   directory = out              ; optional (default "out"), relative to the suite file
 *   set = patch.depth = 70 m     ; optional: SECTION.KEY = VALUE overrides for every task,
 *                                ; separated by commas (not void.depth or case.seed)
 * Task directories: DIRECTORY/STEM[-dDEPTHm][-sSEED] (STEM: the case file name without .ini;
 * the parts only for overridden values). */
#ifndef DOLINE_APP_ENSEMBLE_H
#define DOLINE_APP_ENSEMBLE_H

#include <stddef.h>

#include "run.h"

typedef struct ens_task {
  size_t case_index, depth_index, seed_index;
  const char *case_path;   /* resolved path of the case file */
  int has_depth, has_seed;
  char depth_raw[64];      /* the suite's token, as written ("30 m") */
  double depth;            /* m (has_depth) */
  long long seed;          /* (has_seed) */
  char seed_raw[24];       /* its text */
  char dir[4096];          /* task directory */
} ens_task;

typedef struct ens_suite {
  char *path, *text, *name, *directory;
  size_t ncases, ndepths, nseeds;
  char **cases;            /* resolved case paths */
  char **case_stems;
  char **depth_raw;        /* tokens */
  double *depths;          /* m */
  long long *seeds;
  size_t nsets;            /* `set` overrides, applied before depth and seed */
  run_override *sets;      /* pointing into set_text */
  char **set_text;
  int set_line;
  size_t ntasks;
  ens_task *tasks;
} ens_suite;

/* Reads and checks a suite file and expands its tasks. Errors (DOLINE_EIO / DOLINE_EPARSE)
 * are one line, FILE:LINE: [suite] key: what is wrong; allowed: ... */
int ens_suite_load(const char *path, ens_suite **out);
void ens_suite_destroy(ens_suite *s);

/* The request that runs task t of s (the same path as `doline run` with --set: the suite's
 * `set` items, then the depth and the seed). */
void ens_task_request(const ens_suite *s, const ens_task *t, run_request *rq);

/* ens_outcome.status of a task not handed out because DIRECTORY/STOP appeared. */
#define ENS_NOT_RUN (-1)

/* Outcome of one task, as gathered by rank 0 (fixed size: sent as bytes between ranks of
 * the same build). */
typedef struct ens_outcome {
  int task;              /* index, -1: none */
  int status;            /* RUN_OK, RUN_FAILED, RUN_BAD_INPUT, ENS_NOT_RUN */
  int ran;               /* 1: run now, 0: found done from an earlier invocation */
  int have_results;
  double wall;           /* s */
  double res[RUN_NRESULTS];
  long long seed;
  int rank;              /* which rank ran it */
  char message[1024];
} ens_outcome;

/* Runs task t in this process (quietly: its log lines go to its run.log). */
void ens_run_task(const ens_suite *s, size_t t, int rank, ens_outcome *o);

/* 1 when task t is done: its directory holds a run file with status "ok" whose case text is
 * the task's case text (a changed case or suite reruns it); fills o from the run file. */
int ens_task_done(const ens_suite *s, size_t t, ens_outcome *o);
/* 1 when task t is not done but its directory holds a checkpoint of its own case, from which
 * ens_run_task continues it; what gets "stage S, round N". */
int ens_task_resumable(const ens_suite *s, size_t t, char *what, size_t nwhat);

/* 1 when DIRECTORY/STOP exists: the ensemble hands out no more tasks (running ones finish;
 * the rest are reported as not run), so a long suite can be stopped cleanly and resumed. */
int ens_stop_requested(const ens_suite *s);

/* Runs the npending tasks of `pending` one after another in this process, out[task] and
 * report(out + task) for each, until DIRECTORY/STOP appears. */
void ens_run_serial(const ens_suite *s, const size_t *pending, size_t npending, ens_outcome *out,
                    void (*report)(const ens_outcome *o, void *ctx), void *ctx);

/* Writes DIRECTORY/summary.h5, summary.csv (one row per task) and summary-stats.csv (mean
 * and standard deviation over seeds per case and depth), each atomically. */
int ens_write_summary(const ens_suite *s, const ens_outcome *o, int nranks);

/* ---- the scheduler (ensemble_mpi.c) ---------------------------------------------------- */

/* 1 when this process was started by an MPI launcher (mpirun / srun set the environment)
 * and the build has MPI; then MPI is initialised and *rank, *size are set. Otherwise 0 with
 * rank 0 of size 1, and nothing of MPI is touched (a plain `doline ensemble` never needs an
 * MPI runtime). */
int ens_mpi_start(int *argc, char ***argv, int *rank, int *size);
void ens_mpi_stop(void);
/* Rank 0's flag to every rank (1: go on); returns the flag. Without MPI returns it. */
int ens_mpi_bcast_flag(int flag);

/* Rank 0 of size > 1: hands out the npending tasks of `pending` one at a time to whichever
 * worker asks, stores each outcome in out[task] and calls report(out + task) as it arrives;
 * returns when every worker has been told to stop. */
void ens_mpi_master(const ens_suite *s, const size_t *pending, size_t npending, int size, ens_outcome *out,
                    void (*report)(const ens_outcome *o, void *ctx), void *ctx);
/* Ranks > 0: ask for tasks and run them until told to stop. */
void ens_mpi_worker(const ens_suite *s, int rank);

#endif
