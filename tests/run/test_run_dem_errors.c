/* doline run modes dem and hybrid: bad setups are refused before any output exists, with
 * status 2 and one line FILE:LINE: [section] key: ...; allowed: ... (run_setup_read and the
 * case parser's cross-key checks), through the real binary.
 *   test_run_dem_errors DOLINE_BIN WORKDIR */
#include "run_test.h"

static char base[16384];
static const char *bin, *work;
static int nbad = 0;

static void write_case(const char *name, const char *from, const char *to)
{
  CHECK(write_case_variant(work, base, name, from, to) == 0);
}

static void expect(const char *name, const char *args, const char *want1, const char *want2)
{
  nbad++;
  char root[4096];
  snprintf(root, sizeof root, "%s/out-%s", work, name);
  int st = sh("'%s' run --quiet --output '%s' %s '%s/%s.ini'", bin, root, args, work, name);
  CHECK(st == 2);
  CHECK(text_lines(out_buf) == 1);
  CHECK(strstr(out_buf, want1) != NULL);
  if (want2)
    CHECK(strstr(out_buf, want2) != NULL);
  CHECK(!strstr(out_buf, "Sanitizer") && !strstr(out_buf, "runtime error"));
  CHECK(!path_exists("%s", root));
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
  snprintf(p, sizeof p, "%s/cases/benchmark-cavity-coarse.ini", src);
  char *b = slurp(p);
  CHECK(b && strlen(b) < sizeof base);
  if (!b)
    return check_report("test_run_dem_errors");
  snprintf(base, sizeof base, "%s", b);
  free(b);
  CHECK(sh("rm -rf '%s' && mkdir -p '%s'", work, work) == 0);

  /* Layers: a gap, an overlap, a short cover, a missing material. */
  const char *lay = "[layer.all]\nmaterial = benchmark\ntop = 0 m\nbottom = 60 m\n";
  write_case("gap", lay, "[layer.top]\nmaterial = benchmark\ntop = 0 m\nbottom = 10 m\n"
                         "[layer.rest]\nmaterial = benchmark\ntop = 12 m\nbottom = 60 m\n");
  expect("gap", "", "[layer.rest] top: 12 m leaves a gap with the layer above", "allowed: each layer starts where the one above ends");
  write_case("overlap", lay, "[layer.top]\nmaterial = benchmark\ntop = 0 m\nbottom = 10 m\n"
                             "[layer.rest]\nmaterial = benchmark\ntop = 8 m\nbottom = 60 m\n");
  expect("overlap", "", "[layer.rest] top: 8 m overlaps", NULL);
  write_case("short", "bottom = 60 m", "bottom = 50 m");
  expect("short", "", "[layer.all] bottom: 50 m leaves 50 m to 60 m without material", "allowed: the deepest layer ends at [domain] height = 60 m");
  write_case("nomat", "material = benchmark\ntop", "material = benchmrk\ntop");
  expect("nomat", "", "[layer.all] material: no section [material.benchmrk] (did you mean 'benchmark'?)", NULL);
  /* Two materials with different radii in one generation. */
  write_case("radii", lay, "[layer.top]\nmaterial = benchmark\ntop = 0 m\nbottom = 10 m\n"
                           "[layer.rest]\nmaterial = soft\ntop = 10 m\nbottom = 60 m\n"
                           "[material.soft]\ndensity = 2500 kg/m^3\nradius_min = 0.5 m\nradius_max = 1.0 m\n"
                           "contact_modulus = 1 GPa\nbond_modulus = 1 GPa\ntensile_strength = 1 MPa\n"
                           "cohesion = 1 MPa\nfriction_angle = 30 deg\n");
  expect("radii", "", "[material.soft] radius_min: radii 0.5-1 m, porosity 0.2 differ from [material.benchmark]",
         "allowed: the same radius_min, radius_max and porosity");
  write_case("good", NULL, NULL);
  /* Out of range: the void near the box side, the bottom, the surface; too many particles;
   * a box too small for its particles. */
  expect("good", "--set void.x=33m", "[void] x: 33 m puts the zone (reaching 5 m from its centre) within 4 m of the DEM box side at +-40 m",
         "allowed: |x| + 5 m + 4 radius_max < [domain] width / 2");
  expect("good", "--set void.depth=52m", "[void] depth: 52 m: the zone reaches 57 m, within 4 radius_max = 4 m of the DEM box bottom at 60 m", NULL);
  expect("good", "--set void.depth=6.5m", "[void] radius: 5 m at 6.5 m depth leaves less than two particle radii (2 m) of cover", NULL);
  expect("good", "--set void.radius=1.5m", "[void] radius: 1.5 m is smaller than a particle diameter (2 m)", NULL);
  expect("good", "--set material.benchmark.radius_min=0.01m --set material.benchmark.radius_max=0.02m",
         "[domain] width: a 80 m x 60 m box at radii 0.01-0.02 m needs about 5.24e+06 particles", "allowed: at most 4e+06");
  expect("good", "--set domain.width=7m --set void.radius=2m --set void.x=0m", "[domain] width: a 7 m x 60 m box is too small for particles of radius up to 1 m", NULL);
  expect("good", "--set output.profile_half_width=50m", "[output] profile_half_width: 50 m reaches beyond the box; allowed: <= 40 m (0: all of that)", NULL);
  /* an off-centre void: the BEM box of the comparison is centred on it */
  expect("good", "--set void.x=10m --set output.profile_half_width=35m",
         "[output] profile_half_width: 35 m reaches beyond the box or the BEM box centred on the void; allowed: <= 30 m", NULL);
  /* Mismatched void method and shape; keys this mode does not support. */
  expect("good", "--set void.shape=half-ellipse", "[void] shape: 'half-ellipse' with method = M1; allowed: shape = circle for M1-M4", NULL);
  expect("good", "--set domain.thickness=2m", "[domain] thickness: 2 m: the DEM engine works per unit thickness", "allowed: 1 m in mode = dem");
  /* [void] sites: every site's near field inside the box; M1-M4 in mode dem only. */
  expect("good", "--set void.sites=2", "[void] sites: 2 sites 20 m apart put site 2 at x = 20 m, its near field (+-40 m) outside the 80 m wide box",
         "allowed: |x| + 40 m <= [domain] width / 2 at every site");
  expect("good", "--set void.sites=2 --set void.method=growth --set void.shape=half-ellipse",
         "[void] sites: 2 with method = growth; allowed: sites = 1, or more sites for M1-M4 in mode dem", NULL);
  expect("good", "--set void.sites=0", "[void] sites: 0 is out of range; allowed: 1 <= sites <= 15", NULL);
  /* Hybrid: every layer's material needs the far-field constants (the case parser's check). */
  expect("good", "--set case.mode=hybrid --set patch.width=40m --set patch.depth=40m",
         "[material.benchmark] bem_modulus: required when [case] mode = hybrid", NULL);
  printf("%d bad setups refused with status 2 and no output\n", nbad);
  return check_report("test_run_dem_errors");
}
