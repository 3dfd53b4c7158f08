/* Reading and checking case files (doline/case.h).
 *
 * libinih splits the text into sections and key = value pairs. Debian's libinih (r55) is
 * built without INI_HANDLER_LINENO, so the handler gets no line number: we feed inih
 * through ini_parse_stream with our own line reader, which counts lines (the handler runs
 * while its line is the last one read), and which also
 *  - strips leading blanks, so that an indented line is never taken as a continuation of
 *    the previous value (inih's multi-line mode would otherwise report a duplicate key);
 *  - drops comments (';' or '#' at line start or after a blank), so long comment lines
 *    never hit inih's line-length limit;
 *  - checks section headers itself (unterminated, unknown, duplicate) and lines without
 *    '=', so every syntax error gets a precise message with its line.
 * Parsing stops at the first error; the message has the form
 *   FILE:LINE: [section] key: what is wrong; allowed: ...
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <stdarg.h>
#include <errno.h>
#include <float.h>
#include <ini.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "case_internal.h"

#define MAX_CASE_BYTES (16u << 20) /* a case file is text of a few kB; refuse anything huge */
#define MAX_NAME_LEN 49            /* inih keeps section and key names in 50-byte buffers */

typedef struct parse_ctx {
  doline_case *c;
  const char *name; /* file name in messages */
  const char *pos;  /* reader position in c->text */
  int line;         /* number of the line last handed to inih, as messages give it (mapped) */
  int raw;          /* its number in the text */
  const int *map;   /* text line -> line of the file (0: not from it), or NULL */
  size_t nmap;
  int err;          /* first error (status), 0 while none */
  char cur_section[128];
} parse_ctx;

static char *dup_n(const char *s, size_t n)
{
  char *d = malloc(n + 1);
  if (d) {
    memcpy(d, s, n);
    d[n] = '\0';
  }
  return d;
}

static char *dup_str(const char *s) { return dup_n(s, strlen(s)); }

/* ---------------------------------------------------------------- error messages */

/* Records "NAME:LINE: [section] key: message" (parts left out when NULL / 0). */
static int fail(parse_ctx *x, int code, int line, const char *section, const char *key,
                const char *fmt, ...) __attribute__((format(printf, 6, 7)));

static int fail(parse_ctx *x, int code, int line, const char *section, const char *key,
                const char *fmt, ...)
{
  char msg[768], where[320];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  size_t n = 0;
  n += (size_t)snprintf(where, sizeof where, "%s:", x->name);
  if (line > 0 && n < sizeof where)
    n += (size_t)snprintf(where + n, sizeof where - n, "%d:", line);
  if (section && n < sizeof where)
    n += (size_t)snprintf(where + n, sizeof where - n, " [%s]", section);
  if (key && n < sizeof where)
    n += (size_t)snprintf(where + n, sizeof where - n, " %s", key);
  if (n < sizeof where && (section || key))
    snprintf(where + n, sizeof where - n, ":");
  if (!x->err)
    x->err = doline_error(code, "%s %s", where, msg);
  return x->err;
}

/* ---------------------------------------------------------------- storage */

static int add_section(doline_case *c, const char *name, int line)
{
  if (c->ns == c->cap_s) {
    size_t cap = c->cap_s ? 2 * c->cap_s : 16;
    case_section *s = realloc(c->s, cap * sizeof *s);
    if (!s)
      return DOLINE_ENOMEM;
    c->s = s;
    c->cap_s = cap;
  }
  if (!(c->s[c->ns].name = dup_str(name)))
    return DOLINE_ENOMEM;
  c->s[c->ns++].line = line;
  return DOLINE_OK;
}

static const case_section *find_section(const doline_case *c, const char *name)
{
  for (size_t i = 0; i < c->ns; i++)
    if (!strcmp(c->s[i].name, name))
      return &c->s[i];
  return NULL;
}

static case_entry *new_entry(doline_case *c)
{
  if (c->ne == c->cap_e) {
    size_t cap = c->cap_e ? 2 * c->cap_e : 64;
    case_entry *e = realloc(c->e, cap * sizeof *e);
    if (!e)
      return NULL;
    c->e = e;
    c->cap_e = cap;
  }
  case_entry *e = &c->e[c->ne];
  memset(e, 0, sizeof *e);
  return e;
}

const case_entry *doline__case_find(const doline_case *c, const char *section, const char *key)
{
  for (size_t i = 0; i < c->ne; i++)
    if (!strcmp(c->e[i].spec->key, key) && !strcmp(c->e[i].section, section))
      return &c->e[i];
  return NULL;
}

void doline_case_destroy(doline_case *c)
{
  if (!c)
    return;
  for (size_t i = 0; i < c->ne; i++) {
    free(c->e[i].section);
    free(c->e[i].raw);
    free(c->e[i].s);
  }
  for (size_t i = 0; i < c->ns; i++)
    free(c->s[i].name);
  free(c->e);
  free(c->s);
  free(c->path);
  free(c->dir);
  free(c->text);
  free(c);
}

/* ---------------------------------------------------------------- values */

static const char *skip_blank(const char *s)
{
  while (*s == ' ' || *s == '\t')
    s++;
  return s;
}

