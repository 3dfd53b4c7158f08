/* doline/dem.h: the 2-D distinct element engine (libdoline-dem).
 *
 * Disks of unit thickness t = 1 m (m = rho pi R^2 t, I = m R^2 / 2) interacting through
 * the PFC5 linear contact (stiffness from an effective modulus, or a constant Hookean
 * stiffness) and the Potyondy & Cundall (2004) parallel bond, integrated by leapfrog
 * (central differences) with local non-viscous damping (DESIGN.md section 3, paper A1).
 *
 * Particles are addressed by a stable ID (>= 0, returned by dem_particle_add, never reused).
 * Internally the storage order changes (cell sorting, deletion); IDs do not.
 * Sign conventions: forces on particle "b" of a pair (a, b) in the pair's normal frame
 * n = (x_b - x_a)/|x_b - x_a|, t = (-n_y, n_x). Contact normal force Fn >= 0 is compression.
 * Bond normal force is tension positive internally; every *stress* reported here
 * (dem_bond_info.sigma) is compression negative, as the paper's convention. */
#ifndef DOLINE_DEM_H
#define DOLINE_DEM_H

#include <stddef.h>
#include <stdint.h>

#include "doline/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct dem_sim dem_sim;

/* Micro-properties of one material (paper Tables 3, B1). */
typedef struct dem_material {
  double density;   /* particle density rho, kg/m^3 */
  double emod;      /* linear contact effective modulus E*, Pa (kn = 2 rbar t E* / (R1 + R2)) */
  double kn;        /* if > 0: constant Hookean normal stiffness, N/m, instead of emod */
  double kratio;    /* contact normal / shear stiffness ratio kappa* (-) */
  double friction;  /* contact friction coefficient mu (-) */
  double damp_n;    /* normal viscous dashpot, fraction of critical beta_n (-) */
  double damp_s;    /* shear viscous dashpot, fraction of critical beta_s (-) */
  double pb_emod;   /* parallel bond modulus Eb, Pa (kbn = Eb / (R1 + R2), N/m^3) */
  double pb_kratio; /* bond normal / shear stiffness ratio kappa_b (-) */
  double pb_ten;    /* bond tensile strength sigma_c, Pa */
  double pb_coh;    /* bond cohesion c, Pa */
  double pb_phi;    /* bond friction angle phi, rad */
  double pb_mcf;    /* moment contribution factor beta (-), in [0, 1] */
  double pb_rmul;   /* bond radius multiplier lambda (-) */
  int anneal;       /* 1: broken bonds re-form on contact with the same material */
} dem_material;

/* Table B1 / Table 1 benchmark material: rho 2500, E* 5 GPa, kappa* 2.5, mu 0.5,
 * beta_n 0.7, beta_s 0, Eb 5 GPa, kappa_b 2.5, sigma_c = c = 1000 MPa, phi 30 deg,
 * beta 1, lambda 1, no annealing. */
void dem_material_default(dem_material *m);

/* A line-segment wall. It pushes particles on either side; its contacts use its own
 * modulus (ball-wall kn = 2 R t E_w / R), stiffness ratio and friction. */
typedef struct dem_wall {
  double x0, y0, x1, y1; /* end points, m */
  double vx, vy;         /* prescribed velocity, m/s (0 = fixed) */
  double emod;           /* contact modulus E_w, Pa */
  double kn;             /* if > 0: constant normal stiffness, N/m */
  double kratio;         /* normal / shear stiffness ratio (-) */
  double friction;       /* friction coefficient (-) */
} dem_wall;

/* Per-particle fixity flags (a fixed degree of freedom keeps its velocity). */
enum { DEM_FIX_X = 1, DEM_FIX_Y = 2, DEM_FIX_ROT = 4, DEM_FIX_ALL = 7 };

/* One particle's state. */
typedef struct dem_particle {
  int id;               /* stable ID */
  int material;         /* material index */
  double x, y;          /* centre, m */
  double theta;         /* rotation, rad (counter-clockwise) */
  double vx, vy;        /* velocity, m/s */
  double omega;         /* angular velocity, rad/s */
  double fx, fy;        /* unbalanced force of the last step (contacts + bonds + body), N */
  double moment;        /* unbalanced moment of the last step, N m */
  double r;             /* radius, m */
  double mass;          /* kg */
  double inertia;       /* kg m^2 */
  unsigned fix;         /* DEM_FIX_* flags */
} dem_particle;

/* Fields for the bulk accessors. */
typedef enum dem_field {
  DEM_X, DEM_Y, DEM_THETA, DEM_VX, DEM_VY, DEM_OMEGA, DEM_FX, DEM_FY, DEM_MOMENT, DEM_RADIUS,
  DEM_MASS
} dem_field;

