/* run_growth_execute ([void] method = growth) on a small gravity-loaded bonded hexagonal packing
 * (24 m x 12 m, R = 0.3 m, walls left, right, bottom), driven through the run_model callbacks
 * exactly as modes dem and hybrid drive it (the callbacks here: dem_cycle_to_equilibrium and
 * a surface particle line). Two materials:
 *   strong (bonds of 1000 MPa): the cavity is sustained: closed, its height follows the
 *   zone's b, the surface hardly moves (< 5 mm), no collapse onset;
 *   weak (bonds of 1 kPa): the roof fails: the cavity is not sustained, the surface above
 *   subsides by more than the threshold and the collapse onset is detected, after which the
 *   run stops rounds_after_collapse rounds later; with min_removed_volume set beyond that
 *   stop, it goes on until that volume is removed.
 * Also asserted: the removed volume is the sum of the rounds' areas, each round removes its
 * target within one particle, the stop at max_removed_volume, the files (/rounds, /stages,
 * /growth, /profiles, rounds.csv, pictures). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "check.h"
#include "doline/dem_measure.h"
#include "run_growth_int.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define R 0.3
#define W 24.0
#define H 12.0

typedef struct tctx {
  dem_tracker *surf; /* the particles of the top two rows, by reference x ascending */
  int n;
  double *x0;
} tctx;

static int t_equil(run_model *m, double target, int64_t max_steps, double *ratio, int64_t *steps)
{
  int64_t s0 = dem_step(m->sim);
  int rc = dem_cycle_to_equilibrium(m->sim, target, max_steps, ratio);
  if (steps)
    *steps = dem_step(m->sim) - s0;
  return rc;
}

/* displacement of the surface particles, interpolated linearly in their reference x */
static int t_surface(run_model *m, const double *x, size_t n, double *u)
{
  tctx *t = m->ctx;
  int nb = t->n;
  double *ux = malloc(sizeof(double) * nb), *uy = malloc(sizeof(double) * nb);
  dem_tracker_get(t->surf, m->sim, NULL, NULL, ux, uy, NULL);
  for (size_t i = 0; i < n; i++) {
    int k = 0;
    while (k < nb - 2 && t->x0[k + 1] < x[i])
      k++;
    double f = (x[i] - t->x0[k]) / (t->x0[k + 1] - t->x0[k]);
    f = fmin(1.0, fmax(0.0, f));
    u[2 * i] = (1 - f) * ux[k] + f * ux[k + 1];
    u[2 * i + 1] = (1 - f) * uy[k] + f * uy[k + 1];
  }
  free(ux), free(uy);
  return DOLINE_OK;
}

static const double *sort_key;
static int cmp_idx(const void *a, const void *b)
{
  double x = sort_key[*(const int *)a], y = sort_key[*(const int *)b];
  return (x > y) - (x < y);
}

static int surface_line(dem_sim *sim, double ytop, tctx *t)
{
  int n = dem_particle_count(sim), ns = 0;
  int *ids = malloc(sizeof(int) * n), *ord = malloc(sizeof(int) * n), *sel = malloc(sizeof(int) * n);
  double *x = malloc(sizeof(double) * n), *y = malloc(sizeof(double) * n);
  dem_particle_ids(sim, ids);
  dem_get_field(sim, DEM_X, n, NULL, x);
  dem_get_field(sim, DEM_Y, n, NULL, y);
  for (int i = 0; i < n; i++)
    if (y[i] + R > ytop - 1.2)
      ord[ns++] = i;
  sort_key = x;
  qsort(ord, (size_t)ns, sizeof(int), cmp_idx);
  t->n = ns;
  t->x0 = malloc(sizeof(double) * ns);
  for (int k = 0; k < ns; k++)
    sel[k] = ids[ord[k]], t->x0[k] = x[ord[k]];
  int rc = dem_tracker_create(sim, ns, sel, &t->surf);
  free(ids), free(ord), free(sel), free(x), free(y);
  return rc;
}

