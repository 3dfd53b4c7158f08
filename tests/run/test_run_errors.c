/* doline run: bad input exits with status 2, one line naming file:line and the key, and
 * creates no output (modes dem and hybrid too); an output directory
 * that cannot be created or written gives one clean line and status 1.
 *   test_run_errors DOLINE_BIN WORKDIR */
#include "run_test.h"

static char base[16384];
static const char *bin, *work;
static int nbad = 0;

static void write_case(const char *name, const char *from, const char *to)
{
  CHECK(write_case_variant(work, base, name, from, to) == 0);
}

/* Runs case NAME with extra arguments; expects status, one line with every substring, and
 * no output directory. */
static void expect(int status, const char *name, const char *args, const char *want1, const char *want2)
{
  nbad++;
  char root[4096];
  snprintf(root, sizeof root, "%s/out-%s", work, name);
  int st = sh("'%s' run --quiet --output '%s' %s '%s/%s.ini'", bin, root, args, work, name);
  CHECK(st == status);
  CHECK(text_lines(out_buf) == 1);
  CHECK(strstr(out_buf, want1) != NULL);
  if (want2)
    CHECK(strstr(out_buf, want2) != NULL);
  CHECK(!strstr(out_buf, "Sanitizer") && !strstr(out_buf, "runtime error"));
  CHECK(!path_exists("%s", root)); /* nothing created */
}

int main(int argc, char **argv)
{
  if (argc < 3)
    return 2;
  bin = argv[1];
  work = argv[2];
  const char *src = getenv("DOLINE_SOURCE_DIR");
  if (!src)
    return 2;
  char p[4096];
  snprintf(p, sizeof p, "%s/cases/benchmark-cavity-bem.ini", src);
  char *b = slurp(p);
  CHECK(b && strlen(b) < sizeof base);
  if (!b)
    return check_report("test_run_errors");
  snprintf(base, sizeof base, "%s", b);
  free(b);
  CHECK(sh("rm -rf '%s' && mkdir -p '%s'", work, work) == 0);

  /* Modes dem and hybrid check their own setup (run_setup_read) before any output exists;
   * tests/run/test_run_dem_errors.c has the rest. */
  write_case("dem", "mode = bem", "mode = dem");
  expect(2, "dem", "--set void.method=growth", ":53: [void] shape: circle with method = growth", "allowed: shape = half-ellipse");
  write_case("hybrid", "mode = bem", "mode = hybrid");
  expect(2, "hybrid", "--set patch.width=12m", "[void] x: 0 m puts the zone", "[patch] width / 2");
  write_case("shape", "shape = circle", "shape = half-ellipse");
  expect(2, "shape", "", "[void] shape: 'half-ellipse': mode = bem solves a circular cavity", "allowed: shape = circle");
  write_case("typo", "radius = 5 m", "radus = 5 m");
  expect(2, "typo", "", "typo.ini:55: [void] radus: unknown key (did you mean 'radius'?)", NULL);
  write_case("good", NULL, NULL);
  expect(2, "good", "--set void.depth=3m", "[void] radius: a circle of 5 m at 3 m depth cuts the surface", "allowed: radius < depth");
  expect(2, "good", "--set void.depth", "--set 'void.depth': expected SECTION.KEY=VALUE", NULL);
  /* blanks around the parts are dropped, as in a case file: the value reaches the case */
  expect(2, "good", "--set ' void . depth = 3 m '", "[void] radius: a circle of 5 m at 3 m depth cuts the surface", NULL);
  expect(2, "good", "--set ' .depth=3m'", "--set ' .depth=3m': expected SECTION.KEY=VALUE", NULL);
  expect(2, "good", "--set 'void.depth= '", "--set 'void.depth= ': expected SECTION.KEY=VALUE", NULL);
  expect(2, "good", "--set domain.width=500km", "[domain] width: 500000 m is out of range", NULL);
  expect(2, "missing", "", "missing.ini: cannot open the case file: No such file or directory", NULL);
  write_case("layers", "[layer.all]\nmaterial = benchmark\ntop = 0 m\nbottom = 400 m\n",
             "[layer.top]\nmaterial = benchmark\ntop = 0 m\nbottom = 33 m\n"
             "[layer.rest]\nmaterial = benchmark\ntop = 33 m\nbottom = 400 m\n");
  expect(2, "layers", "", "[void] depth: a circle of 5 m at 35 m depth crosses the top of [layer.rest] at 33 m",
         "allowed: a cavity inside one layer");
  expect(2, "layers", "--set void.depth=60m --set bem.mode=halfplane", "[bem] mode: halfplane with 2 layers",
         "allowed: mode = box");
  expect(2, "good", "--set output.profile_half_width=250m", "[output] profile_half_width: 250 m reaches beyond the box", NULL);
  write_case("slash", "name = benchmark-cavity-bem", "name = a/b");
  expect(2, "slash", "", "[case] name: 'a/b' cannot name the output directory", NULL);

  /* Unwritable output: /proc takes no new directories, even for root. */
  int st = sh("'%s' run --quiet --output /proc/doline-run-test '%s/good.ini'", bin, work);
  CHECK(st == 1);
  CHECK(text_lines(out_buf) == 1);
  CHECK(strstr(out_buf, "doline run: cannot create the output directory /proc/doline-run-test") != NULL);
  /* An empty --output would put the run at the file system's root. */
  CHECK(sh("'%s' run --quiet --output '' '%s/good.ini'", bin, work) == 2);
  CHECK(strstr(out_buf, "--output '': an empty directory") != NULL);
  /* The run directory's name is taken by a file: the path given is at fault, bad input. */
  CHECK(sh("mkdir -p '%s/blocked' && touch '%s/blocked/benchmark-cavity-bem'", work, work) == 0);
  st = sh("'%s' run --quiet --output '%s/blocked' '%s/good.ini'", bin, work, work);
  CHECK(st == 2);
  CHECK(text_lines(out_buf) == 1);
  CHECK(strstr(out_buf, "blocked/benchmark-cavity-bem: exists and is not a directory") != NULL);
  /* The run file cannot be created (a directory is in its place): status 1, a clean message. */
  CHECK(sh("mkdir -p '%s/h5dir/benchmark-cavity-bem/run.h5'", work) == 0);
  st = sh("'%s' run --quiet --output '%s/h5dir' '%s/good.ini'", bin, work, work);
  CHECK(st == 1);
  CHECK(strstr(out_buf, "doline run: ") && strstr(out_buf, "run.h5: cannot create HDF5 file"));
  CHECK(!strstr(out_buf, "Sanitizer") && !strstr(out_buf, "HDF5-DIAG"));
  printf("%d bad inputs refused with status 2 and no output\n", nbad);
  return check_report("test_run_errors");
}
