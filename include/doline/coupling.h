/* doline/coupling.h: the DEM-BEM hybrid (libdoline-coupling), prefix cpl_.
 *
 * The interface band (DESIGN.md section 5): patch particles near the interface with the
 * elastic far field. A sparse transfer matrix P maps band-particle displacements to
 * interface-node displacements, u_I = P u_p; forces go back with its transpose,
 * f_p = P^T f_I, so the exchange does no spurious work (f_I . P u_p = (P^T f_I) . u_p).
 *
 * P is built by moving least squares (Lancaster & Salkauskas 1981, Math. Comp. 37:141):
 * for each node n, u(x) ~ a + b (x - x_n) + c (y - y_n) is fitted to the band particles
 * within the support radius with weights (1 - r/rho)^2, and u_I[n] = a. The fit
 * reproduces every linear field exactly, so rigid translations and rotations transfer
 * exactly and P^T conserves both the resultant force and the moment of the nodal forces.
 * All lengths in m, forces in N (per metre of thickness in 2-D). */
#ifndef DOLINE_COUPLING_H
#define DOLINE_COUPLING_H

#include <stddef.h>

#include "doline/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cpl_transfer cpl_transfer;

typedef struct cpl_transfer_params {
  double band_width;     /* m: a particle belongs to the band if its centre lies within this
                            distance of the interface polyline (a few particle diameters) */
  double support_radius; /* m: MLS support radius around each node; 0 = automatic
                            (1.5 x max(largest adjacent segment, band width)) */
  const unsigned char *forced; /* n_part flags or NULL: a flagged particle belongs to the band
                                  whatever its distance (the hybrid's wall-touching particles) */
} cpl_transfer_params;

/* Builds P for the open polyline of n_nodes interface nodes node_xy[2n] (x, y) and the n_part
 * candidate particles part_xy[2p]. An automatic support grows (x 1.25 per try, five tries:
 * up to 3.05 x) at a node with too few band particles or nearly collinear ones; a given
 * support_radius does not. Fails with DOLINE_EINVAL if a node still has too few band particles around it
 * or they are too close to collinear for the linear fit (widen the band or enlarge the
 * support), naming the node and its position. */
int cpl_transfer_create(const double *node_xy, size_t n_nodes, const double *part_xy,
                        size_t n_part, const cpl_transfer_params *params, cpl_transfer **out);
void cpl_transfer_destroy(cpl_transfer *t);

size_t cpl_transfer_node_count(const cpl_transfer *t);
/* Number of band particles and their indices into the part_xy array given at creation. */
size_t cpl_transfer_band_count(const cpl_transfer *t);
const size_t *cpl_transfer_band_indices(const cpl_transfer *t);
/* Of them, the particles there only by their forced flag (their centres beyond band_width). */
size_t cpl_transfer_forced_count(const cpl_transfer *t);
/* Number of stored non-zeros of P (per displacement component). */
size_t cpl_transfer_nnz(const cpl_transfer *t);
/* Number of nodes whose automatic support had to grow, and the largest factor (1: none). */
size_t cpl_transfer_support_growth(const cpl_transfer *t, double *max_factor);

/* u_node[2n] = P u_part: u_part[2p] are displacements of ALL n_part particles (those outside
 * the band are not read). */
void cpl_transfer_gather(const cpl_transfer *t, const double *u_part, double *u_node);

/* f_part[2p] += P^T f_node for the band particles (others untouched). */
void cpl_transfer_scatter_add(const cpl_transfer *t, const double *f_node, double *f_part);


/* ---- The stitched ground-surface profile (DESIGN.md section 5, item 5) ----
 * Inside the patch [patch_x0, patch_x1] the profile comes from the DEM surface particles
 * (irregular samples dem_x[i] with displacements dem_u[2i]), smoothed by a local linear fit
 * over a window of half-width `window` (m); outside it from the BEM surface nodes (bem_x
 * ascending, bem_u[2i]) by linear interpolation. Output on x_out[n_out] into u_out[2n].
 * A NAN sample component is left out of that component's fit; a component without a finite
 * sample in the window comes out NAN (a sinkhole whose surface particles have all gone);
 * no DEM sample at all within the window of a point inside the patch is DOLINE_EINVAL.
 * edge_jump[2] (optional, may be NULL) receives, for the larger of the two patch edges, the
 * |DEM - BEM| difference of ux and uy at the edge (m), both evaluated at the edge itself. */
