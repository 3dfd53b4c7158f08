/* Helpers of the tests of `doline run` and `doline ensemble` (tests only). */
#ifndef DOLINE_TEST_RUN_TEST_H
#define DOLINE_TEST_RUN_TEST_H

#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include <stdarg.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "doline/io.h"

static char out_buf[65536];

/* Runs `cmd` through the shell (stderr merged into stdout), keeps up to cap - 1 bytes of its
 * output in out, returns the exit status (-1 if it did not exit normally). */
static inline int run_prog(const char *cmd, char *out, size_t cap)
{
  size_t len = strlen(cmd) + 8;
  char *full = malloc(len);
  if (!full)
    return -1;
  snprintf(full, len, "%s 2>&1", cmd);
  FILE *p = popen(full, "r");
  free(full);
  if (!p)
    return -1;
  size_t n = fread(out, 1, cap - 1, p);
  out[n] = '\0';
  char sink[4096];
  while (fread(sink, 1, sizeof sink, p) > 0)
    ;
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* Runs a shell command (stderr merged), prints its output, returns the exit status. */
static inline int sh(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static inline int sh(const char *fmt, ...)
{
  char cmd[8192];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(cmd, sizeof cmd, fmt, ap);
  va_end(ap);
  int st = run_prog(cmd, out_buf, sizeof out_buf);
  printf("$ %s\n%s[exit %d]\n", cmd, out_buf, st);
  return st;
}

static inline int path_exists(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static inline int path_exists(const char *fmt, ...)
{
  char p[4096];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(p, sizeof p, fmt, ap);
  va_end(ap);
  struct stat st;
  return stat(p, &st) == 0;
}

/* A whole file, NUL-terminated (malloc'ed; NULL when it cannot be read); *size (may be NULL)
 * gets its length, for binary files. */
static inline char *slurp_n(const char *path, size_t *size)
{
  if (size)
    *size = 0;
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
    free(s);
    s = NULL;
  }
  if (s) {
    s[n] = '\0';
    if (size)
      *size = (size_t)n;
  }
  fclose(f);
  return s;
}

static inline char *slurp(const char *path) { return slurp_n(path, NULL); }

/* One column of a table of an HDF5 file (NULL on error, message printed). */
static inline double *h5_column(const char *file, const char *table, const char *col, size_t *n)
{
  doline_h5 *h = NULL;
  double *d = NULL;
  *n = 0;
  if (doline_h5_open(file, 0, &h) || doline_h5_table_column(h, table, col, &d, n))
    fprintf(stderr, "h5_column %s %s/%s: %s\n", file, table, col, doline_errmsg());
  doline_h5_close(h);
  return d;
}

/* A string attribute of the root of an HDF5 file (malloc'ed; NULL on error). */
static inline char *h5_attr(const char *file, const char *name)
{
  doline_h5 *h = NULL;
  char *v = NULL;
  if (doline_h5_open(file, 0, &h) || doline_h5_get_attr(h, "/", name, &v))
    fprintf(stderr, "h5_attr %s %s: %s\n", file, name, doline_errmsg());
  doline_h5_close(h);
  return v;
}

/* Bitwise equality of two doubles (NaN equals NaN of the same bits). */
static inline int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* Lines in s (its newlines). */
static inline int text_lines(const char *s)
{
  int n = 0;
  for (; *s; s++)
    n += *s == '\n';
  return n;
}

/* Writes `base` with its first `from` replaced by `to` (both may be NULL: base as it is) as
 * WORK/NAME.ini. Returns 0, or -1 (with a message) when `from` is not in base or the file
 * cannot be written. */
static inline int write_case_variant(const char *work, const char *base, const char *name, const char *from,
                                     const char *to)
{
  char path[4096];
  snprintf(path, sizeof path, "%s/%s.ini", work, name);
  const char *at = from ? strstr(base, from) : NULL;
  if (from && !at) {
    fprintf(stderr, "write_case %s: '%s' not in the base case\n", name, from);
    return -1;
  }
  FILE *f = fopen(path, "w");
  if (!f)
    return -1;
  if (at)
    fprintf(f, "%.*s%s%s", (int)(at - base), base, to, at + strlen(from));
  else
    fputs(base, f);
  return fclose(f) == 0 ? 0 : -1;
}

#endif
