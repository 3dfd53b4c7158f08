/* Issue 8 item 2, the paper's behaviours (section 3.1) on measured quantities: subrosion growth
 * of cases/deadsea/mud.ini and alluvium.ini in a small full-DEM box (mode dem, 30 m x 20 m,
 * 1 467 particles, the zone 10 m deep, e = 1 m, A0 = 2 m^2 per round: the paper's geometry
 * scaled down about 3 x). Asserted from /rounds and /growth of the two run files:
 *  - mud subsides gradually before it collapses: it reaches a collapse onset, and before the
 *    onset some round moves the surface above the zone by at least 0.5 mm but every round by
 *    less than the collapse threshold (0.05 m); after the onset it sustains no cavity;
 *  - alluvium sustains its cavity in every round before the onset and collapses suddenly: the
 *    onset round moves the surface at least 100 x the largest motion of the rounds before;
 *  - the uniform alluvium collapses after more removed volume than the uniform mud.
 * Measured (bench/RESULTS.md, "Sinkhole growth"): mud 1 and 4 mm before its onset at 6.5 m^3;
 * alluvium at most 8 mm per round for 37 rounds, then 8.1 m in round 38 at 82 m^3.
 * About 3.5 CPU-minutes: label long.
 * usage: test_growth_behaviour DOLINE WORKDIR */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run_test.h"

static double *column(doline_h5 *h, const char *name, size_t *n)
{
  double *v = NULL;
  if (doline_h5_table_column(h, "/rounds", name, &v, n) != DOLINE_OK) {
    fprintf(stderr, "/rounds column %s: %s\n", name, doline_errmsg());
    *n = 0;
    return NULL;
  }
  return v;
}

typedef struct growth_run {
  size_t n;
  double *motion, *sustained, *volume;
  double onset_round, onset_volume;
} growth_run;

static int run_case(const char *doline, const char *src, const char *work, const char *name, growth_run *g)
{
  memset(g, 0, sizeof *g);
  char cmd[4096], file[2048];
  snprintf(cmd, sizeof cmd,
           "OMP_NUM_THREADS=1 '%s' run --quiet --output '%s' --set case.mode=dem --set domain.width=30m "
           "--set domain.height=20m --set layer.all.bottom=20m --set void.depth=10m --set void.area0=2m^2 "
           "--set void.eccentricity=1m --set equilibrium.round_max_steps=60000 --set output.pictures=false "
           "--set output.profile_half_width=0m '%s/cases/deadsea/%s.ini' > '%s/%s.out' 2>&1",
           doline, work, src, name, work, name);
  if (sh("%s", cmd) != 0) {
    fprintf(stderr, "%s: the run failed (see %s/%s.out)\n", name, work, name);
    return 1;
  }
  snprintf(file, sizeof file, "%s/%s/run.h5", work, name);
  doline_h5 *h = NULL;
  if (doline_h5_open(file, 0, &h) != DOLINE_OK)
    return 1;
  size_t n1 = 0, n2 = 0, n3 = 0;
  g->motion = column(h, "surface_motion", &n1);
  g->sustained = column(h, "cavity_sustained", &n2);
  g->volume = column(h, "removed_volume", &n3);
  double *v = NULL;
  size_t dims[2];
  int rank = 0;
  g->onset_round = g->onset_volume = NAN;
  if (doline_h5_read_double(h, "/growth/onset_round", &rank, dims, &v) == DOLINE_OK && v)
    g->onset_round = v[0];
  free(v);
  v = NULL;
  if (doline_h5_read_double(h, "/growth/onset_volume", &rank, dims, &v) == DOLINE_OK && v)
    g->onset_volume = v[0];
  free(v);
  doline_h5_close(h);
  g->n = n1 == n2 && n2 == n3 ? n1 : 0;
  return g->n > 0 ? 0 : 1;
}

static void free_run(growth_run *g)
{
  free(g->motion);
  free(g->sustained);
  free(g->volume);
}

int main(int argc, char **argv)
{
  if (argc < 3) {
    fprintf(stderr, "usage: %s DOLINE WORKDIR\n", argv[0]);
    return 2;
  }
  const char *src = getenv("DOLINE_SOURCE_DIR");
  src = src ? src : ".";
  CHECK(sh("rm -rf '%s' && mkdir -p '%s'", argv[2], argv[2]) == 0);
  growth_run mud, all;
  CHECK(run_case(argv[1], src, argv[2], "mud", &mud) == 0);
  CHECK(run_case(argv[1], src, argv[2], "alluvium", &all) == 0);

  /* mud: gradual subsidence, then collapse, then no cavity */
  CHECK(isfinite(mud.onset_round) && mud.onset_round >= 2 && (size_t)mud.onset_round <= mud.n);
  double pre_max = 0;
  size_t on = isfinite(mud.onset_round) ? (size_t)mud.onset_round : mud.n + 1;
  for (size_t k = 0; k + 1 < on && k < mud.n; k++)
    pre_max = fmax(pre_max, fabs(mud.motion[k]));
  int sustained_after = 0;
  for (size_t k = on; k < mud.n; k++)
    sustained_after += mud.sustained[k] > 0.5;
  printf("mud: onset round %.0f at %.2f m^3; before it the surface moved up to %.4f m; %d of %zu later rounds "
         "sustain a cavity\n", mud.onset_round, mud.onset_volume, pre_max, sustained_after,
         mud.n >= on ? mud.n - on : 0);
  CHECK(pre_max >= 5e-4 && pre_max < 0.05);
  CHECK(sustained_after == 0);

  /* alluvium: sustained cavity, then a sudden collapse */
  CHECK(isfinite(all.onset_round) && all.onset_round >= 2 && (size_t)all.onset_round <= all.n);
  size_t ona = isfinite(all.onset_round) ? (size_t)all.onset_round : all.n;
  double before = 0;
  int sustained_before = 0;
  for (size_t k = 0; k + 1 < ona; k++) {
    before = fmax(before, fabs(all.motion[k]));
    sustained_before += all.sustained[k] > 0.5;
  }
  double at = ona >= 1 && ona <= all.n ? fabs(all.motion[ona - 1]) : 0;
  printf("alluvium: onset round %.0f at %.2f m^3; cavity sustained in %d of the %zu rounds before; surface motion "
         "%.4f m in the onset round against at most %.4f m before (%.0f x)\n", all.onset_round, all.onset_volume,
         sustained_before, ona - 1, at, before, before > 0 ? at / before : INFINITY);
  CHECK(sustained_before == (int)(ona - 1));
  CHECK(at >= 100.0 * before && at >= 0.05);

  /* the uniform alluvium takes more removal than the uniform mud before it collapses */
  CHECK(all.onset_volume > mud.onset_volume);
  free_run(&mud);
  free_run(&all);
  return check_report("test_growth_behaviour");
}
