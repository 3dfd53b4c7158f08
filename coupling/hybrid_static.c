/* The static solve of a hybrid (issue 10; doline/coupling.h cpl_hybrid_static_solve): the
 * patch's tangent stiffness (doline/dem_static.h) plus the far field on the band,
 * E = P^T K P, as the solve's extra block.
 *
 * The coupled force on a band particle is F_w - P^T K P (u - u0) (coupling.h), linear in the
 * band displacements, so its stiffness is exactly E, on the ux, uy dofs of the band particles
 * (no rotations: P takes centre displacements). E is dense over the band (its rank is at most
 * the interface's dofs) and does not change while P and K do not, so it is built once per
 * driver and handed to the solve as a dense block. Each static step applies the coupled
 * forces at the current positions first (dem_static_assemble then sees them as applied loads
 * in the out-of-balance force), and takes one linearised step with K_dem + E. */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "doline/coupling.h"
#include "doline/dem_static.h"
#include "doline/io.h"
#include "hybrid_int.h"

void cpl_hybrid_static_forget(cpl_hybrid *h)
{
  free(h->extra_dofs);
  free(h->extra_dense);
  h->extra_dofs = NULL;
  h->extra_dense = NULL;
  h->n_extra_dofs = 0;
  h->n_extra = 0;
}

/* E column by column: a unit displacement of one band dof through P, K and P^T (as
 * compute_kff in hybrid.c does for the time step), stored dense (E is dense over the band:
 * as triplets it took three times the memory). Entries below 1e-12 of the largest diagonal
 * entry are round-off of the far-field operator and are set to zero (dem_static ignores
 * them); band particles gone for having left the patch have no dof in it. */
static int build_block(cpl_hybrid *h)
{
  size_t nk = 0;
  for (size_t q = 0; q < h->n_band; q++)
    nk += !h->band_gone[q];
  const size_t nd = 2 * nk;
  double *col = malloc(2 * (h->n_band ? h->n_band : 1) * sizeof *col);
  size_t *kept = malloc((h->n_band ? h->n_band : 1) * sizeof *kept); /* band particle -> dense particle */
  h->extra_dofs = malloc((nd ? nd : 1) * sizeof *h->extra_dofs);
  h->extra_dense = malloc((nd ? nd * nd : 1) * sizeof *h->extra_dense);
  if (!col || !kept || !h->extra_dofs || !h->extra_dense) {
    free(col);
    free(kept);
    cpl_hybrid_static_forget(h);
    return doline_error(DOLINE_ENOMEM, "hybrid static: no memory for the far-field block of %zu band dofs "
                        "(%zu x %zu dense)", nd, nd, nd);
  }
  for (size_t q = 0, k = 0; q < h->n_band; q++)
    if (!h->band_gone[q]) {
      kept[q] = k;
      h->extra_dofs[2 * k] = DEM_STATIC_DOF(h->band_ids[q], 0);
      h->extra_dofs[2 * k + 1] = DEM_STATIC_DOF(h->band_ids[q], 1);
      k++;
    }
  /* every column once; the drop tolerance needs the largest diagonal entry, so the entries
   * are filtered after all columns are in */
  double dmax = 0.0;
  memset(h->ubuf, 0, 2 * h->n_all * sizeof *h->ubuf);
  for (size_t jb = 0; jb < h->n_band; jb++) {
    if (h->band_gone[jb])
      continue;
    for (int a = 0; a < 2; a++) {
      cpl_hybrid_unit_response(h, jb, a); /* fbuf = -E e_j */
      for (size_t q = 0; q < h->n_band; q++) {
        col[2 * q] = -h->fbuf[2 * h->band[q]];
        col[2 * q + 1] = -h->fbuf[2 * h->band[q] + 1];
      }
      dmax = fmax(dmax, fabs(col[2 * jb + a]));
      double *dst = h->extra_dense + (2 * kept[jb] + a) * nd;
      for (size_t q = 0; q < h->n_band; q++)
        if (!h->band_gone[q]) {
          dst[2 * kept[q]] = col[2 * q];
          dst[2 * kept[q] + 1] = col[2 * q + 1];
        }
    }
  }
  int64_t nz = 0;
  for (size_t e = 0; e < nd * nd; e++) {
    if (fabs(h->extra_dense[e]) <= 1e-12 * dmax)
      h->extra_dense[e] = 0.0;
    nz += h->extra_dense[e] != 0.0;
  }
  h->n_extra_dofs = nd;
  h->n_extra = nz;
  free(col);
  free(kept);
  if (!(dmax > 0)) { /* not kept: a later call must not hand out an empty block */
    cpl_hybrid_static_forget(h);
    return doline_error(DOLINE_ERANGE, "hybrid static: the far field has no stiffness on the band (%zu band "
                        "particles)", h->n_band);
  }
  return DOLINE_OK;
}