static int in_range(const doline_key_spec *k, double v);

/* "(did you mean 320 mm?)" for a number out of range whose value in another unit of the
 * same dimension would be in range: of those units, the one giving the value closest (on a
 * log scale) to the default, or to the middle of the range for keys without a default.
 * Dimensionless numbers only get the '%' hint when above 1 (20 -> 20 %). Empty when no unit
 * fits. */
static void unit_hint(const doline_key_spec *k, double number, double used, char *buf, size_t size)
{
  const char *syms[12];
  double f[12];
  size_t n = doline__unit_alternatives(k->unit, used, syms, f, 12);
  buf[0] = '\0';
  if (!strcmp(k->unit, "1") && !(fabs(number) > 1))
    return;
  double target = NAN;
  if (k->def) {
    char *end;
    double d = strtod(k->def, &end);
    double df = 1;
    const char *suf = end;
    while (*suf == ' ')
      suf++;
    if (end != k->def && (!*suf || doline__unit_factor(k->unit, suf, &df)))
      target = d * df;
  }
  if (!(target > 0) && k->min > 0 && k->max > 0)
    target = sqrt(k->min * k->max);
  int best = -1;
  double bestd = INFINITY;
  for (size_t i = 0; i < n; i++) {
    double v = number * f[i];
    if (!in_range(k, v))
      continue;
    double d = (target > 0 && v > 0) ? fabs(log(v / target)) : (double)i;
    if (d < bestd) {
      bestd = d;
      best = (int)i;
    }
  }
  if (best >= 0)
    snprintf(buf, size, " (did you mean %g %s?)", number, syms[best]);
}

static int in_range(const doline_key_spec *k, double v)
{
  if (!(k->flags & DOLINE_KEY_NO_MIN) && ((k->flags & DOLINE_KEY_MIN_OPEN) ? !(v > k->min) : !(v >= k->min)))
    return 0;
  if (!(k->flags & DOLINE_KEY_NO_MAX) && ((k->flags & DOLINE_KEY_MAX_OPEN) ? !(v < k->max) : !(v <= k->max)))
    return 0;
  return 1;
}

static char *join_path(const char *dir, const char *p)
{
  if (p[0] == '/' || !dir || !*dir || !strcmp(dir, "."))
    return dup_str(p);
  size_t n = strlen(dir) + strlen(p) + 2;
  char *r = malloc(n);
  if (r)
    snprintf(r, n, "%s/%s", dir, p);
  return r;
}

/* Parses raw for key k into e. On failure writes the message (without location) to msg
 * and returns the status. */
