/* Internals of [void] method = growth (run_growth.c, run_growth_picture.c). */
#ifndef DOLINE_APP_RUN_GROWTH_INT_H
#define DOLINE_APP_RUN_GROWTH_INT_H

#include <stdint.h>

#include "run_model.h"

/* Measurement circles of each round: three on the axis above the zone (1/4, 1/2, 3/4 of the
 * way from the zone's flat side to the surface) and two beside the zone (the walls, where
 * the paper's Fig. 9 shows the highest shear). */
#define GROWTH_NCIRCLES 5

/* The columns of the per-round table (/rounds, rounds.csv). */
enum {
  GR_ROUND, GR_TARGET, GR_AREA, GR_REMOVED, GR_VOLUME, GR_A, GR_B, GR_ZONE_TOP,
  GR_CAV_FOUND, GR_CAV_OPEN, GR_CAV_AREA, GR_CAV_HEIGHT, GR_CAV_WIDTH, GR_CAV_ROOF_DEPTH,
  GR_CAV_ROOF, GR_SUSTAINED,
  GR_SURF_MOVE, GR_FLANK, GR_SUB_MOVE, GR_COLLAPSE,
  GR_BREAK_T, GR_BREAK_S, GR_BREAK_T_ALL, GR_BREAK_S_ALL, GR_BONDS,
  GR_UY_AXIS, GR_SUBSIDENCE, GR_SUB_UY, GR_SUB_UY_MAX,
  GR_DE, GR_DI, GR_DEDI,
  GR_T, GR_D_COL, GR_TD_CAV, GR_TD_COL,
  GR_STEPS, GR_RATIO, GR_CAPPED, GR_TIME, GR_WALL,
  GR_CIRCLES, /* 4 per circle: sxx, syy, sxy, tau_max */
  GR_NCOL = GR_CIRCLES + 4 * GROWTH_NCIRCLES
};

/* Everything the round loop carries from one round to the next, in one flat struct plus
 * arrays (so a checkpoint can store it as a blob: the counters, then the arrays). */
typedef struct growth_state {
  int round;               /* rounds done */
  double removed;          /* particle area removed so far, m^2 (dV = area x 1 m) */
  int onset;               /* round of the collapse onset (1-based), 0: none yet */
  double onset_volume;     /* m^3 removed at the onset */
  double td_crit;          /* T/D at the onset */
  int td_kind;             /* 1: T/D_cav (sustained cavity), 2: T/D_col (destabilised zone) */
  double T, D;             /* m: the T and D of td_crit */
  int64_t breaks_seen;     /* dem_breaks_count after the last round */
  int64_t steps;           /* cycles of all rounds */
  int nrows, caprows;
  double *rows;            /* nrows x GR_NCOL */
  double *profs;           /* nrows x nprof x 2: every round's surface profile (ux, uy), as in
                            * /profiles/rNNNN (a resumed run writes them again; caprows rows) */
  /* reference state (positions by ID, ascending), before the first round */
  int nref;
  int *ref_id;
  double *ref_x, *ref_y;
  double *prev_x, *prev_y;  /* positions after the last round by reference index (NAN: gone) */
  /* the surface samples and their displacements after the last round */
  int nprof;
  double *prof_x, *prof_u;  /* m; u[2i] = (ux, uy) */
  /* subsurface markers above the zone: IDs, displacement after the last round */
  int nmark;
  int *mark_id;
  double *mark_u;
  /* the bonds broken since the first round: each pair's first break, sorted by pair
   * (run_cracks_merge), for the pictures; the engine's records are let go every round */
  int ncracks, capcracks;
  dem_break *cracks;
} growth_state;

/* ---- the state as checkpoint sections (run_growth_state.c) ----
 * The round loop's whole state is growth_state: GROWTH_NSECTIONS named byte blobs, the
 * scalars first ("growth.scalars": a growth_scalars), then the arrays. Restart = restore the
 * DEM sim from its snapshot, this state from the sections, and go on with round + 1 (the
 * resumed run writes a new run file: its /rounds and /profiles come from rows and profs). */
#define GROWTH_NSECTIONS 12

typedef struct growth_scalars {
  int32_t version;         /* 2 */
  int32_t round, onset, td_kind, nrows, nref, nprof, nmark;
  int32_t ncol;            /* GR_NCOL when written */
  int32_t ncracks;
  double removed, onset_volume, td_crit, T, D;
  int64_t breaks_seen, steps;
} growth_scalars;

/* Fills the section table; sc is the caller's buffer the first section points to. */
void growth_state_sections(const growth_state *st, growth_scalars *sc, const char *names[GROWTH_NSECTIONS],
                           const void *data[GROWTH_NSECTIONS], size_t sizes[GROWTH_NSECTIONS]);
/* Rebuilds st (freshly zeroed, owning new arrays) from sections found by get(ctx, name, &data,
 * &size). DOLINE_ECORRUPT with a message when a section is missing or its size disagrees with
 * the counts. */
int growth_state_restore(growth_state *st,
                         int (*get)(void *ctx, const char *name, const void **data, size_t *size),
                         void *ctx);
void growth_state_free(growth_state *st);

/* Reference position of a particle ID (0 when the reference lacks it). */
int growth_ref_find(const growth_state *st, int id, double *x0, double *y0);

/* A PNG of the DEM box now: colour "material" (materials with passive marker layers every
 * marker m of reference depth below y_surface, Fig. 8), "displacement" (|u| since the reference,
 * m) or "shear" (each particle's largest shear stress (s3 - s1)/2 of its contact and bond
 * forces, MPa, Fig. 9); the bonds broken since the first round (st->cracks) marked in red. The
 * window is [x0, x1] x [y0, y1] (m). */
int growth_picture_write(const run_model *m, const growth_state *st, const char *colour,
                         double marker, double x0, double x1, double y0, double y1,
                         const char *path, const char *title);

#endif
