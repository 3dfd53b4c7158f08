/* dem/static_extra.c: the extra block of a static solve, checked and mapped to the system's
 * dofs (dem/static_extra.h). The dense form exists for the hybrid's far field on the band,
 * P^T K P, which is dense: as triplets it took three times its memory and a sort of all its
 * entries for the symmetry check at every assembly. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"
#include "doline/io.h"
#include "static_extra.h"

/* (lo, hi) keys of the triplets' symmetry check */
static int cmp_key2(const void *a, const void *b)
{
  const double *x = a, *y = b;
  if (x[0] != y[0])
    return (x[0] > y[0]) - (x[0] < y[0]);
  return (x[1] > y[1]) - (x[1] < y[1]);
}

static int cmp_i64(const void *a, const void *b)
{
  int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
  return (x > y) - (x < y);
}

/* The system dof of global dof g, or -1 when it names no particle of s. */
static int64_t sys_dof(const dem_sim *s, int64_t g)
{
  const int64_t id = g >= 0 ? g / 3 : -1;
  if (id < 0 || id >= s->next_id || s->idx[id] < 0)
    return -1;
  return 3 * (int64_t)s->idx[id] + g % 3;
}

/* Triplets: sum of E_ij - E_ji over the sorted (lo, hi) keys; duplicates are summed. */
static int triplets_symmetric(const st_extra *x)
{
  double *sv = malloc(sizeof(double) * 3 * (size_t)x->nt);
  if (!sv)
    return doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the extra block's symmetry check");
  double vmax = 0.0;
  for (int64_t q = 0; q < x->nt; q++) {
    const int64_t r = x->tr[q], c = x->tc[q];
    sv[3 * q] = (double)(r < c ? r : c);
    sv[3 * q + 1] = (double)(r < c ? c : r);
    sv[3 * q + 2] = r == c ? 0.0 : r < c ? x->tv[q] : -x->tv[q];
    vmax = fmax(vmax, fabs(x->tv[q]));
  }
  qsort(sv, (size_t)x->nt, 3 * sizeof(double), cmp_key2);
  double worst = 0.0;
  for (int64_t q = 0; q < x->nt;) {
    int64_t e = q;
    double sum = 0.0;
    while (e < x->nt && sv[3 * e] == sv[3 * q] && sv[3 * e + 1] == sv[3 * q + 1])
      sum += sv[3 * e++ + 2];
    worst = fmax(worst, fabs(sum));
    q = e;
  }
  free(sv);
  if (worst > 1e-9 * vmax)
    return doline_error(DOLINE_EINVAL, "dem static: the extra triplets are not symmetric (|E_ij - E_ji| up "
                        "to %g, largest entry %g); give both (i, j) and (j, i)", worst, vmax);
  return DOLINE_OK;
}

/* The dense block: distinct dofs, finite values, E(a, b) = E(b, a) to 1e-9 of the largest. */
static int dense_valid(const st_extra *x)
{
  const int64_t m = x->m;
  int64_t *sorted = malloc(sizeof(int64_t) * (size_t)m);
  if (!sorted)
    return doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the dense block's check");
  memcpy(sorted, x->gd, sizeof(int64_t) * (size_t)m);
  qsort(sorted, (size_t)m, sizeof(int64_t), cmp_i64);
  for (int64_t a = 1; a < m; a++)
    if (sorted[a] == sorted[a - 1]) {
      const int64_t g = sorted[a];
      free(sorted);
      return doline_error(DOLINE_EINVAL, "dem static: dof %lld (particle %lld, component %d) appears twice "
                          "among the dense block's %lld dofs", (long long)g, (long long)(g / 3), (int)(g % 3),
                          (long long)m);
    }
  free(sorted);
  double vmax = 0.0, worst = 0.0;
  for (int64_t b = 0; b < m; b++)
    for (int64_t a = 0; a < m; a++) {
      const double v = x->dv[a + b * m];
      if (!isfinite(v))
        return doline_error(DOLINE_EINVAL, "dem static: dense extra entry (%lld, %lld) is %g",
                            (long long)a, (long long)b, v);
      vmax = fmax(vmax, fabs(v));
      if (a < b)
        worst = fmax(worst, fabs(v - x->dv[b + a * m]));
    }
  if (worst > 1e-9 * vmax)
    return doline_error(DOLINE_EINVAL, "dem static: the dense extra block is not symmetric (|E_ab - E_ba| up "
                        "to %g, largest entry %g)", worst, vmax);
  return DOLINE_OK;
}

int st_extra_map(st_extra *x, const dem_static_opts *o, const dem_sim *s)
{
  memset(x, 0, sizeof *x);
  if (o->nextra < 0 || o->ndense < 0 || (o->nextra > 0 && (!o->extra_i || !o->extra_j || !o->extra_v)) ||
      (o->ndense > 0 && (!o->dense_dofs || !o->dense_v)))
    return doline_error(DOLINE_EINVAL, "dem static: an extra block of %d triplets and a dense one of %d dofs "
                        "need their arrays", o->nextra, o->ndense);
  x->nt = o->nextra;
  x->m = o->ndense;
  x->gi = o->extra_i;
  x->gj = o->extra_j;
  x->tv = o->extra_v;
  x->gd = o->dense_dofs;
  x->dv = o->dense_v;
  int rc = DOLINE_OK;
  x->tr = malloc(sizeof(int64_t) * (size_t)(x->nt ? x->nt : 1));
  x->tc = malloc(sizeof(int64_t) * (size_t)(x->nt ? x->nt : 1));
  x->dd = malloc(sizeof(int64_t) * (size_t)(x->m ? x->m : 1));
  if (!x->tr || !x->tc || !x->dd) {
    rc = doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the extra block's map");
    goto fail;
  }
  for (int64_t q = 0; q < x->nt; q++) {
    x->tr[q] = sys_dof(s, x->gi[q]);
    x->tc[q] = sys_dof(s, x->gj[q]);
    if (x->tr[q] < 0 || x->tc[q] < 0 || !isfinite(x->tv[q])) {
      rc = doline_error(DOLINE_EINVAL, "dem static: extra entry %lld (dof %lld, %lld, value %g) names no "
                        "particle or is not finite", (long long)q, (long long)x->gi[q], (long long)x->gj[q],
                        x->tv[q]);
      goto fail;
    }
  }
  for (int64_t a = 0; a < x->m; a++)
    if ((x->dd[a] = sys_dof(s, x->gd[a])) < 0) {
      rc = doline_error(DOLINE_EINVAL, "dem static: dense extra dof %lld (%lld) names no particle",
                        (long long)a, (long long)x->gd[a]);
      goto fail;
    }
  if ((x->nt && (rc = triplets_symmetric(x))) || (x->m && (rc = dense_valid(x))))
    goto fail;
  return DOLINE_OK;
fail:
  st_extra_free(x);
  return rc;
}

void st_extra_free(st_extra *x)
{
  free(x->tr);
  free(x->tc);
  free(x->dd);
  memset(x, 0, sizeof *x);
}