static int parse_value(const doline_key_spec *k, const char *raw, const char *dir, int check_paths, case_entry *e,
                       char *msg, size_t size)
{
  char allowed[320];
  doline__allowed_text(k, allowed, sizeof allowed);
  if (!*raw && !(k->type == DOLINE_KEY_STRING && !(k->flags & DOLINE_KEY_REQUIRED))) {
    snprintf(msg, size, "missing value; allowed: %s", allowed);
    return DOLINE_EPARSE;
  }
  switch (k->type) {
  case DOLINE_KEY_DOUBLE:
  case DOLINE_KEY_INT: {
    char *end;
    errno = 0;
    double v = strtod(raw, &end);
    const char *digits = raw + (*raw == '-' || *raw == '+');
    if (end == raw || !strncasecmp(digits, "0x", 2)) { /* strtod would take hex floats */
      snprintf(msg, size, "'%s' is not a number; allowed: %s", raw, allowed);
      return DOLINE_EPARSE;
    }
    if (!isfinite(v)) {
      snprintf(msg, size, "'%s' is not a finite number; allowed: %s", raw, allowed);
      return DOLINE_EPARSE;
    }
    if (errno == ERANGE && v == 0.0) { /* underflow: 1e-400 was read as 0 (a subnormal is kept) */
      snprintf(msg, size, "'%s' is too small for a double (it would be read as 0); allowed: %s", raw, allowed);
      return DOLINE_EPARSE;
    }
    const char *suffix = skip_blank(end);
    double factor = 1.0;
    if (*suffix) {
      if (k->type == DOLINE_KEY_INT) {
        snprintf(msg, size, "'%s' is not an integer; allowed: %s", raw, allowed);
        return DOLINE_EPARSE;
      }
      if (!doline__unit_factor(k->unit, suffix, &factor))
        return doline__unit_error(suffix, k->unit, msg, size);
    }
    double si = v * factor;
    if (v != 0.0 && si == 0.0) { /* underflow through the unit: 4e-320 nm */
      snprintf(msg, size, "'%s' is too small for a double in SI units (it would be read as 0); allowed: %s", raw,
               allowed);
      return DOLINE_EPARSE;
    }
    if (k->type == DOLINE_KEY_INT && (si != floor(si) || fabs(si) > 9007199254740992.0)) {
      snprintf(msg, size, "'%s' is not an integer; allowed: %s", raw, allowed);
      return DOLINE_EPARSE;
    }
    if (!in_range(k, si)) {
      char range[160], hint[160] = "";
      doline__range_text(k, range, sizeof range);
      if (k->type == DOLINE_KEY_DOUBLE)
        unit_hint(k, v, factor, hint, sizeof hint);
      const char *u = strcmp(k->unit, "1") ? k->unit : "";
      snprintf(msg, size, "%g%s%s is out of range; allowed: %s%s", si, *u ? " " : "", u, range, hint);
      return DOLINE_ERANGE;
    }
    e->d = si;
    e->i = (long long)si;
    return DOLINE_OK;
  }
  case DOLINE_KEY_BOOL: {
    static const char *const yes[] = {"true", "yes", "on", "1"}, *const no[] = {"false", "no", "off", "0"};
    for (int i = 0; i < 4; i++) {
      if (!strcasecmp(raw, yes[i])) {
        e->b = 1;
        return DOLINE_OK;
      }
      if (!strcasecmp(raw, no[i])) {
        e->b = 0;
        return DOLINE_OK;
      }
    }
    snprintf(msg, size, "'%s' is not a boolean; allowed: %s", raw, allowed);
    return DOLINE_EPARSE;
  }
  case DOLINE_KEY_ENUM: {
    const char *w = k->choices;
    while (*w) {
      const char *bar = strchr(w, '|');
      size_t n = bar ? (size_t)(bar - w) : strlen(w);
      if (strlen(raw) == n && !strncasecmp(raw, w, n)) {
        if (!(e->s = dup_n(w, n))) {
          snprintf(msg, size, "out of memory");
          return DOLINE_ENOMEM;
        }
        return DOLINE_OK;
      }
      w += n + (bar ? 1 : 0);
    }
    snprintf(msg, size, "'%s' is not a valid choice; allowed: %s", raw, allowed);
    return DOLINE_EPARSE;
  }
  case DOLINE_KEY_STRING:
    if (!(e->s = dup_str(raw))) {
      snprintf(msg, size, "out of memory");
      return DOLINE_ENOMEM;
    }
    return DOLINE_OK;
  case DOLINE_KEY_PATH_IN:
  case DOLINE_KEY_PATH_OUT: {
    char *p = join_path(dir, raw);
    if (!p) {
      snprintf(msg, size, "out of memory");
      return DOLINE_ENOMEM;
    }
    struct stat st;
    if (!check_paths) {
      /* resolved as ever, not required to exist (a stored run's case, read again) */
    } else if (k->type == DOLINE_KEY_PATH_IN) {
      if (stat(p, &st) != 0) {
        snprintf(msg, size, "path '%s' does not exist (looked for %s: %s); allowed: %s", raw, p,
                 strerror(errno), allowed);
        free(p);
        return DOLINE_EPARSE;
      }
    } else {
      char *parent = dup_str(p);
      char *slash = parent ? strrchr(parent, '/') : NULL;
      if (slash)
        *(slash == parent ? slash + 1 : slash) = '\0';
      const char *check = slash ? parent : ".";
      int ok = parent && stat(check, &st) == 0 && S_ISDIR(st.st_mode);
      if (!ok)
        snprintf(msg, size, "parent directory '%s' of '%s' does not exist; allowed: %s", check, raw,
                 allowed);
      free(parent);
      if (!ok) {
        free(p);
        return DOLINE_EPARSE;
      }
    }
    e->s = p;
    return DOLINE_OK;
  }
  }
  snprintf(msg, size, "unknown key type");
  return DOLINE_EINVAL;
}

/* ---------------------------------------------------------------- sections */

static int valid_name_char(int ch) { return isalnum(ch) || ch == '_' || ch == '-'; }

/* Checks a section header's name; on success records it. */
static int open_section(parse_ctx *x, const char *name)
{
  size_t ns;
  const doline_section_spec *s = doline_case_sections_schema(&ns);
  if (!*name)
    return fail(x, DOLINE_EPARSE, x->line, NULL, NULL, "empty section name '[]'");
  int known = 0;
  for (size_t i = 0; i < ns && !known; i++)
    known = doline__section_matches(s[i].name, name);
  const char *dot = strchr(name, '.');
  if (known && dot) {
    for (const char *c = dot + 1; *c; c++)
      if (!valid_name_char((unsigned char)*c))
        return fail(x, DOLINE_EPARSE, x->line, name, NULL,
                    "bad character '%c' in the section name; allowed: letters, digits, '_' and '-' after the dot",
                    *c);
  }
  if (!known) {
    /* Suggest the closest schema name, comparing "material" for "material.*" by the prefix. */
    char list[512] = "", best[160] = "";
    size_t bestd = (size_t)-1, len = 0;
    for (size_t i = 0; i < ns; i++) {
      size_t pl = strlen(s[i].name);
      int wild = s[i].name[pl - 1] == '*';
      char want[64];
      snprintf(want, sizeof want, "%.*s", (int)(wild ? pl - 2 : pl), s[i].name);
      char have[64];
      const char *hd = strchr(name, '.');
      snprintf(have, sizeof have, "%.*s", (int)(wild && hd ? (size_t)(hd - name) : strlen(name)), name);
      size_t d = doline__edit_distance(have, want);
      if (d < bestd) {
        bestd = d;
        if (wild)
          snprintf(best, sizeof best, "%.63s%.90s", want, hd ? hd : ".NAME");
        else
          snprintf(best, sizeof best, "%s", want);
      }
      len += (size_t)snprintf(list + len, sizeof list - len, "%s%s%s", len ? ", " : "", want,
                              wild ? ".NAME" : "");
    }
    char hint[192] = "";
    if (bestd <= 2 || (bestd <= 3 && strlen(name) > 6))
      snprintf(hint, sizeof hint, " (did you mean [%s]?)", best);
    return fail(x, DOLINE_EPARSE, x->line, name, NULL, "unknown section%s; allowed: %s", hint, list);
  }
  const case_section *old = find_section(x->c, name);
  if (old)
    return fail(x, DOLINE_EPARSE, x->line, name, NULL,
                "duplicate section (first on line %d); allowed: each section once", old->line);
  if (add_section(x->c, name, x->line))
    return fail(x, DOLINE_ENOMEM, 0, NULL, NULL, "out of memory");
  snprintf(x->cur_section, sizeof x->cur_section, "%s", name);
  return DOLINE_OK;
}

