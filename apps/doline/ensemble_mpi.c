/* The MPI side of doline ensemble: dynamic hand-out of tasks by rank 0 (ensemble.h).
 * Protocol: a worker sends an outcome (task -1 for its first request) with tag TAG_RESULT; rank
 * 0 answers with the next task index, or -1 to stop (no task left, or DIRECTORY/STOP exists),
 * with tag TAG_TASK. Outcomes travel as
 * bytes: every rank runs the same binary on the same kind of machine. Rank 0 waits with
 * MPI_Iprobe and short sleeps rather than a blocking receive, so that it does not spin a core
 * that a worker on the same node needs. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ensemble.h"

#ifdef DOLINE_HAVE_MPI
#include <mpi.h>

enum { TAG_RESULT = 11, TAG_TASK = 12 };

static int mpi_on = 0;

int ens_mpi_start(int *argc, char ***argv, int *rank, int *size)
{
  *rank = 0;
  *size = 1;
  if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMI_SIZE") && !getenv("PMIX_RANK") && !getenv("PMI_RANK"))
    return 0;
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    return 0;
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
  mpi_on = 1;
  return 1;
}

void ens_mpi_stop(void)
{
  if (mpi_on)
    MPI_Finalize();
  mpi_on = 0;
}

int ens_mpi_bcast_flag(int flag)
{
  if (mpi_on)
    MPI_Bcast(&flag, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return flag;
}

void ens_mpi_master(const ens_suite *s, const size_t *pending, size_t npending, int size, ens_outcome *out,
                    void (*report)(const ens_outcome *o, void *ctx), void *ctx)
{
  size_t next = 0;
  int stopped = 0;
  ens_outcome o;
  const struct timespec nap = {0, 2000000}; /* 2 ms */
  while (stopped < size - 1) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_RESULT, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      nanosleep(&nap, NULL);
      continue;
    }
    MPI_Recv(&o, (int)sizeof o, MPI_BYTE, st.MPI_SOURCE, TAG_RESULT, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (o.task >= 0 && (size_t)o.task < s->ntasks) {
      out[o.task] = o;
      if (report)
        report(&out[o.task], ctx);
    }
    int task = -1;
    if (next < npending && !ens_stop_requested(s))
      task = (int)pending[next++];
    else
      stopped++;
    MPI_Send(&task, 1, MPI_INT, st.MPI_SOURCE, TAG_TASK, MPI_COMM_WORLD);
  }
}

void ens_mpi_worker(const ens_suite *s, int rank)
{
  ens_outcome o;
  memset(&o, 0, sizeof o);
  o.task = -1;
  for (;;) {
    MPI_Send(&o, (int)sizeof o, MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD);
    int task = -1;
    MPI_Recv(&task, 1, MPI_INT, 0, TAG_TASK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (task < 0 || (size_t)task >= s->ntasks)
      return;
    ens_run_task(s, (size_t)task, rank, &o);
  }
}

#else /* no MPI in this build: one process runs every task */

int ens_mpi_start(int *argc, char ***argv, int *rank, int *size)
{
  (void)argc;
  (void)argv;
  *rank = 0;
  *size = 1;
  return 0;
}

void ens_mpi_stop(void) {}

int ens_mpi_bcast_flag(int flag) { return flag; }

void ens_mpi_master(const ens_suite *s, const size_t *pending, size_t npending, int size, ens_outcome *out,
                    void (*report)(const ens_outcome *o, void *ctx), void *ctx)
{
  (void)size;
  ens_run_serial(s, pending, npending, out, report, ctx);
}

void ens_mpi_worker(const ens_suite *s, int rank)
{
  (void)s;
  (void)rank;
}

#endif
