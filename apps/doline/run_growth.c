/* [void] method = growth of doline run (run_model.h): subrosion rounds (paper B5.1, DESIGN 3).
 *
 * Round i: the vertical half-ellipse of fixed linear eccentricity e with its flat side at the
 * zone depth below m->y_surface grows until the particles inside reach f(i) A0 of area, which
 * are deleted (dem_subrosion_step); m->changed; m->equilibrate to [equilibrium] round_ratio
 * within round_max_steps (a cap reached is logged and recorded, the run goes on). Then the
 * round is measured (run_growth_int.h columns) and written: a row of /rounds, rounds.csv, the
 * surface displacements /profiles/rNNNN, pictures on the snapshot rounds. Stop at
 * max_removed_volume, max_rounds, rounds_after_collapse rounds after the onset (once
 * min_removed_volume is removed), or when the half plane above the zone's flat side holds
 * less than the round's area.
 *
 * Definitions (README "Sinkhole growth"):
 *  - surface motion of a round: largest |du - du_flank| of the surface samples within
 *    near = max(5 m, depth/2, a) of the zone's axis, du_flank the median du of the samples
 *    between near and 2 near (a uniform settlement is no collapse); subsurface motion: the
 *    90th percentile of |du| of the particles whose reference position lies in the overburden
 *    (|x - xc| <= near, from 0.5 m above the round's zone crown to 1 m below the surface; when
 *    that band is thinner than 2 rmax, the whole bridge from the crown up, the surface layer
 *    included), so that one loose particle falling off a cavity wall does not count but a
 *    moving roof does;
 *    the markers (three verticals above the zone, every 2 m) give the subsurface uy columns; collapse onset (DESIGN 3, paper 3.4):
 *    the first round in which both exceed [void] collapse_threshold;
 *  - cavity (dem_sinkhole.h): the connected empty region around the zone; sustained when it is
 *    closed (not open to the surface), its empty area is at least half of the particle area
 *    removed so far (the removed volume has not been filled by the surrounding material) and
 *    the round reached its equilibrium (a cavity still closing at the step cap is not);
 *  - T/D (paper 2.3): sustained cavity: T/D_cav = roof (surface above the crown minus the
 *    crown) / cavity width (at the onset: of the onset round, or, under a uniform cover, of the
 *    round before when its cavity was sustained and the onset is its roof's fall); otherwise
 *    T/D_col = T / D_col with T the thickness of the strong material (td_col_strong: the
 *    overburden above the zone's crown; a cover stronger than the zone's layer; or the zone's
 *    stronger layer above the crown under a weaker cover), and D_col the width of the particles
 *    displaced more than collapse_threshold plus the band's median displacement (the
 *    background) since the reference, in a 3 m band at the base of that material
 *    (dem_destabilised_width, 1 m bins);
 *  - De, Di: cpl_depression_measure of the surface uy profile with [output]
 *    depression_threshold, every round; De/Di only where De >= collapse_threshold (a shallower
 *    depression is elastic settlement, not a sinkhole); the stages of Table 6 (100, 160, 220 m^3) by linear
 *    interpolation between the rounds bracketing the volume (NAN when the run stopped before). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "doline/coupling.h"
#include "doline/dem_measure.h"
#include "doline/dem_output.h"
#include "doline/dem_sinkhole.h"
#include "doline/plot.h"
#include "run_cracks.h"
#include "run_growth_int.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define GROWTH_NSTAGES 3
static const double stage_volume[GROWTH_NSTAGES] = {100.0, 160.0, 220.0}; /* m^3, Table 6 */

static const char *const col_base[] = {
  "round", "target_area", "removed_area", "removed_particles", "removed_volume", "zone_a", "zone_b",
  "zone_top_depth", "cavity_found", "cavity_open", "cavity_area", "cavity_height", "cavity_width",
  "cavity_roof_depth", "cavity_roof", "cavity_sustained", "surface_motion", "flank_motion", "subsurface_motion",
  "collapse", "breaks_tension", "breaks_shear", "breaks_tension_total", "breaks_shear_total",
  "bonds", "uy_axis", "peak_subsidence", "subsurface_uy_mid", "subsurface_subsidence_max",
  "De", "Di", "De_Di", "T", "D_col", "TD_cav", "TD_col", "steps", "ratio", "capped",
  "time", "wall"};
static const char *const unit_base[] = {
  "1", "m^2", "m^2", "1", "m^3", "m", "m", "m", "1", "1", "m^2", "m", "m", "m", "m", "1", "m",
  "m", "m", "1", "1", "1", "1", "1", "1", "m", "m", "m", "m", "m", "m", "1", "m", "m", "1", "1", "1",
  "1", "1", "s", "s"};
_Static_assert(sizeof col_base / sizeof *col_base == GR_CIRCLES, "a name per column");
_Static_assert(sizeof unit_base / sizeof *unit_base == GR_CIRCLES, "a unit per column");
static const char *const circ_part[4] = {"sxx", "syy", "sxy", "tau_max"};

typedef struct growth_ctx {
  run_model *m;
  const run_setup *s;
  doline_h5 *h5;
  const char *dir;
  char *names[GR_NCOL];
  const char *units[GR_NCOL];
  FILE *csv;
  double xc, yf;           /* zone axis and flat side, m */
  double rmin;             /* smallest radius of the materials, m */
  double cx[GROWTH_NCIRCLES], cy[GROWTH_NCIRCLES], cr[GROWTH_NCIRCLES];
  double T_cover;          /* m: cover thickness above the zone's layer (0: uniform) */
  int zone_strong;         /* 1: the zone's layer is stronger than the cover above it */
  double win[4];           /* picture window x0, x1, y0, y1 */
  double t0;               /* wall clock at the start */
  growth_state st;
} growth_ctx;

/* The last round's row (NULL before the first round). */
static const double *last_row(const growth_state *st)
{
  return st->nrows > 0 ? st->rows + (size_t)(st->nrows - 1) * GR_NCOL : NULL;
}

static void ctx_free(growth_ctx *g)
{
  for (int k = 0; k < GR_NCOL; k++)
    free(g->names[k]);
  if (g->csv)
    fclose(g->csv);
  growth_state_free(&g->st);
}

static int mkdir_p1(const char *path)
{
  if (mkdir(path, 0777) && errno != EEXIST)
    return doline_error(DOLINE_EIO, "%s: cannot create the directory: %s", path, strerror(errno));
  return DOLINE_OK;
}

static int ctx_columns(growth_ctx *g)
{
  for (int k = 0; k < GR_CIRCLES; k++) {
    g->names[k] = strdup(col_base[k]);
    g->units[k] = unit_base[k];
  }
  for (int c = 0; c < GROWTH_NCIRCLES; c++)
    for (int q = 0; q < 4; q++) {
      char b[32];
      snprintf(b, sizeof b, "c%d_%s", c, circ_part[q]);
      g->names[GR_CIRCLES + 4 * c + q] = strdup(b);
      g->units[GR_CIRCLES + 4 * c + q] = "Pa";
    }
  for (int k = 0; k < GR_NCOL; k++)
    if (!g->names[k])
      return doline_error(DOLINE_ENOMEM, "growth: cannot allocate the column names");
  return DOLINE_OK;
}

