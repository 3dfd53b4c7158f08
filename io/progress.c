/* Progress reporter: a rewritten terminal line or throttled plain log lines (doline/io.h). */
#define _POSIX_C_SOURCE 200809L
#include "doline/io.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io_internal.h"

#define NFIELD 8

struct doline_progress {
  char label[32];
  char unit[16];          /* what is counted: "step" unless set */
  long long total;
  doline_progress_mode mode;
  FILE *stream;           /* NULL: the log stream */
  double tty_interval;    /* s between terminal redraws */
  double plain_interval;  /* s between plain lines */
  double (*now)(void *);
  void *now_ctx;
  double t0;              /* creation time (or the origin's), s */
  long long step0;        /* the step at t0: the rate counts from it */
  double last;            /* time of the last line written, s (-1: none yet) */
  int line_open;          /* a terminal line without newline is showing */
  long long step;         /* the last step reported (update or finish) */
  int nfield;
  char fname[NFIELD][24];
  char fvalue[NFIELD][48];
};

static double real_now(void *ctx)
{
  (void)ctx;
  return doline_clock_seconds();
}

static FILE *stream_of(const doline_progress *p) { return p->stream ? p->stream : doline__log_stream(); }

static int is_tty(const doline_progress *p)
{
  switch (p->mode) {
  case DOLINE_PROGRESS_TTY: return 1;
  case DOLINE_PROGRESS_PLAIN:
  case DOLINE_PROGRESS_QUIET: return 0;
  default: return isatty(fileno(stream_of(p)));
  }
}

int doline_progress_create(const char *label, long long total, doline_progress **out)
{
  if (!out)
    return doline_error(DOLINE_EINVAL, "progress: NULL output handle");
  *out = NULL;
  doline_progress *p = calloc(1, sizeof *p);
  if (!p)
    return doline_error(DOLINE_ENOMEM, "progress: out of memory");
  snprintf(p->label, sizeof p->label, "%s", label ? label : "");
  snprintf(p->unit, sizeof p->unit, "step");
  p->total = total > 0 ? total : 0;
  p->mode = DOLINE_PROGRESS_AUTO;
  p->tty_interval = 0.2;  /* at most 5 redraws per second */
  p->plain_interval = 10.0;
  p->now = real_now;
  p->t0 = p->now(NULL);
  p->last = -1.0;
  *out = p;
  return DOLINE_OK;
}

/* Ends a terminal line still showing; one a log message already cleared needs nothing. */
static void end_line(doline_progress *p)
{
  if (p->line_open) {
    FILE *f = stream_of(p);
    if (doline__log_open_line() == f) {
      fputc('\n', f);
      fflush(f);
      doline__log_set_open_line(NULL);
    }
    p->line_open = 0;
  }
}

void doline_progress_destroy(doline_progress *p)
{
  if (!p)
    return;
  end_line(p);
  free(p);
}

void doline_progress_set_mode(doline_progress *p, doline_progress_mode mode)
{
  if (p)
    p->mode = mode;
}

void doline_progress_set_stream(doline_progress *p, FILE *stream)
{
  if (p)
    p->stream = stream;
}

void doline_progress_set_interval(doline_progress *p, double tty_seconds, double plain_seconds)
{
  if (!p)
    return;
  if (tty_seconds >= 0)
    p->tty_interval = tty_seconds;
  if (plain_seconds >= 0)
    p->plain_interval = plain_seconds;
}

void doline_progress_set_clock(doline_progress *p, double (*now)(void *ctx), void *ctx)
{
  if (!p)
    return;
  p->now = now ? now : real_now;
  p->now_ctx = now ? ctx : NULL;
  p->t0 = p->now(p->now_ctx);
  p->last = -1.0;
}

void doline_progress_set_origin(doline_progress *p, long long step0)
{
  if (!p)
    return;
  p->t0 = p->now(p->now_ctx);
  p->step0 = step0 > 0 ? step0 : 0;
}

void doline_progress_set_total(doline_progress *p, long long total)
{
  if (p)
    p->total = total > 0 ? total : 0;
}

void doline_progress_set_unit(doline_progress *p, const char *unit)
{
  if (p)
    snprintf(p->unit, sizeof p->unit, "%s", unit && *unit ? unit : "step");
}

