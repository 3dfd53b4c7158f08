/* The io pieces the run framework adds: case text overrides (replace in place, insert after
 * the header, append a section; the result parses and messages keep the file's lines),
 * parsing text as if from a directory, lists of strings in HDF5, and the log copy stream. */
#include "run_test.h"

#include "doline/case.h"

static const char *text =
    "[case]\n"
    "name = t\n"
    "mode = bem\n"
    "\n"
    "[material.m] ; a comment\n"
    "density = 2500\n"
    "contact_modulus = 5 GPa\n"
    "bond_modulus = 5 GPa\n"
    "tensile_strength = 1 MPa\n"
    "cohesion = 1 MPa\n"
    "friction_angle = 30 deg\n"
    "bem_modulus = 5 GPa\n"
    "bem_poisson = 0.39\n"
    "\n"
    "[layer.all]\n"
    "material = m\n"
    "top = 0\n"
    "bottom = 400 m\n"
    "\n"
    "[void]\n"
    "shape = circle\n"
    "  depth = 35 m   ; centre\n"
    "radius = 5 m\n";

/* 1-based line of the first occurrence of needle in t (-1: none). */
static int line_of(const char *t, const char *needle)
{
  const char *p = strstr(t, needle);
  int n = 1;
  for (const char *q = t; p && q < p; q++)
    n += *q == '\n';
  return p ? n : -1;
}

