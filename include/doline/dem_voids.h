/* doline/dem_voids.h: the void-installation methods M1-M4 (paper B1) driven through callbacks
 * (dem/voids_driver.c), so the caller decides what "equilibrium" means: the plain DEM box
 * (dem_equilibrate), or a DEM patch coupled to a far field. The zones, particle selection and
 * bond removal are those of dem_assembly.h (dem_zone_*, dem_bonds_remove_of); the order of
 * operations is that of dem_void_delete / dem_void_delete_incremental / dem_void_reduce:
 *   M1: delete the particles whose centre lies in the zone, equilibrate once;
 *   M2: for k = 1..increments delete those in the zone scaled by sqrt(k / increments) about
 *       its centre (area fraction k / increments), equilibrate after each;
 *   M3: remove the bonds of the zone's particles, multiply their radii by factor, reductions
 *       times, equilibrating after each reduction (the whole zone at once);
 *   M4: M3 per increment of the scaled zone (particles not reduced before; the last increment
 *       takes every particle left in the zone).
 * Removed area: M1/M2 the deleted particles' pi R^2; M3/M4 pi R0^2 (1 - f^2) with f the
 * final radius multiplier (factor^reductions = 0.95^50 = 7.7 %), or pi R0^2 when
 * p->delete_reduced deletes the reduced particles at the end (then `changed` is called once
 * more, with no equilibrium after it). */
#ifndef DOLINE_DEM_VOIDS_H
#define DOLINE_DEM_VOIDS_H

#include <stdint.h>

#include "doline/dem_assembly.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum dem_void_method { DEM_VOID_M1 = 1, DEM_VOID_M2, DEM_VOID_M3, DEM_VOID_M4 } dem_void_method;

typedef struct dem_void_driver {
  /* Equilibrium to ratio within max_steps; *ratio_out and *steps get the last solve ratio and
   * the steps taken. DOLINE_ENOCONV counts as "not converged" and the installation goes on;
   * any other error stops it. Required. */
  int (*equilibrate)(void *ctx, double ratio, int64_t max_steps, double *ratio_out, int64_t *steps);
  /* After particles were deleted or radii changed, before the equilibrium (may be NULL). */
  int (*changed)(void *ctx);
  /* After each equilibrium: k of n done (may be NULL; progress). */
  void (*progress)(void *ctx, int k, int n);
  void *ctx;
} dem_void_driver;

/* Installs the void; p->increments is used by M2 and M4 only, p->reductions and p->factor by
 * M3 and M4 (reductions >= 1, factor in (0, 1)), p->ratio and p->max_steps for every
 * equilibrium. rep gets the counts, area,
 * equilibria (rounds), steps, time, last ratio and converged = 0 when an equilibrium hit its
 * cap (then the return value is DOLINE_ENOCONV, after the whole installation). */
int dem_void_install(dem_sim *sim, const dem_zone *z, dem_void_method method, const dem_void_params *p,
                     const dem_void_driver *d, dem_void_report *rep);

#ifdef __cplusplus
}
#endif
#endif