/* ---------------------------------------------------------------- the inih callbacks */

/* fgets-like reader over the text: one cleaned line per call (see the file comment). */
/* The file's line of the text's line raw (the override map's, else raw itself). */
static int map_line(const parse_ctx *x, int raw)
{
  return x->map && raw > 0 && (size_t)raw <= x->nmap ? x->map[raw - 1] : raw;
}

static char *reader(char *str, int num, void *stream)
{
  parse_ctx *x = stream;
  if (x->err || !*x->pos)
    return NULL;
  const char *p = x->pos;
  const char *eol = strchr(p, '\n');
  size_t len = eol ? (size_t)(eol - p) : strlen(p);
  x->pos = eol ? eol + 1 : p + len;
  x->raw++;
  x->line = map_line(x, x->raw);
  if (x->raw == 1 && len >= 3 && !memcmp(p, "\xEF\xBB\xBF", 3)) { /* UTF-8 byte-order mark */
    p += 3;
    len -= 3;
  }
  while (len && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\f' || *p == '\v')) {
    p++;
    len--;
  }
  /* Cut comments: ';' or '#' at the start or after a blank. */
  for (size_t i = 0; i < len; i++)
    if ((p[i] == ';' || p[i] == '#') && (i == 0 || p[i - 1] == ' ' || p[i - 1] == '\t')) {
      len = i;
      break;
    }
  while (len && isspace((unsigned char)p[len - 1]))
    len--;
  if ((int)len + 2 >= num) {
    fail(x, DOLINE_EPARSE, x->line, NULL, NULL, "line too long (%zu characters); allowed: at most %d",
         len, num - 3);
    return NULL;
  }
  if (len && p[0] == '[') {
    const char *close = memchr(p, ']', len);
    if (!close) {
      fail(x, DOLINE_EPARSE, x->line, NULL, NULL,
           "unterminated section header '%.*s'; allowed: [name] with a closing ']'", (int)(len > 60 ? 60 : len), p);
      return NULL;
    }
    if ((size_t)(close - p) + 1 != len) {
      fail(x, DOLINE_EPARSE, x->line, NULL, NULL,
           "unexpected text '%.*s' after the section header; allowed: a comment after ';' or '#'",
           (int)(len - (size_t)(close - p) - 1), close + 1);
      return NULL;
    }
    const char *a = p + 1, *b = close;
    while (a < b && (*a == ' ' || *a == '\t'))
      a++;
    while (b > a && (b[-1] == ' ' || b[-1] == '\t'))
      b--;
    char name[128];
    if ((size_t)(b - a) > MAX_NAME_LEN) { /* inih would cut it silently */
      fail(x, DOLINE_EPARSE, x->line, NULL, NULL, "section name '%.*s...' too long; allowed: at most %d characters",
           20, a, MAX_NAME_LEN);
      return NULL;
    }
    memcpy(name, a, (size_t)(b - a));
    name[b - a] = '\0';
    if (open_section(x, name))
      return NULL;
    snprintf(str, (size_t)num, "[%s]\n", name);
    return str;
  }
  size_t klen = strcspn(p, "=:");
  if (len && klen < len && klen > MAX_NAME_LEN) {
    fail(x, DOLINE_EPARSE, x->line, x->cur_section[0] ? x->cur_section : NULL, NULL,
         "key name '%.20s...' too long; allowed: at most %d characters", p, MAX_NAME_LEN);
    return NULL;
  }
  if (len && !memchr(p, '=', len) && !memchr(p, ':', len)) {
    fail(x, DOLINE_EPARSE, x->line, x->cur_section[0] ? x->cur_section : NULL, NULL,
         "expected 'key = value', got '%.*s'", (int)(len > 60 ? 60 : len), p);
    return NULL;
  }
  memcpy(str, p, len);
  str[len] = '\n';
  str[len + 1] = '\0';
  return str;
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
  parse_ctx *x = user;
  if (x->err)
    return 0;
  if (!*section) {
    fail(x, DOLINE_EPARSE, x->line, NULL, name, "key outside any section; allowed: keys after a [section] header");
    return 0;
  }
  if (!*name) {
    fail(x, DOLINE_EPARSE, x->line, section, NULL, "empty key name before '='");
    return 0;
  }
  const doline_key_spec *k = doline_case_key_spec(section, name);
  if (!k) {
    /* Unknown key: the closest key of this section, and the list. */
    size_t n, bestd = (size_t)-1, len = 0;
    const doline_key_spec *all = doline_case_schema(&n), *best = NULL;
    char list[1024] = "";
    for (size_t i = 0; i < n; i++) {
      if (!doline__section_matches(all[i].section, section))
        continue;
      size_t d = doline__edit_distance(name, all[i].key);
      if (d < bestd) {
        bestd = d;
        best = &all[i];
      }
      if (len < sizeof list)
        len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", len ? ", " : "", all[i].key);
    }
    size_t nl = strlen(name);
    if (best && (bestd <= 2 || bestd * 3 <= nl || strstr(best->key, name) || strstr(name, best->key)))
      fail(x, DOLINE_EPARSE, x->line, section, name, "unknown key (did you mean '%s'?); allowed: %s",
           best->key, list);
    else
      fail(x, DOLINE_EPARSE, x->line, section, name, "unknown key; allowed: %s", list);
    return 0;
  }
  const case_entry *old = doline__case_find(x->c, section, name);
  if (old) {
    fail(x, DOLINE_EPARSE, x->line, section, name, "duplicate key (first set on line %d); allowed: each key once per section",
         old->line);
    return 0;
  }
  case_entry *e = new_entry(x->c);
  if (!e) {
    fail(x, DOLINE_ENOMEM, 0, NULL, NULL, "out of memory");
    return 0;
  }
  char msg[640];
  int rc = parse_value(k, value, x->c->dir, !x->c->paths_unchecked, e, msg, sizeof msg);
  if (rc) {
    free(e->s);
    fail(x, rc, x->line, section, name, "%s", msg);
    return 0;
  }
  e->section = dup_str(section);
  e->raw = dup_str(value);
  if (!e->section || !e->raw) {
    free(e->section);
    free(e->raw);
    free(e->s);
    fail(x, DOLINE_ENOMEM, 0, NULL, NULL, "out of memory");
    return 0;
  }
  e->spec = k;
  e->line = x->line;
  e->explicit_ = 1;
  x->c->ne++;
  return 1;
}