int cpl_hybrid_static_block(cpl_hybrid *h, size_t *m, const int64_t **dofs, const double **E)
{
  if (!h || !m || !dofs || !E)
    return doline_error(DOLINE_EINVAL, "cpl_hybrid_static_block: NULL argument");
  if (!h->extra_dense) {
    double t0 = doline_clock_seconds();
    int rc = build_block(h);
    h->t_extra = doline_clock_seconds() - t0;
    if (rc)
      return rc;
  }
  *m = h->n_extra_dofs;
  *dofs = h->extra_dofs;
  *E = h->extra_dense;
  return DOLINE_OK;
}

int cpl_hybrid_static_solve(cpl_hybrid *h, const dem_static_opts *opts, int max_steps, double ratio,
                            dem_static_report *rep)
{
  if (!h || max_steps < 1 || !(ratio > 0))
    return doline_error(DOLINE_EINVAL, "cpl_hybrid_static_solve: need a hybrid, max_steps %d >= 1 and ratio %g > 0",
                        max_steps, ratio);
  dem_static_opts o;
  if (opts)
    o = *opts;
  else
    dem_static_opts_default(&o);
  size_t m = 0;
  int rc = cpl_hybrid_static_block(h, &m, &o.dense_dofs, &o.dense_v);
  if (rc)
    return rc;
  if (m > INT_MAX)
    return doline_error(DOLINE_ERANGE, "hybrid static: %zu band dofs exceed the solver's int count", m);
  o.ndense = (int)m;
  o.nextra = 0;
  /* one linearised step per solve: after it the coupled forces move with the band and are
   * applied again before the next (the engine's own static iterations would see stale ones) */
  o.iterations = 1;
  dem_static_report r, sum;
  memset(&sum, 0, sizeof sum);
  double first = NAN, last = NAN;
  int k;
  /* the singularity rules' warning line (dem_static.h) of the first step stands for the
   * following ones, which see the same particles: they are not repeated */
  const doline_log_level level = doline_log_get_level();
  for (k = 0; k < max_steps; k++) {
    if ((rc = cpl_hybrid_apply_forces(h)))
      break;
    if (k == 1 && level > DOLINE_LOG_ERROR)
      doline_log_set_level(DOLINE_LOG_ERROR);
    rc = dem_static_solve(h->sim, &o, &r);
    if (rc) {
      rc = doline_error_prefix(rc, "hybrid static step %d: ", k + 1);
      break;
    }
    if (k == 0)
      first = r.ratio_before;
    last = r.ratio_before;
    sum.t_assemble += r.t_assemble;
    sum.t_analyze += r.t_analyze;
    sum.t_factorize += r.t_factorize;
    sum.t_solve += r.t_solve;
    sum.t_apply += r.t_apply;
    sum.du_max = fmax(sum.du_max, r.du_max);
    sum.nfactor += r.nfactor;
    /* the step's own ratio_before is the true one (coupled forces current): stop once a
     * state was in equilibrium, or the step did not gain (contacts opening: the dynamics'
     * business) */
    if (k > 0 && (r.ratio_before <= ratio || r.ratio_before > 0.5 * sum.ratio_after))
      break;
    sum.ratio_after = r.ratio_before;
  }
  doline_log_set_level(level);
  if (rc || (rc = cpl_hybrid_apply_forces(h)))
    return rc;
  if (rep) {
    double ta = sum.t_assemble, tn = sum.t_analyze, tf = sum.t_factorize, ts = sum.t_solve, tp = sum.t_apply;
    *rep = r; /* the last factorisation's counts */
    rep->t_assemble = ta, rep->t_analyze = tn, rep->t_factorize = tf, rep->t_solve = ts, rep->t_apply = tp;
    rep->iterations = k < max_steps ? k + 1 : max_steps;
    rep->nfactor = sum.nfactor;
    rep->ratio_before = first;
    rep->ratio_after = last; /* the last state whose coupled forces were current */
    rep->du_max = sum.du_max;
  }
  return DOLINE_OK;
}
