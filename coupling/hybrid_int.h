/* The hybrid driver's state, shared by hybrid.c (the switch, cycling, the profile) and
 * hybrid_state.c (its checkpoint blob); private to libdoline-coupling. */
#ifndef DOLINE_COUPLING_HYBRID_INT_H
#define DOLINE_COUPLING_HYBRID_INT_H

#include <stddef.h>
#include <stdint.h>

#include "doline/coupling.h"

/* BLAS (OpenBLAS, Fortran interface). */
void dsymv_(const char *uplo, const int *n, const double *alpha, const double *a, const int *lda,
            const double *x, const int *incx, const double *beta, double *y, const int *incy);

struct cpl_hybrid {
  dem_sim *sim;
  cpl_farfield *ff;
  cpl_hybrid_params par;
  const double *K;   /* n x n, symmetric */
  int n;             /* interface dofs */
  size_t m;          /* interface nodes */
  const double *poly;
  const int *order;
  size_t n_all;      /* particles at the switch (the transfer's candidate array) */
  int *cand_ids;     /* n_all: their IDs */
  double *cand_xy;   /* 2 n_all: their positions at the switch (P is built from them) */
  unsigned char *cand_forced; /* n_all or NULL: 1 for a particle that touched an interface wall
                               * at the switch (in the band whatever its distance) */
  cpl_transfer *tr;
  size_t n_band;
  const size_t *band;  /* band -> candidate index */
  int *band_ids;
  double *band_x0;     /* 2 per band particle: position at the switch */
  double *band_mass;
  double *fw;          /* 3 per band particle: wall force and moment at the switch, N, N m */
  double *fw_tan;      /* 3 per band particle: its tangential part and the moment */
  double *ubuf, *fbuf; /* 2 n_all */
  double *upoly, *fpoly, *uop, *fop; /* 2 m each */
  double *tx, *ty;     /* n_band scratch */
  size_t n_surf;
  int *surf_ids;
  double *surf_x0;     /* 2 per surface particle: position at the profile reference */
  double *surf_top0;   /* per surface particle: ground height above its reference x then, m (the
                        * deformed free surface where the particle is deleted since) */
  double *uI_ref;      /* n: interface displacement at the profile reference (NULL: the switch) */
  double dt_dem, dt, kff_max, kdiag_max;
  double wall_force[3][2], f0_res[3][2], wall_mismatch;
  int64_t steps;
  int nbreak_seen, band_breaks, strain_events, strain_over;
  int nbreak_switch;   /* dem_breaks_count at the switch: the patch's breaks since are counted */
  int n_escaped;       /* particles deleted since the switch for having left the patch */
  int *band_sorted;    /* 2 n_band: (ID, band index) pairs by ID (escape check), built on first use */
  unsigned char *band_gone; /* n_band: 1 for a band particle deleted for having left the patch */
  int n_band_gone;     /* how many (counted in n_escaped too) */
  void *esc_buf;       /* escape check scratch: ids, x, y, r of every particle */
  size_t esc_cap;      /* particles it holds */
  double strain_max, t_force, t_dem;
  int max_interval;
  /* the far field on the band as the static solve's extra block (hybrid_static.c; built on
   * first use): E = P^T K P, dense over the ux, uy dofs of the band particles still in */
  size_t n_extra_dofs;
  int64_t n_extra;     /* its nonzero entries */
  double t_extra;      /* s, wall clock of building it */
  int64_t *extra_dofs; /* n_extra_dofs, DEM_STATIC_DOF */
  double *extra_dense; /* n_extra_dofs^2, column-major */
};

/* A driver on sim and ff with parameters p and nothing else set (calloc'ed; the operator's
 * K, sizes and polyline taken from ff). NULL when out of memory (the error is set). */
cpl_hybrid *cpl_hybrid_alloc(dem_sim *sim, cpl_farfield *ff, const cpl_hybrid_params *p);
/* From h->cand_ids / cand_xy / cand_forced (n_all of them): the transfer P, the band, its IDs, switch
 * positions and masses, and every buffer sized by them; fw and fw_tan zeroed. allow_missing
 * (cpl_hybrid_restore): a band particle no longer in the sim gets mass NAN instead of an
 * error (the restore then checks it is one the state lists as gone). */
int cpl_hybrid_setup_band(cpl_hybrid *h, int allow_missing);

/* fbuf's band entries = -P^T K (upoly in operator order): the far-field force of the
 * interface displacement in h->upoly (polyline order). */
void cpl_hybrid_farfield_forces(cpl_hybrid *h);
/* fbuf's band entries = -P^T K P e for e the unit displacement of band particle b's
 * component a (0 ux, 1 uy); ubuf must be zero and is left so. */
void cpl_hybrid_unit_response(cpl_hybrid *h, size_t b, int a);
/* Applies F_w - P^T K P du_I to every band particle at its current position; checks the band
 * strain (the guard). */
int cpl_hybrid_apply_forces(cpl_hybrid *h);

/* The ground height (highest disk surface, dem_surface_height) above each surface particle's
 * reference x now, m: top[n_surf]. */
int cpl_hybrid_surface_tops(const cpl_hybrid *h, double *top);

/* Drops the static solve's far-field block (hybrid_static.c); the next cpl_hybrid_static_block
 * builds it again. */
void cpl_hybrid_static_forget(cpl_hybrid *h);

#endif
