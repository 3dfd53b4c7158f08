/* Shared setup of the hybrid tests: a lattice patch settled in walls and its far field. */
#ifndef DOLINE_TEST_HYBRID_COMMON_H
#define DOLINE_TEST_HYBRID_COMMON_H

#include <stdio.h>
#include <string.h>
#include <time.h>

#include "doline/coupling.h"
#include "lattice.h"

static inline double wall_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Process CPU time (the tests run one DEM thread and one BLAS thread: CPU time is the cost
 * without the waiting of a loaded machine). */
static inline double cpu_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Settles the lattice under gravity in its walls to the solve ratio `ratio`. */
static inline int lattice_settle(lattice *L, double ratio, int64_t cap)
{
  double r = 0;
  int rc = dem_cycle_to_equilibrium(L->sim, ratio, cap, &r);
  printf("settled: %d disks, ratio %.2e after %lld steps\n", L->n, r, (long long)dem_step(L->sim));
  return rc;
}

/* Far field around the lattice patch: 400 m x 400 m, the lattice's plane-strain pair. */
static inline int lattice_farfield(const lattice *L, double h, cpl_farfield **ff)
{
  bem_ground gd;
  bem_ground_defaults(&gd);
  gd.mat[0] = (bem_material){L->E, L->nu, L->rho_bulk, L->K0};
  gd.h = h;
  gd.has_patch = 1;
  gd.patch_x0 = L->x0;
  gd.patch_x1 = L->x1;
  gd.patch_y0 = -L->D;
  int rc = cpl_farfield_create(&gd, ff);
  if (!rc)
    printf("far field: %zu interface nodes (%zu dofs), built in %.3f s\n", cpl_farfield_node_count(*ff),
           cpl_farfield_size(*ff), cpl_farfield_build_time(*ff));
  return rc;
}

/* The default lattice centred on x = 0. */
static inline void lattice_spec_centred(lattice_spec *sp)
{
  lattice_spec_default(sp);
  sp->x0 = -(2 * sp->R + (sp->nx - 1) * (2 + sp->gap_frac) * sp->R) / 2;
}

/* A settled lattice switched to its far field (elements of 2 m) with hp (the walls are set
 * here, the rest is the caller's). On failure the message is printed and *ff / *hy may be NULL. */
static inline int lattice_switch(lattice *L, cpl_hybrid_params *hp, cpl_farfield **ff, cpl_hybrid **hy)
{
  *ff = NULL;
  *hy = NULL;
  int rc = lattice_farfield(L, 2.0, ff);
  if (!rc) {
    memcpy(hp->walls, L->walls, sizeof hp->walls);
    rc = cpl_hybrid_create(L->sim, *ff, hp, hy);
  }
  if (rc)
    printf("lattice_switch: %s\n", doline_errmsg());
  return rc;
}

/* The lattice of sp built, settled in its walls to `ratio` (at most `cap` steps) and switched
 * (lattice_switch). */
static inline int lattice_hybrid(const lattice_spec *sp, lattice *L, double ratio, int64_t cap, cpl_hybrid_params *hp,
                                 cpl_farfield **ff, cpl_hybrid **hy)
{
  *ff = NULL;
  *hy = NULL;
  int rc = lattice_build(sp, L) == 0 ? DOLINE_OK : DOLINE_EINVAL;
  if (!rc)
    rc = lattice_settle(L, ratio, cap);
  if (rc) {
    printf("lattice_hybrid: %s\n", doline_errmsg());
    return rc;
  }
  return lattice_switch(L, hp, ff, hy);
}

static inline void print_info(const cpl_hybrid *h)
{
  cpl_hybrid_info in;
  cpl_hybrid_get_info(h, &in);
  printf("hybrid: %zu band particles, %zu surface particles, dt_dem %.4g s, dt %.4g s "
         "(k_ff/m row-sum %.4g 1/s^2, diagonal %.4g 1/s^2)\n",
         in.n_band, in.n_surface, in.dt_dem, in.dt, in.kff_max_over_m, in.kdiag_max_over_m);
  const char *side[3] = {"left", "bottom", "right"};
  for (int s = 0; s < 3; s++)
    printf("  %-6s wall on patch (%.6g, %.6g) N, far-field f0 (%.6g, %.6g) N\n", side[s], in.wall_force[s][0],
           in.wall_force[s][1], in.f0_resultant[s][0], in.f0_resultant[s][1]);
  printf("  coupled-force update interval: at most %d steps\n", in.max_interval);
  printf("  per-particle wall forces vs wall totals: mismatch %.3g N\n", in.wall_force_mismatch);
  printf("  %lld coupled steps: %.3f s in the DEM, %.3f s in the coupled forces\n", (long long)in.steps, in.t_dem,
         in.t_force);
}

/* The top row of a lattice as a surface profile: record its positions, then sample its
 * displacement since then at xs (inside [L->x0, L->x1]) with the local linear fit of
 * cpl_profile_stitch over +-window m. Returns the number of top-row disks. */
static inline int top_row_record(const lattice *L, double *xy0)
{
  int top = L->ny - 1, n = L->row_last[top] - L->row_first[top] + 1;
  for (int i = 0; i < n; i++) {
    dem_particle p;
    dem_particle_get(L->sim, L->row_first[top] + i, &p);
    xy0[2 * i] = p.x;
    xy0[2 * i + 1] = p.y;
  }
  return n;
}

static inline int top_row_profile(const lattice *L, const double *xy0, int nrow, double window, const double *xs, int n,
                           double *u)
{
  int top = L->ny - 1;
  double *dx = malloc(sizeof *dx * (size_t)nrow), *du = malloc(sizeof *du * 2 * (size_t)nrow);
  for (int i = 0; i < nrow; i++) {
    dem_particle p;
    dem_particle_get(L->sim, L->row_first[top] + i, &p);
    dx[i] = xy0[2 * i];
    du[2 * i] = p.x - xy0[2 * i];
    du[2 * i + 1] = p.y - xy0[2 * i + 1];
  }
  cpl_profile_input in = {dx, du, (size_t)nrow, NULL, NULL, 0, L->x0, L->x1, window};
  int rc = cpl_profile_stitch(&in, xs, (size_t)n, u, NULL);
  free(dx);
  free(du);
  return rc;
}

#endif
