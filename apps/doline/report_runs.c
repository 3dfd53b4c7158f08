/* The run list of `doline report` and its record, runs.csv (see report.h). The record lets a
 * suite that takes longer than one machine's life be finished in parts: the rows of the runs
 * finished so far are kept, and the report of all parts is made from the rows. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stddef.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "doline/error.h"
#include "doline/io.h"
#include "report.h"

/* The columns of runs.csv, in order: name (the header), kind, the rrun field, what a row may hold
 * (the reader's error message). Kinds: 't' non-empty text, 's' text, 'h' the 16-hex-digit case hash,
 * 'd' number (%.17g, nan allowed), 'i' integer, 'b' 0 or 1 (an int field). */
typedef struct {
  const char *name;
  char kind;
  size_t off, size;
  const char *allowed;
} runs_column;

#define COL(name, kind, field, allowed) {name, kind, offsetof(rrun, field), sizeof(((rrun *)0)->field), allowed}
static const runs_column cols[] = {
  COL("path", 't', path, "a non-empty text"),
  COL("setup", 't', name, "a non-empty text"),
  COL("depth_m", 'd', depth, "a finite number (m)"),
  COL("seed", 'i', seed, "an integer"),
  COL("collapse", 'b', collapse, "0 or 1"),
  COL("onset_volume_m3", 'd', onset_volume, "a number or nan"),
  COL("td_crit", 'd', td, "a number or nan"),
  COL("td_kind", 'd', td_kind, "a number or nan"),
  COL("removed_m3", 'd', removed, "a number or nan"),
  COL("dedi_100", 'd', dedi[0], "a number or nan"),
  COL("dedi_160", 'd', dedi[1], "a number or nan"),
  COL("dedi_220", 'd', dedi[2], "a number or nan"),
  COL("vsub_m2", 'd', vsub, "a number or nan"),
  COL("band_breaks", 'i', band_breaks, "an integer (-1: not hybrid)"),
  COL("band_strain", 'd', band_strain, "a number or nan"),
  COL("wall_s", 'd', wall, "a number or nan"),
  COL("doline_version", 's', version, "a text"),
  COL("revision", 's', revision, "a text"),
  COL("case_hash", 'h', case_hash, "16 lower-case hex digits"),
};
#undef COL
#define NCOL ((int)(sizeof cols / sizeof cols[0]))

/* The header line: the column names joined by commas (the reader wants exactly this). */
static const char *runs_header(void)
{
  static char h[512];
  if (!h[0])
    for (int k = 0; k < NCOL; k++)
      snprintf(h + strlen(h), sizeof h - strlen(h), "%s%s", k ? "," : "", cols[k].name);
  return h;
}

void report_case_hash(const char *text, char out[17])
{
  /* FNV-1a, 64 bit (Fowler, Noll, Vo; offset basis and prime from the published parameters) */
  uint64_t h = 14695981039346656037ull;
  for (const unsigned char *p = (const unsigned char *)text; p && *p; p++)
    h = (h ^ *p) * 1099511628211ull;
  snprintf(out, 17, "%016llx", (unsigned long long)h);
}

static int same_task(const rrun *a, const rrun *b)
{
  return !strcmp(a->name, b->name) && fabs(a->depth - b->depth) < 0.5 && a->seed == b->seed;
}

int report_add_run(runs *rs, const rrun *r)
{
  for (size_t i = 0; i < rs->n; i++)
    if (same_task(&rs->r[i], r)) {
      rs->duplicates++;
      if (strcmp(rs->r[i].case_hash, r->case_hash))
        doline_log_warn("report: %s (%s, %g m, seed %lld) was also met in %s with another case text (hash %s, "
                        "not %s); the first is kept",
                        r->path, r->name, r->depth, r->seed, rs->r[i].path, rs->r[i].case_hash, r->case_hash);
      return DOLINE_OK;
    }
  if (rs->n == rs->cap) {
    size_t cap = rs->cap ? 2 * rs->cap : 32;
    rrun *p = realloc(rs->r, cap * sizeof *p);
    if (!p)
      return doline_error(DOLINE_ENOMEM, "report: out of memory");
    rs->r = p, rs->cap = cap;
  }
  rs->r[rs->n++] = *r;
  return DOLINE_OK;
}

static int csv_safe(const char *s)
{
  return !strpbrk(s, ",\"\n\r");
}