typedef struct cpl_profile_input {
  const double *dem_x, *dem_u;
  size_t n_dem;
  const double *bem_x, *bem_u;
  size_t n_bem;
  double patch_x0, patch_x1; /* m */
  double window;             /* m, > 0: half-width of the DEM smoothing window */
} cpl_profile_input;

int cpl_profile_stitch(const cpl_profile_input *in, const double *x_out, size_t n_out,
                       double *u_out, double edge_jump[2]);


/* ---- Sinkhole morphology from a surface profile (README "Definitions"; paper Table 6) ----
 * x[n] ascending (m), uy[n] vertical surface displacement (m, up positive). De is the largest
 * subsidence max(-uy); Di the width of the contiguous depression around the deepest point
 * where the subsidence exceeds threshold_frac * De (default 0.05), the two crossings found by
 * linear interpolation. A depression reaching the end of the profile gives DOLINE_ERANGE
 * (the profile is too short to measure Di); a profile with no subsidence gives De = Di = 0.
 * A non-finite x or uy is DOLINE_EINVAL (leave deleted or unmeasured samples out first). */
typedef struct cpl_depression {
  double De, Di;            /* m */
  double x_deepest;         /* m */
  double x_left, x_right;   /* m: the threshold crossings, Di = x_right - x_left */
} cpl_depression;

int cpl_depression_measure(const double *x, const double *uy, size_t n, double threshold_frac,
                           cpl_depression *out);


/* ---- The hybrid driver: far field, switch, coupled cycling (DESIGN.md section 5) ----------
 *
 * Far field. The box [-width/2, width/2] x [-height, 0] minus the DEM patch
 * [patch_x0, patch_x1] x [patch_y0, 0], described by a bem_ground (has_patch = 1, no cavity,
 * mesh_patch = 0; layers become multi-region BEM): free ground surface outside the patch,
 * roller sides, fixed bottom, the patch's left side, bottom and right side as INTERFACE parts
 * (elements of size gd->h there, graded coarser away from the patch), geostatic gravity.
 * The interface operator K (bem_operator_create_set over the far-field regions) is built once.
 *
 * Coupling (cpl_hybrid_create performs the switch). The DEM patch has been settled under
 * gravity inside walls standing on the interface (left, bottom, right). At the switch:
 *   - the band: particles whose centres lie within band_width of the interface, and every
 *     particle touching an interface wall (a rough deposited top can stand one against a side
 *     wall above the far field's ground, farther than band_width from the top node: its wall
 *     force must be carried too); P by MLS (cpl_transfer) from band-particle displacements to
 *     the interface nodes;
 *   - F_w,p: each particle's wall-contact force and moment at the switch (dem_contacts_get,
 *     id_b = -1 - wall), u0: the band positions at the switch;
 *   - the walls are taken out of play: the engine has no wall removal, so each interface wall
 *     is made frictionless and slid along its own line, in one step, by its length plus the
 *     patch size (its normal force acts in that step as before; the tangential wall force and
 *     moment of that step are applied as external forces instead; the materials' dashpots are
 *     off for that one step, so a particle touching a wall's end gets no impulse from the
 *     slide), then stopped far from every particle;
 *   - from then on every band particle receives the external force
 *         F_p = F_w,p - [P^T K P (u - u0)]_p
 *     (the far field exerts f = f0 - K u_I on the patch, bem.h; F_w replaces f0 so that the
 *     settled state is in equilibrium at the switch, and -K du_I is the far field's resistance
 *     to interface motion: the force opposes the displacement, test_hybrid_sign).
 *   - time step: the far field adds to band particle p the stiffness
 *         k_ff,p = max over its two components a of sum_q |(P^T K P)_(pa,q)|
 *     (a Gershgorin row sum, >= the diagonal (P^T K P)_(pa,pa), which is also reported), and
 *     with the engine's dt_dem = s min sqrt(m/k_dem) (PFC's rule) the coupled step is
 *         1/dt^2 = 1/dt_dem^2 + max_p k_ff,p / (s^2 m_p),
 *     i.e. dt = s min_p sqrt(m_p / (k_dem,p + k_ff,p)) bounded from below by the sum of the two
 *     maxima (each term is the engine's own Gershgorin-type stiffness sum). dt_dem is the
 *     engine's automatic step once the walls are gone; the coupled step is then set fixed with
 *     dem_set_timestep, so call cpl_hybrid_update_timestep after contacts change a lot (e.g.
 *     after deleting particles). Measured on the lattice tests: the coupled explicit scheme
 *     (no damping) stays stable up to 3.5 x this step and blows up at 4 x.
 *   - update_interval: the coupled force is recomputed every update_interval steps (1: every
 *     step) and held in between. Holding it for N steps integrates the far-field spring with
 *     the step N dt, so N is limited to 2 s / (dt sqrt(max_p k_ff,p / m_p)) (cpl_hybrid_create
 *     refuses more; cpl_hybrid_info.max_interval). Measured on the R = 0.5 m lattice cavity:
 *     N = 5 (the rule allows 4) changes the profile by 1e-3 of its peak, the equilibrium
 *     tolerance; N = 20 blows up.
 * Validity guard: a bond break with its centre inside the band, or a band strain (the largest
 * |d(du_I)/ds| between neighbouring interface nodes) above band_strain_limit, is logged as a
 * warning (doline_log_warn), counted in cpl_hybrid_info, and, with stop_on_band_damage = 1,
 * makes the cycling functions return DOLINE_ERANGE.
 * Units: m, N (per metre of thickness), s. Displacements are measured from the switch. */
