/* doline/case.h: case files (INI, read through libinih) checked against a declared schema.
 *
 * A case file has one section per concern: [case], [domain], [material.NAME] (any NAME),
 * [layer.NAME], [patch], [void], [equilibrium], [output]. Every key has a type, an SI unit,
 * an allowed range and either a default or "required"; `doline config --defaults` prints
 * the whole schema as a commented case file. The schema is one table, io/case_schema.c:
 * a module that needs a new key adds a row there.
 *
 * Values: numbers may carry a unit suffix of the key's dimension, converted to SI
 * ("5 GPa", "320 mm", "30 deg", "5 %"); a number without suffix is in the key's unit.
 * Comments start with ';' or '#' at the start of a line or after whitespace.
 * Relative paths are relative to the directory of the case file.
 *
 * Errors: loading stops at the first problem and records one line (doline_errmsg()):
 *   FILE:LINE: [section] key: what is wrong; allowed: ...
 * (no LINE where none applies, e.g. a missing section), with a suggestion for misspelt
 * keys and sections and for numbers that look like a unit slip ("did you mean 320 mm?").
 * Status codes: DOLINE_EIO (cannot read), DOLINE_EPARSE (syntax, unknown or duplicate names,
 * bad values, missing keys), DOLINE_ERANGE (value outside its range or cross-key check). */
#ifndef DOLINE_CASE_H
#define DOLINE_CASE_H

#include <stddef.h>
#include <stdio.h>

#include "doline/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- schema */

typedef enum doline_key_type {
  DOLINE_KEY_DOUBLE,   /* real number, optional unit suffix */
  DOLINE_KEY_INT,      /* integer (64-bit), no unit */
  DOLINE_KEY_BOOL,     /* true/false, yes/no, on/off, 1/0 */
  DOLINE_KEY_STRING,   /* free text (leading/trailing blanks removed) */
  DOLINE_KEY_ENUM,     /* one word of `choices` ("a|b|c"), case-insensitive */
  DOLINE_KEY_PATH_IN,  /* path of an existing file or directory */
  DOLINE_KEY_PATH_OUT  /* path to be created; its parent directory must exist */
} doline_key_type;

/* Flags of a key. */
enum {
  DOLINE_KEY_REQUIRED = 1u << 0, /* no default: the key must be given */
  DOLINE_KEY_MIN_OPEN = 1u << 1, /* value > min (default: >= min) */
  DOLINE_KEY_MAX_OPEN = 1u << 2, /* value < max (default: <= max) */
  DOLINE_KEY_NO_MIN = 1u << 3,   /* no lower bound */
  DOLINE_KEY_NO_MAX = 1u << 4,   /* no upper bound */
  DOLINE_KEY_OPTIONAL = 1u << 5  /* neither default nor required: test with doline_case_has */
};

typedef struct doline_key_spec {
  const char *section; /* "case", or "material.*" for every [material.NAME] */
  const char *key;
  doline_key_type type;
  const char *unit;    /* numeric keys: "m", "Pa", "kg/m^3", "m/s^2", "s", "deg", "m^2",
                          "m^3", "1" (dimensionless); "" otherwise */
  double min, max;     /* allowed range in `unit` (numeric keys), see flags */
  unsigned flags;
  const char *def;     /* default as it would be written in the file; NULL if none */
  const char *choices; /* enum words separated by '|' */
  const char *desc;    /* one line, with the paper's symbol and source of the default */
} doline_key_spec;

typedef struct doline_section_spec {
  const char *name;    /* "case", or "material.*" (any name after the dot) */
  int required;        /* at least one such section must be present */
  const char *desc;
} doline_section_spec;

/* The schema tables (static, never freed). *n receives the number of rows. */
const doline_key_spec *doline_case_schema(size_t *n);
const doline_section_spec *doline_case_sections_schema(size_t *n);

/* The row of section/key; section may be concrete ("material.mud"). NULL when unknown. */
const doline_key_spec *doline_case_key_spec(const char *section, const char *key);

/* Writes every section and key as a valid case file whose values are the defaults
 * (required keys commented out), each preceded by a comment with type, unit, range and
 * description. Returns DOLINE_EIO on a write error. */
int doline_case_print_defaults(FILE *out);

/* ---------------------------------------------------------------- units */

/* Converts `value` given in `unit` (a suffix such as "mm", "GPa", "deg", "%") to the SI unit
 * `dimension` of a key ("m", "Pa", ...). DOLINE_EPARSE when the unit is unknown or of
 * another dimension (the message names the expected units). */
