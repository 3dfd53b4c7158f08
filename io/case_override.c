/* Text-level overrides of case files (doline/case.h): the overridden text goes through the
 * same parser and checks as a file, and it is what a run file stores as its case text. */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include "doline/case.h"

static int name_ok(const char *s)
{
  if (!s || !*s)
    return 0;
  for (; *s; s++)
    if (!(isalnum((unsigned char)*s) || *s == '_' || *s == '-' || *s == '.'))
      return 0;
  return 1;
}

/* [a, b) trimmed of blanks. */
static void trim(const char **a, const char **b)
{
  while (*a < *b && (**a == ' ' || **a == '\t' || **a == '\r'))
    (*a)++;
  while (*b > *a && ((*b)[-1] == ' ' || (*b)[-1] == '\t' || (*b)[-1] == '\r'))
    (*b)--;
}

/* End of the content of line [p, eol): before a comment (';' or '#' at the start or after
 * a blank), as the parser cuts it. */
static const char *content_end(const char *p, const char *eol)
{
  for (const char *q = p; q < eol; q++)
    if ((*q == ';' || *q == '#') && (q == p || q[-1] == ' ' || q[-1] == '\t'))
      return q;
  return eol;
}

/* *where: 0 when the key's line was replaced in place, the 1-based line of the inserted key
 * line, or -1 when a new section was appended. */
static int override_at(const char *text, const char *section, const char *key, const char *value, char **out,
                       long *where);

int doline_case_text_override(const char *text, const char *section, const char *key,
                              const char *value, char **out)
{
  long where = 0;
  return override_at(text, section, key, value, out, &where);
}

/* Lines as the parser reads them: one per newline, and a last one without it. */
static size_t count_lines(const char *t)
{
  size_t n = 0;
  for (const char *p = t; *p; p++)
    n += *p == '\n';
  size_t len = strlen(t);
  return n + (len && t[len - 1] != '\n');
}

int doline_case_text_override_map(const char *text, const char *section, const char *key, const char *value,
                                  char **out, int **line_map, size_t *nlines)
{
  if (!line_map || !nlines)
    return doline_error(DOLINE_EINVAL, "case override: NULL line map");
  long where = 0;
  int rc = override_at(text, section, key, value, out, &where);
  if (rc)
    return rc;
  const size_t nold = count_lines(text), nnew = count_lines(*out);
  int *m = malloc((nnew ? nnew : 1) * sizeof *m);
  if (!m) {
    free(*out);
    *out = NULL;
    return doline_error(DOLINE_ENOMEM, "case override: out of memory");
  }
  /* the old text's map, identity when it has none */
  const int *old = *line_map && *nlines == nold ? *line_map : NULL;
  for (size_t i = 0, j = 0; i < nnew; i++) {
    if (where > 0 && i + 1 == (size_t)where) { /* the inserted line stands for its section's header */
      m[i] = i ? m[i - 1] : 0;
      continue;
    }
    if (j < nold) {
      m[i] = old ? old[j] : (int)(j + 1);
      j++;
    } else {
      m[i] = 0; /* an appended section: not in the file */
    }
  }
  free(*line_map);
  *line_map = m;
  *nlines = nnew;
  return DOLINE_OK;
}

static int override_at(const char *text, const char *section, const char *key, const char *value, char **out,
                       long *where)
{
  *where = 0;
  if (!out)
    return doline_error(DOLINE_EINVAL, "case override: NULL output");
  *out = NULL;
  if (!text || !value)
    return doline_error(DOLINE_EINVAL, "case override: NULL text or value");
  if (!name_ok(section) || !name_ok(key))
    return doline_error(DOLINE_EINVAL, "case override: '[%s] %s' is not a valid section and key name",
                        section ? section : "", key ? key : "");
  if (strchr(value, '\n') || strchr(value, '\r'))
    return doline_error(DOLINE_EINVAL, "case override: [%s] %s: the value holds a line break", section, key);
  /* the parser would cut the value there, as it cuts a file's comments ("run #2" became "run") */
  {
    const char *v = value;
    while (*v == ' ' || *v == '\t')
      v++;
    const char *c = content_end(v, v + strlen(v));
    if (*c)
      return doline_error(DOLINE_EINVAL, "case override: [%s] %s = '%s': '%c' %s starts a comment, which would cut "
                          "the value; allowed: a value without ';' or '#' at its start or after a blank",
                          section, key, value, *c, c == v ? "at the start" : "after a blank");
  }

  size_t nsec = strlen(section), nkey = strlen(key);
  const char *cur = NULL, *cur_end = NULL; /* current section name */
  const char *replace_a = NULL, *replace_b = NULL; /* the whole line to replace */
  const char *insert_at = NULL;                    /* start of the line after the header */
  for (const char *p = text; *p;) {
    const char *eol = strchr(p, '\n');
    const char *next = eol ? eol + 1 : p + strlen(p);
    if (!eol)
      eol = next;
    const char *a = p, *b = content_end(p, eol);
    trim(&a, &b);
    if (a < b && *a == '[') {
      const char *close = memchr(a, ']', (size_t)(b - a));
      if (close) {
        cur = a + 1;
        cur_end = close;
        trim(&cur, &cur_end);
        if (!insert_at && (size_t)(cur_end - cur) == nsec && !strncmp(cur, section, nsec))
          insert_at = next;
      }
    } else if (a < b && cur && (size_t)(cur_end - cur) == nsec && !strncmp(cur, section, nsec)) {
      const char *k = a, *ke = a + strcspn(a, "=:");
      if (ke < b) {
        trim(&k, &ke);
        if ((size_t)(ke - k) == nkey && !strncmp(k, key, nkey) && !replace_a) {
          replace_a = p;
          replace_b = eol;
        }
      }
    }
    p = next;
  }

  size_t nt = strlen(text), nv = strlen(value);
  size_t cap = nt + nsec + nkey + nv + 64;
  char *s = malloc(cap);
  if (!s)
    return doline_error(DOLINE_ENOMEM, "case override: out of memory");
  size_t n = 0;
  if (replace_a) {
    memcpy(s, text, (size_t)(replace_a - text));
    n = (size_t)(replace_a - text);
    n += (size_t)snprintf(s + n, cap - n, "%s = %s", key, value);
    size_t rest = nt - (size_t)(replace_b - text);
    memcpy(s + n, replace_b, rest + 1);
  } else if (insert_at) {
    size_t head = (size_t)(insert_at - text);
    memcpy(s, text, head);
    n = head;
    if (n && s[n - 1] != '\n')
      s[n++] = '\n';
    *where = 1;
    for (size_t q = 0; q < n; q++)
      *where += s[q] == '\n';
    n += (size_t)snprintf(s + n, cap - n, "%s = %s\n", key, value);
    memcpy(s + n, insert_at, nt - head + 1);
  } else {
    memcpy(s, text, nt);
    n = nt;
    if (n && s[n - 1] != '\n')
      s[n++] = '\n';
    snprintf(s + n, cap - n, "\n[%s]\n%s = %s\n", section, key, value);
    *where = -1;
  }
  *out = s;
  return DOLINE_OK;
}