#include "doline/bem.h"
#include "doline/dem.h"
#include "doline/dem_static.h"

typedef struct cpl_farfield cpl_farfield;
typedef struct cpl_hybrid cpl_hybrid;

/* Builds the far-field model and its operator. gd is copied. */
int cpl_farfield_create(const bem_ground *gd, cpl_farfield **out);
void cpl_farfield_destroy(cpl_farfield *ff);
size_t cpl_farfield_size(const cpl_farfield *ff);       /* interface dofs n = 2 m */
size_t cpl_farfield_node_count(const cpl_farfield *ff); /* interface nodes m */
double cpl_farfield_build_time(const cpl_farfield *ff); /* s, wall clock: model + operator */
const bem_operator *cpl_farfield_operator(const cpl_farfield *ff);
const bem_ground *cpl_farfield_ground(const cpl_farfield *ff);
/* Interface node positions (m) along the interface polyline, from the top of the left side
 * down, along the bottom, up the right side: xy[2k]; order[k] is the operator node index of
 * polyline node k. Both arrays live as long as ff. */
const double *cpl_farfield_polyline(const cpl_farfield *ff);
const int *cpl_farfield_polyline_order(const cpl_farfield *ff);
/* Surface displacement (m) of the far field at the n ground-surface abscissae x (m, outside
 * the patch) for the interface displacement u_I (n dofs, operator order, m): the far field
 * solved with u_I prescribed on the interface (the perturbation from the switch state). */
int cpl_farfield_surface(cpl_farfield *ff, const double *u_I, const double *x, size_t n, double *u);

typedef struct cpl_hybrid_params {
  double band_width;        /* m: band = particles whose centres are within this of the interface */
  double support_radius;    /* m: MLS support (0: automatic, see cpl_transfer_params) */
  int walls[3];             /* DEM wall indices standing on the interface: left, bottom, right */
  int update_interval;      /* steps between coupled-force updates (>= 1; 1 = every step) */
  double dt_safety;         /* s in the time-step rule (0.8) */
  double band_strain_limit; /* -: guard limit on the interface strain (1e-3) */
  int stop_on_band_damage;  /* 1: the guard makes cycling return DOLINE_ERANGE */
  double surface_bin;       /* m: DEM surface particles = highest particle per bin of this width (0: 2 x largest radius), among the bonded ones where the bin has any (a loose grain can roll), except one lying in a hollow (more than its radius below an overlapping neighbour bin's) */
} cpl_hybrid_params;

