/* Command-line parsing of bem-bench: every option, its range and its unit in one table. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "options.h"

typedef struct num_opt {
  const char *name;
  double *v;
  double min, max;
  int min_open;   /* value must be > min (else >= min) */
  const char *unit, *help;
} num_opt;

static void usage(FILE *f, const num_opt *t, size_t n)
{
  fprintf(f,
          "usage: bem-bench [--mode box|halfplane|fullplane] [--load gravity|uniform] [OPTIONS]\n"
          "Excavation-induced surface displacements above a circular cavity: the BEM against the\n"
          "Kirsch (full plane) and Mindlin / Verruijt-Booker (half plane) solutions (paper Fig. 5).\n\n"
          "  --mode M        box (default: free top, roller sides, fixed bottom), halfplane, fullplane\n"
          "  --load L        gravity (default: stress grows with depth) or uniform (cavity-centre\n"
          "                  stress everywhere, Kirsch's assumption)\n");
  for (size_t i = 0; i < n; i++)
    fprintf(f, "  --%-13s %s [%s] (default %g)\n", t[i].name, t[i].help, t[i].unit, *t[i].v);
  fprintf(f, "  --csv FILE      profile table (default bem-bench.csv; '' to skip)\n"
             "  --png FILE      the four panels of Fig. 5 (default bem-bench.png; '' to skip)\n"
             "Exit status: 0 ok, 1 computation failed, 2 bad arguments.\n");
}

static int parse_double(const char *s, double *v)
{
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return end != s && *end == '\0' && errno == 0 && isfinite(*v);
}

