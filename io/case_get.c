/* Typed getters of a parsed case (doline/case.h). Defaults were filled in at load time, so
 * a getter is a look-up plus a type check. */
#include <string.h>

#include "case_internal.h"

static int lookup(const doline_case *c, const char *section, const char *key, doline_key_type want,
                  const case_entry **out)
{
  if (!c || !section || !key)
    return doline_error(DOLINE_EINVAL, "case getter: NULL argument");
  const doline_key_spec *k = doline_case_key_spec(section, key);
  if (!k)
    return doline_error(DOLINE_EINVAL, "case: [%s] %s is not in the schema", section, key);
  int ok = k->type == want || (want == DOLINE_KEY_STRING && (k->type == DOLINE_KEY_ENUM ||
                                                            k->type == DOLINE_KEY_PATH_IN ||
                                                            k->type == DOLINE_KEY_PATH_OUT));
  if (!ok)
    return doline_error(DOLINE_EINVAL, "case: [%s] %s is not of the requested type", section, key);
  const case_entry *e = doline__case_find(c, section, key);
  if (!e) {
    if (strchr(k->section, '*') && !doline_case_has_section(c, section))
      return doline_error(DOLINE_EINVAL, "%s: no section [%s]", c->path, section);
    return doline_error(DOLINE_EINVAL, "%s: [%s] %s is not set and has no default", c->path, section,
                        key);
  }
  *out = e;
  return DOLINE_OK;
}

int doline_case_get_double(const doline_case *c, const char *section, const char *key, double *v)
{
  const case_entry *e = NULL;
  int rc = lookup(c, section, key, DOLINE_KEY_DOUBLE, &e);
  if (!rc && v)
    *v = e->d;
  return rc;
}

int doline_case_get_int(const doline_case *c, const char *section, const char *key, long long *v)
{
  const case_entry *e = NULL;
  int rc = lookup(c, section, key, DOLINE_KEY_INT, &e);
  if (!rc && v)
    *v = e->i;
  return rc;
}

int doline_case_get_bool(const doline_case *c, const char *section, const char *key, int *v)
{
  const case_entry *e = NULL;
  int rc = lookup(c, section, key, DOLINE_KEY_BOOL, &e);
  if (!rc && v)
    *v = e->b;
  return rc;
}

int doline_case_get_string(const doline_case *c, const char *section, const char *key,
                           const char **v)
{
  const case_entry *e = NULL;
  int rc = lookup(c, section, key, DOLINE_KEY_STRING, &e);
  if (!rc && v)
    *v = e->s;
  return rc;
}

int doline_case_has(const doline_case *c, const char *section, const char *key)
{
  if (!c || !section || !key)
    return 0;
  const case_entry *e = doline__case_find(c, section, key);
  return e && e->explicit_;
}

int doline_case_has_section(const doline_case *c, const char *section)
{
  if (!c || !section)
    return 0;
  for (size_t i = 0; i < c->ns; i++)
    if (!strcmp(c->s[i].name, section))
      return 1;
  return 0;
}

int doline_case_line(const doline_case *c, const char *section, const char *key)
{
  if (!c || !section)
    return 0;
  const case_entry *e = key ? doline__case_find(c, section, key) : NULL;
  if (e && e->line)
    return e->line;
  for (size_t i = 0; i < c->ns; i++)
    if (!strcmp(c->s[i].name, section))
      return c->s[i].line;
  return 0;
}

size_t doline_case_section_count(const doline_case *c, const char *prefix)
{
  if (!c)
    return 0;
  size_t n = 0, pl = prefix ? strlen(prefix) : 0;
  for (size_t i = 0; i < c->ns; i++)
    n += !pl || !strncmp(c->s[i].name, prefix, pl);
  return n;
}

const char *doline_case_section_name(const doline_case *c, const char *prefix, size_t i)
{
  if (!c)
    return NULL;
  size_t pl = prefix ? strlen(prefix) : 0;
  for (size_t j = 0; j < c->ns; j++)
    if (!pl || !strncmp(c->s[j].name, prefix, pl)) {
      if (i == 0)
        return c->s[j].name;
      i--;
    }
  return NULL;
}

const char *doline_case_text(const doline_case *c) { return c ? c->text : NULL; }

const char *doline_case_path(const doline_case *c) { return c ? c->path : NULL; }
