/* Internal data structures of libdoline-bem (not installed). */
#ifndef DOLINE_BEM_INTERNAL_H
#define DOLINE_BEM_INTERNAL_H

#include "doline/bem.h"
#include "doline/error.h"
#include "doline/io.h"

#include <math.h>
#include <stddef.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Semi-discontinuous shift: the end node of an open part sits at xi = -+(1 - BEM_DISC) of
 * its element, i.e. a sixth of the element length inside (a common choice for discontinuous quadratic elements, cf. Becker 1992). */
#define BEM_DISC (1.0 / 3.0)

typedef struct bem_part {
  bem_bc bc;
  int closed;
  size_t ne;        /* elements */
  size_t np;        /* points = nodes: 2 ne + 1 (open) or 2 ne (closed) */
  double *xy;       /* geometric points, 2 per point */
  double *cxy;      /* collocation (node) positions, 2 per node */
  double *nrm;      /* unit normal at the nodes (right of travel), 2 per node */
  double *val;      /* given values, 2 per node, global frame */
  int excavated;
  int region[2];    /* regions attached (-1 none) */
  int side[2];      /* their sides (+1 left, -1 right) */
  size_t node0;     /* offset in the global node list */
} bem_part;

typedef struct bem_region {
  bem_material mat;
  int unbounded;
} bem_region;

struct bem_model {
  bem_part *parts;
  size_t nparts, cparts;
  bem_region *regions;
  size_t nregions, cregions;
  bem_geostatic gs;
  int has_gs;
};

/* One element seen from a region: geometry points, functional node positions in xi, global
 * node ids, normal sign. */
typedef struct bem_elem {
  double gx[3], gy[3];
  double xi[3];
  size_t node[3];  /* global node ids */
  int part;
  size_t ip[3];    /* node index inside the part */
  int sign;        /* +1: part normal is the region's outward normal */
} bem_elem;

/* Gauss-Legendre tables on [-1, 1]. */
#define BEM_NQ 4
typedef struct bem_quad {
  int n[BEM_NQ];
  double x[BEM_NQ][16], w[BEM_NQ][16];
} bem_quad;
int bem_quad_init(bem_quad *q);

/* Kelvin plane-strain kernels (kelvin.c). r = x - xi (field minus source), n at the field
 * point. U[i][j], T[i][j]: displacement / traction j at x for a unit force i at xi. */
typedef struct bem_kelvin {
  double mu, nu;
  double cu, cu1;   /* 1 / (8 pi mu (1-nu)), 3 - 4 nu */
  double ct;        /* -1 / (4 pi (1-nu)) */
  double cd;        /* 1 / (4 pi (1-nu)) */
  double cs;        /* mu / (2 pi (1-nu)) */
} bem_kelvin;
void bem_kelvin_init(bem_kelvin *k, double E, double nu);
void bem_kelvin_UT(const bem_kelvin *k, double rx, double ry, double nx, double ny,
                   double U[2][2], double T[2][2]);
/* Stress kernels of the interior stress identity sigma_ij = int D_kij t_k - int S_kij u_k
 * (Brebbia & Dominguez 1992, 2-D elastostatics; formulas in kelvin.c): D[k][c], S[k][c], c = xx, yy, xy. */
void bem_kelvin_DS(const bem_kelvin *k, double rx, double ry, double nx, double ny,
                   double D[2][3], double S[2][3]);

/* Element geometry and shape functions (element.c). */
void bem_elem_geom(const bem_elem *e, double xi, double *x, double *y, double *dx, double *dy);
void bem_elem_shape(const bem_elem *e, double xi, double N[3]);
void bem_elem_dshape(const bem_elem *e, double xi, double dN[3]);
void bem_elem_get(const bem_model *m, int part, size_t ie, int sign, bem_elem *e);

/* Integrates G[i][2k+j] = int U_ij N_k J dxi and H[i][2k+j] = int T_ij N_k J dxi over the
 * element for source (px, py). sing = local node index if the source is that functional
 * node (graded rule; H of that node left 0 for the rigid-body identity), else -1. H is
 * multiplied by the element sign. */
