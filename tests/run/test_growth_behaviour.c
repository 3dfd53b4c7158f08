/* Issue 8 item 2, the paper's behaviours (sections 3.1 and 3.3) on measured quantities:
 * subrosion growth of the cases/deadsea models in a small full-DEM box (mode dem, 30 m x 20 m,
 * about 1 470 particles, the zone 10 m deep, e = 1 m, A0 = 2 m^2 per round: the paper's
 * geometry scaled down about 3 x). Asserted from /rounds and /growth of the run files.
 *
 * test_growth_behaviour DOLINE WORKDIR: the uniform materials.
 *  - mud subsides gradually before it collapses: it reaches a collapse onset, and before the
 *    onset some round moves the surface above the zone by at least 0.5 mm but every round by
 *    less than the collapse threshold (0.05 m); after the onset it sustains no cavity;
 *  - alluvium sustains its cavity in every round before the onset and collapses suddenly: the
 *    onset round moves the surface at least 100 x the largest motion of the rounds before;
 *  - the uniform alluvium collapses after more removed volume than the uniform mud;
 *  - salt keeps a stable cavity up to a thin bridge (3.1: "large stable cavities ...
 *    essentially unaffected by deformation of the surrounding material - until only a thin
 *    bridge of overburden is left"; 3.3: "no surface subsidence ... before the collapse"): in
 *    every round before the bridge fails (the first round that moves the surface by the
 *    collapse threshold) the cavity is sustained, the surface moves by less than 5 mm, and
 *    fewer than 1 % of the bonds break in all those rounds together; the roof over the cavity
 *    thins from more than 6 m to at most 1.92 m (3 mean particle diameters: "a few") in the
 *    last of them; the failure moves the surface at least 100 x the largest motion before;
 *    the collapse onset is that round, with T/D_crit the T/D_cav of the cavity that fell.
 * Measured (bench/RESULTS.md, "Sinkhole growth"): mud 1 and 4 mm before its onset at 6.5 m^3;
 * alluvium at most 8 mm per round for 37 rounds, then 8.1 m in round 38 at 82 m^3; salt
 * sustained 44 rounds with no break and at most 2.6 mm per round while its roof thinned from
 * 8.1 m to 1.26 m, then 9.05 m in round 45 at 97.7 m^3 (seed 2: 39 rounds, 6 breaks, roof
 * 7.9 m to 1.47 m, then 8.55 m in round 40 at 86.9 m^3; so the roof limit leaves about a
 * particle diameter above the thicker of the two bridges).
 *
 * test_growth_behaviour DOLINE WORKDIR layered UNIFORM_WORKDIR: the layered models (3.2, 3.3:
 * "for layered materials with mud as the subrosion-affected interlayer, the ground tends to
 * fail clearly earlier than for the uniform materials"): alluvium-on-mud and salt-on-mud with
 * the paper's layering scaled with the box (cover 0-4 m, mud 4-13 m, the cover material
 * below; the zone in the mud as in the paper), each run to at most the onset volume of its
 * uniform cover material read from UNIFORM_WORKDIR (the run files of the first form): each
 * reaches a collapse onset after at most 0.75 x the uniform cover's onset volume.
 * Measured: alluvium-on-mud onset at 38.9 m^3 (0.47 x alluvium's 82.2 m^3), salt-on-mud at
 * 12.9 m^3 (0.13 x salt's 99.8 m^3): the factor 0.75 leaves the layered alluvium 60 % more
 * volume (10 rounds) than it took.
 *
 * About 6 CPU-minutes (uniform) and 8 (layered): label long. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run_test.h"

/* The collapse threshold of the cases ([void] collapse_threshold, DESIGN.md section 3). */
#define COLLAPSE_THRESHOLD 0.05
/* Mean particle diameter of the cases (R uniform in 0.24-0.40 m), m. */
#define MEAN_DIAMETER 0.64

static double *column(doline_h5 *h, const char *name, size_t n)
{
  double *v = NULL;
  size_t m = 0;
  if (doline_h5_table_column(h, "/rounds", name, &v, &m) != DOLINE_OK || m != n) {
    fprintf(stderr, "/rounds column %s: %s\n", name, doline_errmsg());
    free(v);
    return NULL;
  }
  return v;
}

