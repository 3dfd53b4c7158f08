/* Suite files of doline ensemble (ensemble.h): a small schema of its own, checked as strictly
 * as case files (unknown or duplicate keys, bad numbers and units are FILE:LINE errors). */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ensemble.h"

static const char *const suite_keys[] = {"name", "cases", "depths", "seeds", "directory", "set"};
#define NKEYS 6
#define ALLOWED_KEYS "name, cases, depths, seeds, directory, set"

static char *dupn(const char *s, size_t n)
{
  char *d = malloc(n + 1);
  if (d) {
    memcpy(d, s, n);
    d[n] = '\0';
  }
  return d;
}

static int sfail(const char *path, int line, const char *key, const char *fmt, ...)
{
  char msg[800];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  char where[32] = "";
  if (line > 0)
    snprintf(where, sizeof where, ":%d", line);
  return doline_error(DOLINE_EPARSE, "%s%s: [suite]%s%s: %s", path, where, key ? " " : "", key ? key : "", msg);
}

void ens_suite_destroy(ens_suite *s)
{
  if (!s)
    return;
  for (size_t i = 0; i < s->ncases; i++) {
    free(s->cases[i]);
    free(s->case_stems[i]);
  }
  for (size_t i = 0; i < s->ndepths; i++)
    free(s->depth_raw[i]);
  free(s->cases);
  free(s->case_stems);
  free(s->depth_raw);
  free(s->depths);
  free(s->seeds);
  for (size_t i = 0; i < s->nsets; i++)
    free(s->set_text[i]);
  free(s->set_text);
  free(s->sets);
  free(s->tasks);
  free(s->path);
  free(s->text);
  free(s->name);
  free(s->directory);
  free(s);
}

/* Narrows [*a, *b) to its non-blank part. */
static void trim_span(const char **a, const char **b)
{
  while (*a < *b && isspace((unsigned char)**a))
    (*a)++;
  while (*b > *a && isspace((unsigned char)(*b)[-1]))
    (*b)--;
}

/* Splits a list at commas into trimmed, non-empty items (malloc'ed). */
static int split_list(const char *v, char ***items, size_t *n)
{
  *items = NULL;
  *n = 0;
  size_t cap = 0;
  const char *p = v;
  for (;;) {
    const char *e = strchr(p, ',');
    if (!e)
      e = p + strlen(p);
    const char *a = p, *b = e;
    trim_span(&a, &b);
    if (b == a)
      return 1; /* empty item */
    if (*n == cap) {
      cap = cap ? 2 * cap : 8;
      char **ni = realloc(*items, cap * sizeof *ni);
      if (!ni)
        return 2;
      *items = ni;
    }
    if (!((*items)[*n] = dupn(a, (size_t)(b - a))))
      return 2;
    (*n)++;
    if (!*e)
      return 0;
    p = e + 1;
  }
}

static void free_list(char **items, size_t n)
{
  for (size_t i = 0; i < n; i++)
    free(items[i]);
  free(items);
}

static char *join_dir(const char *dir, const char *p)
{
  if (p[0] == '/' || !strcmp(dir, "."))
    return dupn(p, strlen(p));
  size_t n = strlen(dir) + strlen(p) + 2;
  char *r = malloc(n);
  if (r)
    snprintf(r, n, "%s/%s", dir, p);
  return r;
}

/* A length with an optional unit suffix, to metres. */
static int parse_length(const char *tok, double *m)
{
  char *end;
  errno = 0;
  double v = strtod(tok, &end);
  if (end == tok || !isfinite(v) || errno)
    return 0;
  while (isspace((unsigned char)*end))
    end++;
  if (!*end) {
    *m = v;
    return 1;
  }
  return doline_unit_convert(v, end, "m", m) == DOLINE_OK;
}

static int parse_ll(const char *a, const char *b, long long *v)
{
  char buf[32];
  if (b - a <= 0 || b - a >= (long)sizeof buf)
    return 0;
  memcpy(buf, a, (size_t)(b - a));
  buf[b - a] = '\0';
  char *end;
  errno = 0;
  long long x = strtoll(buf, &end, 10);
  if (end == buf || *end || errno || x < 0 || x > 2147483647LL)
    return 0;
  *v = x;
  return 1;
}