void bem_elem_integrate(const bem_kelvin *k, const bem_quad *q, const bem_elem *e, double px,
                        double py, int sing, double G[2][6], double H[2][6]);
/* Interior stress: Ds[c][2k+j] = int D_jc N_k J, Ss likewise. */
void bem_elem_integrate_stress(const bem_kelvin *k, const bem_quad *q, const bem_elem *e,
                               double px, double py, double Ds[3][6], double Ss[3][6]);

/* Near-boundary stress with the linear field of the closest boundary point subtracted:
 * adds int D (t_h - sigma~ n) - S (u_h - u~) over the element to sig[3]. */
typedef struct bem_subtract {
  double xb, yb;        /* closest boundary point, m */
  double ub[2];         /* u there, m */
  double gu[2][2];      /* displacement gradient du_i/dx_j there */
  double s[3];          /* stress there (sxx, syy, sxy), Pa, tension positive */
  double ue[3][2], te[3][2]; /* element nodal u and t (region convention) */
} bem_subtract;
void bem_elem_integrate_stress_sub(const bem_kelvin *k, const bem_quad *q, const bem_elem *e,
                                   double px, double py, const bem_subtract *sub, double sig[3]);

/* Distance from a point to an element (approximate: min over a fine sampling, refined),
 * and the xi of the closest point. */
double bem_elem_distance(const bem_elem *e, double px, double py, double *xi_closest);
double bem_elem_length(const bem_elem *e);

/* Solution storage. */
struct bem_solution {
  const bem_model *model;  /* borrowed: the model must outlive the solution */
  bem_model *own;          /* copy kept alive */
  size_t nnodes;
  double *u;   /* 2 per global node */
  double *t;   /* 2 per global node, part convention */
  unsigned char *valid; /* per node: 1 if solved */
  bem_info info;
};

size_t bem_model_total_nodes(const bem_model *m);
int bem_model_copy(const bem_model *m, bem_model **out);
/* Traction on the region of a single-region part with the excavation term, global. */
void bem_part_traction_given(const bem_model *m, const bem_part *p, size_t i, double t[2]);

/* Elements of a region (allocated list). */
int bem_region_elements(const bem_model *m, int region, bem_elem **out, size_t *n);

/* Sign of the traction stored for part p as seen from region r. */
int bem_part_tsign(const bem_part *p, int region);

/* Dense LU solve (column-major A n x n, B n x nrhs); returns a doline status. */
int bem_lu_solve(int n, double *A, int nrhs, double *B, int ldb);

#endif

/* ---- dense system (assemble.c) ---- */
typedef enum { BEM_IFACE_GIVEN, BEM_IFACE_COLUMNS, BEM_IFACE_BOTH } bem_iface_mode;

typedef struct bem_system {
  int nrow;          /* BEM rows + extra rows */
  int nbem;          /* BEM collocation rows */
  int nunk;          /* unknowns (square part) */
  int nextra_col;    /* interface-u columns after the unknowns (IFACE_COLUMNS) */
  double *A;         /* nrow x (nunk + nextra_col), column-major, ld = nrow */
  double *b;         /* nrow */
  size_t nnodes;
  double *Q;         /* 4 per node: local frame columns (e1x, e1y, e2x, e2y) */
  int *ui, *ti;      /* 2 per node: unknown index of local u / t component, -1 given */
  double *uv, *tv;   /* 2 per node: given local values */
  int *part_of;      /* per node */
  unsigned char *active_node; /* per node: on the boundary of an active region */
  double t_assemble;
} bem_system;

int bem_system_build(const bem_model *m, const unsigned char *active, bem_iface_mode mode,
                     int extra_rows, bem_system *sys);
void bem_system_free(bem_system *sys);
/* Nodal u, t (global; t in part convention) from the unknown vector x. */
void bem_system_extract(const bem_system *sys, const double *x, double *u, double *t);
int bem_solution_alloc(const bem_model *m, bem_solution **out);
/* Solves the assembled system by LU, extracts the boundary solution into a new bem_solution
 * and frees the system, whatever the outcome; t1 is the clock (doline_clock_seconds) at which
 * the solve phase began, for the reported solve time. */
int bem_system_solve_finish(const bem_model *m, bem_system *sys, double t1, bem_solution **out);
