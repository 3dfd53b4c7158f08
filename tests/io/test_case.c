/* Case files: unit conversion, the schema's own consistency, a full case read back through
 * the typed getters (values given in mixed units come back in SI, defaults fill the rest),
 * `doline config --defaults` output parsing back to the defaults, and error messages. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "doline/case.h"

static double conv(double v, const char *unit, const char *dim)
{
  double si = NAN;
  if (doline_unit_convert(v, unit, dim, &si))
    return NAN;
  return si;
}

static double getd(const doline_case *c, const char *sec, const char *key)
{
  double v = NAN;
  if (doline_case_get_double(c, sec, key, &v))
    fprintf(stderr, "get [%s] %s: %s\n", sec, key, doline_errmsg());
  return v;
}

static const char *gets_(const doline_case *c, const char *sec, const char *key)
{
  const char *v = NULL;
  if (doline_case_get_string(c, sec, key, &v))
    fprintf(stderr, "get [%s] %s: %s\n", sec, key, doline_errmsg());
  return v ? v : "";
}

/* Replaces every occurrence of `from` in *s by `to` (s is malloc'ed). */
static void replace(char **s, const char *from, const char *to)
{
  char *p;
  while ((p = strstr(*s, from))) {
    size_t a = (size_t)(p - *s), lf = strlen(from), lt = strlen(to), n = strlen(*s);
    char *r = malloc(n - lf + lt + 1);
    memcpy(r, *s, a);
    memcpy(r + a, to, lt);
    memcpy(r + a + lt, p + lf, n - a - lf + 1);
    free(*s);
    *s = r;
  }
}

/* Parses text and returns the status; the message is left in doline_errmsg(). */
static int parse(const char *text)
{
  doline_case *c = NULL;
  int rc = doline_case_parse_string(text, "t.ini", &c);
  CHECK((rc == DOLINE_OK) == (c != NULL));
  doline_case_destroy(c);
  return rc;
}

#define BASE                                                                         \
  "[case]\nname = t\nmode = dem\n[material.m]\ndensity = 2000\ncontact_modulus = 1 GPa\n" \
  "bond_modulus = 1 GPa\ntensile_strength = 1 MPa\ncohesion = 1 MPa\nfriction_angle = 30\n" \
  "[layer.1]\nmaterial = m\ntop = 0\nbottom = 400\n"