enum { C_MOTION, C_SUSTAINED, C_VOLUME, C_ROOF, C_BREAK_T, C_BREAK_S, C_BONDS, C_SUBSIDENCE, C_NCOL };
static const char *const col_name[C_NCOL] = {"surface_motion", "cavity_sustained", "removed_volume", "cavity_roof",
                                             "breaks_tension", "breaks_shear", "bonds", "peak_subsidence"};

typedef struct growth_run {
  size_t n;
  double *c[C_NCOL];
  double onset_round, onset_volume, td_crit, td_kind;
} growth_run;

static void free_run(growth_run *g)
{
  for (int k = 0; k < C_NCOL; k++)
    free(g->c[k]);
  memset(g, 0, sizeof *g);
}

static double growth_value(doline_h5 *h, const char *name)
{
  double *v = NULL, x = NAN;
  size_t dims[2];
  int rank = 0;
  if (doline_h5_read_double(h, name, &rank, dims, &v) == DOLINE_OK && v)
    x = v[0];
  free(v);
  return x;
}

/* Reads WORK/NAME/run.h5. */
static int read_run(const char *work, const char *name, growth_run *g)
{
  memset(g, 0, sizeof *g);
  char file[2048];
  snprintf(file, sizeof file, "%s/%s/run.h5", work, name);
  doline_h5 *h = NULL;
  if (doline_h5_open(file, 0, &h) != DOLINE_OK) {
    fprintf(stderr, "%s: %s\n", file, doline_errmsg());
    return 1;
  }
  size_t n = 0;
  double *r = NULL;
  if (doline_h5_table_column(h, "/rounds", "round", &r, &n) != DOLINE_OK)
    n = 0;
  free(r);
  int bad = n == 0;
  for (int k = 0; k < C_NCOL && !bad; k++)
    bad = !(g->c[k] = column(h, col_name[k], n));
  g->onset_round = growth_value(h, "/growth/onset_round");
  g->onset_volume = growth_value(h, "/growth/onset_volume");
  g->td_crit = growth_value(h, "/growth/td_crit");
  g->td_kind = growth_value(h, "/growth/td_kind");
  doline_h5_close(h);
  g->n = bad ? 0 : n;
  if (bad)
    free_run(g);
  return g->n > 0 ? 0 : 1;
}

/* Runs cases/deadsea/CASE.ini in the small box (EXTRA: more --set options) into WORK/CASE. The
 * cases' min_removed_volume (220 m^3, Table 6's stage in the 400 m model) is off here: the
 * small box's runs stop rounds_after_collapse rounds after the onset, as they were measured. */
static int run_case(const char *doline, const char *src, const char *work, const char *name, const char *extra,
                    growth_run *g)
{
  if (sh("OMP_NUM_THREADS=1 '%s' run --quiet --output '%s' --set case.mode=dem --set domain.width=30m "
         "--set domain.height=20m --set void.depth=10m --set void.area0=2m^2 --set void.eccentricity=1m "
         "--set equilibrium.round_max_steps=60000 --set output.pictures=false --set output.profile_half_width=0m "
         "--set 'void.min_removed_volume=0 m^3' %s '%s/cases/deadsea/%s.ini' > '%s/%s.out' 2>&1",
         doline, work, extra, src, name, work, name) != 0) {
    fprintf(stderr, "%s: the run failed (see %s/%s.out)\n", name, work, name);
    memset(g, 0, sizeof *g);
    return 1;
  }
  return read_run(work, name, g);
}

/* The round number of the collapse onset (n + 1 when there is none). */
static size_t onset_of(const growth_run *g)
{
  return isfinite(g->onset_round) && g->onset_round >= 1 ? (size_t)g->onset_round : g->n + 1;
}

