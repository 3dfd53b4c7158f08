/* Internals shared by io/case_*.c (not installed). */
#ifndef DOLINE_CASE_INTERNAL_H
#define DOLINE_CASE_INTERNAL_H

#include <stddef.h>

#include "doline/case.h"

/* "a length", "a pressure", ... for the SI unit of a key. */
const char *doline__dimension_name(const char *dim);

/* Comma-separated accepted suffixes of a dimension ("m, mm, cm, km, um"). */
void doline__unit_list(const char *dim, char *buf, size_t size);

/* Factor of suffix sym for dimension dim; 1 when found, 0 when not. */
int doline__unit_factor(const char *dim, const char *sym, double *factor);

/* Units of dim with a factor other than used_factor (one per distinct factor): the
 * candidates of a "did you mean" hint. Returns how many were stored (at most max). */
size_t doline__unit_alternatives(const char *dim, double used_factor, const char **syms,
                                 double *factors, size_t max);

/* Formats "unit 'm' is a length, expected a pressure; allowed: Pa, ..." into buf. */
int doline__unit_error(const char *sym, const char *dim, char *buf, size_t size);

/* Edit distance of two short names (for "did you mean"). */
size_t doline__edit_distance(const char *a, const char *b);

/* "0 m < radius_min <= 50 m" for a numeric key. */
void doline__range_text(const doline_key_spec *k, char *buf, size_t size);

/* "allowed: ..." text of any key: range and units, enum words, booleans, ... */
void doline__allowed_text(const doline_key_spec *k, char *buf, size_t size);

/* Does section name `sec` ("material.mud") match the schema name `pattern` ("material.*")? */
int doline__section_matches(const char *pattern, const char *sec);


/* ---------------------------------------------------------------- the parsed case */

typedef struct case_entry {
  char *section;               /* concrete: "material.mud" */
  const doline_key_spec *spec; /* its schema row */
  char *raw;                   /* value text as written (or the default text) */
  int line;                    /* 0 for a default */
  int explicit_;               /* set in the file (1) or filled from the default (0) */
  double d;                    /* DOUBLE (SI) */
  long long i;                 /* INT */
  int b;                       /* BOOL */
  char *s;                     /* STRING, ENUM (canonical word), PATH (resolved) */
} case_entry;

typedef struct case_section {
  char *name;
  int line;
} case_section;

struct doline_case {
  char *path;  /* as given to load (or the name of parse_string) */
  char *dir;   /* directory relative paths are resolved against */
  char *text;  /* the full file text */
  case_entry *e;
  size_t ne, cap_e;
  case_section *s;
  size_t ns, cap_s;
  int paths_unchecked; /* DOLINE_CASE_PATHS_UNCHECKED: paths resolved, not required to exist */
};

/* Entry of section/key, or NULL. */
const case_entry *doline__case_find(const doline_case *c, const char *section, const char *key);

#endif
