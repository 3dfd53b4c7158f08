/* doline/dem_assembly.h: building a gravity-loaded bonded assembly (paper A2), material
 * layers, and the void-creation methods (paper B1, B5: M1-M4 and subrosion growth).
 *
 * Assembly generation, in order (DESIGN.md section 3, paper A2):
 *  1. placement: radii uniform in [rmin, rmax] are drawn (GSL mt19937, seeded) until their area
 *     reaches (1 - n) W H (n the target porosity); centres are placed by random sequential
 *     addition WITHOUT overlap at radii scaled by s = sqrt(0.4 / (1 - n)) (a packing fraction
 *     of 0.4, far below the RSA jamming limit), so the placement is cheap and uniform;
 *  2. relaxation (PFC radius expansion): in a private, closed box (the three walls plus a
 *     temporary lid 5 % above the box top) the radii grow back to full size in relax_stages stages,
 *     gravity off, friction 0, local damping, cycling until the mean overlap is small and
 *     zeroing velocities ("calm"). The relaxed positions are copied into the caller's sim,
 *     which only ever gets the three walls (left, right, bottom; the top stays open);
 *  (placement = DEM_PLACE_DEPOSIT replaces steps 1-2 by a geometric deposition under gravity,
 *  see dem_assembly_params.placement: settling is then 10-30 x shorter, bench/RESULTS.md
 *  "DEM assembly: fast generation")
 *  3. materials by layers (depth below the box top), gravity on, the walls at the low
 *     settling friction (0.01; particles at settle_friction if >= 0), cycling to settle_ratio;
 *  4. layers re-assigned by depth below the settled top (so layer depths are those of the
 *     final assembly), friction restored, parallel bonds installed within the surface gap
 *     (dem_bonds_install), cycling to bonded_ratio (1e-5).
 * Annealing (dem_material.anneal, paper B5.1 step 2: FAILED bonds re-form) is switched off
 * through steps 1-3 and on again once the bonds are installed (bond = 0: on return), so the
 * settling is unbonded for every material and all bonds start at zero force (paper A2).
 * The same seed gives bitwise the same assembly on the same build and thread count.
 * Every phase has a step cap; a cap reached returns DOLINE_ENOCONV with the report filled up to
 * that phase (never hangs). Units SI, unit thickness t = 1 m. */
#ifndef DOLINE_DEM_ASSEMBLY_H
#define DOLINE_DEM_ASSEMBLY_H

#include <stdint.h>

#include "doline/dem.h"

