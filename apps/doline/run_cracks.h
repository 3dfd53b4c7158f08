/* Broken bonds drawn as cracks in the particle pictures (run_picture.c, run_growth_picture.c). */
#ifndef DOLINE_RUN_CRACKS_H
#define DOLINE_RUN_CRACKS_H

#include <stddef.h>

#include "doline/dem.h"

/* The segments (x0, y0, x1, y1 each, m) that mark the bonds broken in br[0 .. nbr-1], each
 * particle pair once (annealed mud re-forms and breaks the same bond again and again). A crack
 * lies across the broken bond: a segment Ra + Rb long (the pair's mean diameter), normal to the
 * line joining the two particles as they are now, centred in the gap between their surfaces, so
 * it moves with the material. When the gap is wider than that length (the pair torn apart in a
 * collapse), each broken face gets its own mark on its particle's surface, not one segment in
 * the void between them. A pair whose particle was deleted (the removal zone) is drawn as a
 * cross of half-width `cross` (m) at the bond centre where it broke, or not at all if cross <= 0.
 * ids, x, y, r: the n particles now (ids in any order). *seg (free it) holds *nseg segments. */
int run_crack_segments(const dem_break *br, int nbr, const int *ids, const double *x, const double *y,
                       const double *r, int n, double cross, double **seg, size_t *nseg);

/* Adds the breaks br[0 .. nbr-1] to *set, a list of *n records (*cap allocated) sorted by
 * particle pair that keeps each pair's earliest break: what run_crack_segments draws from all
 * the breaks, in as many records as pairs ever broken (an annealed mud breaks the same bonds
 * again and again). */
int run_cracks_merge(dem_break **set, int *n, int *cap, const dem_break *br, int nbr);

#endif