void cpl_hybrid_params_default(cpl_hybrid_params *p);

typedef struct cpl_hybrid_info {
  size_t n_band, n_nodes, n_dofs;  /* band particles, interface nodes, dofs 2 m */
  size_t n_surface;                /* DEM surface particles of the profile */
  size_t n_band_forced;            /* of the band, particles whose centres lie beyond band_width but that
                                    * touched an interface wall at the switch (a rough deposited top) */
  size_t n_support_grown;          /* interface nodes whose MLS support had to grow (cpl_transfer_create) */
  double support_growth_max;       /* -: the largest growth factor (1: none) */
  double dt_dem, dt;               /* s: engine step with walls, coupled step in force */
  double kff_max_over_m;           /* 1/s^2: max_p k_ff,p / m_p (row-sum rule) */
  double kdiag_max_over_m;         /* 1/s^2: the same with the diagonal of P^T K P only */
  double wall_force_mismatch;      /* N: |sum of the recorded per-particle wall forces + totals of dem_wall_force| */
  double wall_force[3][2];         /* N: total force each interface wall (left, bottom, right) exerts on the patch at the switch */
  double f0_resultant[3][2];       /* N: resultant of the far field's geostatic load f0 on each side (left, bottom, right) */
  int64_t steps;                   /* coupled steps done */
  int band_breaks;                 /* bond breaks inside the band since the switch */
  int patch_breaks;                /* bond breaks in the whole patch since the switch (an
                                    * annealing mud breaks its bonds wherever it flows: the
                                    * band's share of them tells more than its count) */
  int strain_events;               /* updates at which the band strain exceeded the limit */
  double band_strain_max;          /* -: largest band strain seen */
  int n_escaped;                   /* particles deleted since the switch for having left the patch
                                    * (below its bottom or beyond its sides: the far field cannot
                                    * hold them); > 0 means the patch is too small for the case */
  int n_band_lost;                 /* of them, interface-band particles (then gone from the coupling) */
  double t_force;                  /* s, wall clock spent computing coupled forces */
  double t_dem;                    /* s, wall clock spent in dem_cycle */
  int max_interval;                /* largest stable update_interval, steps */
  int64_t n_static_block;          /* nonzero entries of the static solve's far-field block
                                    * (0: not built) */
  double t_static_block;           /* s, wall clock spent building it */
} cpl_hybrid_info;

/* The switch (see above). sim must outlive h; ff must outlive h. An error before the walls
 * go (the band, the interval's limit, ...) leaves sim as it was; an error of the switch step
 * itself (a blow-up) leaves sim after that step, its interface walls slid away and
 * frictionless, at rest. */
int cpl_hybrid_create(dem_sim *sim, cpl_farfield *ff, const cpl_hybrid_params *p, cpl_hybrid **out);
void cpl_hybrid_destroy(cpl_hybrid *h);
/* nsteps coupled DEM steps; dem_solve_ratio(sim) is then the ratio of the last one. Every
 * 1000 coupled steps (counted from the switch) a particle whose centre lies more than half its
 * radius below the patch's bottom or beyond its sides is deleted, counted
 * (cpl_hybrid_info.n_escaped) and warned about: nothing holds it there, it would fall for
 * ever. A band particle so deleted is gone from the coupling (n_band_lost): it moves no
 * interface node and the static solve's block is built again without it. */
int cpl_hybrid_cycle(cpl_hybrid *h, int64_t nsteps);
/* Coupled steps until the engine's solve ratio (which includes the coupled forces, being
 * external forces) is <= target, checked every 10 steps; DOLINE_ENOCONV after max_steps. */