/* `set`: overrides for every task, each SECTION.KEY = VALUE as with `doline run --set`
 * (blanks around the parts allowed); the items are separated by commas, so a value cannot
 * hold one. void.depth and case.seed belong to `depths` and `seeds`. */
static int parse_sets(ens_suite *s, const char *path, int line, const char *v)
{
  s->set_line = line;
  int e = split_list(v, &s->set_text, &s->nsets);
  if (e == 1)
    return sfail(path, line, "set", "empty item in '%s'; allowed: SECTION.KEY = VALUE items separated by commas", v);
  if (e)
    return doline_error(DOLINE_ENOMEM, "out of memory");
  if (s->nsets > RUN_MAX_OVERRIDES - 2)
    return sfail(path, line, "set", "%zu items; allowed: at most %d", s->nsets, RUN_MAX_OVERRIDES - 2);
  if (!(s->sets = calloc(s->nsets, sizeof *s->sets)))
    return doline_error(DOLINE_ENOMEM, "out of memory");
  for (size_t i = 0; i < s->nsets; i++) {
    char copy[200];
    snprintf(copy, sizeof copy, "%s", s->set_text[i]);
    if (!run_override_parse(s->set_text[i], &s->sets[i]))
      return sfail(path, line, "set", "'%s' is not SECTION.KEY = VALUE (e.g. patch.depth = 70 m)", copy);
    const char *it = s->sets[i].section, *ks = s->sets[i].key;
    if ((!strcmp(it, "void") && !strcmp(ks, "depth")) || (!strcmp(it, "case") && !strcmp(ks, "seed")))
      return sfail(path, line, "set", "'%s' is set by the suite's %s; allowed: other keys", copy,
                   ks[0] == 'd' ? "depths" : "seeds");
    for (size_t j = 0; j < i; j++)
      if (!strcmp(s->sets[j].section, it) && !strcmp(s->sets[j].key, ks))
        return sfail(path, line, "set", "%s.%s is set twice; allowed: one value per key", it, ks);
  }
  return DOLINE_OK;
}

/* Every case must take the suite's overrides: parsed here, so a bad key or value is an error
 * of the suite file before any task runs, not of each task. */
static int check_sets(const ens_suite *s, const char *path)
{
  if (!s->nsets)
    return DOLINE_OK;
  int rc = DOLINE_OK;
  for (size_t c = 0; c < s->ncases && !rc; c++) {
    run_request rq;
    memset(&rq, 0, sizeof rq);
    rq.case_path = s->cases[c];
    for (size_t i = 0; i < s->nsets; i++)
      rq.overrides[rq.noverrides++] = s->sets[i];
    char *text = NULL, *dir = NULL;
    doline_case *cs = NULL;
    rc = run_case_text(&rq, &text, &dir);
    if (!rc)
      rc = doline_case_parse_string_at(text, s->cases[c], dir, &cs);
    if (rc) {
      char msg[900];
      snprintf(msg, sizeof msg, "%s", doline_errmsg());
      rc = sfail(path, s->set_line, "set", "%s does not take it: %s", s->cases[c], msg);
    }
    doline_case_destroy(cs);
    free(text);
    free(dir);
  }
  return rc;
}