/* ---------------------------------------------------------------- whole-file checks */

/* The first byte that cannot be in a text file: NUL, control characters other than tab,
 * CR, LF, FF, VT, or a malformed UTF-8 sequence. Returns its offset or -1. */
static long binary_offset(const unsigned char *s, size_t n)
{
  for (size_t i = 0; i < n;) {
    unsigned c = s[i];
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v') || c == 0x7f)
        return (long)i;
      i++;
      continue;
    }
    size_t len = c >= 0xF0 && c <= 0xF4 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 && c <= 0xDF ? 2 : 0;
    if (!len || c > 0xF4 || i + len > n)
      return (long)i;
    for (size_t j = 1; j < len; j++)
      if ((s[i + j] & 0xC0) != 0x80)
        return (long)i;
    i += len;
  }
  return -1;
}

static int line_of_offset(const char *text, size_t off)
{
  int line = 1;
  for (size_t i = 0; i < off; i++)
    line += text[i] == '\n';
  return line;
}

/* Adds the defaults of every key not set in a present section (and in absent sections of
 * the fixed kind, which exist implicitly with all defaults). */
static int fill_defaults(parse_ctx *x)
{
  size_t nk, ns;
  const doline_key_spec *k = doline_case_schema(&nk);
  const doline_section_spec *s = doline_case_sections_schema(&ns);
  for (size_t i = 0; i < ns; i++) {
    int wild = strchr(s[i].name, '*') != NULL;
    /* The concrete sections this schema section stands for. */
    for (size_t j = 0; j < (wild ? x->c->ns : 1); j++) {
      const char *sec = wild ? x->c->s[j].name : s[i].name;
      if (wild && !doline__section_matches(s[i].name, sec))
        continue;
      const case_section *cs = find_section(x->c, sec);
      for (size_t q = 0; q < nk; q++) {
        if (strcmp(k[q].section, s[i].name) || doline__case_find(x->c, sec, k[q].key))
          continue;
        if (k[q].flags & DOLINE_KEY_REQUIRED) {
          if (!cs && !s[i].required)
            continue; /* an absent optional section: its required keys only matter if present */
          char allowed[320];
          doline__allowed_text(&k[q], allowed, sizeof allowed);
          return fail(x, DOLINE_EPARSE, cs ? cs->line : 0, sec, k[q].key,
                      "required key missing (%s); allowed: %s", k[q].desc, allowed);
        }
        if (!k[q].def)
          continue;
        case_entry *e = new_entry(x->c);
        if (!e)
          return fail(x, DOLINE_ENOMEM, 0, NULL, NULL, "out of memory");
        char msg[640];
        int rc = parse_value(&k[q], k[q].def, x->c->dir, !x->c->paths_unchecked, e, msg, sizeof msg);
        if (rc) {
          free(e->s);
          return fail(x, rc, cs ? cs->line : 0, sec, k[q].key, "default '%s': %s", k[q].def, msg);
        }
        e->section = dup_str(sec);
        e->raw = dup_str(k[q].def);
        if (!e->section || !e->raw) {
          free(e->section);
          free(e->raw);
          free(e->s);
          return fail(x, DOLINE_ENOMEM, 0, NULL, NULL, "out of memory");
        }
        e->spec = &k[q];
        x->c->ne++;
      }
    }
  }
  return DOLINE_OK;
}

