/* doline/bem.h: 2-D plane-strain elastostatic boundary elements with gravity (libdoline-bem).
 *
 * Direct BEM with the Kelvin fundamental solution, continuous quadratic elements (semi-
 * discontinuous at the ends of every open boundary part, so corners and jumps of the boundary
 * condition never share a collocation point), collocation, Gauss-Legendre quadrature with
 * adaptive subdivision, graded quadrature for the weakly singular kernel and the rigid-body
 * identity for the strongly singular diagonal. Dense LAPACK solve.
 *
 * Vocabulary.
 *   part    an oriented chain of quadratic elements carrying one boundary condition. Its
 *           normal points to the RIGHT of the direction of travel, so a region lying to the
 *           LEFT of the part sees it as its outward normal (box counter-clockwise, cavity
 *           clockwise).
 *   region  an elastic subdomain (one layer, one block) bounded by parts attached to it with
 *           side +1 (region on the part's left) or -1 (region on its right).
 *           An INTERFACE part attached to two regions joins them (u continuous, t in
 *           equilibrium: multi-region BEM). An INTERFACE part of one region only is a given
 *           displacement in bem_solve (zero by default) and the coupling surface of
 *           bem_operator_create.
 *   gravity by superposition (DESIGN.md section 4): the geostatic state sigma0 is in
 *           equilibrium by itself; the BEM solves the excavation-induced perturbation.
 *           "Excavated" parts receive the traction t = -sigma0 . n.
 *
 * Units: SI (m, Pa, N/m for forces per metre of thickness). Reported stresses are
 * COMPRESSION NEGATIVE (the paper's convention, which is the same as tension positive).
 * Every fallible function returns a doline status and records a message (doline/error.h). */
#ifndef DOLINE_BEM_H
#define DOLINE_BEM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct bem_model bem_model;       /* geometry, materials, conditions */
typedef struct bem_solution bem_solution; /* boundary solution of a model */
typedef struct bem_operator bem_operator; /* Steklov-Poincare interface operator */

/* Isotropic linear elastic material of one region (plane-strain moduli). */
typedef struct bem_material {
  double E;   /* Young's modulus, Pa (plane-strain pair: see DESIGN.md section 8) */
  double nu;  /* Poisson's ratio, - (0 <= nu < 0.5) */
  double rho; /* density, kg/m^3 (informative; gravity comes from bem_geostatic) */
  double K0;  /* earth pressure coefficient sigma_xx / sigma_yy, - (informative) */
} bem_material;

typedef enum bem_bc {
  BEM_BC_TRACTION = 0,  /* traction given (values, plus -sigma0.n if excavated) */
  BEM_BC_DISPLACEMENT,  /* displacement given */
  BEM_BC_ROLLER,        /* u_n = 0, t_s = 0 */
  BEM_BC_INTERFACE      /* two regions: continuity; one region: given u / coupling surface */
} bem_bc;

typedef enum bem_loading {
  BEM_LOAD_GRAVITY = 0, /* geostatic stress varying with depth */
  BEM_LOAD_UNIFORM      /* stress constant at its value at (x_ref, y_ref) (Kirsch) */
} bem_loading;

#define BEM_MAX_LAYERS 16

/* Geostatic (initial) stress: sigma_yy = -g * integral of rho over the overburden,
 * sigma_xx = K0 sigma_yy, sigma_xy = 0, layer by layer (compression negative). */
typedef struct bem_geostatic {
  bem_loading loading;
  double g;                        /* gravitational acceleration, m/s^2 */
  double y_surface;                /* ground surface elevation, m */
  size_t nlayers;                  /* 1 .. BEM_MAX_LAYERS */
  double y_bottom[BEM_MAX_LAYERS]; /* bottom elevation of layer k, m, descending (last may be -HUGE_VAL) */
  double rho[BEM_MAX_LAYERS];      /* density of layer k, kg/m^3 */
  double K0[BEM_MAX_LAYERS];       /* sigma_xx / sigma_yy of layer k, - */
  double x_ref, y_ref;             /* m: point whose stress is used everywhere (UNIFORM only) */
} bem_geostatic;

/* Geostatic stress at (x, y), m: s = {sxx, syy, sxy}, Pa, compression negative. Above the
 * surface it is zero. A point exactly on a layer boundary takes the upper layer's K0. */
int bem_geostatic_stress(const bem_geostatic *gs, double x, double y, double s[3]);

