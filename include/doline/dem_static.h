/* doline/dem_static.h: static equilibrium of a DEM assembly by a sparse direct solve
 * (libdoline-dem, issue 10).
 *
 * The assembly is linearised about its current state: intact parallel bonds and active
 * contacts (overlapping particle pairs and particle-wall contacts) become linear springs
 * that do not open; a contact whose shear force is at the Coulomb limit mu Fn keeps its
 * normal spring only (it slides; dem_static_opts.stick_all = 1 makes every contact stick).
 * The tangent stiffness K has 3 degrees of freedom per particle (ux m, uy m, theta rad); K du = f is solved with CHOLMOD (supernodal Cholesky),
 * f being the out-of-balance force (contacts + bonds + gravity + applied loads) of the
 * current state. Applying du moves the particles and updates the engine's incremental
 * state exactly as the engine's own force law would for the same displacement: bond
 * Fn += kbn Ab dun, Fs -= kbs Ab dus, M -= kbn Ib dtheta, contact shear Fs -= ks dus
 * (Coulomb cap applied as in the engine); contact normal forces follow from the overlap.
 *
 * Element stiffness of a bond or contact between disks a and b (centres xa, xb, normal
 * n = (xb - xa)/|xb - xa|, t = (-ny, nx), lever arms la, lb from the centres to the contact
 * point, la + lb = |xb - xa|): with the relative displacements (Potyondy & Cundall 2004,
 * DESIGN.md section 3)
 *   dun = (ub - ua).n,  dus = (ub - ua).t - la theta_a - lb theta_b,  dth = theta_b - theta_a,
 * the spring energy is U = 1/2 (kN dun^2 + kS dus^2 + kR dth^2) and Ke = kN Bn'Bn + kS Bs'Bs
 * + kR Br'Br with Bn = [-n, 0, n, 0], Bs = [-t, -la, t, -lb], Br = [0 0 -1, 0 0 1].
 * Bonds: kN = kbn Ab, kS = kbs Ab, kR = kbn Ib, la = Ra + g/2; contacts: kN = kn, kS = ks,
 * kR = 0, la = Ra - overlap/2; walls (a spring to ground): Bn = [n, 0], Bs = [-t, -R + ov/2]
 * with n from the particle to the wall. K is the material stiffness: the initial-stress
 * (geometric) terms, of relative size F / (k d) (the strain, ~1e-5), are left out, so K is
 * symmetric and rigid-body motions are exact null vectors of every element.
 *
 * Singular systems (stated rule, reported in dem_static_report and as one warning line on
 * the doline log):
 *  1. floating clusters: particles in a connected component (bonds + active contacts) with
 *     no support (no fixed degree of freedom, no active wall contact, no diagonal entry of
 *     the extra block) are HELD (du = 0) and left to the dynamics;
 *  2. under-constrained particles (no bond and fewer than 2 active contacts, or a free
 *     degree of freedom with zero stiffness): a regularisation spring reg x (median
 *     diagonal stiffness) to ground on their free degrees of freedom, and their own load
 *     removed from f (the linear system has no equilibrium for them; the dynamics settles them);
 *  3. mechanisms found by the factorisation (CHOLMOD: not positive definite at a column, or
 *     a pivot below 1e-3 reg of its diagonal entry, i.e. round-off of an exact mechanism):
 *     that particle is held and the numeric factorisation repeated (at most 64 times);
 *     past that the solve fails with DOLINE_ESINGULAR and a message.
 * Fixed degrees of freedom (DEM_FIX_*) are held (du = 0). Walls are held at their current
 * position.
 *
 * Velocities: the engine's pending increment (the last motion, v dt, not yet added to the
 * incremental forces) of the free degrees of freedom is first added to the bond and
 * contact-shear forces, as the next engine step would, and the free velocities are then
 * set to zero (a static state is at rest). Velocities of fixed degrees of freedom and
 * moving walls are left to the engine. */
#ifndef DOLINE_DEM_STATIC_H
#define DOLINE_DEM_STATIC_H

#include <stdint.h>

