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
} cpl_transfer_params;

/* Builds P for the open polyline of n_nodes interface nodes node_xy[2n] (x, y) and the n_part
 * candidate particles part_xy[2p]. Fails with DOLINE_EINVAL if a node has too few band
 * particles around it or they are too close to collinear for the linear fit (widen the band
 * or enlarge the support), naming the node and its position. */
int cpl_transfer_create(const double *node_xy, size_t n_nodes, const double *part_xy,
                        size_t n_part, const cpl_transfer_params *params, cpl_transfer **out);
void cpl_transfer_destroy(cpl_transfer *t);

size_t cpl_transfer_node_count(const cpl_transfer *t);
/* Number of band particles and their indices into the part_xy array given at creation. */
size_t cpl_transfer_band_count(const cpl_transfer *t);
const size_t *cpl_transfer_band_indices(const cpl_transfer *t);
/* Number of stored non-zeros of P (per displacement component). */
size_t cpl_transfer_nnz(const cpl_transfer *t);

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
 * (the profile is too short to measure Di); a profile with no subsidence gives De = Di = 0. */
typedef struct cpl_depression {
  double De, Di;            /* m */
  double x_deepest;         /* m */
  double x_left, x_right;   /* m: the threshold crossings, Di = x_right - x_left */
} cpl_depression;

int cpl_depression_measure(const double *x, const double *uy, size_t n, double threshold_frac,
                           cpl_depression *out);

#ifdef __cplusplus
}
#endif
#endif