int report_write_runs(const char *path, const runs *rs)
{
  for (size_t i = 0; i < rs->n; i++) {
    const rrun *r = &rs->r[i];
    if (!csv_safe(r->path) || !csv_safe(r->name) || !csv_safe(r->version) || !csv_safe(r->revision))
      return doline_error(DOLINE_EINVAL, "%s: run %s (setup %s) has a comma, quote or line break in its path or name, "
                          "which runs.csv cannot hold", path, r->path, r->name);
  }
  char tmp[4300];
  if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp)
    return doline_error(DOLINE_EINVAL, "%s: path too long", path);
  FILE *f = fopen(tmp, "w");
  if (!f)
    return doline_error(DOLINE_EIO, "%s: cannot write: %s", tmp, strerror(errno));
  fprintf(f, "%s\n", runs_header());
  for (size_t i = 0; i < rs->n; i++) {
    const char *r = (const char *)&rs->r[i];
    for (int k = 0; k < NCOL; k++) {
      const void *v = r + cols[k].off;
      fputs(k ? "," : "", f);
      switch (cols[k].kind) {
      case 'd': fprintf(f, "%.17g", *(const double *)v); break;
      case 'i': fprintf(f, "%lld", *(const long long *)v); break;
      case 'b': fprintf(f, "%d", *(const int *)v); break;
      default: fputs((const char *)v, f); break;
      }
    }
    fputc('\n', f);
  }
  if (fclose(f) || rename(tmp, path)) {
    int e = errno;
    remove(tmp);
    return doline_error(DOLINE_EIO, "%s: writing failed: %s", path, strerror(e));
  }
  return DOLINE_OK;
}

/* One number field; 0 when the whole field is not a number ("nan" and "inf" are numbers). */
static int number(const char *s, double *v)
{
  char *end = NULL;
  errno = 0;
  *v = strtod(s, &end);
  return end != s && *end == 0 && errno != ERANGE;
}

static int integer(const char *s, long long *v)
{
  char *end = NULL;
  errno = 0;
  *v = strtoll(s, &end, 10);
  return end != s && *end == 0 && errno != ERANGE;
}

static int text_field(const char *s, char *out, size_t size)
{
  if (strlen(s) >= size)
    return 0;
  memcpy(out, s, strlen(s) + 1);
  return 1;
}

/* Fills a run from the NCOL fields of a row; the 0-based column that is wrong, or -1. */
static int parse_row(char **fld, rrun *r)
{
  memset(r, 0, sizeof *r);
  for (int k = 0; k < NCOL; k++) {
    void *v = (char *)r + cols[k].off;
    long long n = 0;
    int ok = 1;
    switch (cols[k].kind) {
    case 't': ok = *fld[k] && text_field(fld[k], v, cols[k].size); break;
    case 's': ok = text_field(fld[k], v, cols[k].size); break;
    case 'h':
      ok = strlen(fld[k]) == cols[k].size - 1 && strspn(fld[k], "0123456789abcdef") == cols[k].size - 1 &&
           text_field(fld[k], v, cols[k].size);
      break;
    case 'd': ok = number(fld[k], v); break;
    case 'i': ok = integer(fld[k], v); break;
    case 'b':
      ok = integer(fld[k], &n) && (n == 0 || n == 1);
      *(int *)v = (int)n;
      break;
    }
    if (ok && !strcmp(cols[k].name, "depth_m"))
      ok = isfinite(r->depth);
    if (!ok)
      return k;
  }
  r->recorded = 1;
  return -1;
}

int report_read_runs(const char *path, runs *rs)
{
  FILE *f = fopen(path, "r");
  if (!f)
    return doline_error(DOLINE_EIO, "%s: cannot read: %s", path, strerror(errno));
  char line[8192];
  int lineno = 0, rc = DOLINE_OK;
  while (!rc && fgets(line, sizeof line, f)) {
    lineno++;
    size_t len = strlen(line);
    if (len == sizeof line - 1 && line[len - 1] != '\n') {
      rc = doline_error(DOLINE_EPARSE, "%s:%d: line longer than %zu characters", path, lineno, sizeof line - 2);
      break;
    }
    while (len && (line[len - 1] == '\n' || line[len - 1] == '\r'))
      line[--len] = 0;
    if (lineno == 1) {
      if (strcmp(line, runs_header()))
        rc = doline_error(DOLINE_EPARSE, "%s:1: not a runs.csv of doline report: the header must be \"%s\"", path,
                          runs_header());
      continue;
    }
    if (!len)
      continue;
    char *fld[NCOL + 1];
    int n = 0;
    for (char *p = line; n <= NCOL;) {
      fld[n++] = p;
      char *c = strchr(p, ',');
      if (!c)
        break;
      *c = 0;
      p = c + 1;
    }
    if (n != NCOL) {
      rc = doline_error(DOLINE_EPARSE, "%s:%d: %d fields, a row has %d (%s)", path, lineno, n, NCOL, runs_header());
      break;
    }
    rrun r;
    int bad = parse_row(fld, &r);
    if (bad >= 0) {
      rc = doline_error(DOLINE_EPARSE, "%s:%d: column %s is \"%s\"; allowed: %s", path, lineno, cols[bad].name,
                        fld[bad], cols[bad].allowed);
      break;
    }
    rc = report_add_run(rs, &r);
  }
  if (!rc && ferror(f))
    rc = doline_error(DOLINE_EIO, "%s: read error", path);
  if (!rc && lineno == 0)
    rc = doline_error(DOLINE_EPARSE, "%s: empty file, not a runs.csv of doline report", path);
  fclose(f);
  return rc;
}