#include "doline/dem.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Global degree-of-freedom number of component c (0 ux, 1 uy, 2 theta) of particle id,
 * used by the extra block. */
#define DEM_STATIC_DOF(id, c) (3 * (int64_t)(id) + (c))

enum { DEM_STATIC_MAX_IDS = 16 }; /* IDs kept per category in the report */

struct dem_static_report;
typedef struct dem_static_opts {
  double reg;     /* regularisation spring, fraction of the median diagonal stiffness (-);
                   * 0 = 1e-8 (the default) */
  /* Extra symmetric block E added to K (for the hybrid: P^T K P of the far field), in
   * either form or both (summed). Triplets (dof_i, dof_j, value) list the entries of the
   * FULL matrix (both (i, j) and (j, i) off the diagonal; duplicates are summed). A dense
   * block: ndense distinct dofs dense_dofs[] and the ndense^2 values dense_v[a + b ndense] =
   * E(dense_dofs[a], dense_dofs[b]) (column-major, symmetric; for a dense matrix it takes a
   * third of the triplets' memory and no sort). Dofs are DEM_STATIC_DOF(id, c); units N/m,
   * N/rad, N m/rad. Each form must be symmetric to 1e-9 of its largest entry. Entries that
   * are exactly zero are ignored (no pattern, no support); entries on held dofs are dropped.
   * Particle pairs coupled only by translational entries get no rotation rows in K, and the
   * ux, uy of the dense block's particles are ordered last: its rotations stay out of the
   * factor's dense front (for the hybrid's band: 2/3 of the front, 1/3.4 of its flops). */
  int nextra;
  const int64_t *extra_i, *extra_j;
  const double *extra_v;
  int ndense;
  const int64_t *dense_dofs;
  const double *dense_v;
  int iterations; /* static steps at most (the dropped initial-stress terms leave a
                   * residual of relative size ~ rotation after one step); 0 = default 4 */
  double ratio;   /* stop the static steps once the solve ratio is <= ratio (-); 0 = 1e-9 */
  int persist;    /* 1: keep taking static steps when contacts open or change between
                   * sticking and sliding; 0 (default): stop there (rep->stopped), the
                   * linearised steps would chatter, leave those contacts to the dynamics */
  int stick_all;  /* 1: every active contact sticks in K (the literal linearisation); 0
                   * (default): contacts at the Coulomb limit slide, no shear stiffness in K */
  int raw;        /* 1: K exactly as assembled, for checks: no dof held (not even fixed
                   * ones), no regularisation (the rules below are off) */
  int reuse;      /* 1: every further static step reuses the first factorisation (modified
                   * Newton about the state of the first assembly, whatever the contacts do;
                   * implies persist: each step's right-hand side is the engine's true
                   * out-of-balance force, opened contacts and the Coulomb cap included);
                   * 0: re-factorise when contacts changed (the rule of dem_static_solve) */
  int accel;      /* with reuse: Anderson acceleration over the last accel steps (0-16; 0 =
                   * plain modified Newton). The stale factor misses the contacts that changed;
                   * the mixing is their secant correction */
  int relax_steps; /* > 0: at most this many dynamic relaxation steps (dem_cycle_to_equilibrium
                   * to opts.ratio) before every further static step (alternating) */
  /* called after every static step of dem_static_solve (monitoring, benches; NULL: none) with
   * the step's number (1 = the first) and its report; the sim must not be changed */
  void (*step_hook)(const dem_sim *sim, int step, const struct dem_static_report *rep, void *ctx);
  void *step_hook_ctx;
} dem_static_opts;

void dem_static_opts_default(dem_static_opts *o);