/* An intact parallel bond. */
typedef struct dem_bond_info {
  int id_a, id_b;   /* bonded particle IDs (id_a < id_b) */
  double x, y;      /* bond centre (contact point), m */
  double nx, ny;    /* unit normal from a to b */
  double fn;        /* normal force, N, tension positive */
  double fs;        /* shear force on b along t = (-ny, nx), N */
  double moment;    /* bending moment on b, N m */
  double sigma;     /* max normal edge stress, Pa, COMPRESSION NEGATIVE (tension positive) */
  double tau;       /* shear stress |Fs| / Ab, Pa */
} dem_bond_info;

/* A particle-particle or particle-wall contact carrying force. */
typedef struct dem_contact_info {
  int id_a, id_b;   /* particle IDs; for a wall contact id_b = -1 - wall index */
  double x, y;      /* contact point, m */
  double nx, ny;    /* unit normal from a to b (to the wall for wall contacts) */
  double fn;        /* normal force, N, compression positive (linear part, with dashpot) */
  double fs;        /* shear force on b along t = (-ny, nx), N */
  int bonded;       /* 1 if a parallel bond acts in parallel */
} dem_contact_info;

enum { DEM_BREAK_TENSION = 1, DEM_BREAK_SHEAR = 2 };

/* A bond break event. */
typedef struct dem_break {
  double time;      /* s */
  int64_t step;     /* cycle number */
  double x, y;      /* bond centre, m */
  int id_a, id_b;   /* particle IDs */
  int mode;         /* DEM_BREAK_TENSION or DEM_BREAK_SHEAR */
  double sigma;     /* normal edge stress at break, Pa, tension positive (Fn/Ab + beta|M|Rb/Ib) */
  double tau;       /* shear stress at break, Pa */
  double fn;        /* bond normal force at break, N, tension positive */
  double strength;  /* the strength exceeded: sigma_c, or c - (Fn/Ab) tan(phi), Pa */
} dem_break;

/* Energies (J, per unit thickness t = 1 m). The works are cumulative since energy tracking
 * was switched on (dem_set_energy_tracking); friction slip and dashpots are not tracked. */
typedef struct dem_energy {
  double kinetic;        /* 1/2 m v^2 + 1/2 I w^2, velocities of the last half step */
  double kinetic_sync;   /* kinetic energy at the time of the last force evaluation
                          * (mean of the two half-step velocities), to add to the strains */
  double strain_contact; /* 1/2 Fn^2/kn + 1/2 Fs^2/ks over contacts */
  double strain_bond;    /* 1/2 (Fn^2/(kbn Ab) + Fs^2/(kbs Ab) + M^2/(kbn Ib)) over bonds */
  double work_body;      /* work of gravity and applied forces */
  double work_damping;   /* work of the local damping (<= 0) */
  double work_wall;      /* work of moving walls on the particles */
} dem_energy;

/* ---- life cycle and parameters ---- */
int dem_create(dem_sim **sim);
void dem_destroy(dem_sim *sim);

int dem_set_gravity(dem_sim *sim, double gx, double gy);     /* m/s^2 */
int dem_set_damping(dem_sim *sim, double alpha);             /* local damping alpha in [0, 1) */
/* dt > 0: fixed time step (s). dt = 0: automatic, safety * min(sqrt(m/k), sqrt(I/k_rot)). */
int dem_set_timestep(dem_sim *sim, double dt);
int dem_set_timestep_safety(dem_sim *sim, double safety);    /* default 0.8 */
/* Density scaling (quasi-static only): inertial masses are set so that the step is dt
 * (dem_set_timestep, default 1 s); gravity still acts on the real masses. */
int dem_set_density_scaling(dem_sim *sim, int on);
int dem_set_gap(dem_sim *sim, double gs);     /* surface gap gs, m: contact and bonding range */
int dem_set_skin(dem_sim *sim, double skin);  /* neighbour skin, m (default 0.1 x mean radius) */
/* OpenMP threads of the force and update loops (default: omp_get_max_threads()). Results are
 * bitwise independent of it. On a machine shared with other jobs, OMP_WAIT_POLICY=passive in
 * the environment keeps a descheduled thread from stalling the other at each barrier. */
int dem_set_threads(dem_sim *sim, int nthreads);
/* Loops over fewer than nmin items run on one thread (default 4096: fork/join costs more
 * than small loops gain). Results never depend on it. */
int dem_set_parallel_min(dem_sim *sim, int nmin);
int dem_set_energy_tracking(dem_sim *sim, int on);