int cpl_hybrid_cycle_to_equilibrium(cpl_hybrid *h, double target, int64_t max_steps, double *ratio);
/* Changes the guard: limit on the band strain (-, > 0) and whether it stops the cycling. */
int cpl_hybrid_set_guard(cpl_hybrid *h, double band_strain_limit, int stop_on_band_damage);
/* Recomputes dt_dem (automatic engine step) and the coupled step. */
int cpl_hybrid_update_timestep(cpl_hybrid *h);
int cpl_hybrid_get_info(const cpl_hybrid *h, cpl_hybrid_info *info);
/* Current interface displacement du_I = P (u - u0), n dofs in operator order, m. */
int cpl_hybrid_interface_displacement(const cpl_hybrid *h, double *u_I);
/* The stitched surface profile at x_out[n] (m): DEM surface particles inside the patch
 * (displacement since the switch, smoothed over +-window m), the far field with the current
 * u_I outside; u_out[2i] = (ux, uy) in m; edge_jump as in cpl_profile_stitch (may be NULL). */
int cpl_hybrid_profile(cpl_hybrid *h, const double *x_out, size_t n_out, double window,
                       double *u_out, double edge_jump[2]);
/* Makes the current state the reference of cpl_hybrid_profile (e.g. just before the void):
 * the DEM surface particles' positions now and, the far field being linear, the current u_I
 * subtracted before the far-field surface is solved. The coupled forces still act from the
 * switch state (u0, F_w): only the profile's reference moves. Surface particles deleted since
 * the switch are dropped. */
int cpl_hybrid_profile_reset(cpl_hybrid *h);

/* ---- the static solve of a hybrid (issue 10) ---- */

/* The far field's stiffness on the band, E = P^T K P (N/m), as the dense extra block of
 * dem_static_opts: *m dofs (*dofs: DEM_STATIC_DOF ux, uy of the band particles still in the
 * patch) and the symmetric m x m matrix *E, column-major, entries below 1e-12 of the largest
 * diagonal one set to zero. Built on the first call (2 n_band far-field products) and kept by
 * h; the arrays are valid until a band particle leaves the patch (cpl_hybrid_cycle deletes it
 * and drops the block, which the next call builds again without it) or h is destroyed. */
int cpl_hybrid_static_block(cpl_hybrid *h, size_t *m, const int64_t **dofs, const double **E);
/* Static steps of the patch with the far field (dem_static_solve with E as its extra block,
 * one linearised step per call, the coupled forces applied again at the new positions before
 * each): at most max_steps, stopping once the solve ratio of a state is <= ratio or a step
 * gains less than a factor 2 (contacts opening or sliding: left to the dynamics). opts may be
 * NULL (defaults; its extra block and iterations are replaced). rep (may be NULL): times summed,
 * iterations = static steps, ratio_before = the first state's ratio, ratio_after = the ratio of
 * the last state measured with current coupled forces (the state before the last step). The
 * velocities of the patch are zero afterwards, the coupled forces current. */
int cpl_hybrid_static_solve(cpl_hybrid *h, const dem_static_opts *opts, int max_steps, double ratio,
                            dem_static_report *rep);

/* The driver's whole state as a blob (malloc'ed, *size bytes; free() it), for a checkpoint
 * taken together with a snapshot of sim: the switch-time particle positions P is built from,
 * the band (and which of its particles left the patch), the frozen wall forces F_w, the profile
 * reference, the time steps, the guard's counts and the parameters. Portable between runs of
 * the same build (native byte order). */
int cpl_hybrid_pack(const cpl_hybrid *h, void **blob, size_t *size);
/* The driver of a blob of cpl_hybrid_pack, on sim restored from the snapshot taken with it
 * (the walls already gone: no switch is done) and ff built from the same ground as the
 * packed driver's: coupled cycling from here reproduces the packed run bit for bit. A blob
 * that is not one, or that does not fit ff or sim (sizes, the band P finds, particles
 * missing other than the band particles it lists as gone): DOLINE_ECORRUPT with what does not
 * fit; nothing is changed. */
int cpl_hybrid_restore(dem_sim *sim, cpl_farfield *ff, const void *blob, size_t size, cpl_hybrid **out);

#ifdef __cplusplus
}
#endif
#endif