static int uniform(const char *doline, const char *src, const char *work)
{
  CHECK(sh("rm -rf '%s' && mkdir -p '%s'", work, work) == 0);
  growth_run mud, all, salt;
  CHECK(run_case(doline, src, work, "mud", "--set layer.all.bottom=20m", &mud) == 0);
  CHECK(run_case(doline, src, work, "alluvium", "--set layer.all.bottom=20m", &all) == 0);
  /* one round after the onset is enough for salt: the assertions end at the onset */
  CHECK(run_case(doline, src, work, "salt", "--set layer.all.bottom=20m --set void.rounds_after_collapse=1", &salt) ==
        0);

  if (mud.n > 0) {
    /* mud: gradual subsidence, then collapse, then no cavity */
    CHECK(isfinite(mud.onset_round) && mud.onset_round >= 2 && (size_t)mud.onset_round <= mud.n);
    double pre_max = 0;
    size_t on = onset_of(&mud);
    for (size_t k = 0; k + 1 < on && k < mud.n; k++)
      pre_max = fmax(pre_max, fabs(mud.c[C_MOTION][k]));
    int sustained_after = 0;
    for (size_t k = on; k < mud.n; k++)
      sustained_after += mud.c[C_SUSTAINED][k] > 0.5;
    printf("mud: onset round %.0f at %.2f m^3; before it the surface moved up to %.4f m; %d of %zu later rounds "
           "sustain a cavity\n", mud.onset_round, mud.onset_volume, pre_max, sustained_after,
           mud.n >= on ? mud.n - on : 0);
    CHECK(pre_max >= 5e-4 && pre_max < COLLAPSE_THRESHOLD);
    CHECK(sustained_after == 0);
  }

  if (all.n > 0) {
    /* alluvium: sustained cavity, then a sudden collapse */
    CHECK(isfinite(all.onset_round) && all.onset_round >= 2 && (size_t)all.onset_round <= all.n);
    size_t ona = onset_of(&all) <= all.n ? onset_of(&all) : all.n;
    double before = 0;
    int sustained_before = 0;
    for (size_t k = 0; k + 1 < ona; k++) {
      before = fmax(before, fabs(all.c[C_MOTION][k]));
      sustained_before += all.c[C_SUSTAINED][k] > 0.5;
    }
    double at = fabs(all.c[C_MOTION][ona - 1]);
    printf("alluvium: onset round %.0f at %.2f m^3; cavity sustained in %d of the %zu rounds before; surface "
           "motion %.4f m in the onset round against at most %.4f m before (%.0f x)\n", all.onset_round,
           all.onset_volume, sustained_before, ona - 1, at, before, before > 0 ? at / before : INFINITY);
    CHECK(sustained_before == (int)(ona - 1));
    CHECK(at >= 100.0 * before && at >= COLLAPSE_THRESHOLD);
  }

  /* the uniform alluvium takes more removal than the uniform mud before it collapses */
  CHECK(all.onset_volume > mud.onset_volume);

  if (salt.n > 0) {
    /* salt: the bridge fails in the first round that moves the surface by the collapse
     * threshold; before it, a stable sustained cavity under a thinning roof */
    size_t kf = 0;
    while (kf < salt.n && !(fabs(salt.c[C_MOTION][kf]) >= COLLAPSE_THRESHOLD))
      kf++;
    CHECK(kf >= 2 && kf < salt.n); /* kf: 0-based index of the failure round */
    if (kf >= 2 && kf < salt.n) {
      double before = 0, breaks = 0;
      int sustained = 0;
      for (size_t k = 0; k < kf; k++) {
        before = fmax(before, fabs(salt.c[C_MOTION][k]));
        sustained += salt.c[C_SUSTAINED][k] > 0.5;
        breaks += salt.c[C_BREAK_T][k] + salt.c[C_BREAK_S][k];
      }
      double roof0 = salt.c[C_ROOF][0], roof = salt.c[C_ROOF][kf - 1], at = fabs(salt.c[C_MOTION][kf]);
      printf("salt: cavity sustained in %d of the %zu rounds before the bridge fails in round %zu at %.2f m^3; "
             "roof %.2f m in round 1, %.2f m (%.1f mean diameters) in round %zu; surface motion at most %.4f m per "
             "round before (subsidence %.4f m), %.3f m in round %zu (%.0f x); %.0f breaks before of %.0f bonds; "
             "collapse onset flagged in round %.0f at %.2f m^3\n",
             sustained, kf, kf + 1, salt.c[C_VOLUME][kf], roof0, roof, roof / MEAN_DIAMETER, kf, before,
             salt.c[C_SUBSIDENCE][kf - 1], at, kf + 1, before > 0 ? at / before : INFINITY, breaks,
             salt.c[C_BONDS][0], salt.onset_round, salt.onset_volume);
      CHECK(sustained == (int)kf);
      CHECK(before < 5e-3);
      CHECK(breaks < 0.01 * salt.c[C_BONDS][0]);
      CHECK(roof0 > 6.0 && roof <= 3.0 * MEAN_DIAMETER);
      CHECK(at >= 100.0 * before);
      /* the collapse onset is the bridge's fall (round kf + 1), and T/D_crit is the T/D_cav of
       * the cavity that fell: its roof (<= 3 mean diameters, above) over its width (2 x the
       * zone's half-width a at least; measured 1.26 m / 17.8 m = 0.071, the paper's salt 0.02-0.08) */
      printf("salt: T/D_crit %.4g (kind %.0f)\n", salt.td_crit, salt.td_kind);
      CHECK(salt.onset_round == (double)(kf + 1));
      CHECK(salt.td_kind == 1 && salt.td_crit > 0 && salt.td_crit < 0.15);
    }
  }
  free_run(&mud);
  free_run(&all);
  free_run(&salt);
  return check_report("test_growth_behaviour");
}