double dem_time(const dem_sim *sim);          /* s */
int64_t dem_step(const dem_sim *sim);
/* The time step in force (computed if automatic; forces a neighbour rebuild if needed). */
int dem_timestep(dem_sim *sim, double *dt);
int dem_density_scaling(const dem_sim *sim); /* 1 if on */
int dem_neighbor_rebuilds(const dem_sim *sim);

/* ---- materials, particles, walls ---- */
int dem_material_add(dem_sim *sim, const dem_material *m, int *index);
int dem_material_set(dem_sim *sim, int index, const dem_material *m); /* e.g. friction after settling */
int dem_material_get(const dem_sim *sim, int index, dem_material *m);

int dem_particle_add(dem_sim *sim, double x, double y, double r, int material, int *id);
int dem_particle_count(const dem_sim *sim);
int dem_particle_ids(const dem_sim *sim, int *ids); /* all IDs, ascending */
int dem_particle_get(const dem_sim *sim, int id, dem_particle *p);
int dem_particle_set_position(dem_sim *sim, int id, double x, double y, double theta);
int dem_particle_set_velocity(dem_sim *sim, int id, double vx, double vy, double omega);
int dem_particle_set_radius(dem_sim *sim, int id, double r); /* mass and inertia follow */
int dem_particle_fix(dem_sim *sim, int id, unsigned fix);    /* DEM_FIX_* flags */
int dem_particle_apply(dem_sim *sim, int id, double fx, double fy, double moment); /* N, N m */
/* Bulk access: n values for the IDs ids[0..n-1]; ids = NULL means all particles in
 * ascending ID order (n must then be dem_particle_count). */
int dem_get_field(const dem_sim *sim, dem_field f, int n, const int *ids, double *out);
int dem_set_field(dem_sim *sim, dem_field f, int n, const int *ids, const double *in);

int dem_particles_delete(dem_sim *sim, int n, const int *ids);
/* Deletes every particle for which pred returns nonzero (a zone: circle, ellipse, ...). */
int dem_particles_delete_if(dem_sim *sim, int (*pred)(const dem_particle *p, void *ctx),
                            void *ctx, int *ndeleted);

int dem_wall_add(dem_sim *sim, const dem_wall *w, int *index);
int dem_wall_get(const dem_sim *sim, int index, dem_wall *w); /* current end points */
int dem_wall_set_velocity(dem_sim *sim, int index, double vx, double vy);
int dem_wall_set_friction(dem_sim *sim, int index, double mu);
/* Total force the particles exert on the wall in the last step, N. */
int dem_wall_force(const dem_sim *sim, int index, double *fx, double *fy);

/* ---- bonds ---- */
/* Bonds every particle pair whose surface gap is <= gap (gap < 0: the sim's gs) and that
 * has no bond yet, with zero initial force. n (may be NULL) gets the count installed. */
int dem_bonds_install(dem_sim *sim, double gap, int *n);
int dem_bond_add(dem_sim *sim, int id_a, int id_b); /* one bond, zero force */
int dem_bond_count(const dem_sim *sim);             /* intact bonds */
/* Intact bonds of every particle, in ascending ID order (as dem_particle_ids; n must be
 * dem_particle_count): a particle with none is loose in a bonded assembly. */
int dem_particle_bond_counts(const dem_sim *sim, int n, int *counts);
int dem_bonds_get(const dem_sim *sim, dem_bond_info *out, int cap, int *n);
/* Break records: every bond break gets the next number, from 0. dem_breaks_count is the number
 * of breaks so far; dem_breaks the records held, the first being number dem_breaks_first (0
 * unless dem_breaks_forget dropped older ones); valid until the next cycle or forget. */
int dem_breaks_count(const dem_sim *sim);
int dem_breaks_first(const dem_sim *sim);
const dem_break *dem_breaks(const dem_sim *sim);
/* The records from number `from` on (*n of them); NULL and *n = 0 when `from` was forgotten
 * or lies beyond the count. */
const dem_break *dem_breaks_since(const dem_sim *sim, int from, int *n);
/* Drops the records numbered below `before` (the count goes on): a long run of an annealing
 * material breaks bonds by the million, so a driver that has read them may let them go.
 * DOLINE_EINVAL when `before` lies outside [dem_breaks_first, dem_breaks_count]. */
int dem_breaks_forget(dem_sim *sim, int before);
int dem_contacts_get(dem_sim *sim, dem_contact_info *out, int cap, int *n);

/* ---- snapshot and restart ---- */
/* Writes the complete state (particles, contacts with shear history, bonds with forces and
 * moments, walls, the break count and the records held, step, time) to a binary file, atomically,
 * with a CRC-32.
 * Restart on the same build gives the bitwise-identical continuation. */