static double getd(const doline_case *c, const char *sec, const char *key)
{
  const case_entry *e = doline__case_find(c, sec, key);
  return e ? e->d : NAN;
}

static const char *gets_(const doline_case *c, const char *sec, const char *key)
{
  const case_entry *e = doline__case_find(c, sec, key);
  return e ? e->s : NULL;
}

/* Line of a key (of its section when the key is defaulted). */
static int line_of(const doline_case *c, const char *sec, const char *key)
{
  const case_entry *e = doline__case_find(c, sec, key);
  if (e && e->line)
    return e->line;
  const case_section *s = find_section(c, sec);
  return s ? s->line : 0;
}

typedef struct layer_ref {
  const char *name;
  double top, bottom;
} layer_ref;

static int cmp_layer(const void *a, const void *b)
{
  const layer_ref *p = a, *q = b;
  return (p->top > q->top) - (p->top < q->top);
}

static int required_sections(parse_ctx *x)
{
  doline_case *c = x->c;
  size_t ns;
  const doline_section_spec *spec = doline_case_sections_schema(&ns);
  for (size_t i = 0; i < ns; i++) {
    if (!spec[i].required)
      continue;
    int found = 0;
    for (size_t j = 0; j < c->ns && !found; j++)
      found = doline__section_matches(spec[i].name, c->s[j].name);
    if (!found) {
      size_t l = strlen(spec[i].name);
      int wild = spec[i].name[l - 1] == '*';
      char shown[64];
      snprintf(shown, sizeof shown, "%.*s%s", (int)(wild ? l - 1 : l), spec[i].name, wild ? "NAME" : "");
      return fail(x, DOLINE_EPARSE, 0, shown, NULL, "required section missing (%s)", spec[i].desc);
    }
  }
  return DOLINE_OK;
}