/* ---- model building ------------------------------------------------------------------- */

int bem_model_create(bem_model **out);
void bem_model_destroy(bem_model *m);

/* Adds a region. unbounded = 1: the region is the infinite plane outside its (clockwise)
 * boundary (full-plane mode); the rigid-body identity then has the free-term correction
 * c + int T = I. */
int bem_model_add_region(bem_model *m, const bem_material *mat, int unbounded, int *id);

/* Adds a part from its element points: an open part of ne elements has npts = 2 ne + 1
 * points (end, middle, end, middle, ..., end), a closed one npts = 2 ne (the last element
 * ends at point 0). normals (2 per point, unit, pointing right of the travel direction) may
 * be NULL: they are then taken from the element geometry (averaged at shared points). */
int bem_model_add_part(bem_model *m, bem_bc bc, int closed, size_t npts, const double *xy,
                       const double *normals, int *id);

/* Attaches a part to a region: side +1 region on the part's left, -1 on its right. */
int bem_model_attach(bem_model *m, int region, int part, int side);

/* Where the elements of a straight segment are finest. */
typedef enum bem_fine { BEM_FINE_NONE = 0, BEM_FINE_START, BEM_FINE_END, BEM_FINE_MIDDLE, BEM_FINE_ENDS } bem_fine;

/* Straight part from (x0,y0) to (x1,y1), m, with ne elements whose lengths grow
 * geometrically from the fine place by the overall factor grade (largest/smallest, >= 1). */
int bem_model_add_segment(bem_model *m, bem_bc bc, double x0, double y0, double x1, double y1,
                          size_t ne, bem_fine fine, double grade, int *id);

/* A graded segment of length L (m) from elements of h0 growing by 1.15 per element up to hmax
 * (m): its element count *ne (>= 1) and overall grade *grade for bem_model_add_segment (the
 * benchmark's meshes; callers that mesh alike share it). */
void bem_segment_grading(double L, double h0, double hmax, size_t *ne, double *grade);

/* Circle / ellipse (semi-axes a along x, b along y), m, closed, ne elements of equal angle;
 * orient +1 counter-clockwise (outer boundary of a region inside it), -1 clockwise (a hole).
 * Points and normals are exact on the curve. */
int bem_model_add_circle(bem_model *m, bem_bc bc, double xc, double yc, double r, size_t ne,
                         int orient, int *id);
int bem_model_add_ellipse(bem_model *m, bem_bc bc, double xc, double yc, double a, double b,
                          size_t ne, int orient, int *id);

/* Half-ellipse with its flat side on y = yflat, half-width a, height b, m; up = +1: the dome
 * is above the flat side (flat side down), -1 below. Two parts (arc, flat side), ids[2]. */
int bem_model_add_half_ellipse(bem_model *m, bem_bc bc, double xc, double yflat, double a,
                               double b, int up, size_t ne_arc, size_t ne_flat, int orient,
                               int ids[2]);

/* Polyline through npts vertices (xy, 2 per vertex), m, closed or not: one part per
 * straight side (so corners are semi-discontinuous), elements no longer than h, m.
 * ids receives the part ids (npts - 1 or npts of them). */
int bem_model_add_polyline(bem_model *m, bem_bc bc, size_t npts, const double *xy, int closed,
                           double h, int *ids);

/* Rectangle [x0,x1] x [y0,y1], m, counter-clockwise, attached to region with side +1.
 * Parts in the order bottom, right, top, left with conditions bc[4] and ne[4] elements. */
int bem_model_add_box(bem_model *m, int region, double x0, double y0, double x1, double y1,
                      const bem_bc bc[4], const size_t ne[4], int ids[4]);

/* Given values, 2 per node in the global frame (x, y): the traction (Pa) of a TRACTION part
 * or the displacement (m) of a DISPLACEMENT / single-region INTERFACE part. Default 0. */
int bem_model_set_values(bem_model *m, int part, const double *v);
int bem_model_set_uniform(bem_model *m, int part, double vx, double vy);

/* Marks a TRACTION part as an excavation boundary: its traction gets -sigma0 . n from the
 * model's geostatic state (n outward from its region). */
int bem_model_set_excavated(bem_model *m, int part, int on);

/* Geostatic state used by excavated parts and by stress evaluation (copied). */
int bem_model_set_geostatic(bem_model *m, const bem_geostatic *gs);