#ifdef __cplusplus
extern "C" {
#endif

struct dem_assembly_report;

/* A horizontal layer: particles whose centre depth d (below a reference height, see
 * dem_layers_assign) satisfies top <= d < bottom get the material. */
typedef struct dem_layer {
  double top;    /* depth of the layer top, m (use -INFINITY for "everything above") */
  double bottom; /* depth of the layer bottom, m, > top (INFINITY for "everything below") */
  int material;  /* material index in the sim */
} dem_layer;

/* Assigns materials by depth d = y_ref - y (m) of each particle centre. Layers are checked in
 * order; the first that contains d wins. A particle in no layer is an error (DOLINE_EINVAL,
 * nothing changed). counts (may be NULL, nlayers entries) gets the particles per layer. */
int dem_layers_assign(dem_sim *sim, const dem_layer *layers, int nlayers, double y_ref,
                      int *counts);

typedef struct dem_assembly_params {
  double x0, y0;          /* lower left corner of the box, m */
  double width, height;   /* box W, H, m */
  double rmin, rmax;      /* radius range, m (uniform; Table B1: 0.24, 0.40 (Rmax/Rmin 1.66)) */
  double porosity;        /* target porosity of the placement n (-), 0.2 */
  unsigned long seed;     /* GSL mt19937 seed */
  int material;           /* material index used when nlayers == 0 (and for relaxation) */
  const dem_layer *layers;/* optional layers (depth below the top of the assembly) */
  int nlayers;
  double wall_emod;       /* wall contact modulus E_w, Pa (Table 3: 5 GPa) */
  double wall_kratio;     /* wall normal/shear stiffness ratio (-), 2.5 */
  double wall_friction;   /* wall friction (-), 0.01, kept after settling */
  double settle_friction; /* particle friction during settling (-); < 0 (default): the
                           * materials' own friction. 0.01 follows a literal reading of A2 but
                           * creeps for long (10 m x 20 m, 716 particles: ratio 3.6e-5 after
                           * 1e5 steps; at mu = 0.5 1e-6 within 7e4-1.1e5 steps) */
  double timestep_safety; /* dem_set_timestep_safety for relaxation, settling and after, 0.5:
                           * with dashpots beta_n = 0.7 the central-difference limit drops to
                           * (sqrt(1 + beta^2) - beta) = 0.52 of the undamped one, and the
                           * engine default 0.8 does not settle (ratio stalls near 0.3) */
  double gap;             /* surface gap gs, m (Table B1: 0.021 Rmin); bonding range */
  double gravity;         /* |g|, m/s^2, acting towards -y, 9.81 */
  double damping;         /* local damping alpha (-), 0.7 */
  int relax_stages;       /* radius-expansion stages, 4 */
  double relax_ratio;     /* each expansion stage ends when the mean overlap of touching pairs
                           * is below relax_ratio x mean radius, 1e-4 (report: relax.ratio) */
  int64_t relax_steps;    /* step cap per expansion stage (not an error when reached), 10000 */
  double settle_ratio;    /* settling solve ratio, 1e-6 */
  int64_t settle_steps;   /* settling step cap, 2e6 */
  int bond;               /* 1: install parallel bonds and cycle to bonded_ratio (default 1) */
  double bonded_ratio;    /* bonded solve ratio, 1e-5 */
  int64_t bonded_steps;   /* bonded step cap, 1e6 */
  int density_scaling;    /* 1: density scaling during settling and bonded cycling (default 0);
                           * the report says so; it is switched off again at the end */
  int nthreads;           /* threads for the private relaxation sim (0: OpenMP default) */
  /* Fast generation (bench/RESULTS.md "DEM assembly: fast generation"); the defaults keep
   * the procedure above. */
  int placement;          /* DEM_PLACE_EXPAND (0, steps 1-2 above) or DEM_PLACE_DEPOSIT (1):
                           * geometric deposition (dem/assembly_deposit.c), which replaces
                           * steps 1-2: the same radii, dropped one by one in drawing order at
                           * a random x, each rolling down over the disks already placed
                           * (steepest descent) until it rests stably on two of them, a wall
                           * and one, or the floor; a packing that is stable under gravity,
                           * contact-connected, with no overlap but a contact overlap of
                           * 1e-7 (Ra + Rb) (so the supports carry force from the first step).
                           * Measured: same porosity and bulk density after settling, 3-4 x
                           * fewer settling steps (about 4e4 from 40 m x 24 m to 220 m x 112 m
                           * and for a 20 m x 400 m column; 7.9e4 for the 400 m x 400 m
                           * box); a different fabric: K0 0.6 at mid-depth instead of 0.9 */
  int settle_static;      /* 1: before the dynamic settling, static solves of the elastic
                           * compression under gravity (dem_static_solve, contacts as springs,
                           * sliding contacts without shear stiffness; useful after
                           * DEM_PLACE_DEPOSIT, where every contact exists at the start);
                           * report: predict. Default 0. Measured: no fewer settling
                           * steps (the Coulomb caps after the step leave ratio 0.1-0.3;
                           * persisting through them ends in DOLINE_ESINGULAR) */
  /* Settling checkpoints (optional; a 400 m box settles for over an hour): every
   * settle_hook_steps steps of the settling (a multiple of 10, the engine's equilibrium-check
   * interval, so the checks fall on the same steps as without the hook) settle_hook(ctx, sim,
   * rep) is called with the sim in its settling state and the report filled so far
   * (settle.steps: steps done); a nonzero return ends the generation with that code (the
   * materials restored). dem_assembly_resume continues from a copy of that state. */
  int (*settle_hook)(void *ctx, const dem_sim *sim, const struct dem_assembly_report *rep);
  void *settle_hook_ctx;
  int64_t settle_hook_steps; /* 0 (default): no calls */
} dem_assembly_params;

enum { DEM_PLACE_EXPAND = 0, DEM_PLACE_DEPOSIT = 1 };

/* Table B1 defaults: 100 m x 60 m box at (0, 0) (change it), R 0.24-0.40 m, n 0.2, seed 1,
 * material 0, E_w 5 GPa, wall friction 0.01, particles at their own friction, time step
 * safety 0.5, gs = 0.021 x 0.24 m,
 * g 9.81, alpha 0.7, overlap 1e-4, ratios 1e-6 / 1e-5. */
void dem_assembly_params_default(dem_assembly_params *p);

typedef struct dem_phase_report {
  int64_t steps;  /* cycles */
  double seconds; /* wall clock, s */
  double ratio;   /* solve ratio reached (last value) */
  int converged;  /* 1 if the ratio target was reached within the cap */
} dem_phase_report;

typedef struct dem_assembly_report {
  int particles;            /* particles generated */
  int rsa_overlapping;      /* particles the reduced-radius placement could not place free
                             * (DEM_PLACE_DEPOSIT: disks left after 1e4 roll events, no overlap) */
  double porosity_placed;   /* porosity of the placement in the box (-) (DEM_PLACE_DEPOSIT:
                             * below the mean surface of the deposit, as porosity) */
  double porosity;          /* bulk porosity after settling: 1 - sum(pi R^2) / (W (y_surface - y0)) */
  double bulk_density;      /* sum of masses / (W (y_surface - y0)), kg/m^3 */
  double y_top;             /* highest particle top max(y + R) after settling, m (layer depth 0) */
  double y_surface;         /* mean height of the surface profile after settling, m */
  int bonds;                /* parallel bonds installed (pairs within the gap after settling) */
  int bonds_intact;         /* intact bonds after the bonded cycling (annealing materials:
                             * broken and re-formed ones counted as they stand) */
  int walls[3];             /* wall indices: left, right, bottom */
  int density_scaling;      /* 1 if density scaling was used for settling/bonding */
  dem_phase_report place;   /* placement (steps 0) */
  dem_phase_report relax;   /* radius expansion (all stages) */
  dem_phase_report predict; /* settle_static: the static solves (steps = static steps taken,
                             * ratio = engine solve ratio after them) */
  dem_phase_report settle;  /* gravity settling */
  dem_phase_report bonded;  /* bonded equilibrium */
  double seconds;           /* total wall clock, s */
} dem_assembly_report;

/* Generates the assembly into sim, which must already hold the materials (indices in params)
 * and no particles. The sim's gap, gravity and damping are set from params. */
int dem_assembly_generate(dem_sim *sim, const dem_assembly_params *p, dem_assembly_report *rep);

/* Continues a generation whose settling was interrupted after a settle_hook call: sim is the
 * state the hook saw (e.g. through dem_snapshot_write_mem / dem_snapshot_read_mem), rep the
 * report it was given (updated here to the end), p the same parameters, and mats[0..nmat-1]
 * the materials as the caller added them before dem_assembly_generate (the sim holds the
 * settling copies: friction settle_friction, no annealing). The settling goes on from its step
 * count, then step 4; the result is bit for bit that of the uninterrupted generation on the
 * same build and thread count. */
int dem_assembly_resume(dem_sim *sim, const dem_assembly_params *p, const dem_material *mats, int nmat,
                        dem_assembly_report *rep);

/* ---- zones ---- */

typedef enum dem_zone_kind {
  DEM_ZONE_CIRCLE = 0,      /* centre (cx, cy), radius a */
  DEM_ZONE_ELLIPSE,         /* centre, semi-axes a (along angle), b, rotation angle */
  DEM_ZONE_HALF_ELLIPSE,    /* flat side on y = cy, centred at cx; horizontal semi-axis a,
                             * vertical semi-axis b; dome above the flat side (up = 1) or below */
  DEM_ZONE_POLYGON          /* vertices xy[2 k], xy[2 k + 1], k < nvert (even-odd rule) */
} dem_zone_kind;

typedef struct dem_zone {
  dem_zone_kind kind;
  double cx, cy;     /* centre (half ellipse: middle of the flat side), m */
  double a, b;       /* semi-axes / radius, m */
  double angle;      /* ellipse rotation, rad */
  int up;            /* half ellipse: 1 dome upwards (+y), 0 downwards */
  const double *xy;  /* polygon vertices, m (not copied) */
  int nvert;
} dem_zone;

/* 1 if (x, y) lies in the zone. */
int dem_zone_contains(const dem_zone *z, double x, double y);
/* Same zone scaled by s about its centre (polygon: about (cx, cy)); s > 0. */
int dem_zone_contains_scaled(const dem_zone *z, double s, double x, double y);
/* Checks a zone's parameters (DOLINE_EINVAL with a message). */
int dem_zone_check(const dem_zone *z);

/* Particles whose centre lies in the zone: count, IDs (ids may be NULL, cap entries), and the
 * sum of their areas pi R^2 (area may be NULL), m^2. */
int dem_zone_particles(const dem_sim *sim, const dem_zone *z, int *ids, int cap, int *n,
                       double *area);

/* ---- void creation (paper B1) ---- */

typedef struct dem_void_params {
  int increments;     /* M2/M4: zone increments (scaled zones s_k = sqrt(k / increments));
                       * 1 = whole zone (M1/M3). M2 default 15 */
  int reductions;     /* M3/M4: radius-reduction steps per particle, 50 */
  double factor;      /* M3/M4: radius multiplier per step, 0.95 (0.95^50 = 7.7 %) */
  double ratio;       /* solve ratio of the equilibrium cycling after each step, 1e-5 */
  int64_t max_steps;  /* step cap of each equilibrium cycling, 200000 */
  int delete_reduced; /* M3/M4: 1 deletes the reduced particles at the end (default 0) */
} dem_void_params;

void dem_void_params_default(dem_void_params *p);

typedef struct dem_void_report {
  int removed;          /* particles deleted (M1/M2) or reduced (M3/M4) */
  double area;          /* particle area removed, m^2 (dV = area x t, t = 1 m) */
  int bonds_removed;    /* M3/M4: bonds of the zone particles removed first */
  int rounds;           /* equilibrium cyclings done */
  int64_t steps;        /* cycles, total */
  double seconds;       /* wall clock, s */
  double ratio;         /* last solve ratio */
  int converged;        /* 1 if every cycling reached the ratio */
} dem_void_report;

/* M1: deletes the particles whose centre lies in the zone (no cycling). */
int dem_void_delete(dem_sim *sim, const dem_zone *z, dem_void_report *rep);
/* M2: deletes in p->increments steps (zone scaled by sqrt(k / increments), k = 1..), cycling to
 * p->ratio after each (dem_cycle_to_equilibrium). Returns DOLINE_ENOCONV (after finishing all
 * steps) if a cycling hit its cap. This and dem_void_reduce are dem_void_install
 * (doline/dem_voids.h) with the engine's own cycling as the equilibrium: the candidates are the
 * particles in the zone at the start, and the parameters are checked as there. */
int dem_void_delete_incremental(dem_sim *sim, const dem_zone *z, const dem_void_params *p,
                                dem_void_report *rep);
/* M3 (increments = 1) / M4 (increments > 1): removes the parallel bonds of the particles in
 * the zone (or increment), then multiplies their radii by p->factor p->reductions times,
 * cycling to p->ratio after each reduction. Removed area = original - remaining area (all of
 * it with p->delete_reduced). */
int dem_void_reduce(dem_sim *sim, const dem_zone *z, const dem_void_params *p,
                    dem_void_report *rep);

/* Removes every intact parallel bond with at least one particle among ids. n removed. */
int dem_bonds_remove_of(dem_sim *sim, int nids, const int *ids, int *nremoved);

/* ---- subrosion growth (paper B5.1, eq. B9) ---- */

typedef enum dem_growth_law {
  DEM_GROWTH_CONSTANT = 0, /* f(i) = 1 */
  DEM_GROWTH_DOUBLE,       /* f(i) = 2^(i-1) */
  DEM_GROWTH_EXP           /* f(i) = e^(i-1) */
} dem_growth_law;

/* f(i) of the law (i >= 1). */
double dem_growth_factor(dem_growth_law law, int i);

typedef struct dem_subrosion_result {
  double a, b;       /* half-ellipse semi-axes found, m (horizontal a, vertical b, b^2 - a^2 = e^2) */
  double target;     /* area asked for, m^2 */
  double area;       /* particle area removed, m^2 (dV = area x 1 m); target <= area < target + max pi R^2 */
  int removed;       /* particles deleted */
} dem_subrosion_result;

/* One growth round: a vertically oriented half ellipse with its flat side on y = y_flat
 * centred at x = xc, dome upwards (up = 1) or downwards, with linear eccentricity e
 * (b = sqrt(a^2 + e^2), major axis vertical) is grown by bisection on a until the area of the
 * particles whose centre it contains reaches target (the smallest such a); those particles
 * are deleted. DOLINE_ERANGE if the whole half plane holds less than target. No cycling. */
int dem_subrosion_step(dem_sim *sim, double xc, double y_flat, double e, int up, double target,
                       dem_subrosion_result *res);

#ifdef __cplusplus
}
#endif
#endif