static int cross_checks(parse_ctx *x)
{
  doline_case *c = x->c;
  const char *mode = gets_(c, "case", "mode");
  int needs_bem = mode && strcmp(mode, "dem");
  double H = getd(c, "domain", "height"), W = getd(c, "domain", "width");

  /* Materials: radius order. */
  char mats[512] = "";
  size_t mlen = 0;
  for (size_t j = 0; j < c->ns; j++) {
    const char *sec = c->s[j].name;
    if (strncmp(sec, "material.", 9))
      continue;
    if (mlen < sizeof mats)
      mlen += (size_t)snprintf(mats + mlen, sizeof mats - mlen, "%s%s", mlen ? ", " : "", sec + 9);
    double rmin = getd(c, sec, "radius_min"), rmax = getd(c, sec, "radius_max");
    if (!(rmin < rmax))
      return fail(x, DOLINE_ERANGE, line_of(c, sec, doline_case_has(c, sec, "radius_max") ? "radius_max" : "radius_min"),
                  sec, "radius_max", "%g m must be larger than radius_min = %g m; allowed: radius_min < radius_max",
                  rmax, rmin);
  }

  /* Layers: existing materials, ordered depths inside the box, covering 0..H. */
  layer_ref lay[64];
  size_t nl = 0;
  for (size_t j = 0; j < c->ns; j++) {
    const char *sec = c->s[j].name;
    if (strncmp(sec, "layer.", 6))
      continue;
    if (nl == sizeof lay / sizeof lay[0])
      return fail(x, DOLINE_EUNSUP, c->s[j].line, sec, NULL, "too many layers; allowed: at most 64");
    const char *mat = gets_(c, sec, "material");
    char msec[160];
    snprintf(msec, sizeof msec, "material.%s", mat ? mat : "");
    if (!find_section(c, msec)) {
      /* Closest material name, if any is close. */
      const char *best = NULL;
      size_t bestd = (size_t)-1;
      for (size_t q = 0; q < c->ns; q++)
        if (!strncmp(c->s[q].name, "material.", 9)) {
          size_t d = doline__edit_distance(mat ? mat : "", c->s[q].name + 9);
          if (d < bestd) {
            bestd = d;
            best = c->s[q].name + 9;
          }
        }
      char hint[96] = "";
      if (best && bestd <= 2)
        snprintf(hint, sizeof hint, " (did you mean '%s'?)", best);
      return fail(x, DOLINE_EPARSE, line_of(c, sec, "material"), sec, "material",
                  "no section [material.%s]%s; allowed: %s", mat ? mat : "", hint, mats);
    }
    double top = getd(c, sec, "top"), bot = getd(c, sec, "bottom");
    if (!(top < bot))
      return fail(x, DOLINE_ERANGE, line_of(c, sec, "bottom"), sec, "bottom",
                  "%g m must be deeper than top = %g m; allowed: top < bottom", bot, top);
    if (bot > H * (1 + 1e-12))
      return fail(x, DOLINE_ERANGE, line_of(c, sec, "bottom"), sec, "bottom",
                  "%.12g m is below the box bottom; allowed: bottom <= [domain] height = %.12g m", bot, H);
    if (needs_bem && (!doline_case_has(c, msec, "bem_modulus") || !doline_case_has(c, msec, "bem_poisson")))
      return fail(x, DOLINE_EPARSE, line_of(c, msec, "bem_modulus"), msec,
                  doline_case_has(c, msec, "bem_modulus") ? "bem_poisson" : "bem_modulus",
                  "required when [case] mode = %s (the BEM far field needs plane-strain E and nu); allowed: set both, or mode = dem",
                  mode);
    lay[nl].name = sec;
    lay[nl].top = top;
    lay[nl].bottom = bot;
    nl++;
  }
  qsort(lay, nl, sizeof lay[0], cmp_layer);
  double tol = 1e-9 * H; /* depths written in different units may differ by rounding */
  for (size_t i = 0; i < nl; i++) {
    double expect = i ? lay[i - 1].bottom : 0.0;
    if (fabs(lay[i].top - expect) > tol) {
      const char *what = lay[i].top > expect ? "leaves a gap" : "overlaps";
      return fail(x, DOLINE_ERANGE, line_of(c, lay[i].name, "top"), lay[i].name, "top",
                  "%g m %s %s; allowed: each layer starts where the one above ends (%g m), layers cover 0 to %g m",
                  lay[i].top, what, i ? "with the layer above" : "below the surface", expect, H);
    }
  }
  if (nl && fabs(lay[nl - 1].bottom - H) > tol)
    return fail(x, DOLINE_ERANGE, line_of(c, lay[nl - 1].name, "bottom"), lay[nl - 1].name, "bottom",
                "%g m leaves %g m to %g m without material; allowed: the deepest layer ends at [domain] height = %g m",
                lay[nl - 1].bottom, lay[nl - 1].bottom, H, H);

  /* Void inside the box; the patch inside the box and around the void in hybrid mode. */
  const char *shape = gets_(c, "void", "shape");
  double vd = getd(c, "void", "depth"), vr = getd(c, "void", "radius"), vx = getd(c, "void", "x");
  int circle = shape && !strcmp(shape, "circle");
  double vtop = circle ? vd - vr : vd, vbot = circle ? vd + vr : vd;
  if (circle && vtop <= 0)
    return fail(x, DOLINE_ERANGE, line_of(c, "void", "radius"), "void", "radius",
                "a circle of %g m at %g m depth cuts the surface; allowed: radius < depth", vr, vd);
  if (vbot >= H)
    return fail(x, DOLINE_ERANGE, line_of(c, "void", "depth"), "void", "depth",
                "%g m reaches the box bottom; allowed: inside [domain] height = %g m", vd, H);
  if (fabs(vx) + (circle ? vr : 0) >= W / 2)
    return fail(x, DOLINE_ERANGE, line_of(c, "void", "x"), "void", "x",
                "%g m puts the zone outside the box; allowed: |x| < [domain] width / 2 = %g m", vx, W / 2);
  if (mode && !strcmp(mode, "hybrid")) {
    double pw = getd(c, "patch", "width"), pd = getd(c, "patch", "depth");
    if (pw >= W)
      return fail(x, DOLINE_ERANGE, line_of(c, "patch", "width"), "patch", "width",
                  "%g m is not inside the box; allowed: width < [domain] width = %g m", pw, W);
    if (pd >= H)
      return fail(x, DOLINE_ERANGE, line_of(c, "patch", "depth"), "patch", "depth",
                  "%g m is not inside the box; allowed: depth < [domain] height = %g m", pd, H);
    if (vbot >= pd)
      return fail(x, DOLINE_ERANGE, line_of(c, "patch", "depth"), "patch", "depth",
                  "%g m does not contain the void (reaching %g m); allowed: depth > the void's lowest point", pd, vbot);
  }
  return DOLINE_OK;
}

/* ---------------------------------------------------------------- entry points */

static int parse_text(doline_case *c, const char *name, const int *map, size_t nmap)
{
  parse_ctx x = {0};
  x.c = c;
  x.name = name;
  x.pos = c->text;
  x.map = map;
  x.nmap = nmap;
  size_t n = strlen(c->text);
  long bad = binary_offset((const unsigned char *)c->text, n);
  if (bad >= 0)
    return fail(&x, DOLINE_EPARSE, map_line(&x, line_of_offset(c->text, (size_t)bad)), NULL, NULL,
                "binary data (byte 0x%02x at offset %ld): not a text case file; allowed: UTF-8 text",
                (unsigned char)c->text[bad], bad);
  int rc = ini_parse_stream(reader, &x, handler, &x);
  if (x.err)
    return x.err;
  if (rc == -2)
    return fail(&x, DOLINE_ENOMEM, 0, NULL, NULL, "out of memory in the INI parser");
  if (rc != 0) /* a syntax error our reader did not foresee */
    return fail(&x, DOLINE_EPARSE, map_line(&x, rc), NULL, NULL, "syntax error; allowed: [section] headers, key = value lines, comments");
  if (c->ns == 0 && c->ne == 0)
    return fail(&x, DOLINE_EPARSE, 0, NULL, NULL,
                "empty case file (no sections, no keys); allowed: see `doline config --defaults`");
  if (required_sections(&x) || fill_defaults(&x))
    return x.err;
  if (cross_checks(&x))
    return x.err;
  return DOLINE_OK;
}

