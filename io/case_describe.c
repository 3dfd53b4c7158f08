/* Schema look-ups and the human-readable texts of keys: ranges, "allowed: ..." and
 * `doline config --defaults` (doline/case.h). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <string.h>

#include "case_internal.h"

int doline__section_matches(const char *pattern, const char *sec)
{
  size_t n = strlen(pattern);
  if (n >= 2 && pattern[n - 1] == '*' && pattern[n - 2] == '.')
    return !strncmp(pattern, sec, n - 1) && sec[n - 1] != '\0';
  return !strcmp(pattern, sec);
}

const doline_key_spec *doline_case_key_spec(const char *section, const char *key)
{
  if (!section || !key)
    return NULL;
  size_t n;
  const doline_key_spec *k = doline_case_schema(&n);
  for (size_t i = 0; i < n; i++)
    if (!strcmp(k[i].key, key) && doline__section_matches(k[i].section, section))
      return &k[i];
  return NULL;
}

size_t doline__edit_distance(const char *a, const char *b)
{
  /* Levenshtein distance with two rows; names longer than 63 characters are cut. */
  size_t la = strlen(a), lb = strlen(b);
  if (la > 63)
    la = 63;
  if (lb > 63)
    lb = 63;
  size_t prev[64], cur[64];
  for (size_t j = 0; j <= lb; j++)
    prev[j] = j;
  for (size_t i = 1; i <= la; i++) {
    cur[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t sub = prev[j - 1] + (a[i - 1] != b[j - 1]);
      size_t del = prev[j] + 1, ins = cur[j - 1] + 1;
      cur[j] = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
    }
    memcpy(prev, cur, (lb + 1) * sizeof prev[0]);
  }
  return prev[lb];
}

static const char *unit_or_blank(const doline_key_spec *k)
{
  return strcmp(k->unit, "1") ? k->unit : "";
}

void doline__range_text(const doline_key_spec *k, char *buf, size_t size)
{
  const char *u = unit_or_blank(k);
  const char *sp = *u ? " " : "";
  int lo = !(k->flags & DOLINE_KEY_NO_MIN), hi = !(k->flags & DOLINE_KEY_NO_MAX);
  const char *lo_op = (k->flags & DOLINE_KEY_MIN_OPEN) ? "<" : "<=";
  const char *hi_op = (k->flags & DOLINE_KEY_MAX_OPEN) ? "<" : "<=";
  if (lo && hi)
    snprintf(buf, size, "%.10g%s%s %s %s %s %.10g%s%s", k->min, sp, u, lo_op, k->key, hi_op, k->max, sp, u);
  else if (lo)
    snprintf(buf, size, "%s %s %.10g%s%s", k->key, (k->flags & DOLINE_KEY_MIN_OPEN) ? ">" : ">=",
             k->min, sp, u);
  else if (hi)
    snprintf(buf, size, "%s %s %.10g%s%s", k->key, hi_op, k->max, sp, u);
  else
    snprintf(buf, size, "any number");
}

static const char *type_name(doline_key_type t)
{
  switch (t) {
  case DOLINE_KEY_DOUBLE: return "number";
  case DOLINE_KEY_INT: return "integer";
  case DOLINE_KEY_BOOL: return "boolean";
  case DOLINE_KEY_STRING: return "text";
  case DOLINE_KEY_ENUM: return "word";
  case DOLINE_KEY_PATH_IN: return "path of an existing file";
  case DOLINE_KEY_PATH_OUT: return "path to create";
  }
  return "?";
}

void doline__allowed_text(const doline_key_spec *k, char *buf, size_t size)
{
  char range[160], list[160];
  switch (k->type) {
  case DOLINE_KEY_DOUBLE:
    doline__range_text(k, range, sizeof range);
    doline__unit_list(k->unit, list, sizeof list);
    if (!strcmp(k->unit, "1"))
      snprintf(buf, size, "%s (dimensionless; or in %%)", range);
    else
      snprintf(buf, size, "%s (units: %s)", range, list);
    break;
  case DOLINE_KEY_INT:
    doline__range_text(k, range, sizeof range);
    snprintf(buf, size, "an integer, %s", range);
    break;
  case DOLINE_KEY_BOOL: snprintf(buf, size, "true or false (yes/no, on/off, 1/0)"); break;
  case DOLINE_KEY_ENUM: {
    /* "a|b|c" -> "a, b, c" */
    size_t n = 0;
    for (const char *c = k->choices; *c && n + 3 < size; c++) {
      if (*c == '|') {
        buf[n++] = ',';
        buf[n++] = ' ';
      } else {
        buf[n++] = *c;
      }
    }
    buf[n] = '\0';
    break;
  }
  case DOLINE_KEY_STRING: snprintf(buf, size, "text"); break;
  case DOLINE_KEY_PATH_IN: snprintf(buf, size, "the path of an existing file or directory"); break;
  case DOLINE_KEY_PATH_OUT: snprintf(buf, size, "a path whose parent directory exists"); break;
  }
}

int doline_case_print_defaults(FILE *out)
{
  size_t nk, ns;
  const doline_key_spec *k = doline_case_schema(&nk);
  const doline_section_spec *s = doline_case_sections_schema(&ns);
  fprintf(out,
          "; doline case file: every section and key with its default (`doline config --defaults`).\n"
          "; SI units; a number may carry a unit suffix of the key's dimension (5 GPa, 320 mm,\n"
          "; 30 deg, 5 %%). Required keys have no default and are commented out here.\n"
          "; Sections written [material.*] and [layer.*] stand for any name: [material.mud].\n");
  for (size_t i = 0; i < ns; i++) {
    size_t len = strlen(s[i].name);
    int wild = len > 2 && s[i].name[len - 1] == '*';
    fprintf(out, "\n; %s%s\n[%.*s%s]\n", s[i].desc, s[i].required ? " (required section)" : "",
            (int)(wild ? len - 1 : len), s[i].name, wild ? "NAME" : "");
    for (size_t j = 0; j < nk; j++) {
      if (strcmp(k[j].section, s[i].name))
        continue;
      char allowed[256];
      doline__allowed_text(&k[j], allowed, sizeof allowed);
      const char *what = (k[j].flags & DOLINE_KEY_REQUIRED)   ? "required"
                         : (k[j].flags & DOLINE_KEY_OPTIONAL) ? "optional, no default"
                         : (k[j].def && !*k[j].def)           ? "default \"\""
                                                              : "default";
      fprintf(out, "; %s: %s\n", k[j].key, k[j].desc);
      if (*k[j].unit && strcmp(k[j].unit, "1"))
        fprintf(out, ";   %s in %s, %s%s%s; allowed: %s\n", type_name(k[j].type), k[j].unit, what,
                k[j].def && *k[j].def ? " " : "", k[j].def ? k[j].def : "", allowed);
      else
        fprintf(out, ";   %s, %s%s%s; allowed: %s\n", type_name(k[j].type), what,
                k[j].def && *k[j].def ? " " : "", k[j].def ? k[j].def : "", allowed);
      if (k[j].def && !(k[j].flags & (DOLINE_KEY_REQUIRED | DOLINE_KEY_OPTIONAL)))
        fprintf(out, "%s =%s%s\n", k[j].key, *k[j].def ? " " : "", k[j].def);
      else
        fprintf(out, ";%s =\n", k[j].key);
    }
  }
  fflush(out);
  if (ferror(out))
    return doline_error(DOLINE_EIO, "writing the defaults failed");
  return DOLINE_OK;
}