typedef struct dem_static_report {
  int nparticles;        /* particles in the system */
  int ndof;              /* equations (3 per particle) */
  int64_t nnz;           /* stored entries of K (upper triangle with diagonal) */
  int64_t nnz_factor;    /* entries of the Cholesky factor */
  int nbonds, ncontacts, nwall;   /* springs assembled */
  int nheld_dof;         /* degrees of freedom held (fixed, floating, mechanisms) */
  int nfloating;         /* particles held as floating clusters (rule 1) */
  int nregularised;      /* particles given regularisation springs (rule 2) */
  int nmechanism;        /* particles held after a failed or near-zero pivot (rule 3) */
  int floating_ids[DEM_STATIC_MAX_IDS];    /* the first of them, by ID */
  int regularised_ids[DEM_STATIC_MAX_IDS];
  int mechanism_ids[DEM_STATIC_MAX_IDS];
  double kreg;           /* regularisation spring used, N/m (N m/rad on rotations) */
  double t_assemble, t_analyze, t_factorize, t_solve, t_apply; /* wall clock, s */
  double fnorm;          /* |f|, 2-norm of the right-hand side (N, N m mixed) */
  double residual;       /* |K du - f| / |f| of the linear solve (-) */
  double du_max;         /* largest displacement, m */
  double rot_max;        /* largest rotation, rad */
  double ratio_before;   /* solve ratio before the step (engine formula) */
  double ratio_after;    /* solve ratio after the last static step (-) */
  double ratio_first;    /* solve ratio after the first static step (-) */
  int iterations;        /* static steps taken */
  int nfactor;           /* factorisations done (steps that did not reuse a factor) */
  int stopped;           /* 1: the static steps stopped because contacts opened or changed
                          * between sticking and sliding (opts.persist = 0) */
  double ratio_steps[8]; /* solve ratio after each of the first 8 static steps (-) */
  int nsliding;          /* contacts assembled as sliding (at mu Fn: no shear stiffness) */
  int nslip;             /* contacts at the Coulomb limit mu Fn after the step */
  int nslip_changed;     /* contacts that changed between sticking and sliding in the step */
  int nopened;           /* assembled contacts no longer overlapping after the step */
  int nclosed;           /* contacts overlapping after the step that were not assembled */
  int noverstressed;     /* bonds at or beyond their strength after the step (the
                          * engine breaks them at its next step) */
  double load_fx, load_fy; /* dem_static_excavate: net load of the removal on the rest, N */
  int64_t dyn_steps;     /* dem_static_equilibrate, dem_equilibrate: dynamic steps taken */
  double dyn_ratio;      /* dem_static_equilibrate, dem_equilibrate: final solve ratio */
} dem_static_report;

/* ---- one call ---- */

/* Linearises, solves K du = f and applies du (the static step), repeated up to
 * opts->iterations times until the solve ratio is <= opts->ratio (or, unless opts->persist
 * or opts->reuse, until a step opened contacts or changed them between sticking and
 * sliding). A further step reuses the last factor (modified Newton: only the new
 * out-of-balance force) while that cuts the ratio 10-fold per step and no contact opened,
 * closed or changed between sticking and sliding; else it re-assembles and re-factorises at
 * the current state. With opts->reuse every further step reuses the first factor, mixed by
 * Anderson acceleration over opts->accel steps: one factorisation for the whole solve,
 * each further step costs a solve and a force evaluation (see opts).
 * rep may be NULL; its times are sums over the steps, the rule counts those of the last
 * factorisation. */
int dem_static_solve(dem_sim *sim, const dem_static_opts *opts, dem_static_report *rep);

/* solver = static+dynamic: the static step as a predictor, then dem_cycle_to_equilibrium
 * to ratio_target with at most max_steps steps; rep->dyn_steps and rep->dyn_ratio report
 * the dynamic part. Returns DOLINE_ENOCONV (rep still filled) if the cap is reached. */
int dem_static_equilibrate(dem_sim *sim, const dem_static_opts *opts, double ratio_target,
                           int64_t max_steps, dem_static_report *rep);

/* The equilibrium solver of a case file: solver = dynamic | static | static+dynamic. */
typedef enum dem_solver {
  DEM_SOLVER_DYNAMIC = 0,        /* dem_cycle_to_equilibrium only */
  DEM_SOLVER_STATIC = 1,         /* dem_static_solve only (elastic phases: bonds do not break) */
  DEM_SOLVER_STATIC_DYNAMIC = 2  /* dem_static_equilibrate: predictor, then the dynamics */
} dem_solver;