static int t_reset(run_model *m)
{
  tctx *t = m->ctx;
  return dem_tracker_reset(t->surf, m->sim);
}

/* the packing, settled under gravity, bonded, settled again */
static dem_sim *packing(double strength, double *ytop)
{
  dem_sim *s;
  dem_material mt;
  dem_material_default(&mt);
  mt.density = 2500;
  mt.pb_ten = mt.pb_coh = strength;
  if (dem_create(&s) || dem_material_add(s, &mt, NULL))
    return NULL;
  dem_set_gap(s, 0.02);
  dem_set_damping(s, 0.7);
  dem_set_timestep_safety(s, 0.5);
  dem_set_threads(s, 1);
  double dy = R * sqrt(3.0);
  int ny = (int)(H / dy), nx = (int)(W / (2 * R));
  *ytop = -INFINITY;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      double x = -W / 2 + R + 2 * R * i + (j % 2 ? R : 0.0), y = -H + R + dy * j;
      if (x > W / 2 - R + 1e-9)
        continue;
      if (dem_particle_add(s, x, y, R, 0, NULL))
        return NULL;
      *ytop = fmax(*ytop, y + R);
    }
  dem_wall w = {0};
  w.emod = 5e9, w.kratio = 2.5, w.friction = 0.0;
  w.x0 = -W / 2, w.y0 = -H, w.x1 = W / 2, w.y1 = -H;
  dem_wall_add(s, &w, NULL);
  w.x0 = -W / 2, w.y0 = -H, w.x1 = -W / 2, w.y1 = 2;
  dem_wall_add(s, &w, NULL);
  w.x0 = W / 2, w.y0 = -H, w.x1 = W / 2, w.y1 = 2;
  dem_wall_add(s, &w, NULL);
  dem_set_gravity(s, 0, -9.81);
  double ratio;
  dem_cycle_to_equilibrium(s, 1e-5, 100000, &ratio);
  dem_bonds_install(s, -1, NULL);
  dem_cycle_to_equilibrium(s, 1e-5, 100000, &ratio);
  return s;
}

static double col_last(doline_h5 *h5, const char *c, double **all, size_t *n)
{
  double *v = NULL;
  size_t k = 0;
  if (doline_h5_table_column(h5, "/rounds", c, &v, &k) || k == 0) {
    free(v);
    *n = 0;
    if (all)
      *all = NULL;
    return NAN;
  }
  double last = v[k - 1];
  *n = k;
  if (all)
    *all = v;
  else
    free(v);
  return last;
}

static size_t count_lines(const char *path)
{
  FILE *f = fopen(path, "r");
  if (!f)
    return 0;
  size_t n = 0;
  int c;
  while ((c = fgetc(f)) != EOF)
    n += c == '\n';
  fclose(f);
  return n;
}

static int exists(const char *p)
{
  struct stat sb;
  return stat(p, &sb) == 0;
}

typedef struct outcome {
  size_t rounds;
  double removed, onset_round, onset_volume, td_crit;
  int sustained_last, collapse_any;
  double uy_axis, subsidence, cav_height_last, b_last;
  double removed_before_last; /* removed volume after the round before the last */
} outcome;