/* The paper's layering (cover 0-13 m, mud 13-40 m, the cover material below; zone 30 m deep)
 * scaled with the box: cover 0-4 m, mud 4-13 m, the cover material to the box's 20 m; the
 * 10 m deep zone in the mud, 6 m below its top as in the paper (17 m / 3). */
#define LAYERS "--set layer.cover.bottom=4m --set layer.mobile.top=4m --set layer.mobile.bottom=13m " \
               "--set layer.basement.top=13m --set layer.basement.bottom=20m"

static int layered(const char *doline, const char *src, const char *work, const char *uniform_work)
{
  CHECK(sh("rm -rf '%s' && mkdir -p '%s'", work, work) == 0);
  static const char *const cover[2] = {"alluvium", "salt"};
  static const char *const model[2] = {"alluvium-on-mud", "salt-on-mud"};
  for (int m = 0; m < 2; m++) {
    growth_run u, g;
    if (read_run(uniform_work, cover[m], &u) != 0 || !isfinite(u.onset_volume)) {
      fprintf(stderr, "%s: no onset volume of the uniform %s in %s (run test_growth_behaviour first)\n",
              model[m], cover[m], uniform_work);
      CHECK(0);
      free_run(&u);
      continue;
    }
    /* stop at the uniform cover's onset volume: a layered model that has not collapsed by
     * then fails the comparison anyway */
    char extra[512];
    snprintf(extra, sizeof extra, "%s --set void.rounds_after_collapse=1 --set 'void.max_removed_volume=%.3f m^3'",
             LAYERS, u.onset_volume);
    CHECK(run_case(doline, src, work, model[m], extra, &g) == 0);
    if (g.n > 0) {
      size_t on = onset_of(&g);
      double before = 0, sub = 0;
      for (size_t k = 0; k + 1 < on && k < g.n; k++)
        before = fmax(before, fabs(g.c[C_MOTION][k]));
      if (on >= 2 && on - 2 < g.n)
        sub = g.c[C_SUBSIDENCE][on - 2];
      printf("%s: onset round %.0f at %.2f m^3 against the uniform %s's %.2f m^3 (%.2f x); surface motion at most "
             "%.4f m per round before (subsidence %.4f m), %.3f m in the onset round\n", model[m], g.onset_round,
             g.onset_volume, cover[m], u.onset_volume, g.onset_volume / u.onset_volume, before, sub,
             on <= g.n ? fabs(g.c[C_MOTION][on - 1]) : NAN);
      CHECK(isfinite(g.onset_volume) && g.onset_volume <= 0.75 * u.onset_volume);
    }
    free_run(&u);
    free_run(&g);
  }
  return check_report("test_growth_layered");
}

int main(int argc, char **argv)
{
  if (argc != 3 && !(argc == 5 && !strcmp(argv[3], "layered"))) {
    fprintf(stderr, "usage: %s DOLINE WORKDIR [layered UNIFORM_WORKDIR]\n", argv[0]);
    return 2;
  }
  const char *src = getenv("DOLINE_SOURCE_DIR");
  src = src ? src : ".";
  return argc == 5 ? layered(argv[1], src, argv[2], argv[4]) : uniform(argv[1], src, argv[2]);
}
