/* Levelled log lines with a UTC timestamp on stderr (doline/io.h). */
#define _POSIX_C_SOURCE 200809L
#include "doline/io.h"

#include <stdarg.h>
#include <string.h>
#include <strings.h>
#include <time.h>

#include "io_internal.h"

/* The logger's only state: documented in io.h as set-before-threads plain variables. */
static doline_log_level log_level = DOLINE_LOG_INFO;
static FILE *log_stream = NULL;
static FILE *open_line = NULL;
static FILE *log_copy = NULL; /* a second sink, e.g. a run's log file */

static const char *const level_names[] = {"error", "warn", "info", "debug"};

void doline_log_set_level(doline_log_level level)
{
  if (level < DOLINE_LOG_ERROR)
    level = DOLINE_LOG_ERROR;
  if (level > DOLINE_LOG_DEBUG)
    level = DOLINE_LOG_DEBUG;
  log_level = level;
}

doline_log_level doline_log_get_level(void) { return log_level; }

int doline_log_level_parse(const char *word, doline_log_level *level)
{
  if (!word || !level)
    return doline_error(DOLINE_EINVAL, "log level: missing word");
  for (int i = 0; i < 4; i++)
    if (!strcasecmp(word, level_names[i])) {
      *level = (doline_log_level)i;
      return DOLINE_OK;
    }
  if (!strcasecmp(word, "warning")) {
    *level = DOLINE_LOG_WARN;
    return DOLINE_OK;
  }
  return doline_error(DOLINE_EINVAL, "log level '%s' unknown; allowed: error, warn, info, debug",
                      word);
}

void doline_log_set_stream(FILE *stream) { log_stream = stream; }

void doline_log_set_copy(FILE *copy) { log_copy = copy; }

FILE *doline__log_stream(void) { return log_stream ? log_stream : stderr; }

void doline__log_set_open_line(FILE *stream) { open_line = stream; }

FILE *doline__log_open_line(void) { return open_line; }

double doline_clock_seconds(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void doline_log(doline_log_level level, const char *fmt, ...)
{
  if (level > log_level || !fmt)
    return;
  if (level < DOLINE_LOG_ERROR)
    level = DOLINE_LOG_ERROR;
  char line[2048];
  time_t t = time(NULL);
  struct tm tm;
  gmtime_r(&t, &tm);
  size_t n = strftime(line, sizeof line, "%Y-%m-%dT%H:%M:%SZ", &tm);
  FILE *out = doline__log_stream();
  /* Clear a progress line that is showing on the same stream; it is redrawn later. */
  const char *clear = (open_line == out) ? "\r\033[K" : "";
  int m = snprintf(line + n, sizeof line - n, " doline %s: ", level_names[level]);
  if (m > 0 && (size_t)m < sizeof line - n)
    n += (size_t)m;
  va_list ap;
  va_start(ap, fmt);
  m = vsnprintf(line + n, sizeof line - n, fmt, ap);
  va_end(ap);
  if (m > 0)
    n = (size_t)m < sizeof line - n ? n + (size_t)m : sizeof line - 1;
  if (n + 1 < sizeof line) {
    if (n == 0 || line[n - 1] != '\n') {
      line[n++] = '\n';
      line[n] = '\0';
    }
  } else {
    line[sizeof line - 2] = '\n';
  }
  fputs(clear, out);
  if (open_line == out)
    open_line = NULL;
  fputs(line, out);
  fflush(out);
  if (log_copy && log_copy != out) {
    fputs(line, log_copy);
    fflush(log_copy);
  }
}