static void run_case(const char *root, const char *name, double strength, double max_volume,
                     double min_volume, int max_rounds, outcome *o)
{
  char dir[1024], path[1200];
  snprintf(dir, sizeof dir, "%s/%s", root, name);
  mkdir(root, 0777);
  mkdir(dir, 0777);
  double ytop;
  dem_sim *sim = packing(strength, &ytop);
  CHECK(sim != NULL);
  if (!sim)
    return;
  run_setup s;
  memset(&s, 0, sizeof s);
  s.nmat = 1;
  snprintf(s.mat[0].name, sizeof s.mat[0].name, "%s", name);
  s.mat[0].rmin = s.mat[0].rmax = R;
  s.nlayers = 1;
  s.layer[0] = (dem_layer){0.0, INFINITY, 0};
  s.ap.y0 = -H, s.ap.height = H, s.ap.rmin = R;
  snprintf(s.method, sizeof s.method, "growth");
  s.void_depth = 7.0, s.void_x = 0.0, s.eccentricity = 1.0, s.area0 = 1.5;
  s.law = DEM_GROWTH_CONSTANT;
  s.max_rounds = max_rounds, s.rounds_after_collapse = 1;
  s.max_removed_volume = max_volume, s.min_removed_volume = min_volume, s.collapse_threshold = 0.05;
  s.round_ratio = 1e-4, s.round_max_steps = 40000;
  s.snapshot_rounds = 3, s.pictures = 1, s.picture_colour = "displacement";
  s.profile_spacing = 0.5, s.profile_half_width = 0, s.depression_threshold = 0.05;
  tctx t = {NULL, 0, NULL};
  CHECK(surface_line(sim, ytop, &t) == DOLINE_OK);
  run_model m;
  memset(&m, 0, sizeof m);
  m.s = &s, m.sim = sim, m.ctx = &t;
  double prof[96];
  dem_surface_profile(sim, -W / 2, W / 2, 96, prof);
  double ys = 0;
  for (int i = 0; i < 96; i++)
    ys += prof[i] / 96;
  m.y_surface = ys;
  m.x_min = -W / 2 + 0.25, m.x_max = W / 2 - 0.25;
  m.equilibrate = t_equil, m.surface = t_surface, m.reset_reference = t_reset;
  snprintf(path, sizeof path, "%s/run.h5", dir);
  doline_h5 *h5 = NULL;
  CHECK(doline_h5_create(path, &h5) == DOLINE_OK);
  run_results res;
  memset(&res, 0, sizeof res);
  double t0 = doline_clock_seconds();
  int rc = run_growth_execute(&m, h5, dir, NULL, NULL, &res);
  if (rc)
    fprintf(stderr, "run_growth_execute: %s\n", doline_errmsg());
  CHECK(rc == DOLINE_OK);
  printf("%s: %.1f s, %d breaks\n", name, doline_clock_seconds() - t0, dem_breaks_count(sim));
  /* every round's break records are counted, then let go (run_growth.c): none is held */
  CHECK(dem_breaks_first(sim) == dem_breaks_count(sim));

  memset(o, 0, sizeof *o);
  double *vol = NULL, *area = NULL, *target = NULL, *sus = NULL, *col = NULL, *hgt = NULL, *bb = NULL;
  size_t n, n2;
  o->removed = col_last(h5, "removed_volume", &vol, &n);
  o->rounds = n;
  col_last(h5, "removed_area", &area, &n2);
  col_last(h5, "target_area", &target, &n2);
  col_last(h5, "cavity_sustained", &sus, &n2);
  col_last(h5, "collapse", &col, &n2);
  o->cav_height_last = col_last(h5, "cavity_height", &hgt, &n2);
  o->b_last = col_last(h5, "zone_b", &bb, &n2);
  o->uy_axis = col_last(h5, "uy_axis", NULL, &n2);
  o->subsidence = col_last(h5, "peak_subsidence", NULL, &n2);
  double sum = 0;
  for (size_t k = 0; k < n; k++) {
    sum += area[k];
    /* each round: target <= area < target + one particle */
    CHECK(area[k] >= target[k] && area[k] < target[k] + M_PI * R * R + 1e-9);
    CHECK_NEAR(vol[k], sum, 1e-9 * sum);
    o->collapse_any |= col[k] > 0;
    printf("  round %zu: dV %.2f cavity sustained %g height %.2f (b %.2f) collapse %g\n", k + 1, vol[k],
           sus[k], hgt[k], bb[k], col[k]);
  }
  o->sustained_last = n ? sus[n - 1] > 0 : 0;
  o->removed_before_last = n > 1 ? vol[n - 2] : 0;
  double *g = NULL;
  size_t gn = 0;
  CHECK(doline_h5_table_column(h5, "/growth", "onset_round", &g, &gn) == DOLINE_OK && gn == 1);
  o->onset_round = gn ? g[0] : NAN;
  free(g), g = NULL;
  doline_h5_table_column(h5, "/growth", "onset_volume", &g, &gn);
  o->onset_volume = gn ? g[0] : NAN;
  free(g), g = NULL;
  doline_h5_table_column(h5, "/growth", "td_crit", &g, &gn);
  o->td_crit = gn ? g[0] : NAN;
  free(g), g = NULL;
  size_t sn = 0;
  CHECK(doline_h5_table_size(h5, "/stages", NULL, &sn) == DOLINE_OK && sn == 3);
  CHECK(doline_h5_exists(h5, "/profiles/x") == 1);
  CHECK(doline_h5_exists(h5, "/profiles/r0001") == 1);
  CHECK(doline_h5_exists(h5, "/snapshots/000000") == 1);
  CHECK_NEAR(res.removed_volume, o->removed, 1e-12);
  free(vol), free(area), free(target), free(sus), free(col), free(hgt), free(bb);
  doline_h5_close(h5);
  snprintf(path, sizeof path, "%s/rounds.csv", dir);
  CHECK(count_lines(path) == o->rounds + 1);
  snprintf(path, sizeof path, "%s/pictures/round0000-material.png", dir);
  CHECK(exists(path));
  snprintf(path, sizeof path, "%s/pictures/round%04zu-shear.png", dir, o->rounds);
  CHECK(exists(path));
  snprintf(path, sizeof path, "%s/profiles.png", dir);
  CHECK(exists(path));
  dem_tracker_destroy(t.surf);
  free(t.x0);
  dem_destroy(sim);
}

