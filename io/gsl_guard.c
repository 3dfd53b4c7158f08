/* doline_gsl_begin/end: GSL errors inside doline become status codes (doline/error.h).
 * GSL has one process-wide error handler; doline installs its own once, which records the
 * error when the calling thread is inside a doline scope and otherwise passes it on to the
 * handler that was there before, so the host's handling is unchanged. */
#include "doline/error.h"

#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <threads.h>

static once_flag installed = ONCE_FLAG_INIT;
static gsl_error_handler_t *previous; /* NULL: GSL's default (print, abort) */

static _Thread_local int depth;
static _Thread_local int first_errno;
static _Thread_local char first_msg[512];

static void handler(const char *reason, const char *file, int line, int gsl_errno)
{
  if (depth > 0) {
    if (!first_errno) {
      first_errno = gsl_errno ? gsl_errno : GSL_FAILURE;
      snprintf(first_msg, sizeof first_msg, "%s (GSL %s:%d: %s)", reason ? reason : "",
               file ? file : "?", line, gsl_strerror(gsl_errno));
    }
    return;
  }
  if (previous) {
    previous(reason, file, line, gsl_errno);
    return;
  }
  /* GSL's own default handler: the message, then abort (gsl/err/error.c) */
  fprintf(stderr, "gsl: %s:%d: ERROR: %s\nDefault GSL error handler invoked.\n",
          file ? file : "?", line, reason ? reason : "");
  fflush(stderr);
  abort();
}

static void install(void) { previous = gsl_set_error_handler(handler); }

void doline_gsl_begin(void)
{
  call_once(&installed, install);
  if (depth++ == 0)
    first_errno = 0;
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
  if (--depth > 0 || !first_errno)
    return DOLINE_OK;
  const int e = first_errno;
  first_errno = 0;
  return doline_error(status_of(e), "%s", first_msg);
}