/* Queries. */
size_t bem_model_nparts(const bem_model *m);
size_t bem_model_nregions(const bem_model *m);
size_t bem_model_part_nodes(const bem_model *m, int part);
size_t bem_model_part_elements(const bem_model *m, int part);
/* Position (m) and outward normal (right of travel) of node i of a part. */
int bem_model_node(const bem_model *m, int part, size_t i, double xy[2], double n[2]);

/* ---- solve and evaluate ---------------------------------------------------------------- */

typedef struct bem_info {
  size_t nunknowns;   /* size of the dense system */
  double t_assemble;  /* s, wall clock */
  double t_solve;     /* s, wall clock (LU factorisation and solve) */
} bem_info;

int bem_solve(const bem_model *m, bem_solution **out);
void bem_solution_destroy(bem_solution *s);
void bem_solution_info(const bem_solution *s, bem_info *info);

/* Nodal displacement u (m) and traction t (Pa), 2 per node, global frame. t is the traction
 * on the region attached with side +1 (the part's normal), or on the only region of the part.
 * Either pointer may be NULL. */
int bem_solution_part(const bem_solution *s, int part, double *u, double *t);

/* Resultant of the traction over a part, F = int t ds (N/m), t as in bem_solution_part. */
int bem_solution_resultant(const bem_solution *s, int part, double F[2]);

/* Excavation-induced displacement (m) at n points (xy, 2 per point) of region (-1: found
 * from the points). Points on the boundary (within 1e-9 of an element length) are
 * interpolated from the boundary solution; interior points use Somigliana's identity. */
int bem_solution_displacement(const bem_solution *s, int region, size_t n, const double *xy,
                              double *u);

/* Stress at n points: s = {sxx, syy, sxy} per point, Pa, compression negative. total = 1 adds
 * the geostatic stress, 0 gives the excavation-induced part. Boundary points use traction and
 * the tangential derivative of the displacement. */
int bem_solution_stress(const bem_solution *s, int region, size_t n, const double *xy,
                        int total, double *sig);

/* ---- interface (Steklov-Poincare) operator -------------------------------------------- */

/* For region (the far field), whose INTERFACE parts form the coupling surface Gamma_I with
 * nodes x_1..x_m (parts in id order, nodes in part order; dof 2i = x, 2i+1 = y), builds
 *   K   (n = 2m, row-major): u_I -> nodal forces K u_I (N/m) the interface must apply to the
 *       far field; K = M S with S the discrete Dirichlet-to-Neumann map of the BEM and
 *       M_ij = int N_i N_j ds the consistent traction-to-force matrix; symmetrised;
 *   f0  (n): the nodal forces (N/m) the prestressed far field exerts on whatever is inside
 *       the interface at u_I = 0 (geostatic sigma0 plus any perturbation from loads of the
 *       far field itself), so the far field exerts f = f0 - K u_I.
 * With the geostatic state unset f0 contains only the perturbation part.
 * Node layout: along each part the nodes are the quadratic elements' end and middle points;
 * the end node of every part sits a sixth of an element inside the part (semi-discontinuous),
 * so at a corner of the interface there are two nodes near it and none on it. Between the
 * nodes u is interpolated by the elements' quadratic shape functions (which M integrates).
 * Cost: one LU of the far-field system with n + 1 right-hand sides (bench/RESULTS.md). */
int bem_operator_create(const bem_model *m, int region, bem_operator **out);
/* The same for a far field of several regions (e.g. layers): its coupling surface is made of
 * the INTERFACE parts with exactly one of their regions in the set. */
int bem_operator_create_set(const bem_model *m, size_t nreg, const int *regions, bem_operator **out);
void bem_operator_destroy(bem_operator *op);
size_t bem_operator_size(const bem_operator *op);          /* n = 2 m */
const double *bem_operator_K(const bem_operator *op);      /* n x n, symmetrised, N/m^2 */
const double *bem_operator_K_raw(const bem_operator *op);  /* n x n, as computed */
const double *bem_operator_M(const bem_operator *op);      /* n x n, m */
const double *bem_operator_load(const bem_operator *op);   /* f0, n, N/m */
const double *bem_operator_load_perturbation(const bem_operator *op); /* -M t0, n, N/m */
const double *bem_operator_nodes(const bem_operator *op);  /* 2 per node, m */
double bem_operator_asymmetry(const bem_operator *op);     /* ||K - K^T||_F / ||K||_F */
double bem_operator_time(const bem_operator *op);          /* s, wall clock to build */
/* Far-field displacement at npts points (xy, 2 per point, m; on a far-field boundary such as
 * the ground surface outside the patch, or inside the far field) as an affine function of
 * the interface displacements: u(x_p) = r0_p + R_p u_I, R (2 npts x n, row-major: rows 2p
 * and 2p + 1 are the x and y components of point p), r0 (2 npts), m. Exact for the BEM
 * (the same solves as K), so the far-field surface can be updated at the cost of a
 * matrix-vector product. */
