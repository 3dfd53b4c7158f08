/* The run list of `doline report` and its record, runs.csv (see report.h). The record lets a
 * suite that takes longer than one machine's life be finished in parts: the rows of the runs
 * finished so far are kept, and the report of all parts is made from the rows. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "doline/error.h"
#include "doline/io.h"
#include "report.h"

/* The columns, in order; the reader wants exactly this header. */
static const char runs_header[] =
  "path,setup,depth_m,seed,collapse,onset_volume_m3,td_crit,td_kind,removed_m3,dedi_100,dedi_160,dedi_220,"
  "vsub_m2,band_breaks,band_strain,wall_s,doline_version,revision,case_hash";
#define NCOL 19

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
  fprintf(f, "%s\n", runs_header);
  for (size_t i = 0; i < rs->n; i++) {
    const rrun *r = &rs->r[i];
    fprintf(f, "%s,%s,%.17g,%lld,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%lld,%.17g,%.17g,%s,%s,%s\n", r->path,
            r->name, r->depth, r->seed, r->collapse, r->onset_volume, r->td, r->td_kind, r->removed, r->dedi[0],
            r->dedi[1], r->dedi[2], r->vsub, r->band_breaks, r->band_strain, r->wall, r->version, r->revision,
            r->case_hash);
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
  static const char *const kind[NCOL] = {"t", "t", "d", "i", "i", "d", "d", "d", "d", "d",
                                         "d", "d", "d", "i", "d", "d", "v", "r", "h"};
  memset(r, 0, sizeof *r);
  double *dv[NCOL] = {NULL,      NULL,           &r->depth,      NULL,           NULL,          &r->onset_volume,
                      &r->td,    &r->td_kind,    &r->removed,    &r->dedi[0],    &r->dedi[1],   &r->dedi[2],
                      &r->vsub,  NULL,           &r->band_strain, &r->wall,      NULL,          NULL,
                      NULL};
  long long coll = 0;
  for (int k = 0; k < NCOL; k++) {
    int ok = 1;
    switch (kind[k][0]) {
    case 't':
      ok = *fld[k] && text_field(fld[k], k == 0 ? r->path : r->name, k == 0 ? sizeof r->path : sizeof r->name);
      break;
    case 'd':
      ok = number(fld[k], dv[k]);
      break;
    case 'i':
      ok = integer(fld[k], k == 3 ? &r->seed : k == 4 ? &coll : &r->band_breaks);
      break;
    case 'v':
      ok = text_field(fld[k], r->version, sizeof r->version);
      break;
    case 'r':
      ok = text_field(fld[k], r->revision, sizeof r->revision);
      break;
    case 'h':
      ok = strlen(fld[k]) == 16 && strspn(fld[k], "0123456789abcdef") == 16;
      if (ok)
        memcpy(r->case_hash, fld[k], 17);
      break;
    }
    if (!ok)
      return k;
  }
  if (coll != 0 && coll != 1)
    return 4;
  if (!isfinite(r->depth))
    return 2;
  r->collapse = (int)coll;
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
      if (strcmp(line, runs_header))
        rc = doline_error(DOLINE_EPARSE, "%s:1: not a runs.csv of doline report: the header must be \"%s\"", path,
                          runs_header);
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
      rc = doline_error(DOLINE_EPARSE, "%s:%d: %d fields, a row has %d (%s)", path, lineno, n, NCOL, runs_header);
      break;
    }
    rrun r;
    int bad = parse_row(fld, &r);
    if (bad >= 0) {
      static const char *const col[NCOL] = {"path", "setup", "depth_m", "seed", "collapse", "onset_volume_m3",
                                            "td_crit", "td_kind", "removed_m3", "dedi_100", "dedi_160", "dedi_220",
                                            "vsub_m2", "band_breaks", "band_strain", "wall_s", "doline_version",
                                            "revision", "case_hash"};
      static const char *const allowed[NCOL] = {
        "a non-empty text", "a non-empty text", "a finite number (m)", "an integer", "0 or 1", "a number or nan",
        "a number or nan", "a number or nan", "a number or nan", "a number or nan", "a number or nan",
        "a number or nan", "a number or nan", "an integer (-1: not hybrid)", "a number or nan",
        "a number or nan", "a text", "a text", "16 lower-case hex digits"};
      rc = doline_error(DOLINE_EPARSE, "%s:%d: column %s is \"%s\"; allowed: %s", path, lineno, col[bad],
                        fld[bad], allowed[bad]);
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