int dem_snapshot_write(const dem_sim *sim, const char *path);
/* Creates a simulation from a snapshot (DOLINE_ECORRUPT for a damaged file). */
int dem_snapshot_read(dem_sim **sim, const char *path);
/* The same snapshot bytes to and from memory (a section of a checkpoint, doline/io.h).
 * write_mem: *buf is malloc'ed (the caller frees it), *size bytes. read_mem: label names the
 * data in messages (NULL: "(memory)"); the buffer is only read. */
int dem_snapshot_write_mem(const dem_sim *sim, void **buf, size_t *size);
int dem_snapshot_read_mem(dem_sim **sim, const void *buf, size_t size, const char *label);

/* ---- cycling ---- */
/* Blow-up check (issue 9), after every step, folded into the motion loop (no extra pass):
 * each particle's velocities must be finite and its motion in one step must stay below f
 * times the smallest radius R_min of the sim,
 *     sqrt(vx^2 + vy^2 + (omega R_min)^2) dt < f R_min
 * (translation plus the surface speed of its rotation at the smallest radius). A non-finite
 * force or moment on a free degree of freedom makes the velocity non-finite at once; on a
 * fixed one it changes no state and is caught in the last step of the dem_cycle call (by one
 * pass over the fixity flags). Why this rule: a particle that crosses a sizeable part of a radius
 * in one step makes overlaps the explicit scheme cannot resolve; with a stable step
 * (dt <= 2 / omega_max) even the largest contact force moves a particle by far less than a
 * radius per step, so only an unstable step or a numerical fault gets there. It is a
 * kinetic-energy bound per particle, E_k < 1/2 m (f R_min / dt)^2 (rotation counted at R_min),
 * and scale-free: with the automatic step and f = 1 the speed limit is about
 * 1.25 sqrt(E* / (pi rho)) (~1000 m/s for the Table B1 material), far above gravity-driven
 * speeds (free fall from 1 km: 140 m/s). A NaN check alone is not enough: an unstable step
 * can throw disks off at thousands of m/s without ever producing a non-finite value
 * (tests/dem/test_dem_blowup.c). The default is f = DEM_BLOWUP_DEFAULT; f <= 0 switches the
 * runaway test off (non-finite values are still caught). f is not stored in snapshots (a
 * loaded sim has the default).
 * On failure dem_cycle (and dem_cycle_to_equilibrium) returns DOLINE_ENUMERIC with one line:
 *   dem: blow-up at step S (t = T s, dt = D s): particle ID I: runaway motion: speed V m/s,
 *   rotation W rad/s x smallest radius R m: moves X m in one step, limit F x the smallest
 *   radius; position (x, y) m, velocity (vx, vy) m/s, omega W rad/s, force (fx, fy) N,
 *   moment M N m
 * (or "force or moment not finite", "velocity not finite"), naming the first failing particle
 * in storage order. The failing step is completed, not undone (its state is the blown-up
 * one): the caller falls back to its last checkpoint. The same holds for any other error of
 * a cycle (DOLINE_ENOMEM, DOLINE_ERANGE at the break count's limit): the step's forces and
 * shear increments are applied, its motion may not be, so cycling on from that state counts
 * the increments twice; restore a snapshot instead. */
#define DEM_BLOWUP_DEFAULT 1.0
int dem_set_blowup_limit(dem_sim *sim, double f); /* f (-): displacement per step / R_min */
double dem_blowup_limit(const dem_sim *sim);      /* f in force, 0 when off */
int dem_cycle(dem_sim *sim, int64_t nsteps);
/* dem_cycle without the solve ratio of its last step: dem_solve_ratio keeps the value of the
 * last dem_cycle call. The state is bit for bit that of dem_cycle (the ratio only reads it);
 * the ratio's sums (a square root per contact, bond and wall contact, twice) are ~20 % of a
 * step. For drivers that step a few at a time and look at the ratio only now and then (the
 * hybrid coupling exchanges forces every step, tests the ratio every 10). The blow-up check
 * is the same, fixed degrees of freedom included (last step of the call). */
int dem_cycle_no_ratio(dem_sim *sim, int64_t nsteps);
/* Cycles until the solve ratio (mean |unbalanced force| / mean applied force, PFC's
 * ratio-average, over particles without fixity; 0 when no force acts at all) is
 * <= ratio_target, checked every 10 steps. Returns DOLINE_ENOCONV
 * after max_steps without reaching it; *ratio gets the last ratio (may be NULL). */
int dem_cycle_to_equilibrium(dem_sim *sim, double ratio_target, int64_t max_steps,
                             double *ratio);
/* The solve ratio computed at the last step of the last dem_cycle call. */
double dem_solve_ratio(const dem_sim *sim);
int dem_energies(const dem_sim *sim, dem_energy *e);

#ifdef __cplusplus
}
#endif
#endif