int bem_operator_probe(const bem_operator *op, size_t npts, const double *xy, double *R, double *r0);
/* f = f0 - K u (symmetrised K), u and f of size n. */
int bem_operator_forces(const bem_operator *op, const double *u, double *f);

/* Solves region `region` of m (e.g. the inner block) with the far field condensed into op
 * (built from another region of the same model sharing the INTERFACE parts):
 * M t_far = K u_I - f0_pert, t_inner = -t_far. symmetric = 0 uses the raw K (then the
 * result equals the multi-region solve to round-off), 1 the symmetrised one. Only the
 * nodes of `region` (and the interface) carry values in the result. */
int bem_solve_condensed(const bem_model *m, int region, const bem_operator *op, int symmetric,
                        bem_solution **out);
int bem_solve_condensed_set(const bem_model *m, size_t nreg, const int *regions, const bem_operator *op,
                            int symmetric, bem_solution **out);

/* ---- layered ground box with an optional patch and cavity ---------------------------- */

/* A box [-width/2, width/2] x [-height, 0] of horizontal layers (free top, roller sides, fixed
 * bottom), optionally with a rectangular patch [patch_x0, patch_x1] x [patch_y0, 0] reaching
 * the surface (the DEM patch of the hybrid), whose sides and bottom become INTERFACE parts
 * (split at the layer boundaries), and optionally an excavated circular cavity. One region
 * per connected piece of each layer; the patch itself is meshed too (one region per layer)
 * when mesh_patch = 1, for BEM-BEM checks of the coupling. Element sizes: h near the patch
 * and cavity (the surface above them, the patch boundary), growing by 20 % of the distance
 * up to width / 20 far away. */
#define BEM_GROUND_MAX_REGIONS 64
#define BEM_GROUND_MAX_PARTS 256

typedef struct bem_ground {
  double width, height;            /* m */
  size_t nlayers;                  /* 1 .. BEM_MAX_LAYERS, from the top */
  double y_bottom[BEM_MAX_LAYERS]; /* m, bottom of layer k, descending; the last one is the box bottom (ignored) */
  bem_material mat[BEM_MAX_LAYERS];/* E (Pa), nu, rho (kg/m^3), K0 of layer k */
  double g;                        /* m/s^2 */
  bem_loading loading;             /* GRAVITY, or UNIFORM at (x_ref, y_ref) (m) */
  double x_ref, y_ref;
  double h;                        /* m, fine element size (0: 2 m) */
  double h_far;                    /* m, largest element size, far from the patch and cavity
                                    * (0: width / 20) */
  int has_patch;                   /* 1: cut out the patch */
  double patch_x0, patch_x1, patch_y0; /* m, patch_x0 < patch_x1, -height < patch_y0 < 0 */
  int mesh_patch;                  /* 1: mesh the patch as regions too */
  int has_cavity;                  /* 1: excavated circular cavity */
  double cavity_x, cavity_y, cavity_r; /* m; the cavity must lie inside one layer */
  size_t cavity_elements;          /* quadratic elements on the cavity (0: 64) */
} bem_ground;

typedef struct bem_ground_info {
  size_t nfar;                         /* far-field regions (the set for bem_operator_create_set) */
  int far[BEM_GROUND_MAX_REGIONS];
  size_t npatch;                       /* patch regions (mesh_patch) */
  int patch[BEM_GROUND_MAX_REGIONS];
  size_t ninterface;                   /* INTERFACE parts on the patch boundary */
  int interface[BEM_GROUND_MAX_PARTS];
  size_t nsurface;                     /* ground-surface parts, left to right */
  int surface[8];
  int cavity_part, cavity_region;      /* -1 without a cavity */
} bem_ground_info;

/* Defaults: the paper's box (400 m x 400 m, one layer of the Table 1 material, gravity),
 * no patch, no cavity, h = 2 m. */
void bem_ground_defaults(bem_ground *gd);
/* Builds the model; info may be NULL. */
int bem_ground_model(const bem_ground *gd, bem_model **out, bem_ground_info *info);