int bench_parse(int argc, char **argv, bench_options *o)
{
  memset(o, 0, sizeof *o);
  bem_benchmark_defaults(&o->p);
  o->mode = BEM_MODE_BOX;
  o->load = BEM_LOAD_GRAVITY;
  o->xmax = 200.0;
  o->dx = 1.0;
  o->csv = "bem-bench.csv";
  o->png = "bem-bench.png";
  double elements = o->p.elements;
  num_opt t[] = {
    {"radius", &o->p.radius, 0, 1e4, 1, "m", "cavity radius r"},
    {"depth", &o->p.depth, 0, 1e5, 1, "m", "cavity centre depth h (> r)"},
    {"width", &o->p.width, 0, 1e6, 1, "m", "box width (box mode)"},
    {"height", &o->p.height, 0, 1e6, 1, "m", "box height (box mode, > h + r)"},
    {"E", &o->p.E, 0, 1e13, 1, "Pa", "Young's modulus (plane strain)"},
    {"nu", &o->p.nu, 0, 0.4999, 0, "-", "Poisson's ratio (plane strain), < 0.5"},
    {"K0", &o->p.K0, 0, 10, 0, "-", "horizontal / vertical initial stress"},
    {"rho", &o->p.rho, 0, 1e5, 1, "kg/m^3", "bulk density"},
    {"g", &o->p.g, 0, 1e3, 1, "m/s^2", "gravitational acceleration"},
    {"dh", &o->p.dh, 0, 1e3, 1, "-", "Mindlin fixed-point depth d / h (paper: 4 or 11.43)"},
    {"xmax", &o->xmax, 0, 1e6, 1, "m", "profile half-width"},
    {"dx", &o->dx, 0, 1e5, 1, "m", "profile spacing"},
    {"elements", &elements, 8, 4096, 0, "-", "quadratic elements on the cavity"},
  };
  const size_t nt = sizeof t / sizeof t[0];
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      usage(stdout, t, nt);
      return 1;
    }
    if (strncmp(a, "--", 2) != 0) {
      fprintf(stderr, "bem-bench: unexpected argument '%s' (options start with --; see --help)\n", a);
      return 2;
    }
    if (i + 1 >= argc) {
      fprintf(stderr, "bem-bench: option %s needs a value (see --help)\n", a);
      return 2;
    }
    const char *val = argv[++i], *name = a + 2;
    if (!strcmp(name, "mode")) {
      if (!strcmp(val, "box")) o->mode = BEM_MODE_BOX;
      else if (!strcmp(val, "halfplane")) o->mode = BEM_MODE_HALFPLANE;
      else if (!strcmp(val, "fullplane")) o->mode = BEM_MODE_FULLPLANE;
      else {
        fprintf(stderr, "bem-bench: --mode '%s': allowed box, halfplane, fullplane\n", val);
        return 2;
      }
      continue;
    }
    if (!strcmp(name, "load")) {
      if (!strcmp(val, "gravity")) o->load = BEM_LOAD_GRAVITY;
      else if (!strcmp(val, "uniform")) o->load = BEM_LOAD_UNIFORM;
      else {
        fprintf(stderr, "bem-bench: --load '%s': allowed gravity, uniform\n", val);
        return 2;
      }
      continue;
    }
    if (!strcmp(name, "csv") || !strcmp(name, "png")) {
      const char **dst = name[0] == 'c' ? &o->csv : &o->png;
      *dst = val[0] ? val : NULL;
      continue;
    }
    size_t k = 0;
    while (k < nt && strcmp(name, t[k].name) != 0)
      k++;
    if (k == nt) {
      fprintf(stderr, "bem-bench: unknown option %s (see --help)\n", a);
      return 2;
    }
    double v;
    if (!parse_double(val, &v)) {
      fprintf(stderr, "bem-bench: --%s '%s' is not a number (unit %s)\n", name, val, t[k].unit);
      return 2;
    }
    if ((t[k].min_open ? !(v > t[k].min) : !(v >= t[k].min)) || !(v <= t[k].max)) {
      fprintf(stderr, "bem-bench: --%s %g is out of range: allowed %s%g, %g] %s\n", name, v,
              t[k].min_open ? "(" : "[", t[k].min, t[k].max, t[k].unit);
      return 2;
    }
    *t[k].v = v;
  }
  if (elements != floor(elements)) {
    fprintf(stderr, "bem-bench: --elements %g must be a whole number\n", elements);
    return 2;
  }
  o->p.elements = (int)elements;
  if (!(o->p.depth > o->p.radius)) {
    fprintf(stderr, "bem-bench: --depth %g m must exceed --radius %g m (the cavity must lie below the surface)\n",
            o->p.depth, o->p.radius);
    return 2;
  }
  if (o->mode == BEM_MODE_BOX) {
    if (!(o->p.width > 2 * o->p.radius) || !(o->p.height > o->p.depth + o->p.radius)) {
      fprintf(stderr, "bem-bench: the box %g m x %g m must contain the cavity (width > 2r, height > h + r)\n",
              o->p.width, o->p.height);
      return 2;
    }
    if (o->xmax > 0.5 * o->p.width) {
      fprintf(stderr, "bem-bench: --xmax %g m reaches beyond the box half-width %g m\n",
              o->xmax, 0.5 * o->p.width);
      return 2;
    }
  }
  /* the fixed point of the Mindlin reference (and of the BEM's in the half and full planes) */
  const double d = o->p.dh * o->p.depth;
  if (fabs(d - o->p.depth) <= o->p.radius) {
    fprintf(stderr, "bem-bench: --dh %g puts the fixed point at %g m depth, inside the cavity (%g-%g m); "
            "allowed d/h outside [%g, %g]\n", o->p.dh, d, o->p.depth - o->p.radius, o->p.depth + o->p.radius,
            1 - o->p.radius / o->p.depth, 1 + o->p.radius / o->p.depth);
    return 2;
  }
  if (o->mode == BEM_MODE_HALFPLANE) {
    const double S = o->p.halfplane_size;
    if (!(o->p.depth + o->p.radius < 0.25 * S)) {
      fprintf(stderr, "bem-bench: --depth %g m: the half-plane mode (truncated at %g m) needs depth + "
              "radius < %g m\n", o->p.depth, S, 0.25 * S);
      return 2;
    }
    if (!(d < S)) {
      fprintf(stderr, "bem-bench: --dh %g puts the fixed point at %g m depth, below the half plane's "
              "truncation at %g m; allowed d/h < %g\n", o->p.dh, d, S, S / o->p.depth);
      return 2;
    }
  }
  if (o->xmax / o->dx > 1e6) {
    fprintf(stderr, "bem-bench: --xmax / --dx gives more than 2e6 samples\n");
    return 2;
  }
  return 0;
}
