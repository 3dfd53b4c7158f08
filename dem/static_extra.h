/* dem/static_extra.h: the extra block E of dem_static_opts (doline/dem_static.h) in its two
 * forms, triplets and a dense block over a list of dofs, mapped once to the system's dofs
 * (the particle order of the assembly) and read as one list of entries: the triplets first,
 * then the dense block column by column. Internal to libdoline-dem (dem/static.c). */
#ifndef DOLINE_DEM_STATIC_EXTRA_H
#define DOLINE_DEM_STATIC_EXTRA_H

#include <stdint.h>

#include "doline/dem.h"
#include "doline/dem_static.h"

typedef struct st_extra {
  int64_t nt;            /* triplets */
  int64_t m;             /* dofs of the dense block */
  int64_t *tr, *tc;      /* the triplets' system dofs (nt) */
  int64_t *dd;           /* the dense dofs' system dofs (m) */
  const int64_t *gi, *gj, *gd; /* the global dofs as given (DEM_STATIC_DOF) */
  const double *tv, *dv; /* values: nt, and m x m column-major */
} st_extra;

/* Validates the block of o (dofs naming particles of s, finite values, distinct dense dofs,
 * each form symmetric to 1e-9 of its largest entry), maps it to the system dofs
 * 3 s->idx[id] + c. x is zeroed first; st_extra_free releases it. */
int st_extra_map(st_extra *x, const dem_static_opts *o, const dem_sim *s);
void st_extra_free(st_extra *x);

static inline int64_t st_extra_count(const st_extra *x) { return x->nt + x->m * x->m; }

/* Entry q < st_extra_count: its value, row and column system dofs *r, *c, and the column's
 * global dof *g (the dof the entry multiplies). */
static inline double st_extra_get(const st_extra *x, int64_t q, int64_t *r, int64_t *c, int64_t *g)
{
  if (q < x->nt) {
    *r = x->tr[q];
    *c = x->tc[q];
    *g = x->gj[q];
    return x->tv[q];
  }
  q -= x->nt;
  const int64_t a = q % x->m, b = q / x->m;
  *r = x->dd[a];
  *c = x->dd[b];
  *g = x->gd[b];
  return x->dv[q];
}

#endif