/* Parses "dynamic", "static", "static+dynamic" (case-insensitive); DOLINE_EINVAL otherwise. */
int dem_solver_parse(const char *word, dem_solver *solver);
const char *dem_solver_name(dem_solver solver);

/* DEM_SOLVER_STATIC: the static steps alone to the case's ratio target. Unless opts chose
 * reuse or persist, dem_equilibrate runs dem_static_solve with reuse = 1, accel =
 * DEM_STATIC_ACCEL (or opts.accel), at most DEM_STATIC_ITERATIONS steps (or more if
 * opts.iterations says so), stopping at ratio_target: one factorisation for the solve. On the
 * 390 000-particle benchmark's excavation increment (bench/RESULTS.md) this reaches the
 * dynamic relaxation's ratio 1e-8 in 12 steps, 25 CPU s, within 0.74 % of its surface Uy. */
enum { DEM_STATIC_ACCEL = 10, DEM_STATIC_ITERATIONS = 50 };

/* Brings sim to equilibrium with the chosen solver; ratio_target and max_steps as for
 * dem_cycle_to_equilibrium (DEM_SOLVER_STATIC: see above; max_steps is not used;
 * DOLINE_ENOCONV when the static steps end above ratio_target, the state is kept). rep
 * (may be NULL) gets the static report with dyn_steps and dyn_ratio filled for every solver. */
int dem_equilibrate(dem_sim *sim, dem_solver solver, const dem_static_opts *opts,
                    double ratio_target, int64_t max_steps, dem_static_report *rep);

/* The increment after a cavity is installed: deletes particles ids[0..n-1], whose bond and
 * contact forces on the remaining particles become the load, and takes the static step.
 * rep->load_fx/fy get the net load (for a removal from equilibrium under gravity: the
 * weight of the removed particles, acting upwards). */
int dem_static_excavate(dem_sim *sim, int n, const int *ids, const dem_static_opts *opts,
                        dem_static_report *rep);

/* ---- step by step (tests, the hybrid driver) ---- */

typedef struct dem_static dem_static;

int dem_static_create(dem_static **st);
void dem_static_destroy(dem_static *st);

/* Assembles K and f from the current state of sim (rebuilds the sim's lists if needed,
 * takes the pending increments and zeroes the free velocities: see above) and applies the
 * singularity rules 1 and 2. The system's particles are sim's particles in its internal
 * order at this moment: system particle k has ID dem_static_ids(st)[k], dofs 3k + c. */
int dem_static_assemble(dem_static *st, dem_sim *sim, const dem_static_opts *opts);
/* CHOLMOD analyse + factorise (rule 3 on failure). */
int dem_static_factorize(dem_static *st);
/* du = K^-1 rhs (rhs NULL: the assembled f); arrays of dem_static_ndof values. */
int dem_static_solve_rhs(dem_static *st, const double *rhs, double *du);
/* Applies du to sim (which must not have changed since dem_static_assemble): moves the
 * particles, updates bond and contact forces, rebuilds, computes the new out-of-balance
 * forces (dem_particle_get fx, fy, moment) and solve ratio (dem_solve_ratio). */
int dem_static_apply(dem_static *st, dem_sim *sim, const double *du);

int dem_static_ndof(const dem_static *st);
const int *dem_static_ids(const dem_static *st);  /* particle ID of each system particle */
const double *dem_static_rhs(const dem_static *st); /* assembled f, N and N m */
/* 1 where the dof is held (its row and column of K are the identity times a scale). */
const unsigned char *dem_static_held(const dem_static *st);
/* K as an upper-triangular compressed-column matrix (rows sorted, diagonal included). */
int dem_static_matrix(const dem_static *st, int64_t *nnz, const int64_t **colptr,
                      const int64_t **rowind, const double **val);
/* y = K x (the full symmetric K). */
int dem_static_matvec(const dem_static *st, const double *x, double *y);
const dem_static_report *dem_static_get_report(const dem_static *st);

#ifdef __cplusplus
}
#endif
#endif