int main(int argc, char **argv)
{
  const char *root = argc > 1 ? argv[1] : "run-growth";
  outcome st, wk;
  /* strong: 6 rounds of 1.5 m^2, stopped by max_removed_volume = 7 m^3 (after round 5) */
  run_case(root, "strong", 1e9, 7.0, 0.0, 20, &st);
  CHECK(st.rounds == 5);
  CHECK(st.removed >= 7.0 && st.removed < 7.0 + 1.5 + M_PI * R * R);
  CHECK(st.sustained_last == 1);
  CHECK(st.collapse_any == 0);
  CHECK(isnan(st.onset_round));
  /* the cavity fills the zone: its height within one radius (+ a cell) of b */
  CHECK_NEAR(st.cav_height_last, st.b_last, R + 0.1);
  CHECK(fabs(st.uy_axis) < 0.005);
  /* weak: the roof fails; onset detected, then one more round */
  run_case(root, "weak", 1e3, 0.0, 0.0, 12, &wk);
  printf("weak: onset round %g at %.2f m^3, T/D %.3g; last round %zu, subsidence %.3f m\n", wk.onset_round,
         wk.onset_volume, wk.td_crit, wk.rounds, wk.subsidence);
  CHECK(wk.collapse_any == 1);
  CHECK(wk.onset_round >= 1);
  CHECK((double)wk.rounds == wk.onset_round + 1);
  CHECK(wk.subsidence > 0.05);
  CHECK(wk.sustained_last == 0);
  CHECK(isfinite(wk.td_crit) && wk.td_crit > 0);
  /* weak with min_removed_volume one round beyond that stop: rounds_after_collapse waits for it;
   * the last round is the first whose removed volume reaches it */
  outcome wm;
  double vmin = wk.removed + 1.5;
  run_case(root, "weak-min", 1e3, 0.0, vmin, 12, &wm);
  printf("weak-min: onset round %g, last round %zu, removed %.2f m^3 (min %.2f)\n", wm.onset_round, wm.rounds,
         wm.removed, vmin);
  CHECK(wm.onset_round == wk.onset_round);
  CHECK((double)wm.rounds > wm.onset_round + 1);
  CHECK(wm.removed >= vmin && wm.removed_before_last < vmin);
  return check_report("test_run_growth");
}
