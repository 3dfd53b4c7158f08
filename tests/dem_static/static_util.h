/* Shared set-up for the dem_static tests: materials, hexagonal bonded lattices, K as a dense
 * matrix. */
#ifndef DOLINE_TEST_STATIC_UTIL_H
#define DOLINE_TEST_STATIC_UTIL_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "doline/dem.h"
#include "doline/dem_static.h"

/* Table B1 material without dashpots (a static state does not depend on them, and the
 * finite-difference check needs a rate-independent force law), unbreakable bonds. */
static inline int util_material(dem_sim *s)
{
  dem_material m;
  dem_material_default(&m);
  m.damp_n = m.damp_s = 0.0;
  m.pb_ten = m.pb_coh = 1e30;
  int mat = 0;
  dem_material_add(s, &m, &mat);
  return mat;
}

/* Deterministic value in [0, 1) from an integer (a hash, so tests need no RNG state). */
static inline double util_u01(uint32_t k)
{
  k ^= k >> 16;
  k *= 0x7feb352dU;
  k ^= k >> 15;
  k *= 0x846ca68bU;
  k ^= k >> 16;
  return (double)k / 4294967296.0;
}

/* nx x ny hexagonal lattice of disks, centre spacing d = 2 R + gap, radii R (1 - rvar u)
 * (u in [0, 1), so every surface gap is >= gap), lower-left centre (x0, y0).
 * ids[k] (k = row * nx + col) gets the IDs if ids != NULL. */
static inline void util_lattice(dem_sim *s, int mat, int nx, int ny, double R, double gap,
                                double rvar, double x0, double y0, int *ids)
{
  const double d = 2.0 * R + gap, dy = d * sqrt(3.0) / 2.0;
  for (int r = 0; r < ny; r++)
    for (int c = 0; c < nx; c++) {
      int id = 0;
      double rad = R * (1.0 - rvar * util_u01((uint32_t)(r * nx + c + 1)));
      dem_particle_add(s, x0 + c * d + (r & 1 ? 0.5 * d : 0.0), y0 + r * dy, rad, mat, &id);
      if (ids)
        ids[r * nx + c] = id;
    }
}

/* The assembled K as a dense n x n column-major matrix (calloc'ed): the stored upper triangle
 * only (as LAPACK's 'U' routines read it; full = 0) or mirrored into the lower one (full = 1). */
static inline double *util_dense_k(const dem_static *st, int full)
{
  const int n = dem_static_ndof(st);
  int64_t nnz;
  const int64_t *cp, *ri;
  const double *v;
  dem_static_matrix(st, &nnz, &cp, &ri, &v);
  double *K = calloc((size_t)n * n, sizeof(double));
  for (int c = 0; K && c < n; c++)
    for (int64_t q = cp[c]; q < cp[c + 1]; q++) {
      K[ri[q] + (size_t)c * n] = v[q];
      if (full)
        K[c + (size_t)ri[q] * n] = v[q];
    }
  return K;
}

#endif
