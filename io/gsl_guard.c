/* doline_gsl_begin/end: GSL errors inside doline become status codes (doline/error.h).
 * GSL has one process-wide error handler. Each scope makes sure doline's is the one installed
 * (re-installing it if the host has set another since, which then becomes the one passed on
 * to); it records the error when the calling thread is inside a scope and otherwise passes it
 * to the handler that was there before, so the host's handling is unchanged. */
#include "doline/error.h"

#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <threads.h>

enum { MAX_DEPTH = 16, MSG = 512 };

static once_flag once = ONCE_FLAG_INIT;
static mtx_t lock;                    /* guards previous and the swap of the handler */
static gsl_error_handler_t *previous; /* NULL: GSL's default (print, abort) */

/* per thread: the open scopes, each with its first error (slot depth; deeper nesting shares
 * the last slot) */
static _Thread_local int depth;
static _Thread_local int first_errno[MAX_DEPTH + 1];
static _Thread_local char first_msg[MAX_DEPTH + 1][MSG];

static int slot(void) { return depth > MAX_DEPTH ? MAX_DEPTH : depth; }

static void handler(const char *reason, const char *file, int line, int gsl_errno)
{
  if (depth > 0) {
    const int s = slot();
    if (!first_errno[s]) {
      first_errno[s] = gsl_errno ? gsl_errno : GSL_FAILURE;
      snprintf(first_msg[s], MSG, "%s (GSL %s:%d: %s)", reason ? reason : "", file ? file : "?", line,
               gsl_strerror(gsl_errno));
    }
    return;
  }
  /* outside a scope: the host's handler; the lock waits out a scope's swap on another thread */
  mtx_lock(&lock);
  gsl_error_handler_t *h = previous;
  mtx_unlock(&lock);
  if (h) {
    h(reason, file, line, gsl_errno);
    return;
  }
  /* GSL's own default handler: the message, then abort (gsl/err/error.c) */
  fprintf(stderr, "gsl: %s:%d: ERROR: %s\nDefault GSL error handler invoked.\n", file ? file : "?", line,
          reason ? reason : "");
  fflush(stderr);
  abort();
}

static void init(void) { mtx_init(&lock, mtx_plain); }

void doline_gsl_begin(void)
{
  call_once(&once, init);
  mtx_lock(&lock);
  gsl_error_handler_t *old = gsl_set_error_handler(handler);
  if (old != handler)
    previous = old; /* the first scope, or the host has set a handler since */
  mtx_unlock(&lock);
  depth++;
  first_errno[slot()] = 0;
}

static int status_of(int gsl_errno)
{
  switch (gsl_errno) {
  case GSL_ENOMEM: return DOLINE_ENOMEM;
  case GSL_EDOM:
  case GSL_EINVAL:
  case GSL_EBADLEN:
  case GSL_ENOTSQR:
  case GSL_EFAULT: return DOLINE_EINVAL;
  case GSL_ERANGE:
  case GSL_EOVRFLW:
  case GSL_EUNDRFLW: return DOLINE_ERANGE;
  case GSL_ESING: return DOLINE_ESINGULAR;
  case GSL_EMAXITER:
  case GSL_ENOPROG:
  case GSL_ENOPROGJ:
  case GSL_ETOL:
  case GSL_ETOLF:
  case GSL_ETOLX:
  case GSL_ETOLG: return DOLINE_ENOCONV;
  case GSL_EUNIMPL:
  case GSL_EUNSUP: return DOLINE_EUNSUP;
  default: return DOLINE_ENUMERIC; /* GSL_EBADFUNC, GSL_EZERODIV, GSL_ELOSS, ... */
  }
}

int doline_gsl_end(void)
{
  if (depth <= 0)
    return doline_error(DOLINE_EINVAL, "doline_gsl_end without doline_gsl_begin");
  const int s = slot();
  depth--;
  if (s == MAX_DEPTH && depth >= MAX_DEPTH)
    return DOLINE_OK; /* beyond the last slot: the scope that owns it reports */
  const int e = first_errno[s];
  first_errno[s] = 0;
  if (!e)
    return DOLINE_OK;
  return doline_error(status_of(e), "%s", first_msg[s]);
}