int main(void)
{
  /* ---- units: exact factors, so exact results (up to one rounding). */
  CHECK(conv(5, "GPa", "Pa") == 5e9);
  CHECK_REL(conv(320, "mm", "m"), 0.32, 1e-15);
  CHECK(conv(30, "deg", "deg") == 30);
  CHECK_REL(conv(3.14159265358979323846, "rad", "deg"), 180.0, 1e-15);
  CHECK_REL(conv(5, "%", "1"), 0.05, 1e-15);
  CHECK(conv(2.5, "g/cm^3", "kg/m^3") == 2500);
  CHECK(conv(16.3, "m^2", "m^2") == 16.3);
  CHECK(conv(3, "", "m") == 3);
  double si;
  CHECK(doline_unit_convert(5, "m", "Pa", &si) == DOLINE_EPARSE);
  CHECK(strstr(doline_errmsg(), "unit 'm' is a length, expected a pressure") != NULL);
  CHECK(doline_unit_convert(5, "furlong", "m", &si) == DOLINE_EPARSE);

  /* ---- the schema itself: sane rows, defaults inside their own ranges (checked below by
   * parsing them), enum defaults among the choices, units known. */
  size_t nk, ns;
  const doline_key_spec *k = doline_case_schema(&nk);
  const doline_section_spec *s = doline_case_sections_schema(&ns);
  CHECK(nk > 60);
  /* The sections of DESIGN.md section 6 are all declared, and every declared section has keys. */
  const char *design[] = {"case", "domain", "material.*", "layer.*", "patch", "void", "output"};
  for (size_t d = 0; d < sizeof design / sizeof design[0]; d++) {
    int found = 0;
    for (size_t j = 0; j < ns; j++)
      found |= !strcmp(s[j].name, design[d]);
    CHECK(found);
  }
  for (size_t j = 0; j < ns; j++) {
    int keys = 0;
    for (size_t i = 0; i < nk; i++)
      keys += !strcmp(k[i].section, s[j].name);
    CHECK(keys > 0);
  }
  for (size_t i = 0; i < nk; i++) {
    int sec_ok = 0;
    for (size_t j = 0; j < ns; j++)
      sec_ok |= !strcmp(k[i].section, s[j].name);
    CHECK(sec_ok);
    for (size_t j = 0; j < i; j++)
      CHECK(strcmp(k[i].section, k[j].section) || strcmp(k[i].key, k[j].key));
    int req = !!(k[i].flags & DOLINE_KEY_REQUIRED), opt = !!(k[i].flags & DOLINE_KEY_OPTIONAL);
    CHECK(req + opt + (k[i].def != NULL) == 1); /* exactly one of: required, optional, default */
    CHECK(k[i].desc && strlen(k[i].desc) > 10);
    if (k[i].type == DOLINE_KEY_DOUBLE)
      CHECK(doline_unit_convert(1, k[i].unit, k[i].unit, &si) == DOLINE_OK && k[i].min <= k[i].max);
    if (k[i].type == DOLINE_KEY_ENUM) {
      CHECK(k[i].choices && k[i].def && strstr(k[i].choices, k[i].def));
    }
  }
  CHECK(doline_case_key_spec("material.anything", "density") != NULL);
  CHECK(doline_case_key_spec("material.", "density") == NULL);
  CHECK(doline_case_key_spec("case", "density") == NULL);

  /* ---- a complete case in mixed units. */
  const char *src = getenv("DOLINE_SOURCE_DIR");
  char path[1024];
  snprintf(path, sizeof path, "%s/tests/io/data/good.ini", src ? src : ".");
  doline_case *c = NULL;
  int rc = doline_case_load(path, &c);
  if (rc)
    fprintf(stderr, "%s\n", doline_errmsg());
  CHECK(rc == DOLINE_OK && c);
  if (c) {
    CHECK(!strcmp(gets_(c, "case", "name"), "good-example"));
    CHECK(!strcmp(gets_(c, "case", "mode"), "hybrid"));
    long long seed = 0;
    CHECK(doline_case_get_int(c, "case", "seed", &seed) == DOLINE_OK && seed == 7);
    CHECK_REL(getd(c, "material.mud", "radius_min"), 0.24, 1e-15); /* "240 mm" */
    CHECK(getd(c, "material.mud", "radius_max") == 0.4);           /* bare number: m */
    CHECK(getd(c, "material.mud", "contact_modulus") == 1e8);      /* "0.1 GPa" */
    CHECK(getd(c, "material.mud", "bond_modulus") == 1e8);         /* "100 MPa" */
    CHECK(getd(c, "material.mud", "cohesion") == 2e4);             /* "20 kPa" */
    CHECK(getd(c, "material.mud", "friction_angle") == 2.4);
    CHECK_REL(getd(c, "material.salt", "friction_angle"), 54.0, 1e-14); /* 0.94247... rad */
    CHECK(getd(c, "material.salt", "density") == 2500);            /* indented key */
    CHECK(getd(c, "layer.2", "bottom") == 35);                     /* "3500 cm" */
    CHECK(getd(c, "layer.3", "bottom") == 400);                    /* "0.4 km" */
    CHECK_REL(getd(c, "output", "depression_threshold"), 0.05, 1e-15); /* "5 %" */
    /* Defaults (Tables 1, 3, B1 and Appendix B5). */
    CHECK(getd(c, "material.mud", "porosity") == 0.2);
    CHECK(getd(c, "material.mud", "stiffness_ratio") == 2.5);
    CHECK(getd(c, "material.mud", "wall_modulus") == 5e9);
    CHECK(getd(c, "material.mud", "wall_friction") == 0.01);
    CHECK(getd(c, "material.mud", "k0") == 0.26);
    CHECK(getd(c, "domain", "thickness") == 1);
    CHECK(getd(c, "void", "eccentricity") == 2.64);
    CHECK(getd(c, "void", "area0") == 16.3);
    CHECK(getd(c, "void", "collapse_threshold") == 0.05);
    CHECK(getd(c, "equilibrium", "settle_ratio") == 1e-6);
    CHECK(getd(c, "equilibrium", "round_ratio") == 1e-5);
    CHECK(getd(c, "patch", "width") == 100); /* [patch] absent: all defaults */
    long long steps = 0;
    CHECK(doline_case_get_int(c, "void", "deletion_steps", &steps) == DOLINE_OK && steps == 15);
    CHECK(!strcmp(gets_(c, "void", "growth_law"), "power2"));
    CHECK(!strcmp(gets_(c, "void", "method"), "growth"));
    int b = -1;
    CHECK(doline_case_get_bool(c, "material.mud", "annealing", &b) == DOLINE_OK && b == 1);
    CHECK(doline_case_get_bool(c, "material.salt", "annealing", &b) == DOLINE_OK && b == 0);
    /* Paths resolve against the case file's directory. */
    const char *out = gets_(c, "output", "directory");
    CHECK(strlen(out) > 9 && !strcmp(out + strlen(out) - 9, "/data/out"));
    /* Which keys the file set, where, and the sections of a kind in file order. */
    CHECK(doline_case_has(c, "material.mud", "radius_min") == 1);
    CHECK(doline_case_has(c, "material.mud", "porosity") == 0);
    CHECK(doline_case_line(c, "material.mud", "density") == 14);
    CHECK(doline_case_line(c, "material.mud", "porosity") == 13); /* its section header */
    CHECK(doline_case_section_count(c, "material.") == 3);
    CHECK(!strcmp(doline_case_section_name(c, "material.", 0), "material.mud"));
    CHECK(!strcmp(doline_case_section_name(c, "material.", 2), "material.salt"));
    CHECK(doline_case_section_name(c, "material.", 3) == NULL);
    CHECK(doline_case_section_count(c, "layer.") == 3);
    CHECK(doline_case_section_count(c, "") == 10);
    CHECK(doline_case_has_section(c, "patch") == 0);
    /* The full text, byte for byte, for the HDF5 attribute. */
    FILE *f = fopen(path, "rb");
    char buf[8192];
    size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
    buf[n] = '\0';
    if (f)
      fclose(f);
    CHECK(n > 0 && !strcmp(doline_case_text(c), buf));
    CHECK(!strcmp(doline_case_path(c), path));
    /* Getter misuse. */
    double v;
    CHECK(doline_case_get_double(c, "material.mud", "densty", &v) == DOLINE_EINVAL);
    CHECK(doline_case_get_double(c, "case", "mode", &v) == DOLINE_EINVAL);
    CHECK(doline_case_get_double(c, "material.granite", "density", &v) == DOLINE_EINVAL);
    CHECK(strstr(doline_errmsg(), "no section [material.granite]") != NULL);
    const char *str;
    CHECK(doline_case_get_string(c, "case", "assembly", &str) == DOLINE_EINVAL); /* optional, unset */
    CHECK(doline_case_has(c, "case", "assembly") == 0);
    CHECK(doline_case_get_double(c, "material.mud", "bulk_density", &v) == DOLINE_EINVAL);
    doline_case_destroy(c);
  }

  /* ---- `doline config --defaults` is a case file: with the required keys filled in it
   * parses, and every default (parsed and range-checked like user input) comes back. */
  char *text = NULL;
  size_t tn = 0;
  FILE *mf = open_memstream(&text, &tn);
  CHECK(doline_case_print_defaults(mf) == DOLINE_OK);
  fclose(mf);
  CHECK(text && strstr(text, "[material.NAME]") && strstr(text, "\nk0 = 0.26\n"));
  replace(&text, "\n;name =\n", "\nname = defaults\n");
  replace(&text, "\n;density =\n", "\ndensity = 2500\n");
  replace(&text, "\n;contact_modulus =\n", "\ncontact_modulus = 5 GPa\n");
  replace(&text, "\n;bond_modulus =\n", "\nbond_modulus = 5 GPa\n");
  replace(&text, "\n;tensile_strength =\n", "\ntensile_strength = 1000 MPa\n");
  replace(&text, "\n;cohesion =\n", "\ncohesion = 1000 MPa\n");
  replace(&text, "\n;friction_angle =\n", "\nfriction_angle = 30 deg\n");
  replace(&text, "\n;bem_modulus =\n", "\nbem_modulus = 5 GPa\n");
  replace(&text, "\n;bem_poisson =\n", "\nbem_poisson = 0.39\n");
  replace(&text, "\n;material =\n", "\nmaterial = NAME\n");
  replace(&text, "\n;top =\n", "\ntop = 0\n");
  replace(&text, "\n;bottom =\n", "\nbottom = 400 m\n");
  rc = doline_case_parse_string(text, "defaults.ini", &c);
  if (rc)
    fprintf(stderr, "%s\n", doline_errmsg());
  CHECK(rc == DOLINE_OK);
  if (c) {
    CHECK(getd(c, "material.NAME", "radius_min") == 0.24);
    CHECK(getd(c, "material.NAME", "surface_gap") == 0.021);
    CHECK(getd(c, "domain", "width") == 400);
    CHECK(getd(c, "domain", "gravity") == 9.81);
    CHECK(!strcmp(gets_(c, "case", "solver"), "dynamic"));
    for (size_t i = 0; i < nk; i++) /* every key with a default was written out */
      if (k[i].def)
        CHECK(doline_case_has(c, strcmp(k[i].section, "material.*") ? strcmp(k[i].section, "layer.*") ? k[i].section : "layer.NAME" : "material.NAME", k[i].key));
    doline_case_destroy(c);
  }
  free(text);

  /* ---- messages of the library (the CLI tests cover the files in data/). */
  CHECK(parse(BASE) == DOLINE_OK);
  CHECK(parse(BASE "[void]\nradius = 5\ndepth: 40 m\n") == DOLINE_OK); /* ':' separator */
  CHECK(parse(BASE "[output]\ndepression_threshold = 5 %   ; inline comment\n") == DOLINE_OK);
  CHECK(parse(BASE "[material.n]\ncontact_modulus = 5\n") == DOLINE_ERANGE);
  CHECK(strstr(doline_errmsg(), "t.ini:16: [material.n] contact_modulus: 5 Pa is out of range") &&
        strstr(doline_errmsg(), "(did you mean 5 GPa?)"));
  CHECK(parse(BASE "[output]\ndepression_threshold = 20\n") == DOLINE_ERANGE);
  CHECK(strstr(doline_errmsg(), "(did you mean 20 %?)") != NULL);
  /* a number below the doubles' range is not silently 0 (seed = 1e-400 ran with seed 0) */
  CHECK(parse(BASE "[void]\ndepth = 1e-400 m\n") == DOLINE_EPARSE && strstr(doline_errmsg(), "too small"));
  CHECK(parse(BASE "[void]\ndepth = 0.0 m\n") == DOLINE_ERANGE); /* a plain 0 is 0: out of (0, ...] */
  CHECK(parse(BASE "[domain]\ngravity = 9.81 m/s\n") == DOLINE_EPARSE);
  CHECK(strstr(doline_errmsg(), "t.ini:16: [domain] gravity: unknown unit 'm/s'") != NULL);
  CHECK(parse(BASE "[domain]\nwidth = nan\n") == DOLINE_EPARSE);
  CHECK(parse(BASE "[domain]\nwidth = 0x10\n") == DOLINE_EPARSE);
  CHECK(parse(BASE "[domain]\nwidth =\n") == DOLINE_EPARSE);
  CHECK(strstr(doline_errmsg(), "width: missing value") != NULL);
  CHECK(parse(BASE "[equilibrium]\nsettle_max_steps = 2e6\n") == DOLINE_OK);
  CHECK(parse(BASE "[case]\n") == DOLINE_EPARSE);
  CHECK(parse(BASE "[layer.2]\nmaterial = m\ntop = 300\nbottom = 500\n") == DOLINE_ERANGE);
  CHECK(strstr(doline_errmsg(), "t.ini:18: [layer.2] bottom: 500 m is below the box bottom") != NULL);
  CHECK(parse(BASE "[void]\nshape = circle\nradius = 40\n") == DOLINE_ERANGE);
  CHECK(strstr(doline_errmsg(), "cuts the surface") != NULL);
  char longline[800];
  snprintf(longline, sizeof longline, "[case]\nname = %0300d\n", 1);
  CHECK(parse(longline) == DOLINE_EPARSE);
  CHECK(strstr(doline_errmsg(), "line too long") != NULL);
  CHECK(parse("[case]\nname = t\n\n[material.a b]\n") == DOLINE_EPARSE);
  CHECK(strstr(doline_errmsg(), "t.ini:4: [material.a b]: bad character ' '") != NULL);
  CHECK(parse("[case] trailing\n") == DOLINE_EPARSE);
  CHECK(parse("[material.a_very_long_material_name_that_inih_would_truncate]\n") == DOLINE_EPARSE);
  CHECK(strstr(doline_errmsg(), "too long; allowed: at most 49 characters") != NULL);
  CHECK(parse("[case]\nname_that_is_far_too_long_to_be_any_key_of_the_schema_at_all = 1\n") == DOLINE_EPARSE);
  CHECK(strstr(doline_errmsg(), "t.ini:2: [case]: key name") != NULL);
  CHECK(parse("\xEF\xBB\xBF" BASE) == DOLINE_OK); /* a UTF-8 byte-order mark is fine */
  CHECK(doline_case_load("/nonexistent/case.ini", &c) == DOLINE_EIO && c == NULL);
  return check_report("test_case");
}
