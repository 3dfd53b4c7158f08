/* doline_gsl_begin/end: inside a scope GSL's errors become doline statuses on that thread
 * only; outside it the handler the host installed before doline's first call still runs. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_vector.h>
#include <string.h>
#include <threads.h>

#include "check.h"
#include "doline/error.h"

static int host_calls;
static int host_errno;

static void host_handler(const char *reason, const char *file, int line, int gsl_errno)
{
  (void)reason, (void)file, (void)line;
  host_calls++;
  host_errno = gsl_errno;
}

static int host2_calls;

static void host2_handler(const char *reason, const char *file, int line, int gsl_errno)
{
  (void)reason, (void)file, (void)line, (void)gsl_errno;
  host2_calls++;
}

/* A GSL call that fails: copying between vectors of unequal length (GSL_EBADLEN). */
static int bad_copy(void)
{
  gsl_vector *a = gsl_vector_calloc(2), *b = gsl_vector_calloc(3);
  int st = gsl_vector_memcpy(a, b);
  gsl_vector_free(a);
  gsl_vector_free(b);
  return st;
}

static int outside(void *arg)
{
  (void)arg;
  bad_copy();
  return 0;
}

int main(void)
{
  gsl_set_error_handler(host_handler);

  /* inside: recorded, the host not called, the status and GSL's reason returned */
  doline_gsl_begin();
  CHECK(bad_copy() == GSL_EBADLEN);
  int rc = doline_gsl_end();
  CHECK(rc == DOLINE_EINVAL);
  CHECK(strstr(doline_errmsg(), "lengths") != NULL);
  CHECK(host_calls == 0);

  /* a clean scope returns OK */
  doline_gsl_begin();
  gsl_vector *v = gsl_vector_alloc(3);
  CHECK(v != NULL);
  gsl_vector_free(v);
  CHECK(doline_gsl_end() == DOLINE_OK);

  /* outside a scope: the host's handler, as before doline */
  outside(NULL);
  CHECK(host_calls == 1 && host_errno == GSL_EBADLEN);

  /* nested scopes: an error belongs to the innermost open scope (a function with a scope of
   * its own, called inside its caller's, sees its own failure); the outer one sees its own */
  doline_gsl_begin();
  doline_gsl_begin();
  outside(NULL);
  CHECK(doline_gsl_end() == DOLINE_EINVAL);
  CHECK(doline_gsl_end() == DOLINE_OK);
  doline_gsl_begin();
  doline_gsl_begin();
  CHECK(doline_gsl_end() == DOLINE_OK);
  outside(NULL);
  CHECK(doline_gsl_end() == DOLINE_EINVAL);
  CHECK(host_calls == 1);

  /* the scope is the calling thread's: another thread's error goes to the host */
  doline_gsl_begin();
  thrd_t t;
  CHECK(thrd_create(&t, outside, NULL) == thrd_success);
  thrd_join(t, NULL);
  CHECK(host_calls == 2);
  CHECK(doline_gsl_end() == DOLINE_OK);

  /* the host sets another handler after doline's first scope: the next scope still records,
   * and outside it the host's new handler runs */
  gsl_set_error_handler(host2_handler);
  doline_gsl_begin();
  CHECK(bad_copy() == GSL_EBADLEN);
  CHECK(doline_gsl_end() == DOLINE_EINVAL);
  CHECK(host2_calls == 0);
  outside(NULL);
  CHECK(host2_calls == 1 && host_calls == 2);

  CHECK(doline_gsl_end() == DOLINE_EINVAL); /* end without begin */
  return check_report("test_gsl_guard");
}