/* ---- the paper's benchmark (Fig. 5, Table 1) ------------------------------------------ */

typedef enum bem_mode {
  BEM_MODE_BOX = 0,   /* width x height box: free top, roller sides, fixed bottom */
  BEM_MODE_HALFPLANE, /* free surface, domain truncated far away (halfplane_size) */
  BEM_MODE_FULLPLANE  /* only the cavity meshed, infinite medium */
} bem_mode;

typedef enum bem_reference {
  BEM_REF_DEFAULT = 0, /* absolute for the box (fixed bottom) and the uniformly loaded full
                        * plane (u -> 0 far away); otherwise the fixed point */
  BEM_REF_ABSOLUTE,
  BEM_REF_FIXED_POINT  /* u minus u at (0, -dh * depth), paper B3 */
} bem_reference;

typedef struct bem_benchmark_params {
  double radius;   /* cavity radius r, m (5) */
  double depth;    /* cavity centre depth h below the surface, m (35) */
  double width;    /* box width, m (400) */
  double height;   /* box height, m (400) */
  double E;        /* Young's modulus, Pa (5e9) */
  double nu;       /* Poisson's ratio (0.39) */
  double K0;       /* horizontal / vertical stress (0.26) */
  double rho;      /* density, kg/m^3 (2100) */
  double g;        /* m/s^2 (9.81) */
  double dh;       /* fixed-point depth / h (4) */
  int elements;    /* quadratic elements on the cavity (64) */
  double halfplane_size; /* m: half-plane truncation S: box of width 2 S and depth S (16000);
                          * the error falls like 1/S (about 0.3 % of the peak at 16 km) */
  bem_reference reference;
  double h_near;   /* m, element size on the surface above the cavity (0: min(r/3, depth/10)) */
  double h_far;    /* m, largest element size at the far ends of the surface, sides and bottom
                    * (0: half width / 10 on the surface, height / 8 on the sides and bottom) */
} bem_benchmark_params;

void bem_benchmark_defaults(bem_benchmark_params *p);

/* Builds the benchmark model (surface y = 0, cavity centre (0, -depth)); surface_part
 * receives the id of the ground-surface part (-1 in full-plane mode). */
int bem_benchmark_model(const bem_benchmark_params *p, bem_mode mode, bem_loading loading,
                        bem_model **out, int *surface_part);

/* Excavation-induced surface displacements ux, uy (m) at the n abscissae x (m) of the
 * ground surface y = 0 (in full-plane mode the line y = 0 of the infinite medium), with the
 * reference of p->reference. info may be NULL. */
int bem_benchmark_surface(const bem_benchmark_params *p, bem_mode mode, bem_loading loading,
                          const double *x, size_t n, double *ux, double *uy, bem_info *info);

/* Displacement differences between neighbouring samples (the paper's dU, Fig. 5):
 * dux[i] = ux(x[i] + dx/2) - ux(x[i] - dx/2), likewise duy, m, dx > 0 (m). They do not depend
 * on the displacement reference. One solve. */
int bem_benchmark_surface_diff(const bem_benchmark_params *p, bem_mode mode, bem_loading loading,
                               const double *x, size_t n, double dx, double *dux, double *duy);

/* The sample points of a surface profile with its differences (bem-bench, doline run mode
 * bem): pts[0..n-1] = -h + i dx, the n = bem_profile_count(xmax, dx) = floor(2 xmax / dx) + 1
 * samples centred on 0 within [-xmax, xmax] (h = (n - 1) dx / 2, = xmax when 2 xmax / dx is
 * whole), then the n + 1 staggered mid-points pts[n + j] = -h - dx/2 + j dx clamped to
 * [-edge, edge] (edge: the box's half-width, HUGE_VAL for the half plane); 2 n + 1 values.
 * Returns n. */
size_t bem_profile_count(double xmax, double dx);
size_t bem_profile_points(double xmax, double dx, double edge, double *pts);
/* Values at those 2 n + 1 points to the profile u[2i] = (ux, uy)(x_i) and its differences
 * du[2i] = u(x_i + dx/2) - u(x_i - dx/2); a difference over clamped mid-points (closer than dx)
 * is scaled to dx. */
void bem_profile_split(const double *pts, const double *ux, const double *uy, size_t n, double dx, double *u,
                       double *du);

#ifdef __cplusplus
}
#endif
#endif
