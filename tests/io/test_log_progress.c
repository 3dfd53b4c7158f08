/* Log levels and format, and the progress reporter's line, throttling and modes, driven by
 * a fake clock so the test is deterministic; and the real clock, doline_clock_seconds. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "check.h"
#include "doline/io.h"

static double fake_t = 0.0;
static double fake_now(void *ctx)
{
  (void)ctx;
  return fake_t;
}

static char *contents(FILE *f)
{
  fflush(f);
  long n = ftell(f);
  rewind(f);
  char *buf = calloc((size_t)n + 1, 1);
  if (fread(buf, 1, (size_t)n, f) != (size_t)n)
    buf[0] = '\0';
  fseek(f, 0, SEEK_END);
  return buf;
}

static int count(const char *s, const char *sub)
{
  int n = 0;
  for (const char *p = s; (p = strstr(p, sub)); p += strlen(sub))
    n++;
  return n;
}

int main(void)
{
  FILE *log = tmpfile();
  CHECK(log != NULL);
  doline_log_set_stream(log);

  /* Levels: the default is info; debug is dropped until enabled. */
  CHECK(doline_log_get_level() == DOLINE_LOG_INFO);
  doline_log_info("settled in %d steps", 1200);
  doline_log_debug("not shown");
  doline_log_level lv;
  CHECK(doline_log_level_parse("DEBUG", &lv) == DOLINE_OK && lv == DOLINE_LOG_DEBUG);
  CHECK(doline_log_level_parse("warning", &lv) == DOLINE_OK && lv == DOLINE_LOG_WARN);
  CHECK(doline_log_level_parse("loud", &lv) == DOLINE_EINVAL);
  doline_log_set_level(DOLINE_LOG_DEBUG);
  doline_log_debug("shown now\n");
  doline_log_set_level(DOLINE_LOG_ERROR);
  doline_log_warn("dropped");
  doline_log_error("bad thing");
  doline_log_set_level(DOLINE_LOG_INFO);
  char *s = contents(log);
  CHECK(count(s, "\n") == 3);
  CHECK(strstr(s, " doline info: settled in 1200 steps\n") != NULL);
  CHECK(strstr(s, " doline debug: shown now\n") != NULL); /* no doubled newline */
  CHECK(strstr(s, " doline error: bad thing\n") != NULL);
  CHECK(strstr(s, "not shown") == NULL && strstr(s, "dropped") == NULL);
  /* Timestamp "YYYY-MM-DDTHH:MM:SSZ" opens each line. */
  CHECK(strlen(s) > 20 && s[4] == '-' && s[10] == 'T' && s[19] == 'Z');
  free(s);

  /* The line: label, step/total, percentage, rate, ETA and fields. */
  doline_progress *p = NULL;
  CHECK(doline_progress_create("settle", 1000, &p) == DOLINE_OK);
  doline_progress_set_clock(p, fake_now, NULL);
  doline_progress_field(p, "round", "%d", 3);
  doline_progress_field(p, "SR", "%.1e", 2.5e-5);
  doline_progress_field(p, "round", "%d", 4); /* replaces, does not add */
  char line[256];
  /* 250 of 1000 steps in 10 s: 25 step/s, 750 steps left -> 30 s. */
  doline_progress_format(p, 250, 10.0, line, sizeof line);
  CHECK(strstr(line, "settle  250/1000   25.0%  25 step/s  ETA 0:00:30  round=4  SR=2.5e-05") == line);
  doline_progress_format(p, 1000, 3725.0, line, sizeof line);
  CHECK(strstr(line, "took 1:02:05") != NULL);
  /* another unit: 2 of 14 rounds in 100 s, 0.02 round/s, 12 left -> 600 s; "" is "step" again */
  doline_progress_set_total(p, 14);
  doline_progress_set_unit(p, "round");
  doline_progress_format(p, 2, 100.0, line, sizeof line);
  CHECK(strstr(line, "settle  2/14   14.3%  0.02 round/s  ETA 0:10:00") == line);
  doline_progress_set_unit(p, "");
  doline_progress_format(p, 2, 100.0, line, sizeof line);
  CHECK(strstr(line, "0.02 step/s") != NULL);
  /* an origin at step 6 (a run resumed at round 6, or the rounds after a long generation):
   * 2 more rounds in 100 s since it, 6 left -> 0.02 step/s, ETA 300 s */
  doline_progress_set_origin(p, 6);
  doline_progress_format(p, 8, 100.0, line, sizeof line);
  CHECK(strstr(line, "settle  8/14   57.1%  0.02 step/s  ETA 0:05:00") == line);
  doline_progress_format(p, 6, 100.0, line, sizeof line); /* none since: no rate, no ETA guess */
  CHECK(strstr(line, "step/s") == NULL && strstr(line, "ETA") != NULL);
  doline_progress_set_origin(p, 0);
  doline_progress_set_total(p, 1000);

  /* Terminal mode: at most one redraw per 0.2 s. */
  FILE *out = tmpfile();
  doline_progress_set_stream(p, out);
  doline_progress_set_mode(p, DOLINE_PROGRESS_TTY);
  int written = 0;
  for (int i = 0; i <= 1000; i++) { /* 1000 steps over 10 s of fake time */
    fake_t = i * 0.01;
    written += doline_progress_update(p, i);
  }
  /* 10 s / 0.2 s = 50 redraws (+-1 for where the first one falls). */
  CHECK(written >= 49 && written <= 51);
  doline_progress_finish(p, 1000);
  s = contents(out);
  CHECK(count(s, "\r\033[K") == written + 1);
  CHECK(count(s, "\n") == 1); /* one line, ended once by finish */
  CHECK(strstr(s, "1000/1000") != NULL);
  free(s);
  fclose(out);

  /* A log message while the line shows clears it first. */
  out = tmpfile();
  doline_log_set_stream(out);
  doline_progress_set_stream(p, NULL);
  fake_t += 1.0;
  CHECK(doline_progress_update(p, 10) == 1);
  doline_log_warn("band strain high");
  s = contents(out);
  CHECK(count(s, "\r\033[K") == 2); /* the redraw and the clearing */
  free(s);
  fclose(out);

  /* Plain mode: one log line per 10 s, through the logger. */
  out = tmpfile();
  doline_log_set_stream(out);
  doline_progress_set_mode(p, DOLINE_PROGRESS_PLAIN);
  doline_progress_set_clock(p, fake_now, NULL);
  written = 0;
  double t0 = fake_t;
  for (int i = 0; i <= 600; i++) { /* 60 s */
    fake_t = t0 + i * 0.1;
    written += doline_progress_update(p, i);
  }
  CHECK(written == 6);
  s = contents(out);
  CHECK(count(s, "\n") == 6 && count(s, "\r") == 0);
  CHECK(count(s, " doline info: settle  ") == 6);
  free(s);

  /* Quiet writes nothing; unknown total shows elapsed time. */
  doline_progress_set_mode(p, DOLINE_PROGRESS_QUIET);
  fake_t += 100;
  CHECK(doline_progress_update(p, 5) == 0);
  doline_progress_set_total(p, 0);
  doline_progress_format(p, 42, 61.0, line, sizeof line);
  CHECK(strstr(line, "settle  42  ") == line && strstr(line, "elapsed 0:01:01") != NULL);
  doline_progress_destroy(p);
  doline_progress_destroy(NULL);
  fclose(out);

  /* The shared clock: it never goes back, and a 20 ms sleep advances it by at least that
   * (monotonic time counts the sleep; a loaded machine may only add to it). */
  double c0 = doline_clock_seconds();
  const struct timespec nap = {0, 20000000};
  CHECK(nanosleep(&nap, NULL) == 0);
  double c1 = doline_clock_seconds(), c2 = doline_clock_seconds();
  CHECK(c1 - c0 >= 0.020 && c2 >= c1 && c1 - c0 < 60.0);

  doline_log_set_stream(NULL);
  fclose(log);
  return check_report("test_log_progress");
}