int ens_suite_load(const char *path, ens_suite **out)
{
  *out = NULL;
  ens_suite *s = calloc(1, sizeof *s);
  if (!s || !(s->path = dupn(path, strlen(path)))) {
    free(s);
    return doline_error(DOLINE_ENOMEM, "out of memory");
  }
  int rc = DOLINE_OK;
  FILE *f = fopen(path, "rb");
  struct stat st;
  if (!f) {
    rc = doline_error(DOLINE_EIO, "%s: cannot open the suite file: %s", path, strerror(errno));
    goto fail;
  }
  if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
    fclose(f);
    rc = doline_error(DOLINE_EIO, "%s: cannot read the suite file: %s", path, strerror(EISDIR));
    goto fail;
  }
  {
    char *buf = malloc(65537);
    size_t n = buf ? fread(buf, 1, 65536, f) : 0;
    int big = buf && n == 65536 && fgetc(f) != EOF;
    fclose(f);
    if (!buf) {
      rc = doline_error(DOLINE_ENOMEM, "out of memory");
      goto fail;
    }
    buf[n] = '\0';
    s->text = buf;
    if (big || memchr(buf, '\0', n)) {
      rc = sfail(path, 0, NULL, big ? "too large; allowed: at most 64 KiB" : "binary data; allowed: UTF-8 text");
      goto fail;
    }
  }

  /* Lines: [suite], key = value, comments (';' or '#' at the start or after a blank). */
  const char *const *keys = suite_keys;
  char *val[NKEYS] = {0};
  int vline[NKEYS] = {0};
  int line = 0, in_suite = 0, seen_suite = 0;
  for (const char *p = s->text; *p && !rc;) {
    const char *eol = strchr(p, '\n'), *next = eol ? eol + 1 : p + strlen(p);
    if (!eol)
      eol = next;
    line++;
    const char *a = p, *b = eol;
    for (const char *q = a; q < b; q++)
      if ((*q == ';' || *q == '#') && (q == a || q[-1] == ' ' || q[-1] == '\t')) {
        b = q;
        break;
      }
    trim_span(&a, &b);
    p = next;
    if (a == b)
      continue;
    if (*a == '[') {
      if (b[-1] != ']') {
        rc = sfail(path, line, NULL, "unterminated section header; allowed: [suite]");
        break;
      }
      const char *x = a + 1, *y = b - 1;
      trim_span(&x, &y);
      if ((size_t)(y - x) != 5 || strncmp(x, "suite", 5)) {
        rc = doline_error(DOLINE_EPARSE, "%s:%d: [%.*s]: unknown section; allowed: [suite]", path, line,
                          (int)(y - x > 60 ? 60 : y - x), x);
        break;
      }
      if (seen_suite) {
        rc = sfail(path, line, NULL, "duplicate section");
        break;
      }
      in_suite = seen_suite = 1;
      continue;
    }
    const char *eq = memchr(a, '=', (size_t)(b - a));
    if (!eq) {
      rc = sfail(path, line, NULL, "expected 'key = value', got '%.*s'", (int)(b - a > 60 ? 60 : b - a), a);
      break;
    }
    if (!in_suite) {
      rc = doline_error(DOLINE_EPARSE, "%s:%d: key outside any section; allowed: after [suite]", path, line);
      break;
    }
    const char *ka = a, *ke = eq, *vs = eq + 1, *ve = b;
    trim_span(&ka, &ke);
    trim_span(&vs, &ve);
    int k = 0;
    while (k < NKEYS && ((size_t)(ke - ka) != strlen(keys[k]) || strncmp(ka, keys[k], (size_t)(ke - ka))))
      k++;
    if (k == NKEYS) {
      rc = doline_error(DOLINE_EPARSE, "%s:%d: [suite] %.*s: unknown key; allowed: " ALLOWED_KEYS,
                        path, line, (int)(ke - ka > 60 ? 60 : ke - ka), ka);
      break;
    }
    if (val[k]) {
      rc = sfail(path, line, keys[k], "duplicate key (first set on line %d)", vline[k]);
      break;
    }
    if (vs == ve) {
      rc = sfail(path, line, keys[k], "missing value");
      break;
    }
    if (!(val[k] = dupn(vs, (size_t)(ve - vs))))
      rc = doline_error(DOLINE_ENOMEM, "out of memory");
    vline[k] = line;
  }
  if (!rc && !seen_suite)
    rc = sfail(path, 0, NULL, "required section missing");
  if (!rc && !val[1])
    rc = sfail(path, 0, "cases", "required key missing; allowed: a comma-separated list of case files");

  /* Directory of the suite file: relative paths start there. */
  const char *slash = strrchr(path, '/');
  char *dir = slash ? dupn(path, slash == path ? 1 : (size_t)(slash - path)) : dupn(".", 1);
  if (!rc && !dir)
    rc = doline_error(DOLINE_ENOMEM, "out of memory");

  if (!rc) { /* name */
    if (val[0]) {
      s->name = val[0];
      val[0] = NULL;
    } else {
      const char *base = slash ? slash + 1 : path, *dot = strrchr(base, '.');
      s->name = dupn(base, dot && dot != base ? (size_t)(dot - base) : strlen(base));
    }
    s->directory = join_dir(dir, val[4] ? val[4] : "out");
    if (!s->name || !s->directory)
      rc = doline_error(DOLINE_ENOMEM, "out of memory");
  }
  if (!rc) { /* cases */
    char **items = NULL;
    size_t n = 0;
    int e = split_list(val[1], &items, &n);
    if (e == 1)
      rc = sfail(path, vline[1], "cases", "empty item in '%s'; allowed: case files separated by commas", val[1]);
    else if (e)
      rc = doline_error(DOLINE_ENOMEM, "out of memory");
    s->ncases = n;
    s->cases = calloc(n ? n : 1, sizeof *s->cases);
    s->case_stems = calloc(n ? n : 1, sizeof *s->case_stems);
    if (!rc && (!s->cases || !s->case_stems))
      rc = doline_error(DOLINE_ENOMEM, "out of memory");
    for (size_t i = 0; i < n && !rc; i++) {
      s->cases[i] = join_dir(dir, items[i]);
      const char *base = strrchr(items[i], '/');
      base = base ? base + 1 : items[i];
      size_t bl = strlen(base);
      if (bl > 4 && !strcmp(base + bl - 4, ".ini"))
        bl -= 4;
      s->case_stems[i] = dupn(base, bl);
      if (!s->cases[i] || !s->case_stems[i]) {
        rc = doline_error(DOLINE_ENOMEM, "out of memory");
        break;
      }
      if (stat(s->cases[i], &st) != 0 || !S_ISREG(st.st_mode))
        rc = sfail(path, vline[1], "cases", "case file '%s' %s (looked for %s)", items[i],
                   stat(s->cases[i], &st) != 0 ? "does not exist" : "is not a regular file", s->cases[i]);
      for (size_t j = 0; j < i && !rc; j++)
        if (!strcmp(s->case_stems[j], s->case_stems[i]))
          rc = sfail(path, vline[1], "cases", "'%s' and '%s' would share the task directories %s-*; allowed: case files with different names",
                     s->cases[j], s->cases[i], s->case_stems[i]);
    }
    if (items)
      free_list(items, n);
  }
  if (!rc && val[2]) { /* depths */
    int e = split_list(val[2], &s->depth_raw, &s->ndepths);
    if (e == 1)
      rc = sfail(path, vline[2], "depths", "empty item in '%s'; allowed: lengths separated by commas (e.g. 20 m, 30 m)", val[2]);
    else if (e)
      rc = doline_error(DOLINE_ENOMEM, "out of memory");
    s->depths = calloc(s->ndepths ? s->ndepths : 1, sizeof *s->depths);
    if (!rc && !s->depths)
      rc = doline_error(DOLINE_ENOMEM, "out of memory");
    for (size_t i = 0; i < s->ndepths && !rc; i++) {
      if (strlen(s->depth_raw[i]) >= sizeof s->tasks[0].depth_raw || !parse_length(s->depth_raw[i], &s->depths[i]))
        rc = sfail(path, vline[2], "depths", "'%s' is not a length; allowed: numbers in m, or with a unit (mm, cm, m, km)",
                   s->depth_raw[i]);
      char a[40], b[40];
      snprintf(a, sizeof a, "%.10g", s->depths[i]);
      for (size_t j = 0; j < i && !rc; j++) {
        snprintf(b, sizeof b, "%.10g", s->depths[j]);
        if (!strcmp(a, b))
          rc = sfail(path, vline[2], "depths", "%s m is listed twice; allowed: distinct depths", a);
      }
    }
  }
  if (!rc && val[3]) { /* seeds: integers and ranges A..B */
    char **items = NULL;
    size_t n = 0, cap = 0;
    int e = split_list(val[3], &items, &n);
    if (e == 1)
      rc = sfail(path, vline[3], "seeds", "empty item in '%s'; allowed: integers or ranges A..B separated by commas", val[3]);
    else if (e)
      rc = doline_error(DOLINE_ENOMEM, "out of memory");
    for (size_t i = 0; i < n && !rc; i++) {
      const char *it = items[i], *dots = strstr(it, "..");
      long long lo, hi;
      int ok = dots ? parse_ll(it, dots, &lo) && parse_ll(dots + 2, it + strlen(it), &hi) && lo <= hi
                    : parse_ll(it, it + strlen(it), &lo);
      if (!dots)
        hi = lo;
      if (!ok || hi - lo >= 100000) {
        rc = sfail(path, vline[3], "seeds", "'%s' is not a seed or range; allowed: integers 0..2147483647 or A..B (A <= B)", it);
        break;
      }
      for (long long v = lo; v <= hi && !rc; v++) {
        for (size_t j = 0; j < s->nseeds; j++)
          if (s->seeds[j] == v)
            rc = sfail(path, vline[3], "seeds", "seed %lld is listed twice; allowed: distinct seeds", v);
        if (rc)
          break;
        if (s->nseeds == cap) {
          cap = cap ? 2 * cap : 8;
          long long *ns = realloc(s->seeds, cap * sizeof *ns);
          if (!ns) {
            rc = doline_error(DOLINE_ENOMEM, "out of memory");
            break;
          }
          s->seeds = ns;
        }
        s->seeds[s->nseeds++] = v;
      }
    }
    if (items)
      free_list(items, n);
  }
  if (!rc && val[5]) /* set: SECTION.KEY = VALUE, ... */
    rc = parse_sets(s, path, vline[5], val[5]);
  for (int k = 0; k < NKEYS; k++)
    free(val[k]);
  free(dir);
  if (!rc)
    rc = check_sets(s, path);
  if (rc)
    goto fail;

  /* Tasks: case x depth x seed, in that order. */
  size_t nd = s->ndepths ? s->ndepths : 1, ns = s->nseeds ? s->nseeds : 1;
  s->ntasks = s->ncases * nd * ns;
  if (s->ntasks > 1000000) {
    rc = sfail(path, 0, NULL, "%zu tasks; allowed: at most 1000000", s->ntasks);
    goto fail;
  }
  s->tasks = calloc(s->ntasks ? s->ntasks : 1, sizeof *s->tasks);
  if (!s->tasks) {
    rc = doline_error(DOLINE_ENOMEM, "out of memory");
    goto fail;
  }
  size_t t = 0;
  for (size_t c = 0; c < s->ncases; c++)
    for (size_t d = 0; d < nd; d++)
      for (size_t q = 0; q < ns; q++, t++) {
        ens_task *k = &s->tasks[t];
        k->case_index = c;
        k->depth_index = d;
        k->seed_index = q;
        k->case_path = s->cases[c];
        k->has_depth = s->ndepths > 0;
        k->has_seed = s->nseeds > 0;
        int len = snprintf(k->dir, sizeof k->dir, "%s/%s", s->directory, s->case_stems[c]);
        if (k->has_depth) {
          snprintf(k->depth_raw, sizeof k->depth_raw, "%s", s->depth_raw[d]);
          k->depth = s->depths[d];
          len += snprintf(k->dir + len, sizeof k->dir - (size_t)len, "-d%.10gm", k->depth);
        }
        if (k->has_seed) {
          k->seed = s->seeds[q];
          snprintf(k->seed_raw, sizeof k->seed_raw, "%lld", k->seed);
          len += snprintf(k->dir + len, sizeof k->dir - (size_t)len, "-s%lld", k->seed);
        }
        if (len >= (int)sizeof k->dir) {
          rc = sfail(path, 0, "directory", "task directory names too long");
          goto fail;
        }
      }
  *out = s;
  return DOLINE_OK;
fail:
  ens_suite_destroy(s);
  return rc;
}

void ens_task_request(const ens_suite *s, const ens_task *t, run_request *rq)
{
  memset(rq, 0, sizeof *rq);
  rq->case_path = t->case_path;
  rq->task_dir = t->dir;
  rq->quiet = 1;
  for (size_t i = 0; i < s->nsets; i++)
    rq->overrides[rq->noverrides++] = s->sets[i];
  if (t->has_depth)
    rq->overrides[rq->noverrides++] = (run_override){"void", "depth", t->depth_raw};
  if (t->has_seed)
    rq->overrides[rq->noverrides++] = (run_override){"case", "seed", t->seed_raw};
}