static int make_case(const char *name, const char *dir, doline_case **out)
{
  doline_case *c = calloc(1, sizeof *c);
  if (!c || !(c->path = dup_str(name)) || !(c->dir = dup_str(dir))) {
    doline_case_destroy(c);
    return doline_error(DOLINE_ENOMEM, "%s: out of memory", name);
  }
  *out = c;
  return DOLINE_OK;
}

int doline_case_parse_string(const char *text, const char *name, doline_case **out)
{
  return doline_case_parse_string_at(text, name, NULL, out);
}

int doline_case_parse_string_at(const char *text, const char *name, const char *dir,
                                doline_case **out)
{
  return doline_case_parse_string_map(text, name, dir, NULL, 0, 0, out);
}

int doline_case_parse_string_map(const char *text, const char *name, const char *dir, const int *line_map,
                                 size_t nlines, int flags, doline_case **out)
{
  if (!out)
    return doline_error(DOLINE_EINVAL, "case: NULL output handle");
  *out = NULL;
  if (!text)
    return doline_error(DOLINE_EINVAL, "case: NULL text");
  if (!name)
    name = "(string)";
  if (!dir || !*dir)
    dir = ".";
  doline_case *c = NULL;
  int rc = make_case(name, dir, &c);
  if (rc)
    return rc;
  if (!(c->text = dup_str(text))) {
    doline_case_destroy(c);
    return doline_error(DOLINE_ENOMEM, "%s: out of memory", name);
  }
  c->paths_unchecked = (flags & DOLINE_CASE_PATHS_UNCHECKED) != 0;
  rc = parse_text(c, name, line_map, nlines);
  if (rc) {
    doline_case_destroy(c);
    return rc;
  }
  *out = c;
  return DOLINE_OK;
}

int doline_case_load(const char *path, doline_case **out)
{
  if (!out)
    return doline_error(DOLINE_EINVAL, "case: NULL output handle");
  *out = NULL;
  if (!path || !*path)
    return doline_error(DOLINE_EINVAL, "case: empty file name");
  FILE *f = fopen(path, "rb");
  if (!f)
    return doline_error(DOLINE_EIO, "%s: cannot open the case file: %s", path, strerror(errno));
  struct stat st;
  if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
    fclose(f);
    return doline_error(DOLINE_EIO, "%s: cannot read the case file: %s", path, strerror(EISDIR));
  }
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  if (!buf) {
    fclose(f);
    return doline_error(DOLINE_ENOMEM, "%s: out of memory", path);
  }
  for (;;) {
    if (n + 1 >= cap) {
      if (cap >= MAX_CASE_BYTES) {
        free(buf);
        fclose(f);
        return doline_error(DOLINE_EPARSE, "%s: too large for a case file; allowed: at most %u bytes",
                            path, MAX_CASE_BYTES);
      }
      char *nb = realloc(buf, cap * 2);
      if (!nb) {
        free(buf);
        fclose(f);
        return doline_error(DOLINE_ENOMEM, "%s: out of memory", path);
      }
      buf = nb;
      cap *= 2;
    }
    size_t got = fread(buf + n, 1, cap - 1 - n, f);
    n += got;
    if (got == 0)
      break;
  }
  int rerr = ferror(f) ? errno : 0;
  fclose(f);
  if (rerr) {
    free(buf);
    return doline_error(DOLINE_EIO, "%s: cannot read the case file: %s", path, strerror(rerr));
  }
  buf[n] = '\0';
  /* An embedded NUL would end the text early: report it as binary data right here. */
  if (memchr(buf, '\0', n)) {
    size_t off = (size_t)((char *)memchr(buf, '\0', n) - buf);
    long earlier = binary_offset((const unsigned char *)buf, off); /* report the first bad byte */
    if (earlier >= 0)
      off = (size_t)earlier;
    int line = line_of_offset(buf, off);
    unsigned byte = (unsigned char)buf[off];
    free(buf);
    return doline_error(DOLINE_EPARSE,
                        "%s:%d: binary data (byte 0x%02x at offset %zu): not a text case file; allowed: UTF-8 text",
                        path, line, byte, off);
  }
  const char *slash = strrchr(path, '/');
  char *dir = slash ? dup_n(path, slash == path ? 1 : (size_t)(slash - path)) : dup_str(".");
  doline_case *c = NULL;
  int rc = dir ? make_case(path, dir, &c) : doline_error(DOLINE_ENOMEM, "%s: out of memory", path);
  free(dir);
  if (rc) {
    free(buf);
    return rc;
  }
  c->text = buf;
  rc = parse_text(c, path, NULL, 0);
  if (rc) {
    doline_case_destroy(c);
    return rc;
  }
  *out = c;
  return DOLINE_OK;
}
