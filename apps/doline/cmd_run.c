/* doline run: one case (DESIGN.md section 1). Loads and checks the case, then writes into
 * [output] directory/NAME: run.h5 (the case text, build version, start and end time,
 * status, results), run.log, and the mode's outputs. Without CASE it runs the built-in
 * quick-start case (cases/quickstart.ini as it was at build time). --resume RUNDIR continues
 * a run of mode dem or hybrid from its last good checkpoint (issue 9). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "run.h"

const char cmd_run_summary[] = "run a case file (modes bem, dem, hybrid)";

static void usage(FILE *f)
{
  fprintf(f,
          "usage: doline run [--output DIR] [--set SECTION.KEY=VALUE]... [--quiet] [CASE]\n"
          "       doline run --resume RUNDIR [--quiet]\n"
          "Runs the case file CASE; without CASE the built-in quick-start case (%s).\n"
          "  --resume RUNDIR  continue the run whose output directory is RUNDIR from its last good\n"
          "                 checkpoint (RUNDIR/checkpoint.ck, else checkpoint.prev.ck; written once\n"
          "                 the assembly is built and every [output] checkpoint_rounds rounds); the\n"
          "                 case is the one stored in the checkpoint, the results are those of an\n"
          "                 uninterrupted run\n"
          "  --output DIR   write into DIR/NAME instead of [output] directory/NAME (NAME: [case] name)\n"
          "  --set S.K=V    override key K of section [S] as if the file said `K = V`\n"
          "                 (e.g. --set void.depth=30m, --set material.salt.bem_modulus=2GPa)\n"
          "  --quiet        no progress line\n"
          "Writes NAME/run.h5 (case text, version, times, status, /results) and run.log; a cavity\n"
          "(modes bem, dem, hybrid with [void] method M1-M4) also /profile, profile.csv and\n"
          "profile.png, and for dem and hybrid /assembly, /bulk (measured porosity, K0, density,\n"
          "E, nu) and /comparison (the DEM against the BEM run with them); subrosion growth\n"
          "([void] method = growth) /rounds, /profiles, /stages, rounds.csv, profiles.png and\n"
          "pictures/. Modes dem and hybrid also write checkpoint.ck (see --resume).\n"
          "Exit status: 0 ok, 1 run failed, 2 bad input (nothing is written then).\n",
          run_default_case_name);
}

int cmd_run(int argc, char **argv)
{
  run_request rq = {0};
  /* run_override_parse cuts its text in pieces: a copy, so the command line (ps, pkill -f) stays as typed */
  static char sets[RUN_MAX_OVERRIDES][1024];
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      usage(stdout);
      return 0;
    }
    if (!strcmp(a, "--quiet")) {
      rq.quiet = 1;
    } else if (!strcmp(a, "--resume")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "doline run: --resume needs the run's output directory (see --help)\n");
        return 2;
      }
      rq.resume_dir = argv[++i];
    } else if (!strcmp(a, "--output") || !strcmp(a, "--set")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "doline run: %s needs a value (see --help)\n", a);
        return 2;
      }
      if (a[2] == 'o') {
        rq.output_root = argv[++i];
        if (!*rq.output_root) { /* "" + "/NAME" would write at the file system's root */
          fprintf(stderr, "doline run: --output '': an empty directory; allowed: a path, e.g. --output out\n");
          return 2;
        }
      } else {
        if (rq.noverrides == RUN_MAX_OVERRIDES) {
          fprintf(stderr, "doline run: at most %d --set options\n", RUN_MAX_OVERRIDES);
          return 2;
        }
        const char *v = argv[++i];
        char *cp = sets[rq.noverrides];
        if (strlen(v) >= sizeof sets[0]) {
          fprintf(stderr, "doline run: --set '%.40s...': longer than %zu characters\n", v, sizeof sets[0] - 1);
          return 2;
        }
        snprintf(cp, sizeof sets[0], "%s", v);
        if (!run_override_parse(cp, &rq.overrides[rq.noverrides])) {
          fprintf(stderr, "doline run: --set '%s': expected SECTION.KEY=VALUE, e.g. void.depth=30m\n", v);
          return 2;
        }
        rq.noverrides++;
      }
    } else if (a[0] == '-' && a[1]) {
      fprintf(stderr, "doline run: unknown option %s (see --help)\n", a);
      return 2;
    } else if (rq.case_path) {
      fprintf(stderr, "doline run: one case at a time ('%s' and '%s'); use doline ensemble for several\n",
              rq.case_path, a);
      return 2;
    } else {
      rq.case_path = a;
    }
  }
  if (rq.resume_dir && (rq.case_path || rq.noverrides || rq.output_root)) {
    fprintf(stderr, "doline run: --resume takes the case, its --set values and the output directory from the "
                    "checkpoint; give no CASE, --set or --output with it\n");
    return 2;
  }
  if (!rq.case_path && !rq.resume_dir) {
    rq.case_text = run_default_case_text;
    rq.case_name = run_default_case_name;
  }
  run_report rep;
  int st = run_execute(&rq, &rep);
  if (st != RUN_OK) {
    fprintf(stderr, "doline run: %s\n", rep.message);
    return st;
  }
  const run_results *r = &rep.res;
  if (isnan(r->collapse)) /* a cavity (modes bem, dem, hybrid with M1-M4) */
    printf("%s: ok in %.2f s: Uy above the cavity %.4f mm, peak subsidence %.4f mm at x = %g m, "
           "peak uplift %.4f mm, peak |Ux| %.4f mm\n",
           rep.name, rep.wall, 1e3 * r->uy_axis, 1e3 * r->peak_subsidence, r->x_peak_subsidence,
           1e3 * r->peak_uplift, 1e3 * r->peak_ux);
  else
    printf("%s: ok in %.2f s: %.1f m^3 removed, %s, De %.3f m, Di %.2f m, peak subsidence %.4f mm at x = %g m\n",
           rep.name, rep.wall, r->removed_volume,
           r->collapse > 0 ? "collapsed" : "no collapse", r->de, r->di, 1e3 * r->peak_subsidence, r->x_peak_subsidence);
  printf("wrote %s: %s\n", rep.dir, rep.outputs);
  return 0;
}