int doline_unit_convert(double value, const char *unit, const char *dimension, double *si);

/* ---------------------------------------------------------------- parsed cases */

typedef struct doline_case doline_case;

/* Reads and checks the case file at path. On success *out owns everything and must be
 * freed with doline_case_destroy; on failure *out is NULL and doline_errmsg() holds the
 * one-line message. */
int doline_case_load(const char *path, doline_case **out);

/* The same for text held in memory; `name` stands for the file name in messages and
 * relative paths are taken relative to the current directory. */
int doline_case_parse_string(const char *text, const char *name, doline_case **out);

/* The same with relative paths taken relative to dir (NULL: the current directory), as if
 * the text had been read from a file in dir: for case texts derived from a file (overrides). */
int doline_case_parse_string_at(const char *text, const char *name, const char *dir,
                                doline_case **out);
/* As doline_case_parse_string_at, with messages and doline_case_line giving line_map[L - 1]
 * for line L of text (see doline_case_text_override_map; NULL: the text's own numbers).
 * flags: DOLINE_CASE_PATHS_UNCHECKED resolves path keys without requiring them (or their
 * parent directory) to exist: a stored run's case read again elsewhere or later. */
#define DOLINE_CASE_PATHS_UNCHECKED 1
int doline_case_parse_string_map(const char *text, const char *name, const char *dir, const int *line_map,
                                 size_t nlines, int flags, doline_case **out);

/* Text overrides (ensembles, `doline run --set`): *out receives a malloc'ed copy of text in
 * which key of [section] has the raw value `value` (as it would be written in the file, units
 * allowed). An existing `key = ...` line of the section is replaced in place (so line numbers
 * of messages stay those of the file); otherwise the line is inserted right after the
 * section header, or a new section is appended at the end. The result is not validated:
 * parse it. DOLINE_EINVAL for names with characters a case file cannot hold, or a value with
 * a newline or a comment character (';' or '#' at its start or after a blank: the parser
 * would cut it there). An inserted line moves the file's later lines down by one in the
 * parsed text's messages; doline_case_text_override_map keeps the file's numbers. */
int doline_case_text_override(const char *text, const char *section, const char *key,
                              const char *value, char **out);
/* The same, keeping line numbers the file's: *line_map (malloc'ed; NULL on the first call: the
 * text's own lines) maps each line of *out to the line of the original file it came from, an
 * inserted key line to its section's header, an appended section's lines to 0; *nlines is the
 * number of lines of *out. doline_case_parse_string_map reports the file's lines with it. */
int doline_case_text_override_map(const char *text, const char *section, const char *key, const char *value,
                                  char **out, int **line_map, size_t *nlines);

void doline_case_destroy(doline_case *c);

/* Typed getters. section is concrete ("material.mud"); the default applies when the key is
 * absent. Numbers come back in the key's SI unit (angles in degrees, as the schema says).
 * DOLINE_EINVAL for a key the schema does not have, a type mismatch, a section of the
 * "NAME.*" kind not in the file, or an OPTIONAL key that is not set. */
int doline_case_get_double(const doline_case *c, const char *section, const char *key, double *v);
int doline_case_get_int(const doline_case *c, const char *section, const char *key, long long *v);
int doline_case_get_bool(const doline_case *c, const char *section, const char *key, int *v);
/* STRING, ENUM (the canonical word of the schema) and PATH keys (resolved against the case
 * file's directory). The string belongs to the case (or the schema) and lives as long as c. */
int doline_case_get_string(const doline_case *c, const char *section, const char *key,
                           const char **v);

/* 1 when the file sets section/key explicitly, 0 otherwise. */
int doline_case_has(const doline_case *c, const char *section, const char *key);

/* 1 when the file has the section, 0 otherwise. */
int doline_case_has_section(const doline_case *c, const char *section);

/* Line of the key in the file (of its section header when the key is not set; 0 if neither). */
int doline_case_line(const doline_case *c, const char *section, const char *key);

/* Sections whose name starts with prefix ("material." for all materials, "" for all), in
 * file order: the count, and the i-th full name ("material.mud"; NULL when i is too big). */
size_t doline_case_section_count(const doline_case *c, const char *prefix);
const char *doline_case_section_name(const doline_case *c, const char *prefix, size_t i);

/* The file's full text (for the HDF5 "case" attribute) and the path it was read from. */
const char *doline_case_text(const doline_case *c);
const char *doline_case_path(const doline_case *c);

#ifdef __cplusplus
}
#endif
#endif