void doline_progress_field(doline_progress *p, const char *name, const char *fmt, ...)
{
  if (!p || !name || !fmt)
    return;
  int i = 0;
  while (i < p->nfield && strcmp(p->fname[i], name))
    i++;
  if (i == p->nfield) {
    if (p->nfield == NFIELD)
      return;
    snprintf(p->fname[i], sizeof p->fname[i], "%s", name);
    p->nfield++;
  }
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(p->fvalue[i], sizeof p->fvalue[i], fmt, ap);
  va_end(ap);
}

/* h:mm:ss, or "--:--" when not finite or absurd. */
static void fmt_duration(char *buf, size_t n, double s)
{
  if (!(s >= 0) || s > 99.0 * 86400.0) {
    snprintf(buf, n, "--:--");
    return;
  }
  long t = (long)(s + 0.5);
  snprintf(buf, n, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
}

int doline_progress_format(const doline_progress *p, long long step, double elapsed,
                           char *buf, size_t size)
{
  if (!p || !buf || size == 0)
    return 0;
  size_t n = 0;
  int m;
#define APPEND(...)                                                  \
  do {                                                               \
    m = snprintf(buf + n, size - n, __VA_ARGS__);                    \
    if (m < 0)                                                       \
      return (int)n;                                                 \
    n = (size_t)m < size - n ? n + (size_t)m : size - 1;             \
  } while (0)
  APPEND("%s", p->label);
  if (p->total > 0)
    APPEND("  %lld/%lld  %5.1f%%", step, p->total, 100.0 * (double)step / (double)p->total);
  else
    APPEND("  %lld", step);
  double rate = elapsed > 0 && step > p->step0 ? (double)(step - p->step0) / elapsed : 0.0;
  if (rate > 0)
    APPEND("  %.3g %s/s", rate, p->unit);
  char d[32];
  if (p->total > 0 && step >= p->total) {
    fmt_duration(d, sizeof d, elapsed);
    APPEND("  took %s", d);
  } else if (p->total > 0) {
    fmt_duration(d, sizeof d, rate > 0 ? (double)(p->total - step) / rate : -1.0);
    APPEND("  ETA %s", d);
  } else {
    fmt_duration(d, sizeof d, elapsed);
    APPEND("  elapsed %s", d);
  }
  for (int i = 0; i < p->nfield; i++)
    APPEND("  %s=%s", p->fname[i], p->fvalue[i]);
#undef APPEND
  return (int)n;
}

static void emit(doline_progress *p, long long step, double t, int final)
{
  char line[512];
  double elapsed = t - p->t0;
  doline_progress_format(p, step, elapsed, line, sizeof line);
  FILE *f = stream_of(p);
  if (is_tty(p)) {
    /* \r + erase-to-end so a shorter line leaves no tail of the previous one. */
    fprintf(f, "\r\033[K%s", line);
    if (final) {
      fputc('\n', f);
      p->line_open = 0;
      doline__log_set_open_line(NULL);
    } else {
      p->line_open = 1;
      doline__log_set_open_line(f);
    }
    fflush(f);
  } else {
    end_line(p); /* switched from terminal to plain mode: finish the open line first */
    if (p->stream) {
      fprintf(f, "%s\n", line);
      fflush(f);
    } else {
      doline_log(DOLINE_LOG_INFO, "%s", line);
    }
  }
  p->last = t;
}

int doline_progress_update(doline_progress *p, long long step)
{
  if (!p || p->mode == DOLINE_PROGRESS_QUIET)
    return 0;
  p->step = step;
  double t = p->now(p->now_ctx);
  double interval = is_tty(p) ? p->tty_interval : p->plain_interval;
  /* The first plain line waits one interval too: short loops stay silent. */
  double since = p->last < 0 ? (is_tty(p) ? interval : t - p->t0) : t - p->last;
  if (since < interval)
    return 0;
  emit(p, step, t, 0);
  return 1;
}

void doline_progress_finish(doline_progress *p, long long step)
{
  if (!p || p->mode == DOLINE_PROGRESS_QUIET)
    return;
  if (step < 0)
    step = p->step;
  emit(p, step, p->now(p->now_ctx), 1);
}