static int cmp_dbl(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static int cmp_id(const void *a, const void *b)
{
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

/* Median of v[0..n-1] (n > 0; v is reordered). */
static double median(double *v, int n)
{
  qsort(v, (size_t)n, sizeof *v, cmp_dbl);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Reference positions of every particle (ascending IDs, as dem_particle_ids gives them). */
static int take_reference(growth_ctx *g)
{
  growth_state *st = &g->st;
  int n = dem_particle_count(g->m->sim);
  st->nref = n;
  st->ref_id = malloc(sizeof(int) * (size_t)(n + 1));
  st->ref_x = malloc(sizeof(double) * (size_t)(n + 1));
  st->ref_y = malloc(sizeof(double) * (size_t)(n + 1));
  st->prev_x = malloc(sizeof(double) * (size_t)(n + 1));
  st->prev_y = malloc(sizeof(double) * (size_t)(n + 1));
  if (!st->ref_id || !st->ref_x || !st->ref_y || !st->prev_x || !st->prev_y)
    return doline_error(DOLINE_ENOMEM, "growth: cannot allocate the reference of %d particles", n);
  int rc;
  if ((rc = dem_particle_ids(g->m->sim, st->ref_id)) ||
      (n && ((rc = dem_get_field(g->m->sim, DEM_X, n, NULL, st->ref_x)) ||
             (rc = dem_get_field(g->m->sim, DEM_Y, n, NULL, st->ref_y)))))
    return rc;
  memcpy(st->prev_x, st->ref_x, sizeof(double) * (size_t)n);
  memcpy(st->prev_y, st->ref_y, sizeof(double) * (size_t)n);
  return DOLINE_OK;
}

/* Marker particles on three verticals above the zone (axis, +-2 m), every 2 m. */
static int place_markers(growth_ctx *g, double crown)
{
  growth_state *st = &g->st;
  int cap = 3 * (int)((g->m->y_surface - crown) / 2.0 + 2);
  st->mark_id = malloc(sizeof(int) * (size_t)(cap + 1));
  st->mark_u = calloc((size_t)(2 * cap + 2), sizeof(double));
  if (!st->mark_id || !st->mark_u)
    return doline_error(DOLINE_ENOMEM, "growth: cannot allocate %d markers", cap);
  st->nmark = 0;
  for (double yy = crown + 1.0; yy <= g->m->y_surface - 2.0 && st->nmark < cap; yy += 2.0)
    for (int k = -1; k <= 1 && st->nmark < cap; k++) {
      double xy[2] = {g->xc + 2.0 * k, yy};
      dem_tracker *t = NULL;
      int rc = dem_tracker_create_near(g->m->sim, 1, xy, &t);
      if (rc)
        return rc;
      int id = dem_tracker_ids(t)[0];
      dem_tracker_destroy(t);
      int dup = 0;
      for (int q = 0; q < st->nmark; q++)
        dup |= st->mark_id[q] == id;
      if (!dup)
        st->mark_id[st->nmark++] = id;
    }
  return DOLINE_OK;
}

/* Displacement of a particle since the reference (NAN when it is gone). */
static void particle_u(const growth_ctx *g, int id, double *ux, double *uy)
{
  dem_particle p;
  double x0, y0;
  if (dem_particle_get(g->m->sim, id, &p) != DOLINE_OK || !growth_ref_find(&g->st, id, &x0, &y0)) {
    *ux = *uy = NAN;
    return;
  }
  *ux = p.x - x0;
  *uy = p.y - y0;
}

/* Subsurface motion of the round: the 90th percentile of |du| over the particles whose
 * reference position lies in the overburden above the zone (|x - xc| <= near, y in [y_lo,
 * y_hi]); at least 5 particles, else the largest. One loose particle falling off a cavity wall
 * does not make it, a moving roof does. Updates the previous positions. */
static int subsurface_motion(growth_ctx *g, double near, double y_lo, double y_hi, double *out)
{
  growth_state *st = &g->st;
  dem_sim *sim = g->m->sim;
  int n = dem_particle_count(sim), rc;
  int *ids = malloc(sizeof(int) * (size_t)(n + 1));
  double *x = malloc(sizeof(double) * (size_t)(n + 1)), *y = malloc(sizeof(double) * (size_t)(n + 1)),
         *d = malloc(sizeof(double) * (size_t)(n + 1));
  unsigned char *seen = calloc((size_t)st->nref + 1, 1);
  *out = 0.0;
  if (!ids || !x || !y || !d || !seen) {
    rc = doline_error(DOLINE_ENOMEM, "growth: cannot allocate %d particles", n);
    goto out;
  }
  if ((rc = dem_particle_ids(sim, ids)) || (n && ((rc = dem_get_field(sim, DEM_X, n, NULL, x)) ||
                                                  (rc = dem_get_field(sim, DEM_Y, n, NULL, y)))))
    goto out;
  int nd = 0;
  for (int i = 0; i < n; i++) {
    const int *p = st->nref ? bsearch(&ids[i], st->ref_id, (size_t)st->nref, sizeof(int), cmp_id) : NULL;
    if (!p)
      continue;
    size_t k = (size_t)(p - st->ref_id);
    seen[k] = 1;
    if (fabs(st->ref_x[k] - g->xc) <= near && st->ref_y[k] >= y_lo && st->ref_y[k] <= y_hi &&
        isfinite(st->prev_x[k]))
      d[nd++] = hypot(x[i] - st->prev_x[k], y[i] - st->prev_y[k]);
    st->prev_x[k] = x[i], st->prev_y[k] = y[i];
  }
  for (int k = 0; k < st->nref; k++)
    if (!seen[k])
      st->prev_x[k] = st->prev_y[k] = NAN;
  if (nd >= 5) {
    qsort(d, (size_t)nd, sizeof *d, cmp_dbl);
    *out = d[(int)floor(0.9 * (nd - 1))];
  } else {
    for (int k = 0; k < nd; k++)
      *out = fmax(*out, d[k]);
  }
out:
  free(ids), free(x), free(y), free(d), free(seen);
  return rc;
}

/* The surface samples of the profile: [x_min, x_max] or +-profile_half_width about the box
 * centre, every profile_spacing. */
static int profile_init(growth_ctx *g)
{
  growth_state *st = &g->st;
  double x0 = g->m->x_min, x1 = g->m->x_max, sp = g->s->profile_spacing;
  if (g->s->profile_half_width > 0) {
    x0 = fmax(x0, -g->s->profile_half_width);
    x1 = fmin(x1, g->s->profile_half_width);
  }
  int n = (int)floor((x1 - x0) / sp + 1e-9) + 1;
  if (n < 3)
    return doline_error(DOLINE_ERANGE, "growth: the surface profile [%g, %g] m at %g m has fewer than 3 samples",
                        x0, x1, sp);
  st->nprof = n;
  st->prof_x = malloc(sizeof(double) * (size_t)n);
  st->prof_u = calloc((size_t)(2 * n), sizeof(double));
  if (!st->prof_x || !st->prof_u)
    return doline_error(DOLINE_ENOMEM, "growth: cannot allocate the profile");
  double off = 0.5 * ((x1 - x0) - (n - 1) * sp);
  for (int i = 0; i < n; i++)
    st->prof_x[i] = x0 + off + i * sp;
  return DOLINE_OK;
}

/* The layered cases' cover: the depth of the top of the zone's layer when a different material
 * lies above it (paper 3.2), else 0; *strong = 1 when the zone's material is the stronger of
 * the two (bond tensile strength and cohesion both at least the cover's, one above it: salt
 * under mud), 0 when the cover is (alluvium or salt on mud). */
static double cover_thickness(const run_setup *s, double depth, int *strong)
{
  int k = -1;
  *strong = 0;
  for (int i = 0; i < s->nlayers; i++)
    if (depth - 0.5 >= s->layer[i].top && depth - 0.5 < s->layer[i].bottom) {
      k = i;
      break;
    }
  if (k < 0 || !(s->layer[k].top > 0))
    return 0.0;
  for (int i = 0; i < s->nlayers; i++)
    if (fabs(s->layer[i].bottom - s->layer[k].top) <= 1e-9 && s->layer[i].material != s->layer[k].material) {
      const dem_material *z = &s->mat[s->layer[k].material].mat, *c = &s->mat[s->layer[i].material].mat;
      *strong = z->pb_ten >= c->pb_ten && z->pb_coh >= c->pb_coh &&
                (z->pb_ten > c->pb_ten || z->pb_coh > c->pb_coh);
      return s->layer[k].top;
    }
  return 0.0;
}

/* T of T/D_col, the thickness of the strong material (paper 2.3), and the depth of the band
 * D_col is measured in, the base of that material: uniform, the overburden above the zone's
 * crown; a strong cover over the zone's weak layer, the cover; the zone in a strong layer
 * under a weak cover, the strong layer's part above the crown. */
static void td_col_strong(const growth_ctx *g, double crown_depth, double *T, double *band)
{
  *band = crown_depth, *T = crown_depth;
  if (g->T_cover > 0 && !g->zone_strong)
    *band = *T = g->T_cover;
  else if (g->T_cover > 0)
    *T = fmax(0.0, crown_depth - g->T_cover); /* 0 once the crown has reached the weak cover */
}

/* Width of the destabilised zone (|u| > threshold since the reference) in a 3 m band at
 * depth T below m->y_surface. */
static int destabilised(const growth_ctx *g, double T, double *D)
{
  dem_sim *sim = g->m->sim;
  int n = dem_particle_count(sim), rc;
  int *ids = malloc(sizeof(int) * (size_t)(n + 1));
  double *x = malloc(sizeof(double) * (size_t)(n + 1)), *y = malloc(sizeof(double) * (size_t)(n + 1)),
         *u = malloc(sizeof(double) * (size_t)(n + 1));
  if (!ids || !x || !y || !u) {
    free(ids), free(x), free(y), free(u);
    return doline_error(DOLINE_ENOMEM, "growth: cannot allocate %d particles", n);
  }
  if (!(rc = dem_particle_ids(sim, ids)) && !(rc = dem_get_field(sim, DEM_X, n, NULL, x)) &&
      !(rc = dem_get_field(sim, DEM_Y, n, NULL, y))) {
    for (int i = 0; i < n; i++) {
      double x0, y0;
      u[i] = growth_ref_find(&g->st, ids[i], &x0, &y0) ? hypot(x[i] - x0, y[i] - y0) : NAN;
    }
    double yb = g->m->y_surface - T, xl, xr;
    /* above the background: the median |u| of the band (a layer settling as a whole is not
     * destabilised) */
    double *b = malloc(sizeof(double) * (size_t)(n + 1)), bg = 0.0;
    int nb = 0;
    if (!b)
      rc = doline_error(DOLINE_ENOMEM, "growth: cannot allocate the band of %d particles", n);
    for (int i = 0; b && i < n; i++)
      if (isfinite(u[i]) && y[i] >= yb - 1.5 && y[i] <= yb + 1.5)
        b[nb++] = u[i];
    if (nb > 0)
      bg = median(b, nb);
    free(b);
    *D = dem_destabilised_width(x, y, u, n, yb - 1.5, yb + 1.5, g->s->collapse_threshold + bg, g->xc, 1.0,
                                &xl, &xr);
  }
  free(ids), free(x), free(y), free(u);
  return rc;
}

/* rounds.csv's write errors (a full disk) fail the run as run.h5's do: a table that stops
 * short must not be listed as written. */
static int csv_flushed(growth_ctx *g)
{
  if (fflush(g->csv) != 0 || ferror(g->csv))
    return doline_error(DOLINE_EIO, "%s/rounds.csv: cannot write: %s", g->dir, strerror(errno));
  return DOLINE_OK;
}

static int write_csv_header(growth_ctx *g)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/rounds.csv", g->dir);
  g->csv = fopen(path, "w");
  if (!g->csv)
    return doline_error(DOLINE_EIO, "%s: cannot write: %s", path, strerror(errno));
  for (int k = 0; k < GR_NCOL; k++)
    fprintf(g->csv, "%s%s [%s]", k ? "," : "", g->names[k], g->units[k]);
  fputc('\n', g->csv);
  return csv_flushed(g);
}

static int write_row(growth_ctx *g, const double *row);

static int append_row(growth_ctx *g, const double *row)
{
  growth_state *st = &g->st;
  if (st->nrows == st->caprows) {
    int cap = st->caprows ? 2 * st->caprows : 64;
    double *r = realloc(st->rows, sizeof(double) * GR_NCOL * (size_t)cap);
    if (r)
      st->rows = r;
    double *pr = r ? realloc(st->profs, sizeof(double) * 2 * (size_t)st->nprof * (size_t)cap) : NULL;
    if (!r || !pr)
      return doline_error(DOLINE_ENOMEM, "growth: cannot grow the round table");
    st->profs = pr, st->caprows = cap;
  }
  memcpy(st->rows + (size_t)st->nrows * GR_NCOL, row, sizeof(double) * GR_NCOL);
  memcpy(st->profs + (size_t)st->nrows * 2 * (size_t)st->nprof, st->prof_u, sizeof(double) * 2 * (size_t)st->nprof);
  st->nrows++;
  return write_row(g, row);
}

/* The row into /rounds and rounds.csv (also the rows a resumed run writes again). */
static int write_row(growth_ctx *g, const double *row)
{
  int rc = doline_h5_table_append(g->h5, "/rounds", row);
  if (rc)
    return rc;
  for (int k = 0; k < GR_NCOL; k++)
    fprintf(g->csv, "%s%.9g", k ? "," : "", row[k]);
  fputc('\n', g->csv);
  if ((rc = csv_flushed(g)))
    return rc;
  return doline_h5_flush(g->h5);
}

/* A checkpoint after round st->round (stage "growth"): the model (case text, assembly
 * report, surface height), the sim, the surface reference (mode hybrid: with the whole
 * coupling state) and the round loop's state. Only for models with pack_reference. */
static int checkpoint_round(growth_ctx *g)
{
  double t0 = doline_clock_seconds();
  void *blob = NULL, *ref = NULL;
  size_t nb = 0, nr = 0;
  int rc = run_model_pack(g->m, &blob, &nb);
  if (!rc)
    rc = g->m->pack_reference(g->m, &ref, &nr);
  if (rc) {
    free(blob);
    return rc;
  }
  growth_scalars sc;
  const char *names[GROWTH_NSECTIONS + 2];
  const void *data[GROWTH_NSECTIONS + 2];
  size_t sizes[GROWTH_NSECTIONS + 2];
  growth_state_sections(&g->st, &sc, names, data, sizes);
  names[GROWTH_NSECTIONS] = "model", data[GROWTH_NSECTIONS] = blob, sizes[GROWTH_NSECTIONS] = nb;
  names[GROWTH_NSECTIONS + 1] = "surface", data[GROWTH_NSECTIONS + 1] = ref, sizes[GROWTH_NSECTIONS + 1] = nr;
  rc = run_checkpoint_write_sections(g->dir, "growth", g->st.round, g->m->sim, GROWTH_NSECTIONS + 2, names, data,
                                     sizes);
  free(blob);
  free(ref);
  if (!rc)
    doline_log_info("growth: checkpoint after round %d in %.2f s", g->st.round, doline_clock_seconds() - t0);
  return rc;
}

/* Pictures of the DEM box now, in dir/pictures. */
static int pictures(growth_ctx *g, int round, int all)
{
  if (!g->s->pictures)
    return DOLINE_OK;
  char d[4200], path[4400], title[256];
  snprintf(d, sizeof d, "%s/pictures", g->dir);
  int rc = mkdir_p1(d);
  if (rc)
    return rc;
  static const char *const cols[3] = {"material", "displacement", "shear"};
  double t0 = doline_clock_seconds();
  for (int k = 0; k < 3; k++) {
    if (!all && strcmp(cols[k], g->s->picture_colour ? g->s->picture_colour : "displacement"))
      continue;
    snprintf(path, sizeof path, "%s/round%04d-%s.png", d, round, cols[k]);
    const char *name = g->s->c ? doline_case_path(g->s->c) : NULL, *sl = name ? strrchr(name, '/') : NULL;
    snprintf(title, sizeof title, "%s: round %d, ΔV = %.1f m^3 (%s)", sl ? sl + 1 : name ? name : "growth",
             round, g->st.removed, cols[k]);
    if ((rc = growth_picture_write(g->m, &g->st, cols[k], 4.0, g->win[0], g->win[1], g->win[2], g->win[3],
                                   path, title)))
      return rc;
  }
  doline_log_debug("growth: pictures of round %d in %.2f s", round, doline_clock_seconds() - t0);
  return DOLINE_OK;
}

static int snapshot(growth_ctx *g, int round)
{
  char grp[64];
  snprintf(grp, sizeof grp, "/snapshots/%06d", round);
  dem_snapshot_ref ref = {g->st.nref, g->st.ref_id, g->st.ref_x, g->st.ref_y};
  int rc = dem_h5_write_snapshot(g->m->sim, g->h5, grp, &ref);
  /* on disk before the round's checkpoint: a run killed after it resumes with the snapshot */
  return rc ? rc : doline_h5_flush(g->h5);
}

/* De/Di of the profile u (finite points only). */
static void depression(const growth_ctx *g, const double *u, double *De, double *Di)
{
  int n = g->st.nprof, k = 0;
  double *x = malloc(sizeof(double) * (size_t)n), *uy = malloc(sizeof(double) * (size_t)n);
  *De = *Di = NAN;
  if (!x || !uy) {
    free(x), free(uy);
    return;
  }
  for (int i = 0; i < n; i++)
    if (isfinite(u[2 * i + 1]))
      x[k] = g->st.prof_x[i], uy[k++] = u[2 * i + 1];
  cpl_depression d;
  int rc = k >= 3 ? cpl_depression_measure(x, uy, (size_t)k, g->s->depression_threshold, &d) : DOLINE_EINVAL;
  if (rc == DOLINE_OK)
    *De = d.De, *Di = d.Di;
  else if (rc == DOLINE_ERANGE && k >= 3) {
    double mn = 0;
    for (int i = 0; i < k; i++)
      mn = fmin(mn, uy[i]);
    *De = -mn; /* the width is not measurable: the depression reaches the profile's end */
  }
  free(x), free(uy);
}

/* Measures round i into row (after equilibrium). */
static int measure(growth_ctx *g, int i, const dem_subrosion_result *sr, int64_t steps, double ratio,
                   int capped, double *row)
{
  growth_state *st = &g->st;
  const run_setup *s = g->s;
  run_model *m = g->m;
  int rc;
  for (int k = 0; k < GR_NCOL; k++)
    row[k] = NAN;
  row[GR_ROUND] = i;
  row[GR_TARGET] = sr->target;
  row[GR_AREA] = sr->area;
  row[GR_REMOVED] = sr->removed;
  row[GR_VOLUME] = st->removed;
  row[GR_A] = sr->a;
  row[GR_B] = sr->b;
  row[GR_ZONE_TOP] = m->y_surface - (g->yf + sr->b);
  /* surface */
  int n = st->nprof;
  double *u = malloc(sizeof(double) * 2 * (size_t)n);
  if (!u)
    return doline_error(DOLINE_ENOMEM, "growth: cannot allocate the profile");
  if ((rc = m->surface(m, st->prof_x, (size_t)n, u))) {
    free(u);
    return rc;
  }
  double near = fmax(5.0, fmax(0.5 * s->void_depth, sr->a)), smove = 0.0, sub = 0.0;
  /* the flanks' motion (median of the samples near < |x - xc| <= 2 near) is taken off, so a
   * uniform settlement of the whole model (a creeping weak layer) is not a collapse */
  double fx = 0.0, fy = 0.0;
  {
    double *ex = malloc(sizeof(double) * (size_t)n), *ey = malloc(sizeof(double) * (size_t)n);
    int ne = 0;
    for (int k = 0; ex && ey && k < n; k++) {
      double d = fabs(st->prof_x[k] - g->xc), dx = u[2 * k] - st->prof_u[2 * k],
             dy = u[2 * k + 1] - st->prof_u[2 * k + 1];
      if (d > near && d <= 2 * near && isfinite(dx) && isfinite(dy))
        ex[ne] = dx, ey[ne++] = dy;
    }
    if (ne > 0) {
      fx = median(ex, ne);
      fy = median(ey, ne);
    }
    free(ex), free(ey);
  }
  row[GR_FLANK] = hypot(fx, fy);
  for (int k = 0; k < n; k++)
    if (fabs(st->prof_x[k] - g->xc) <= near) {
      double dx = u[2 * k] - st->prof_u[2 * k] - fx, dy = u[2 * k + 1] - st->prof_u[2 * k + 1] - fy;
      /* over a sinkhole whose surface particles have gone ux is unknown (NAN): uy still tells */
      double mv = isfinite(dx) && isfinite(dy) ? hypot(dx, dy) : isfinite(dy) ? fabs(dy) : fabs(dx);
      if (isfinite(mv))
        smove = fmax(smove, mv);
    }
  double uax[2];
  if ((rc = m->surface(m, &g->xc, 1, uax))) {
    free(u);
    return rc;
  }
  row[GR_UY_AXIS] = uax[1];
  double peak = 0;
  for (int k = 0; k < n; k++)
    if (isfinite(u[2 * k + 1]))
      peak = fmax(peak, -u[2 * k + 1]);
  row[GR_SUBSIDENCE] = peak;
  depression(g, u, &row[GR_DE], &row[GR_DI]);
  /* a depression shallower than the collapse threshold is no sinkhole: no De/Di */
  row[GR_DEDI] = row[GR_DI] > 0 && row[GR_DE] >= s->collapse_threshold ? row[GR_DE] / row[GR_DI] : NAN;
  /* profile dataset of the round */
  {
    char path[64];
    snprintf(path, sizeof path, "/profiles/r%04d", i);
    size_t dims[2] = {(size_t)n, 2};
    if ((rc = doline_h5_write_double(g->h5, path, 2, dims, u, "m"))) {
      free(u);
      return rc;
    }
  }
  memcpy(st->prof_u, u, sizeof(double) * 2 * (size_t)n);
  free(u);
  /* subsurface markers */
  double mid_uy = NAN, sub_max = 0, ymid = 0.5 * (g->yf + m->y_surface), best = INFINITY;
  for (int k = 0; k < st->nmark; k++) {
    double ux, uy;
    particle_u(g, st->mark_id[k], &ux, &uy);
    st->mark_u[2 * k] = ux, st->mark_u[2 * k + 1] = uy;
    if (isfinite(uy)) {
      sub_max = fmax(sub_max, -uy);
      double x0, y0;
      if (growth_ref_find(st, st->mark_id[k], &x0, &y0) && fabs(y0 - ymid) + fabs(x0 - g->xc) < best)
        best = fabs(y0 - ymid) + fabs(x0 - g->xc), mid_uy = uy;
    }
  }
  /* The overburden band: from 0.5 m above the zone's crown to 1 m below the surface; under a
   * bridge too thin for that band to hold a layer of particles (2 rmax) the bridge itself, the
   * surface particles included, is the overburden (else a thin roof's fall is no collapse) */
  double y_lo = g->yf + sr->b + 0.5, y_hi = m->y_surface - 1.0;
  if (y_hi - y_lo < 2.0 * g->s->ap.rmax) {
    y_lo = g->yf + sr->b;
    y_hi = m->y_surface + 1.0;
  }
  if ((rc = subsurface_motion(g, near, y_lo, y_hi, &sub)))
    return rc;
  row[GR_SUB_UY] = mid_uy;
  row[GR_SUB_UY_MAX] = sub_max;
  row[GR_SURF_MOVE] = smove;
  row[GR_SUB_MOVE] = sub;
  row[GR_COLLAPSE] = smove > s->collapse_threshold && sub > s->collapse_threshold;
  /* breaks by mode: the round's (the records since the last round) and all since the first round
   * (the last row's plus the round's); each pair's first break is kept for the pictures */
  int nb = 0, bt = 0, bs = 0;
  const dem_break *br = dem_breaks_since(m->sim, (int)st->breaks_seen, &nb);
  if (!br && dem_breaks_count(m->sim) > st->breaks_seen)
    return doline_error(DOLINE_EINVAL, "growth: the break records after number %lld were forgotten before round %d read them",
                        (long long)st->breaks_seen, i);
  for (int k = 0; k < nb; k++) {
    int t = br[k].mode == DEM_BREAK_TENSION;
    bt += t, bs += !t;
  }
  const double *last = last_row(st);
  row[GR_BREAK_T] = bt, row[GR_BREAK_S] = bs;
  row[GR_BREAK_T_ALL] = (last ? last[GR_BREAK_T_ALL] : 0) + bt;
  row[GR_BREAK_S_ALL] = (last ? last[GR_BREAK_S_ALL] : 0) + bs;
  if ((rc = run_cracks_merge(&st->cracks, &st->ncracks, &st->capcracks, br, nb)))
    return rc;
  st->breaks_seen += nb;
  row[GR_BONDS] = dem_bond_count(m->sim);
  /* cavity */
  dem_cavity_params cp = {0};
  double half = fmin(0.5 * (m->x_max - m->x_min), fmax(20.0, 1.5 * s->void_depth));
  cp.x0 = g->xc - half, cp.x1 = g->xc + half;
  cp.y0 = g->yf - 3.0, cp.y1 = m->y_surface + 2.0;
  cp.cell = 0.25 * g->rmin;
  cp.probe = 0.5 * g->rmin;
  cp.seed_x = g->xc, cp.seed_y = g->yf + 0.5 * sr->b;
  /* reach: the zone, or half the cover above it, so that a cavity stoped up over its fallen
   * roof is found above the rubble (the largest void in reach is the cavity) */
  cp.seed_radius = fmax(fmax(sr->b, 1.0), 0.5 * (m->y_surface - cp.seed_y));
  dem_cavity cav;
  if ((rc = dem_cavity_measure(m->sim, &cp, &cav)))
    return rc;
  row[GR_CAV_FOUND] = cav.found, row[GR_CAV_OPEN] = cav.open, row[GR_CAV_AREA] = cav.area;
  row[GR_CAV_HEIGHT] = cav.height, row[GR_CAV_WIDTH] = cav.width;
  row[GR_CAV_ROOF_DEPTH] = cav.cells ? m->y_surface - cav.y_top : NAN;
  row[GR_CAV_ROOF] = cav.roof;
  /* a cavity still closing when the round hit its step cap is not sustained */
  int sustained = cav.found && !cav.open && cav.area >= 0.5 * st->removed && !capped;
  row[GR_SUSTAINED] = sustained;
  row[GR_TD_CAV] = sustained && cav.width > 0 ? cav.roof / cav.width : NAN;
  double T, band, D = 0;
  td_col_strong(g, row[GR_ZONE_TOP], &T, &band);
  if ((rc = destabilised(g, band, &D)))
    return rc;
  row[GR_T] = T, row[GR_D_COL] = D;
  row[GR_TD_COL] = D > 0 ? T / D : NAN;
  /* measurement circles */
  dem_mcircle mc[GROWTH_NCIRCLES];
  if ((rc = dem_measure_circles(m->sim, GROWTH_NCIRCLES, g->cx, g->cy, g->cr, mc)))
    return rc;
  for (int c = 0; c < GROWTH_NCIRCLES; c++) {
    double *q = row + GR_CIRCLES + 4 * c;
    q[0] = mc[c].sxx, q[1] = mc[c].syy, q[2] = mc[c].sxy, q[3] = mc[c].tau_max;
  }
  row[GR_STEPS] = (double)steps, row[GR_RATIO] = ratio, row[GR_CAPPED] = capped;
  row[GR_TIME] = dem_time(m->sim);
  row[GR_WALL] = doline_clock_seconds() - g->t0;
  return DOLINE_OK;
}

/* Value of column c at removed volume v by linear interpolation between the bracketing rounds
 * (NAN when the run did not reach v or a bracketing value is missing). */
static double at_volume(const growth_state *st, int c, double v)
{
  double pv = 0.0, pc = 0.0;
  for (int k = 0; k < st->nrows; k++) {
    const double *r = st->rows + (size_t)k * GR_NCOL;
    if (r[GR_VOLUME] >= v) {
      if (k == 0)
        return r[c]; /* the first round is already past v: its value */
      double t = (v - pv) / (r[GR_VOLUME] - pv);
      return pc + t * (r[c] - pc);
    }
    pv = r[GR_VOLUME], pc = r[c];
  }
  return NAN;
}

/* The surface profiles of the Table 6 stages, the onset and the last round (paper Fig. 14). */
static int stage_profiles_png(growth_ctx *g, const int *rounds, const char *const *labels, int nr)
{
  if (!g->s->pictures || nr == 0)
    return DOLINE_OK;
  plot_figure *f = plot_figure_create(1, 1, 1200, 600);
  if (!f)
    return doline_error(DOLINE_ENOMEM, "growth: cannot allocate the stage profiles picture");
  plot_panel_set_labels(f, 0, 0, "Surface profiles of the stages (paper Fig. 14)", "x (m)", "U_y (m)");
  plot_panel_set_zero_line(f, 0, 0, 1);
  int n = g->st.nprof, rc = DOLINE_OK;
  double *uy = malloc(sizeof(double) * (size_t)n);
  for (int k = 0; k < nr && uy && !rc; k++) {
    char path[64];
    snprintf(path, sizeof path, "/profiles/r%04d", rounds[k]);
    double *u = NULL;
    size_t dims[2];
    int rank;
    if ((rc = doline_h5_read_double(g->h5, path, &rank, dims, &u)))
      break;
    for (int i = 0; i < n; i++)
      uy[i] = u[2 * i + 1];
    free(u);
    plot_style st = {0};
    rc = plot_panel_add_series(f, 0, 0, g->st.prof_x, uy, (size_t)n, labels[k], st);
  }
  if (!uy)
    rc = doline_error(DOLINE_ENOMEM, "growth: cannot allocate the stage profiles (%d samples)", n);
  char path[4200];
  snprintf(path, sizeof path, "%s/profiles.png", g->dir);
  if (!rc)
    rc = plot_figure_write_png(f, path);
  free(uy);
  plot_figure_destroy(f);
  return rc;
}

static int finish(growth_ctx *g, run_results *res)
{
  growth_state *st = &g->st;
  int rc;
  /* Table 6 stages */
  {
    static const char *const nm[6] = {"volume", "De", "Di", "De_Di", "round", "reached"};
    static const char *const un[6] = {"m^3", "m", "m", "1", "1", "1"};
    if ((rc = doline_h5_table_create(g->h5, "/stages", 6, nm, un)))
      return rc;
    for (int k = 0; k < GROWTH_NSTAGES; k++) {
      double v = stage_volume[k], row[6];
      row[0] = v;
      row[1] = at_volume(st, GR_DE, v);
      row[2] = at_volume(st, GR_DI, v);
      row[3] = row[2] > 0 && row[1] >= g->s->collapse_threshold ? row[1] / row[2] : NAN;
      row[4] = NAN;
      for (int q = 0; q < st->nrows; q++)
        if (st->rows[(size_t)q * GR_NCOL + GR_VOLUME] >= v) {
          row[4] = q + 1;
          break;
        }
      row[5] = isfinite(row[4]);
      if ((rc = doline_h5_table_append(g->h5, "/stages", row)))
        return rc;
    }
  }
  /* the one-row summary */
  {
    static const char *const nm[10] = {"rounds", "removed_volume", "collapse", "onset_round",
                                       "onset_volume", "td_crit", "td_kind", "T", "D", "steps"};
    static const char *const un[10] = {"1", "m^3", "1", "1", "m^3", "1", "1", "m", "m", "1"};
    double row[10] = {st->nrows, st->removed, st->onset > 0, st->onset > 0 ? st->onset : NAN,
                      st->onset > 0 ? st->onset_volume : NAN, st->onset > 0 ? st->td_crit : NAN,
                      st->td_kind, st->onset > 0 ? st->T : NAN, st->onset > 0 ? st->D : NAN,
                      (double)st->steps};
    if ((rc = doline_h5_table_create(g->h5, "/growth", 10, nm, un)) ||
        (rc = doline_h5_table_append(g->h5, "/growth", row)))
      return rc;
    doline_h5_set_attr(g->h5, "/growth", "td_kind",
                       "1: T/D_cav (sustained cavity: roof over cavity width), 2: T/D_col (the strong material's thickness over the destabilised-zone width)");
  }
  /* Fig. 14 stage profiles */
  int rounds[GROWTH_NSTAGES + 2], nr = 0;
  char lab[GROWTH_NSTAGES + 2][64];
  const char *labels[GROWTH_NSTAGES + 2];
  for (int k = 0; k < GROWTH_NSTAGES; k++)
    for (int q = 0; q < st->nrows; q++)
      if (st->rows[(size_t)q * GR_NCOL + GR_VOLUME] >= stage_volume[k]) {
        rounds[nr] = q + 1;
        snprintf(lab[nr], sizeof lab[nr], "ΔV = %.0f m^3 (round %d)", st->rows[(size_t)q * GR_NCOL + GR_VOLUME], q + 1);
        nr++;
        break;
      }
  if (st->onset > 0) {
    rounds[nr] = st->onset;
    snprintf(lab[nr], sizeof lab[nr], "onset, ΔV = %.0f m^3", st->onset_volume);
    nr++;
  }
  if (st->nrows > 0) {
    rounds[nr] = st->nrows;
    snprintf(lab[nr], sizeof lab[nr], "last, ΔV = %.0f m^3", st->removed);
    nr++;
  }
  for (int k = 0; k < nr; k++)
    labels[k] = lab[k];
  if ((rc = stage_profiles_png(g, rounds, labels, nr)))
    return rc;
  /* results */
  const double *last = last_row(st);
  if (last) {
    res->uy_axis = last[GR_UY_AXIS];
    res->peak_subsidence = last[GR_SUBSIDENCE];
    double px = NAN, pu = 0, pup = 0, pux = 0;
    for (int i = 0; i < st->nprof; i++) {
      double ux = st->prof_u[2 * i], uy = st->prof_u[2 * i + 1];
      if (!isfinite(uy))
        continue;
      if (-uy > pu)
        pu = -uy, px = st->prof_x[i];
      pup = fmax(pup, uy);
      pux = fmax(pux, fabs(ux));
    }
    res->x_peak_subsidence = px;
    res->peak_uplift = pup;
    res->peak_ux = pux;
    res->de = last[GR_DE];
    res->di = last[GR_DI];
  }
  res->depth = g->s->void_depth;
  res->radius = last ? last[GR_A] : NAN;
  res->removed_volume = st->removed;
  res->collapse = st->onset > 0;
  res->collapse_volume = st->onset > 0 ? st->onset_volume : NAN;
  res->td_crit = st->onset > 0 ? st->td_crit : NAN;
  /* the key results every run file has (doline ensemble's summary and run_file_read use them) */
  double rrow[RUN_NRESULTS];
  run_results_to_row(res, rrow);
  if ((rc = doline_h5_table_create(g->h5, "/results", RUN_NRESULTS, run_result_names, run_result_units)) ||
      (rc = doline_h5_table_append(g->h5, "/results", rrow)))
    return rc;
  return doline_h5_set_attr(g->h5, "/results", "description",
                            "the last round's surface: Uy on the zone axis, peak subsidence and where, peak uplift, peak |Ux|; "
                            "zone depth, last half-width a (as radius); removed volume, De, Di, collapse flag, onset volume, T/D_crit");
}

/* What a resumed run takes from its growth checkpoint: the surface reference, the round
 * loop's state; the profile abscissae are rebuilt from the setup. */
static int resume_state(growth_ctx *g, run_checkpoint *ck)
{
  run_model *m = g->m;
  const void *d = NULL;
  size_t n = 0;
  int rc;
  if (!m->restore_reference)
    return doline_error(DOLINE_EUNSUP, "%s: mode %s cannot resume the rounds", ck->path, m->s->hybrid ? "hybrid" : "dem");
  if ((rc = run_checkpoint_section(ck, "surface", &d, &n)) || (rc = m->restore_reference(m, d, n)) ||
      (rc = growth_state_restore(&g->st, run_checkpoint_get, ck)))
    return doline_error_prefix(rc, "%s: ", ck->path);
  growth_state *st = &g->st;
  if (st->round != ck->round || st->nrows != st->round)
    return doline_error(DOLINE_ECORRUPT, "%s: the growth state holds %d rounds and %d rows, the checkpoint says round %lld",
                        ck->path, st->round, st->nrows, ck->round);
  int nprof = st->nprof;
  double *u = st->prof_u;
  st->prof_u = NULL;
  rc = profile_init(g);
  if (!rc && st->nprof != nprof)
    rc = doline_error(DOLINE_ECORRUPT, "%s: %d profile samples, the case gives %d", ck->path, nprof, st->nprof);
  free(st->prof_u);
  st->prof_u = u;
  if (rc)
    return rc;
  return DOLINE_OK;
}

/* A resumed run's new run file gets the rounds done before the checkpoint again: the rows,
 * the profiles, and the snapshots copied from the interrupted run file (kept by run_exec.c
 * as run.interrupted.h5; without it they are missing, which the log says). */
static int resume_outputs(growth_ctx *g)
{
  growth_state *st = &g->st;
  int rc = DOLINE_OK;
  for (int k = 0; k < st->nrows && !rc; k++) {
    char path[64];
    snprintf(path, sizeof path, "/profiles/r%04d", k + 1);
    size_t dims[2] = {(size_t)st->nprof, 2};
    rc = write_row(g, st->rows + (size_t)k * GR_NCOL);
    if (!rc)
      rc = doline_h5_write_double(g->h5, path, 2, dims, st->profs + (size_t)k * 2 * (size_t)st->nprof, "m");
  }
  if (rc)
    return rc;
  char old[4200];
  snprintf(old, sizeof old, "%s/%s", g->dir, RUN_FILE_INTERRUPTED);
  doline_h5 *h = NULL;
  char **names = NULL;
  size_t n = 0, copied = 0;
  if (doline_h5_open(old, 0, &h) || (doline_h5_exists(h, "/snapshots") && doline_h5_list(h, "/snapshots", &names, &n))) {
    doline_log_warn("growth: the snapshots before round %d are not in the new run file: %s", st->round + 1, doline_errmsg());
    doline_error_clear();
  }
  for (size_t k = 0; k < n && !rc; k++) {
    char path[300];
    snprintf(path, sizeof path, "/snapshots/%s", names[k]);
    if (atoi(names[k]) <= st->round && !(rc = doline_h5_copy(h, path, g->h5)))
      copied++;
  }
  doline_h5_free_strings(names, n);
  doline_h5_close(h);
  if (!rc && copied)
    doline_log_info("growth: %zu snapshots of the rounds before the checkpoint copied from %s", copied, old);
  return rc ? rc : doline_h5_flush(g->h5);
}

int run_growth_execute(run_model *m, doline_h5 *h5, const char *dir, doline_progress *pg,
                       run_checkpoint *resume, run_results *res)
{
  const run_setup *s = m->s;
  if (!m->equilibrate || !m->surface)
    return doline_error(DOLINE_EINVAL, "growth: the model has no equilibrate/surface callbacks");
  growth_ctx g;
  memset(&g, 0, sizeof g);
  g.m = m, g.s = s, g.h5 = h5, g.dir = dir;
  g.t0 = doline_clock_seconds();
  g.xc = s->void_x;
  g.yf = m->y_surface - s->void_depth;
  g.rmin = INFINITY;
  for (int k = 0; k < s->nmat; k++)
    g.rmin = fmin(g.rmin, s->mat[k].rmin);
  if (!isfinite(g.rmin))
    g.rmin = s->ap.rmin;
  g.T_cover = cover_thickness(s, s->void_depth, &g.zone_strong);
  int rc;
  if ((rc = ctx_columns(&g)))
    goto out;
  if (resume) {
    if ((rc = resume_state(&g, resume)))
      goto out;
    doline_log_info("growth: resuming after round %d (%.1f m^3 removed, %lld steps so far)", g.st.round, g.st.removed,
                    (long long)g.st.steps);
  } else {
    if (m->reset_reference && (rc = m->reset_reference(m)))
      goto out;
    if ((rc = take_reference(&g)) || (rc = profile_init(&g)))
      goto out;
    g.st.breaks_seen = dem_breaks_count(m->sim);
    /* the breaks of the assembly and the switch are no round's: only counts from here on */
    if ((rc = dem_breaks_forget(m->sim, (int)g.st.breaks_seen)))
      goto out;
  }
  /* the first zone's crown: the half-ellipse of A0 at packing fraction ~0.8 */
  if (!resume) {
    double e = s->eccentricity, A = s->area0 / 0.8;
    /* pi a b / 2 = A with b^2 = a^2 + e^2: solve for a by a few Newton steps */
    double a = sqrt(2 * A / M_PI);
    for (int it = 0; it < 30; it++) {
      double b = sqrt(a * a + e * e), f = 0.5 * M_PI * a * b - A, df = 0.5 * M_PI * (b + a * a / b);
      a -= f / df;
    }
    double crown = g.yf + sqrt(a * a + e * e);
    if ((rc = place_markers(&g, crown)))
      goto out;
  }
  /* measurement circles: three on the axis, two beside the zone */
  {
    double H = m->y_surface - g.yf, r = fmin(2.5, fmax(1.0, 0.1 * s->void_depth));
    for (int c = 0; c < 3; c++)
      g.cx[c] = g.xc, g.cy[c] = g.yf + H * 0.25 * (c + 1), g.cr[c] = r;
    g.cx[3] = g.xc - 8.0, g.cx[4] = g.xc + 8.0;
    g.cy[3] = g.cy[4] = g.yf + 2.0;
    g.cr[3] = g.cr[4] = r;
  }
  /* picture window: the zone's surroundings up to the surface */
  {
    double hw = fmin(0.5 * (m->x_max - m->x_min), fmax(25.0, 1.25 * s->void_depth));
    g.win[0] = g.xc - hw, g.win[1] = g.xc + hw;
    g.win[2] = fmax(g.yf - 0.4 * s->void_depth - 2.0, s->ap.y0);
    g.win[3] = m->y_surface + 3.0;
  }
  if ((rc = doline_h5_table_create(h5, "/rounds", GR_NCOL, (const char *const *)g.names, g.units)) ||
      (rc = doline_h5_create_group(h5, "/profiles")))
    goto out;
  {
    size_t dims[1] = {(size_t)g.st.nprof};
    if ((rc = doline_h5_write_double(h5, "/profiles/x", 1, dims, g.st.prof_x, "m")))
      goto out;
  }
  doline_h5_set_attr(h5, "/rounds", "description",
                     "one row per subrosion round (paper B5.1): zone, cavity, motions, collapse flag, breaks, De/Di, T/D, equilibrium, measurement circles c0-c2 on the axis at 1/4, 1/2, 3/4 of the overburden and c3/c4 8 m left/right of the axis 2 m above the flat side (stresses compression negative)");
  if ((rc = write_csv_header(&g)))
    goto out;
  if (resume) {
    if ((rc = resume_outputs(&g)))
      goto out;
  } else {
    if (s->pictures && (rc = pictures(&g, 0, 1)))
      goto out;
    if (s->snapshot_rounds >= 0 && (rc = snapshot(&g, 0)))
      goto out;
  }
  double last_ck = doline_clock_seconds();
  if (!m->pack_reference && s->checkpoint_rounds > 0)
    doline_log_info("growth: mode %s writes no checkpoints in the rounds; a resumed run starts again from the assembly",
                    s->hybrid ? "hybrid" : "dem");
  doline_log_info("growth: zone at depth %g m (flat side y = %.3f m, x = %g m), e = %g m, A0 = %g m^2, f(i) = %s; "
                  "stop at %g m^3 / %d rounds / %d rounds after the onset (not before %g m^3); cover %g m%s; %d markers",
                  s->void_depth, g.yf, g.xc, s->eccentricity, s->area0,
                  s->law == DEM_GROWTH_DOUBLE ? "2^(i-1)" : s->law == DEM_GROWTH_EXP ? "e^(i-1)" : "1", s->max_removed_volume,
                  s->max_rounds, s->rounds_after_collapse, s->min_removed_volume, g.T_cover,
                  g.T_cover > 0 ? (g.zone_strong ? " (weaker than the zone's layer: T is the zone's layer above the crown)"
                                                 : " (stronger than the zone's layer: T is the cover)") : "",
                  g.st.nmark);
  if (pg) {
    /* the total: the rounds that reach max_removed_volume (each removes at least its target),
     * at most max_rounds; a collapse may stop the run earlier */
    int planned = 0;
    for (double v = 0.0; planned < s->max_rounds && !(s->max_removed_volume > 0 && v >= s->max_removed_volume);)
      v += dem_growth_factor(s->law, ++planned) * s->area0;
    doline_progress_set_total(pg, planned);
    doline_progress_set_unit(pg, "round");
    doline_progress_field(pg, "stage", "rounds");
  }
  growth_state *st = &g.st;
  const char *why = "max_rounds";
  double *row = malloc(sizeof(double) * GR_NCOL);
  if (!row) {
    rc = doline_error(DOLINE_ENOMEM, "growth: cannot allocate a row");
    goto out;
  }
  doline_progress_set_origin(pg, st->round); /* the rate of the rounds, not of the generation */
  for (;;) {
    int i = st->round + 1;
    if (s->max_removed_volume > 0 && st->removed >= s->max_removed_volume) {
      why = "max_removed_volume";
      break;
    }
    if (i > s->max_rounds) {
      why = "max_rounds";
      break;
    }
    /* min_removed_volume keeps a run going that collapsed early, up to Table 6's late stage */
    if (st->onset > 0 && i > st->onset + s->rounds_after_collapse && st->removed >= s->min_removed_volume) {
      why = "rounds_after_collapse";
      break;
    }
    double target = dem_growth_factor(s->law, i) * s->area0;
    dem_subrosion_result sr;
    rc = dem_subrosion_step(m->sim, g.xc, g.yf, s->eccentricity, 1, target, &sr);
    if (rc == DOLINE_ERANGE) {
      doline_log_warn("growth: round %d: %s; stopping", i, doline_errmsg());
      rc = DOLINE_OK;
      why = "no material left above the zone";
      break;
    }
    if (rc)
      break;
    st->removed += sr.area;
    if (m->changed && (rc = m->changed(m)))
      break;
    double ratio = NAN;
    int64_t steps = 0;
    rc = m->equilibrate(m, s->round_ratio, s->round_max_steps, &ratio, &steps);
    int capped = rc == DOLINE_ENOCONV;
    if (capped) {
      doline_log_warn("growth: round %d: step cap %lld reached at ratio %.3g (recorded, going on)", i,
                      (long long)s->round_max_steps, ratio);
      rc = DOLINE_OK;
    }
    if (rc)
      break;
    st->steps += steps;
    if ((rc = measure(&g, i, &sr, steps, ratio, capped, row)))
      break;
    /* the round's break records are counted and their cracks kept: an annealing material
     * breaks ~10^5-10^6 bonds a round, which would otherwise pile up in memory and checkpoints */
    if ((rc = dem_breaks_forget(m->sim, (int)st->breaks_seen)))
      break;
    st->round = i;
    if (row[GR_COLLAPSE] > 0 && st->onset == 0) {
      st->onset = i;
      st->onset_volume = st->removed;
      /* uniform cover: the round before, when its cavity was sustained, holds the cavity whose
       * roof fell in this round (salt, alluvium: paper 2.3 takes T/D of that cavity, its roof
       * over its width); the layered models keep T/D_col, the strong material over the
       * destabilised width */
      const double *prev = g.T_cover <= 0 ? last_row(st) : NULL;
      if (row[GR_SUSTAINED] > 0 && isfinite(row[GR_TD_CAV])) {
        st->td_kind = 1, st->td_crit = row[GR_TD_CAV];
        st->T = row[GR_CAV_ROOF], st->D = row[GR_CAV_WIDTH];
      } else if (prev && prev[GR_SUSTAINED] > 0 && isfinite(prev[GR_TD_CAV])) {
        st->td_kind = 1, st->td_crit = prev[GR_TD_CAV];
        st->T = prev[GR_CAV_ROOF], st->D = prev[GR_CAV_WIDTH];
      } else {
        st->td_kind = 2, st->td_crit = row[GR_TD_COL];
        st->T = row[GR_T], st->D = row[GR_D_COL];
      }
      doline_log_info("growth: collapse onset at round %d, dV = %.1f m^3: T/D_%s = %.3g (T %.2f m, D %.2f m)", i,
                      st->removed, st->td_kind == 1 ? "cav" : "col", st->td_crit, st->T, st->D);
    }
    if ((rc = append_row(&g, row)))
      break;
    doline_log_info("growth: round %d: dV %.2f m^3 (%d particles), a %.2f b %.2f m, cavity %s h %.2f w %.2f m, "
                    "motion surf %.3f sub %.3f m%s, breaks %d+%d, De %.3f Di %.2f m, %lld steps ratio %.2g%s",
                    i, st->removed, sr.removed, sr.a, sr.b,
                    row[GR_CAV_FOUND] > 0 ? (row[GR_CAV_OPEN] > 0 ? "open" : "closed") : "none",
                    row[GR_CAV_HEIGHT], row[GR_CAV_WIDTH], row[GR_SURF_MOVE], row[GR_SUB_MOVE],
                    row[GR_COLLAPSE] > 0 ? " COLLAPSE" : "", (int)row[GR_BREAK_T], (int)row[GR_BREAK_S],
                    row[GR_DE], row[GR_DI], (long long)steps, ratio, capped ? " (cap)" : "");
    int snap = s->snapshot_rounds > 0 && i % s->snapshot_rounds == 0;
    if (snap && (rc = snapshot(&g, i)))
      break;
    if ((snap || i == st->onset) && (rc = pictures(&g, i, i == st->onset)))
      break;
    if (m->pack_reference && run_checkpoint_due(s, i, &last_ck) && (rc = checkpoint_round(&g)))
      break;
    if (pg) {
      doline_progress_field(pg, "dV", "%.1f m^3", st->removed);
      doline_progress_field(pg, "SR", "%.1e", ratio);
      doline_progress_update(pg, i);
    }
  }
  free(row);
  if (rc)
    goto out;
  doline_log_info("growth: stopped after %d rounds (%s), %.1f m^3 removed, %lld steps, %.1f s", st->round, why,
                  st->removed, (long long)st->steps, doline_clock_seconds() - g.t0);
  doline_h5_set_attr(h5, "/rounds", "stopped", why);
  int last_snap = s->snapshot_rounds > 0 && st->round % s->snapshot_rounds == 0;
  if (st->round > 0 && !last_snap && (rc = snapshot(&g, st->round)))
    goto out;
  if (st->round > 0 && (rc = pictures(&g, st->round, 1)))
    goto out;
  rc = finish(&g, res);
out:
  ctx_free(&g);
  return rc;
}