int main(int argc, char **argv)
{
  const char *work = argc > 1 ? argv[1] : "/tmp/doline-test-run-io";
  char *o = NULL;
  doline_case *c = NULL;
  double v = 0;

  /* Replace in place: same line count, the new value is read. */
  CHECK(doline_case_text_override(text, "void", "depth", "20 m", &o) == DOLINE_OK);
  CHECK(o && strstr(o, "depth = 20 m\n") && !strstr(o, "35 m"));
  CHECK(o && strlen(o) == strlen(text) - strlen("  depth = 35 m   ; centre") + strlen("depth = 20 m"));
  CHECK(doline_case_parse_string(o, "t.ini", &c) == DOLINE_OK);
  CHECK(doline_case_get_double(c, "void", "depth", &v) == DOLINE_OK && v == 20.0);
  CHECK(doline_case_line(c, "void", "depth") == 22);
  doline_case_destroy(c);
  free(o);
  /* A value that the checks refuse: the message names the file's line of the key. */
  CHECK(doline_case_text_override(text, "void", "depth", "3 m", &o) == DOLINE_OK);
  CHECK(doline_case_parse_string(o, "t.ini", &c) == DOLINE_ERANGE);
  CHECK(strstr(doline_errmsg(), "t.ini:23: [void] radius: a circle of 5 m at 3 m depth cuts the surface") != NULL);
  free(o);
  /* Insert after the header of an existing section (the header has a comment). */
  CHECK(doline_case_text_override(text, "material.m", "k0", "0.5", &o) == DOLINE_OK);
  CHECK(o && strstr(o, "[material.m] ; a comment\nk0 = 0.5\ndensity = 2500\n"));
  CHECK(doline_case_parse_string(o, "t.ini", &c) == DOLINE_OK);
  CHECK(doline_case_get_double(c, "material.m", "k0", &v) == DOLINE_OK && v == 0.5);
  doline_case_destroy(c);
  free(o);
  /* Append a missing section. */
  CHECK(doline_case_text_override(text, "bem", "load", "uniform", &o) == DOLINE_OK);
  CHECK(o && strstr(o, "\n[bem]\nload = uniform\n"));
  const char *w = NULL;
  CHECK(doline_case_parse_string(o, "t.ini", &c) == DOLINE_OK);
  CHECK(doline_case_get_string(c, "bem", "load", &w) == DOLINE_OK && w && !strcmp(w, "uniform"));
  doline_case_destroy(c);
  free(o);
  /* Only keys of the named section are replaced ("material" of [layer.all] stays). */
  CHECK(doline_case_text_override(text, "case", "material", "x", &o) == DOLINE_OK);
  CHECK(o && strstr(o, "[case]\nmaterial = x\n") && strstr(o, "material = m\n"));
  free(o);
  /* Line numbers through overrides: an inserted key line (threads) stands for its section's
   * header, the lines after it keep the file's numbers (a bad depth was reported one line
   * down), an appended section's lines have none. */
  {
    int *map = NULL;
    size_t nl = 0;
    char *o1 = NULL, *o2 = NULL, *o3 = NULL;
    char want[160];
    CHECK(doline_case_text_override_map(text, "case", "threads", "abc", &o1, &map, &nl) == DOLINE_OK);
    CHECK(doline_case_parse_string_map(o1, "t.ini", NULL, map, nl, 0, &c) == DOLINE_EPARSE && !c);
    snprintf(want, sizeof want, "t.ini:%d: [case] threads: 'abc' is not a number", line_of(text, "[case]"));
    CHECK(strstr(doline_errmsg(), want) != NULL);
    free(o1);
    o1 = NULL;
    CHECK(doline_case_text_override_map(text, "case", "threads", "1", &o1, &map, &nl) == DOLINE_OK);
    CHECK(doline_case_text_override_map(o1, "void", "depth", "-3 m", &o2, &map, &nl) == DOLINE_OK);
    CHECK(doline_case_parse_string_map(o2, "t.ini", NULL, map, nl, 0, &c) == DOLINE_ERANGE && !c);
    snprintf(want, sizeof want, "t.ini:%d: [void] depth: -3 m is out of range", line_of(text, "  depth = 35 m"));
    CHECK(strstr(doline_errmsg(), want) != NULL);
    CHECK(doline_case_text_override_map(o1, "void", "radius", "6 m", &o3, &map, &nl) == DOLINE_OK);
    CHECK(doline_case_parse_string_map(o3, "t.ini", NULL, map, nl, 0, &c) == DOLINE_OK && c);
    CHECK(doline_case_line(c, "void", "radius") == line_of(text, "radius = 5 m"));
    CHECK(doline_case_line(c, "case", "threads") == line_of(text, "[case]"));
    doline_case_destroy(c);
    c = NULL;
    free(o1), free(o2), free(o3);
    o1 = o2 = NULL;
    CHECK(doline_case_text_override_map(text, "bem", "load", "sideways", &o1, &map, &nl) == DOLINE_OK);
    CHECK(doline_case_parse_string_map(o1, "t.ini", NULL, map, nl, 0, &c) == DOLINE_EPARSE && !c);
    CHECK(strstr(doline_errmsg(), "t.ini: [bem] load: 'sideways' is not a valid choice") != NULL);
    free(o1);
    free(map);
  }
  /* Refused names and values. */
  CHECK(doline_case_text_override(text, "void", "de pth", "1", &o) == DOLINE_EINVAL && !o);
  CHECK(doline_case_text_override(text, "vo]id", "depth", "1", &o) == DOLINE_EINVAL);
  CHECK(doline_case_text_override(text, "void", "depth", "1\n[case]", &o) == DOLINE_EINVAL);
  /* a comment character the parser would cut the value at ("1 ; 2" ran with 1) */
  CHECK(doline_case_text_override(text, "case", "seed", "1 ; 2", &o) == DOLINE_EINVAL && !o);
  CHECK(strstr(doline_errmsg(), "starts a comment") != NULL);
  CHECK(doline_case_text_override(text, "case", "name", "#x", &o) == DOLINE_EINVAL && !o);
  CHECK(doline_case_text_override(text, "case", "name", "a#b;c", &o) == DOLINE_OK && o); /* not after a blank */
  free(o);

  /* Relative paths of a text parsed "at" a directory. */
  char dir[4096];
  snprintf(dir, sizeof dir, "%s", work);
  CHECK(sh("rm -rf '%s' && mkdir -p '%s/sub'", work, work) == 0);
  CHECK(doline_case_text_override(text, "output", "directory", "sub/out", &o) == DOLINE_OK);
  CHECK(doline_case_parse_string_at(o, "t.ini", dir, &c) == DOLINE_OK);
  const char *od = NULL;
  char want[4200];
  snprintf(want, sizeof want, "%s/sub/out", work);
  CHECK(doline_case_get_string(c, "output", "directory", &od) == DOLINE_OK && od && !strcmp(od, want));
  doline_case_destroy(c);
  free(o);

  /* String lists in HDF5, with a comma, quotes and UTF-8. */
  char h5path[4200];
  snprintf(h5path, sizeof h5path, "%s/strings.h5", work);
  doline_h5 *h = NULL;
  const char *strs[4] = {"ok", "failed: a, \"b\"", "", "Δ σ_yy"};
  CHECK(doline_h5_create(h5path, &h) == DOLINE_OK);
  CHECK(doline_h5_write_strings(h, "/s/list", 4, strs) == DOLINE_OK);
  CHECK(doline_h5_write_strings(h, "/s/list", 4, strs) == DOLINE_EINVAL); /* exists */
  CHECK(doline_h5_write_strings(h, "/empty", 0, NULL) == DOLINE_OK);
  CHECK(doline_h5_close(h) == DOLINE_OK);
  char **back = NULL;
  size_t n = 0;
  CHECK(doline_h5_open(h5path, 0, &h) == DOLINE_OK);
  CHECK(doline_h5_read_strings(h, "/s/list", &back, &n) == DOLINE_OK && n == 4);
  for (size_t i = 0; i < n && back; i++)
    CHECK(!strcmp(back[i], strs[i]));
  doline_h5_free_strings(back, n);
  CHECK(doline_h5_read_strings(h, "/empty", &back, &n) == DOLINE_OK && n == 0);
  doline_h5_free_strings(back, n);
  CHECK(doline_h5_read_strings(h, "/nothing", &back, &n) == DOLINE_EINVAL && !back);
  doline_h5_close(h);

  /* The log copy receives the same lines as the stream. */
  char lp[4200], lc[4200];
  snprintf(lp, sizeof lp, "%s/stream.log", work);
  snprintf(lc, sizeof lc, "%s/copy.log", work);
  FILE *fs = fopen(lp, "w"), *fc = fopen(lc, "w");
  CHECK(fs && fc);
  doline_log_set_stream(fs);
  doline_log_set_copy(fc);
  doline_log_info("hello %d", 42);
  doline_log_set_copy(NULL);
  doline_log_info("only the stream");
  doline_log_set_stream(NULL);
  fclose(fs);
  fclose(fc);
  char *a = slurp(lp), *b = slurp(lc);
  CHECK(a && b && strstr(a, "doline info: hello 42\n") && strstr(b, "doline info: hello 42\n"));
  CHECK(a && b && strstr(a, "only the stream") && !strstr(b, "only the stream"));
  free(a);
  free(b);
  return check_report("test_run_io");
}
