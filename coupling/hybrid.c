/* The hybrid driver: the switch from walls to the far field, coupled cycling, the time step
 * with the far-field stiffness, the validity guard and the stitched profile
 * (doline/coupling.h, "The hybrid driver"; DESIGN.md section 5). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "doline/coupling.h"
#include "doline/dem_measure.h"
#include "doline/io.h"
#include "hybrid_int.h"

void cpl_hybrid_params_default(cpl_hybrid_params *p)
{
  memset(p, 0, sizeof *p);
  p->band_width = 4.0;
  p->support_radius = 0.0;
  p->walls[0] = 0;
  p->walls[1] = 1;
  p->walls[2] = 2;
  p->update_interval = 1;
  p->dt_safety = 0.8;
  p->band_strain_limit = 1e-3;
  p->stop_on_band_damage = 0;
  p->surface_bin = 0.0;
}

void cpl_hybrid_destroy(cpl_hybrid *h)
{
  if (!h)
    return;
  cpl_transfer_destroy(h->tr);
  free(h->cand_ids);
  free(h->cand_xy);
  free(h->cand_forced);
  free(h->band_ids);
  free(h->band_x0);
  free(h->band_mass);
  free(h->fw);
  free(h->fw_tan);
  free(h->ubuf);
  free(h->fbuf);
  free(h->upoly);
  free(h->fpoly);
  free(h->uop);
  free(h->fop);
  free(h->tx);
  free(h->ty);
  free(h->surf_ids);
  free(h->surf_x0);
  free(h->surf_top0);
  free(h->uI_ref);
  free(h->band_sorted);
  free(h->band_gone);
  free(h->esc_buf);
  cpl_hybrid_static_forget(h);
  free(h);
}

/* Distance from (x, y) to the U-shaped interface of the patch. */
static double iface_dist(const bem_ground *gd, double x, double y)
{
  double x0 = gd->patch_x0, x1 = gd->patch_x1, y0 = gd->patch_y0;
  double yc = y > 0.0 ? 0.0 : (y < y0 ? y0 : y), xc = x < x0 ? x0 : (x > x1 ? x1 : x);
  double dl = hypot(x - x0, y - yc), dr = hypot(x - x1, y - yc), db = hypot(x - xc, y - y0);
  return fmin(dl, fmin(dr, db));
}

/* du_I in polyline and operator order from the current band positions. */
static int interface_disp(cpl_hybrid *h)
{
  int rc = DOLINE_OK;
  if (h->n_band_gone == 0) {
    rc = dem_get_field(h->sim, DEM_X, (int)h->n_band, h->band_ids, h->tx);
    if (!rc)
      rc = dem_get_field(h->sim, DEM_Y, (int)h->n_band, h->band_ids, h->ty);
  } else {
    /* a band particle that left the patch is gone: it moves no interface node (u = 0) */
    for (size_t b = 0; b < h->n_band && !rc; b++) {
      dem_particle p = {0};
      if (!h->band_gone[b])
        rc = dem_particle_get(h->sim, h->band_ids[b], &p);
      h->tx[b] = h->band_gone[b] ? h->band_x0[2 * b] : p.x;
      h->ty[b] = h->band_gone[b] ? h->band_x0[2 * b + 1] : p.y;
    }
  }
  if (rc)
    return doline_error_prefix(rc, "hybrid: band particles: ");
  for (size_t b = 0; b < h->n_band; b++) {
    h->ubuf[2 * h->band[b]] = h->tx[b] - h->band_x0[2 * b];
    h->ubuf[2 * h->band[b] + 1] = h->ty[b] - h->band_x0[2 * b + 1];
  }
  cpl_transfer_gather(h->tr, h->ubuf, h->upoly);
  for (size_t k = 0; k < h->m; k++) {
    h->uop[2 * h->order[k]] = h->upoly[2 * k];
    h->uop[2 * h->order[k] + 1] = h->upoly[2 * k + 1];
  }
  return DOLINE_OK;
}

/* fbuf (band entries) = P^T (-K P u), u given in polyline order in upoly. */
void cpl_hybrid_farfield_forces(cpl_hybrid *h)
{
  const double alpha = -1.0, beta = 0.0;
  const int one = 1;
  for (size_t k = 0; k < h->m; k++) {
    h->uop[2 * h->order[k]] = h->upoly[2 * k];
    h->uop[2 * h->order[k] + 1] = h->upoly[2 * k + 1];
  }
  /* K is symmetrised (bem/operator.c): dsymv reads half of it, and this product is memory-bound
   * (766 dofs: 4.7 MB per step; 443 vs 585 us for dgemv, session 10). */
  dsymv_("L", &h->n, &alpha, h->K, &h->n, h->uop, &one, &beta, h->fop, &one);
  for (size_t k = 0; k < h->m; k++) {
    h->fpoly[2 * k] = h->fop[2 * h->order[k]];
    h->fpoly[2 * k + 1] = h->fop[2 * h->order[k] + 1];
  }
  for (size_t b = 0; b < h->n_band; b++)
    h->fbuf[2 * h->band[b]] = h->fbuf[2 * h->band[b] + 1] = 0.0;
  cpl_transfer_scatter_add(h->tr, h->fpoly, h->fbuf);
}

/* Largest |d(du_I)/ds| between neighbouring interface nodes (polyline order). */
static double band_strain(const cpl_hybrid *h)
{
  double e = 0.0;
  for (size_t k = 0; k + 1 < h->m; k++) {
    double ds = hypot(h->poly[2 * k + 2] - h->poly[2 * k], h->poly[2 * k + 3] - h->poly[2 * k + 1]);
    if (ds <= 0.0)
      continue;
    double du = hypot(h->upoly[2 * k + 2] - h->upoly[2 * k], h->upoly[2 * k + 3] - h->upoly[2 * k + 1]);
    e = fmax(e, du / ds);
  }
  return e;
}

/* Applies F_w - P^T K P du to every band particle; checks the band strain. */
int cpl_hybrid_apply_forces(cpl_hybrid *h)
{
  double t0 = doline_clock_seconds();
  int rc = interface_disp(h);
  if (rc)
    return rc;
  cpl_hybrid_farfield_forces(h);
  for (size_t b = 0; b < h->n_band && !rc; b++) {
    const double *f = h->fbuf + 2 * h->band[b], *w = h->fw + 3 * b;
    if (!h->band_gone[b])
      rc = dem_particle_apply(h->sim, h->band_ids[b], w[0] + f[0], w[1] + f[1], w[2]);
  }
  h->t_force += doline_clock_seconds() - t0;
  if (rc)
    return rc;
  double e = band_strain(h);
  h->strain_max = fmax(h->strain_max, e);
  if (e > h->par.band_strain_limit) {
    if (!h->strain_over) {
      h->strain_events++;
      doline_log_warn("hybrid: band strain %.3g above the limit %.3g at step %lld: the far field is linear "
                      "elastic, the patch may be too small", e, h->par.band_strain_limit,
                      (long long)dem_step(h->sim));
      h->strain_over = 1;
      if (h->par.stop_on_band_damage)
        return doline_error(DOLINE_ERANGE, "hybrid: band strain %.3g above the limit %.3g (stop_on_band_damage)",
                            e, h->par.band_strain_limit);
    }
  } else {
    h->strain_over = 0;
  }
  return DOLINE_OK;
}

/* Particles that have left the DEM patch: a centre more than half its radius below the
 * patch's bottom or beyond its sides (a disk rolled off the surface at an edge, or one that
 * slipped through a broken band). The far field is a continuum with no particles, so nothing
 * holds such a disk: it falls for ever, and moving metres per step it forces a neighbour
 * rebuild of the whole box every step (alluvium at 40 m: 516 disks km below the patch, the
 * rebuild 81 % of the time). They are deleted and counted.
 * Band particles too: the transfer's linear fit extrapolates to the interface, so its weight
 * changes sign about 1 m into the band, and a band particle near there is held by next to
 * nothing (a hexagonal band: sum_i P_ij 0.70, 0.15, -0.10 for the rows at 0.32, 0.87 and
 * 1.43 m; bench/RESULTS.md, session 13). Alluvium at 40 m: 65 band particles down to y = -373 m,
 * pulled down by up to 4 x their weight (the node forces of the other band particles through
 * their tiny weights), their displacements fed into the interface nodes. A deleted band
 * particle is marked gone: it moves no node (u = 0) and gets no force. */
#define CPL_ESCAPE_EVERY 1000 /* coupled steps between checks: a disk falls 0.2 m from rest in 1000 */
static int cmp_first_int(const void *a, const void *b)
{
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

static int remove_escaped(cpl_hybrid *h)
{
  const bem_ground *gd = cpl_farfield_ground(h->ff);
  int n = dem_particle_count(h->sim);
  if (n <= 0)
    return DOLINE_OK;
  if (!h->band_sorted) {
    if (!(h->band_sorted = malloc((2 * h->n_band + 1) * sizeof *h->band_sorted)))
      return doline_error(DOLINE_ENOMEM, "hybrid: no memory for the band IDs");
    for (size_t b = 0; b < h->n_band; b++) {
      h->band_sorted[2 * b] = h->band_ids[b];
      h->band_sorted[2 * b + 1] = (int)b;
    }
    qsort(h->band_sorted, h->n_band, 2 * sizeof *h->band_sorted, cmp_first_int);
  }
  if ((size_t)n > h->esc_cap) {
    void *p = realloc(h->esc_buf, (size_t)n * (3 * sizeof(double) + sizeof(int)));
    if (!p)
      return doline_error(DOLINE_ENOMEM, "hybrid: no memory for the escape check of %d particles", n);
    h->esc_buf = p;
    h->esc_cap = (size_t)n;
  }
  double *x = h->esc_buf, *y = x + n, *r = y + n;
  int *ids = (int *)(r + n);
  int rc = dem_get_field(h->sim, DEM_X, n, NULL, x);
  if (!rc)
    rc = dem_get_field(h->sim, DEM_Y, n, NULL, y);
  if (!rc)
    rc = dem_get_field(h->sim, DEM_RADIUS, n, NULL, r);
  if (!rc)
    rc = dem_particle_ids(h->sim, ids);
  if (rc)
    return doline_error_prefix(rc, "hybrid: escape check: ");
  int k = 0, below = 0, band = 0;
  for (int i = 0; i < n; i++) {
    double m = 0.5 * r[i];
    if (y[i] < gd->patch_y0 - m || x[i] < gd->patch_x0 - m || x[i] > gd->patch_x1 + m) {
      below += y[i] < gd->patch_y0 - m;
      ids[k++] = ids[i]; /* k <= i: the IDs to delete overwrite the ones already read */
    }
  }
  if (k == 0)
    return DOLINE_OK;
  if ((rc = dem_particles_delete(h->sim, k, ids)))
    return doline_error_prefix(rc, "hybrid: deleting the particles that left the patch: ");
  for (int i = 0; i < k; i++) { /* deleted: the band ones are gone */
    const int *e = bsearch(&ids[i], h->band_sorted, h->n_band, 2 * sizeof *h->band_sorted, cmp_first_int);
    if (e) {
      h->band_gone[e[1]] = 1;
      band++;
    }
  }
  h->n_escaped += k;
  h->n_band_gone += band;
  if (band) /* the static solve's block names them: built again without them when next asked */
    cpl_hybrid_static_forget(h);
  doline_log_warn("hybrid: %d particle(s) left the DEM patch by step %lld (%d below its bottom, %d beyond its "
                  "sides; %d of the interface band) and were deleted, %d since the switch (%d of the band): the far "
                  "field cannot hold them; the patch is too small for this case",
                  k, (long long)h->steps, below, k - below, band, h->n_escaped, h->n_band_gone);
  return DOLINE_OK;
}

/* Bond breaks since the last check: those inside the band are the guard's business. */
static int check_breaks(cpl_hybrid *h)
{
  int nb = dem_breaks_count(h->sim);
  if (nb <= h->nbreak_seen)
    return DOLINE_OK;
  /* a driver may have let records go (dem_breaks_forget) only after a cycle, which checks */
  int from = h->nbreak_seen > dem_breaks_first(h->sim) ? h->nbreak_seen : dem_breaks_first(h->sim), nnew = 0;
  const dem_break *br = dem_breaks_since(h->sim, from, &nnew);
  const bem_ground *gd = cpl_farfield_ground(h->ff);
  int fresh = 0;
  double bx = 0, by = 0;
  for (int k = 0; k < nnew; k++)
    if (iface_dist(gd, br[k].x, br[k].y) <= h->par.band_width) {
      if (!fresh) {
        bx = br[k].x;
        by = br[k].y;
      }
      fresh++;
    }
  h->nbreak_seen = nb;
  if (!fresh)
    return DOLINE_OK;
  int before = h->band_breaks;
  h->band_breaks += fresh;
  /* one warning at the first break and then once per decade of the count (no flood) */
  int decade = 1;
  while (decade <= before)
    decade *= 10;
  if (before == 0 || h->band_breaks >= decade)
    doline_log_warn("hybrid: %d bond break%s inside the interface band at step %lld (first at (%.3g, %.3g) m), "
                  "%d so far: the far field is linear elastic, the patch may be too small",
                  fresh, fresh > 1 ? "s" : "", (long long)dem_step(h->sim), bx, by, h->band_breaks);
  if (h->par.stop_on_band_damage)
    return doline_error(DOLINE_ERANGE, "hybrid: %d bond break(s) inside the interface band (stop_on_band_damage)",
                        h->band_breaks);
  return DOLINE_OK;
}

void cpl_hybrid_unit_response(cpl_hybrid *h, size_t b, int a)
{
  h->ubuf[2 * h->band[b] + a] = 1.0; /* ubuf is zero elsewhere */
  cpl_transfer_gather(h->tr, h->ubuf, h->upoly);
  h->ubuf[2 * h->band[b] + a] = 0.0;
  cpl_hybrid_farfield_forces(h);
}

/* k_ff per band particle from P^T K P, and the coupled time step. */
static int compute_kff(cpl_hybrid *h)
{
  h->kff_max = h->kdiag_max = 0.0;
  memset(h->ubuf, 0, 2 * h->n_all * sizeof *h->ubuf);
  for (size_t b = 0; b < h->n_band; b++) {
    double rows = 0.0, diag = 0.0;
    for (int a = 0; a < 2; a++) {
      cpl_hybrid_unit_response(h, b, a); /* fbuf = -(P^T K P) e */
      double s = 0.0;
      for (size_t q = 0; q < h->n_band; q++)
        s += fabs(h->fbuf[2 * h->band[q]]) + fabs(h->fbuf[2 * h->band[q] + 1]);
      rows = fmax(rows, s);
      diag = fmax(diag, -h->fbuf[2 * h->band[b] + a]);
    }
    h->kff_max = fmax(h->kff_max, rows / h->band_mass[b]);
    h->kdiag_max = fmax(h->kdiag_max, diag / h->band_mass[b]);
  }
  return DOLINE_OK;
}

/* A force held for N steps integrates the far-field spring with the step N dt: explicit
 * stability needs N dt sqrt(k_ff / m) < 2, with the safety s as for dt. strict: refuse a larger
 * interval; otherwise (the step has changed since) clamp it with a warning. */
static int check_interval(cpl_hybrid *h, int strict)
{
  if (!(h->kff_max > 0)) {
    h->max_interval = h->par.update_interval;
    return DOLINE_OK;
  }
  double nmax = 2.0 * h->par.dt_safety / (h->dt * sqrt(h->kff_max));
  h->max_interval = nmax < 1 ? 1 : (nmax > 1e6 ? 1000000 : (int)floor(nmax));
  if (h->par.update_interval <= h->max_interval)
    return DOLINE_OK;
  if (strict)
    return doline_error(DOLINE_ERANGE, "cpl_hybrid_create: update_interval %d steps is unstable: the far-field "
                        "force may be held for at most %d steps (2 s / (dt sqrt(max k_ff/m)))",
                        h->par.update_interval, h->max_interval);
  doline_log_warn("hybrid: update_interval %d lowered to %d steps (stability with the step %g s)",
                  h->par.update_interval, h->max_interval, h->dt);
  h->par.update_interval = h->max_interval;
  return DOLINE_OK;
}

int cpl_hybrid_update_timestep(cpl_hybrid *h)
{
  int rc = dem_set_timestep(h->sim, 0.0);
  double dt = 0.0;
  if (!rc)
    rc = dem_timestep(h->sim, &dt);
  if (rc) { /* back on the coupled step in force: the engine's own ignores the far field */
    if (h->dt > 0.0)
      dem_set_timestep(h->sim, h->dt);
    return rc;
  }
  h->dt_dem = dt;
  double s = h->par.dt_safety;
  h->dt = 1.0 / sqrt(1.0 / (dt * dt) + h->kff_max / (s * s));
  rc = dem_set_timestep(h->sim, h->dt);
  if (!rc && h->max_interval > 0)
    rc = check_interval(h, 0);
  return rc;
}

/* Every contact of the sim in *out (malloc'ed; *n of them). */
static int get_contacts(cpl_hybrid *h, dem_contact_info **out, int *n)
{
  int cap = 8 * (int)h->n_all + 64, rc;
  dem_contact_info *ci = NULL;
  *out = NULL;
  for (;;) {
    ci = malloc((size_t)cap * sizeof *ci);
    if (!ci)
      return doline_error(DOLINE_ENOMEM, "hybrid: no memory for %d contacts", cap);
    rc = dem_contacts_get(h->sim, ci, cap, n);
    if (rc != DOLINE_ERANGE)
      break;
    free(ci);
    cap *= 2;
  }
  if (rc) {
    free(ci);
    return rc;
  }
  *out = ci;
  return DOLINE_OK;
}

/* The interface side (0 left, 1 bottom, 2 right) of contact ci, -1 if it is not with an
 * interface wall. */
static int interface_side(const cpl_hybrid *h, const dem_contact_info *ci)
{
  if (ci->id_b >= 0)
    return -1;
  for (int s = 0; s < 3; s++)
    if (h->par.walls[s] == -1 - ci->id_b)
      return s;
  return -1;
}

/* h->cand_forced: the candidates touching an interface wall (idx_of_id: ID -> candidate). */
static int flag_wall_touching(cpl_hybrid *h, const dem_contact_info *ci, int nc, const int *idx_of_id, int max_id)
{
  h->cand_forced = calloc(h->n_all ? h->n_all : 1, 1);
  if (!h->cand_forced)
    return doline_error(DOLINE_ENOMEM, "hybrid: no memory for %zu flags", h->n_all);
  for (int k = 0; k < nc; k++) {
    int id = ci[k].id_a, i = id >= 0 && id < max_id ? idx_of_id[id] : -1;
    if (interface_side(h, &ci[k]) >= 0 && i >= 0)
      h->cand_forced[i] = 1;
  }
  return DOLINE_OK;
}

/* Per-particle wall forces at the switch from the wall contacts ci (idx_of_id: ID -> band index). */
static int record_wall_forces(cpl_hybrid *h, const dem_contact_info *ci, int nc, const int *idx_of_id, int max_id)
{
  int rc = DOLINE_OK;
  double tot[3][2] = {{0}};
  for (int k = 0; k < nc && !rc; k++) {
    int side = interface_side(h, &ci[k]), w = -1 - ci[k].id_b;
    if (side < 0)
      continue;
    int id = ci[k].id_a, bi = id >= 0 && id < max_id ? idx_of_id[id] : -1;
    if (bi < 0) { /* flag_wall_touching put every one in the band */
      rc = doline_error(DOLINE_EINVAL, "hybrid: particle %d touches interface wall %d but is not in the band", id, w);
      break;
    }
    double nx = ci[k].nx, ny = ci[k].ny, tx = -ny, ty = nx;
    /* force on the particle: -(fn n + fs t); moment -l fs with l = r - overlap / 2 */
    dem_particle p;
    dem_wall wl;
    rc = dem_particle_get(h->sim, id, &p);
    if (!rc)
      rc = dem_wall_get(h->sim, w, &wl);
    if (rc)
      break;
    double ex = wl.x1 - wl.x0, ey = wl.y1 - wl.y0;
    double t = ((p.x - wl.x0) * ex + (p.y - wl.y0) * ey) / (ex * ex + ey * ey);
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    double d = hypot(wl.x0 + t * ex - p.x, wl.y0 + t * ey - p.y), l = p.r - 0.5 * (p.r - d);
    double *f = h->fw + 3 * bi, *ft = h->fw_tan + 3 * bi;
    f[0] += -(ci[k].fn * nx + ci[k].fs * tx);
    f[1] += -(ci[k].fn * ny + ci[k].fs * ty);
    f[2] += -l * ci[k].fs;
    ft[0] += -ci[k].fs * tx;
    ft[1] += -ci[k].fs * ty;
    ft[2] += -l * ci[k].fs;
    tot[side][0] += -(ci[k].fn * nx + ci[k].fs * tx);
    tot[side][1] += -(ci[k].fn * ny + ci[k].fs * ty);
  }
  if (rc)
    return rc;
  h->wall_mismatch = 0.0;
  for (int s = 0; s < 3; s++) {
    double fx, fy;
    if ((rc = dem_wall_force(h->sim, h->par.walls[s], &fx, &fy)))
      return rc;
    h->wall_force[s][0] = -fx;
    h->wall_force[s][1] = -fy;
    h->wall_mismatch += hypot(tot[s][0] + fx, tot[s][1] + fy);
  }
  return DOLINE_OK;
}

/* Geostatic far-field load f0 summed per interface side (diagnostic: compare with the walls). */
static void f0_resultants(cpl_hybrid *h)
{
  const bem_ground *gd = cpl_farfield_ground(h->ff);
  const bem_operator *op = cpl_farfield_operator(h->ff);
  const double *f0 = bem_operator_load(op), *xy = bem_operator_nodes(op);
  double tol = 1e-6 * gd->width;
  memset(h->f0_res, 0, sizeof h->f0_res);
  for (size_t i = 0; i < h->m; i++) {
    int s = fabs(xy[2 * i] - gd->patch_x0) < tol && xy[2 * i + 1] > gd->patch_y0 + tol   ? 0
            : fabs(xy[2 * i] - gd->patch_x1) < tol && xy[2 * i + 1] > gd->patch_y0 + tol ? 2
                                                                                          : 1;
    h->f0_res[s][0] += f0[2 * i];
    h->f0_res[s][1] += f0[2 * i + 1];
  }
}

/* DEM surface particles: the highest particle top in each bin across the patch, among the
 * bonded particles where the bin has any (a loose grain on a bonded ground can roll by
 * millimetres: dem_tracker_create_surface has the same rule). Not dem_tracker_create_surface:
 * this one drops a bin whose top particle sits in a hollow (below a neighbour bin's), and a tie
 * goes to the first in storage order, not the lower ID; merging the two would change which
 * particles every hybrid run so far has tracked. */
static int pick_surface(cpl_hybrid *h, const int *ids, const double *xy, const double *r, const int *nbond)
{
  const bem_ground *gd = cpl_farfield_ground(h->ff);
  double rmax = 0.0;
  for (size_t i = 0; i < h->n_all; i++)
    rmax = fmax(rmax, r[i]);
  double bin = h->par.surface_bin > 0 ? h->par.surface_bin : 2.0 * rmax;
  size_t nb = (size_t)ceil((gd->patch_x1 - gd->patch_x0) / bin);
  int *best = malloc((nb ? nb : 1) * sizeof *best);
  h->surf_ids = malloc((nb ? nb : 1) * sizeof *h->surf_ids);
  h->surf_x0 = malloc(2 * (nb ? nb : 1) * sizeof *h->surf_x0);
  h->surf_top0 = malloc((nb ? nb : 1) * sizeof *h->surf_top0);
  if (!best || !h->surf_ids || !h->surf_x0 || !h->surf_top0) {
    free(best);
    return doline_error(DOLINE_ENOMEM, "hybrid: no memory for the surface particles");
  }
  for (size_t b = 0; b < nb; b++)
    best[b] = -1;
  for (size_t i = 0; i < h->n_all; i++) {
    double x = xy[2 * i];
    if (x < gd->patch_x0 || x > gd->patch_x1)
      continue;
    size_t b = (size_t)((x - gd->patch_x0) / bin);
    b = b >= nb ? nb - 1 : b;
    const int this_bonded = nbond[i] > 0, best_bonded = best[b] >= 0 && nbond[best[b]] > 0;
    if (best_bonded && !this_bonded)
      continue;
    if (best[b] < 0 || (this_bonded && !best_bonded) || xy[2 * i + 1] + r[i] > xy[2 * best[b] + 1] + r[best[b]])
      best[b] = (int)i;
  }
  /* a bin's highest particle sitting more than its radius below a neighbour bin's one that
   * overlaps it horizontally is in a hollow of the surface (e.g. a lattice's lower row seen
   * through a bin without a top-row disk), not on it */
  h->n_surf = 0;
  for (size_t b = 0; b < nb; b++) {
    int i = best[b];
    if (i < 0)
      continue;
    int hollow = 0;
    for (int nbh = -1; nbh <= 1; nbh += 2) {
      long c = (long)b + nbh;
      if (c < 0 || c >= (long)nb || best[c] < 0)
        continue;
      int j = best[c];
      if (fabs(xy[2 * j] - xy[2 * i]) < r[i] + r[j] && xy[2 * j + 1] - xy[2 * i + 1] > r[i])
        hollow = 1;
    }
    if (hollow)
      continue;
    h->surf_ids[h->n_surf] = ids[i];
    h->surf_x0[2 * h->n_surf] = xy[2 * i];
    h->surf_x0[2 * h->n_surf + 1] = xy[2 * i + 1];
    h->n_surf++;
  }
  free(best);
  return cpl_hybrid_surface_tops(h, h->surf_top0);
}

/* Takes the interface walls out of play (see coupling.h): frictionless, slid along their own
 * line in one step, with the recorded tangential force applied for that step. For that one
 * step the materials' viscous dashpots are switched off (and restored after): a particle
 * touching a wall's end sees the slide partly as normal velocity, which a dashpot would turn
 * into a spurious impulse; everything else is at rest, so the dashpots have nothing to do. */
#define CPL_MAX_MAT 256
static int remove_walls(cpl_hybrid *h)
{
  const bem_ground *gd = cpl_farfield_ground(h->ff);
  double span = (gd->patch_x1 - gd->patch_x0) - gd->patch_y0;
  dem_material mats[CPL_MAX_MAT];
  int nmat = 0, rc = DOLINE_OK;
  while (nmat < CPL_MAX_MAT && dem_material_get(h->sim, nmat, &mats[nmat]) == DOLINE_OK)
    nmat++;
  doline_error_clear();
  for (int k = 0; k < nmat && !rc; k++) {
    dem_material q = mats[k];
    q.damp_n = q.damp_s = 0.0;
    rc = dem_material_set(h->sim, k, &q);
  }
  for (int s = 0; s < 3 && !rc; s++) {
    dem_wall wl;
    int w = h->par.walls[s];
    rc = dem_wall_get(h->sim, w, &wl);
    if (rc)
      break;
    double ex = wl.x1 - wl.x0, ey = wl.y1 - wl.y0, L = hypot(ex, ey), shift = L + 2.0 * span;
    rc = dem_wall_set_friction(h->sim, w, 0.0);
    if (!rc)
      rc = dem_wall_set_velocity(h->sim, w, ex / L * shift / h->dt, ey / L * shift / h->dt);
  }
  for (size_t b = 0; b < h->n_band && !rc; b++) {
    const double *t = h->fw_tan + 3 * b;
    rc = dem_particle_apply(h->sim, h->band_ids[b], t[0], t[1], t[2]);
  }
  if (!rc)
    rc = dem_cycle(h->sim, 1);
  /* at rest and unloaded again, also after an error (coupling.h: the sim is left after the
   * step, not with walls flying off) */
  for (int s = 0; s < 3; s++) {
    int r2 = dem_wall_set_velocity(h->sim, h->par.walls[s], 0.0, 0.0);
    rc = rc ? rc : r2;
  }
  for (size_t b = 0; rc && b < h->n_band; b++)
    dem_particle_apply(h->sim, h->band_ids[b], 0.0, 0.0, 0.0);
  for (int k = 0; k < nmat; k++) {
    int r2 = dem_material_set(h->sim, k, &mats[k]);
    rc = rc ? rc : r2;
  }
  return rc;
}

cpl_hybrid *cpl_hybrid_alloc(dem_sim *sim, cpl_farfield *ff, const cpl_hybrid_params *p)
{
  cpl_hybrid *h = calloc(1, sizeof *h);
  if (!h) {
    doline_error(DOLINE_ENOMEM, "hybrid: no memory");
    return NULL;
  }
  h->sim = sim;
  h->ff = ff;
  h->par = *p;
  const bem_operator *op = cpl_farfield_operator(ff);
  h->K = bem_operator_K(op);
  h->n = (int)bem_operator_size(op);
  h->m = cpl_farfield_node_count(ff);
  h->poly = cpl_farfield_polyline(ff);
  h->order = cpl_farfield_polyline_order(ff);
  return h;
}

int cpl_hybrid_setup_band(cpl_hybrid *h, int allow_missing)
{
  cpl_transfer_params tp = {h->par.band_width, h->par.support_radius, h->cand_forced};
  int rc = cpl_transfer_create(h->poly, h->m, h->cand_xy, h->n_all, &tp, &h->tr);
  if (rc)
    return rc;
  h->n_band = cpl_transfer_band_count(h->tr);
  h->band = cpl_transfer_band_indices(h->tr);
  size_t nb = h->n_band ? h->n_band : 1, m2 = 2 * h->m;
  h->band_ids = malloc(nb * sizeof *h->band_ids);
  h->band_x0 = malloc(2 * nb * sizeof *h->band_x0);
  h->band_mass = malloc(nb * sizeof *h->band_mass);
  h->fw = calloc(3 * nb, sizeof *h->fw);
  h->fw_tan = calloc(3 * nb, sizeof *h->fw_tan);
  h->ubuf = calloc(2 * h->n_all, sizeof *h->ubuf);
  h->fbuf = calloc(2 * h->n_all, sizeof *h->fbuf);
  h->upoly = calloc(m2, sizeof(double));
  h->fpoly = calloc(m2, sizeof(double));
  h->uop = calloc(m2, sizeof(double));
  h->fop = calloc(m2, sizeof(double));
  h->tx = malloc(nb * sizeof(double));
  h->ty = malloc(nb * sizeof(double));
  h->band_gone = calloc(nb, 1);
  if (!h->band_ids || !h->band_x0 || !h->band_mass || !h->fw || !h->fw_tan || !h->ubuf || !h->fbuf || !h->upoly ||
      !h->fpoly || !h->uop || !h->fop || !h->tx || !h->ty || !h->band_gone)
    return doline_error(DOLINE_ENOMEM, "hybrid: no memory for %zu band particles", h->n_band);
  for (size_t b = 0; b < h->n_band; b++) {
    size_t i = h->band[b];
    h->band_ids[b] = h->cand_ids[i];
    h->band_x0[2 * b] = h->cand_xy[2 * i];
    h->band_x0[2 * b + 1] = h->cand_xy[2 * i + 1];
  }
  rc = dem_get_field(h->sim, DEM_MASS, (int)h->n_band, h->band_ids, h->band_mass);
  if (rc == DOLINE_EINVAL && allow_missing) {
    /* a restored state whose band particles partly left the patch: their masses are NAN
     * (never used: gone), the others one by one; the state's gone list must name exactly them */
    doline_error_clear();
    rc = DOLINE_OK;
    for (size_t b = 0; b < h->n_band && !rc; b++) {
      double m = NAN;
      dem_particle p;
      if (dem_particle_get(h->sim, h->band_ids[b], &p) == DOLINE_OK)
        rc = dem_get_field(h->sim, DEM_MASS, 1, &h->band_ids[b], &m);
      else
        doline_error_clear();
      h->band_mass[b] = m;
    }
  }
  return rc ? doline_error_prefix(rc, "hybrid: band particles: ") : DOLINE_OK;
}

int cpl_hybrid_create(dem_sim *sim, cpl_farfield *ff, const cpl_hybrid_params *p, cpl_hybrid **out)
{
  if (!sim || !ff || !p || !out)
    return doline_error(DOLINE_EINVAL, "cpl_hybrid_create: NULL argument");
  *out = NULL;
  if (!(p->band_width > 0) || p->update_interval < 1 || !(p->dt_safety > 0 && p->dt_safety <= 1) ||
      !(p->band_strain_limit > 0))
    return doline_error(DOLINE_ERANGE, "cpl_hybrid_create: band_width %g m > 0, update_interval %d >= 1, dt_safety "
                        "%g in (0, 1] and band_strain_limit %g > 0 required",
                        p->band_width, p->update_interval, p->dt_safety, p->band_strain_limit);
  if (dem_density_scaling(sim))
    return doline_error(DOLINE_EUNSUP, "cpl_hybrid_create: density scaling is not supported (the far-field "
                        "stiffness is not in the scaled masses)");
  cpl_hybrid *h = cpl_hybrid_alloc(sim, ff, p);
  if (!h)
    return doline_error_prefix(DOLINE_ENOMEM, "cpl_hybrid_create: ");
  int np = dem_particle_count(sim), rc = DOLINE_OK;
  size_t n1 = (size_t)(np ? np : 1);
  h->n_all = (size_t)np;
  h->cand_ids = malloc(n1 * sizeof *h->cand_ids);
  h->cand_xy = malloc(2 * n1 * sizeof *h->cand_xy);
  double *tmp = malloc(n1 * sizeof *tmp), *rad = malloc(n1 * sizeof *rad);
  int *idx_of_id = NULL, nc = 0, *nbond = malloc(n1 * sizeof *nbond);
  dem_contact_info *ci = NULL;
  if (!h->cand_ids || !h->cand_xy || !tmp || !rad || !nbond) {
    rc = doline_error(DOLINE_ENOMEM, "cpl_hybrid_create: no memory");
    goto done;
  }
  if ((rc = dem_particle_ids(sim, h->cand_ids)) || (rc = dem_get_field(sim, DEM_X, np, NULL, tmp)))
    goto done;
  for (int i = 0; i < np; i++)
    h->cand_xy[2 * i] = tmp[i];
  if ((rc = dem_get_field(sim, DEM_Y, np, NULL, tmp)) || (rc = dem_get_field(sim, DEM_RADIUS, np, NULL, rad)))
    goto done;
  for (int i = 0; i < np; i++)
    h->cand_xy[2 * i + 1] = tmp[i];
  int max_id = 0;
  for (int i = 0; i < np; i++)
    max_id = h->cand_ids[i] + 1 > max_id ? h->cand_ids[i] + 1 : max_id;
  idx_of_id = malloc((size_t)(max_id ? max_id : 1) * sizeof *idx_of_id);
  if (!idx_of_id) {
    rc = doline_error(DOLINE_ENOMEM, "cpl_hybrid_create: no memory for %d particle IDs", max_id);
    goto done;
  }
  for (int i = 0; i < max_id; i++)
    idx_of_id[i] = -1;
  for (int i = 0; i < np; i++)
    idx_of_id[h->cand_ids[i]] = i;
  if ((rc = get_contacts(h, &ci, &nc)) || (rc = flag_wall_touching(h, ci, nc, idx_of_id, max_id)) ||
      (rc = cpl_hybrid_setup_band(h, 0)))
    goto done;
  for (int i = 0; i < max_id; i++)
    idx_of_id[i] = -1;
  for (size_t b = 0; b < h->n_band; b++)
    idx_of_id[h->band_ids[b]] = (int)b;
  if ((rc = record_wall_forces(h, ci, nc, idx_of_id, max_id)))
    goto done;
  f0_resultants(h);
  if ((rc = dem_particle_bond_counts(sim, np, nbond)) || (rc = pick_surface(h, h->cand_ids, h->cand_xy, rad, nbond)))
    goto done;
  if ((rc = compute_kff(h)) || (rc = cpl_hybrid_update_timestep(h)))
    goto done;
  /* refused before the walls go, so that a failed create leaves the settled state alone */
  if ((rc = check_interval(h, 1)))
    goto done;
  rc = remove_walls(h);
  if (!rc)
    rc = cpl_hybrid_update_timestep(h);
  if (!rc)
    rc = check_interval(h, 0);
  h->nbreak_seen = h->nbreak_switch = dem_breaks_count(sim);
done:
  free(tmp);
  free(rad);
  free(nbond);
  free(idx_of_id);
  free(ci);
  if (rc) {
    cpl_hybrid_destroy(h);
    return rc;
  }
  *out = h;
  return DOLINE_OK;
}

int cpl_hybrid_cycle(cpl_hybrid *h, int64_t nsteps)
{
  if (!h || nsteps < 0)
    return doline_error(DOLINE_EINVAL, "cpl_hybrid_cycle: need a hybrid and nsteps >= 0");
  int64_t done = 0;
  while (done < nsteps) {
    int64_t chunk = nsteps - done < h->par.update_interval ? nsteps - done : h->par.update_interval;
    int rc = cpl_hybrid_apply_forces(h);
    if (rc)
      return rc;
    double t0 = doline_clock_seconds();
    /* the solve ratio is that of the call's last step: the chunks before it skip its sums */
    rc = done + chunk < nsteps ? dem_cycle_no_ratio(h->sim, chunk) : dem_cycle(h->sim, chunk);
    h->t_dem += doline_clock_seconds() - t0;
    if (rc)
      return rc;
    done += chunk;
    h->steps += chunk;
    if ((rc = check_breaks(h)))
      return rc;
    if (h->steps / CPL_ESCAPE_EVERY != (h->steps - chunk) / CPL_ESCAPE_EVERY && (rc = remove_escaped(h)))
      return rc;
  }
  return DOLINE_OK;
}

int cpl_hybrid_cycle_to_equilibrium(cpl_hybrid *h, double target, int64_t max_steps, double *ratio)
{
  if (!h || !(target > 0.0) || max_steps < 0)
    return doline_error(DOLINE_EINVAL, "cpl_hybrid_cycle_to_equilibrium: ratio target %g must be > 0, step cap "
                        "%lld >= 0", target, (long long)max_steps);
  int64_t done = 0;
  const int64_t every = h->par.update_interval > 10 ? h->par.update_interval : 10;
  while (done < max_steps) {
    int64_t chunk = max_steps - done < every ? max_steps - done : every;
    int rc = cpl_hybrid_cycle(h, chunk);
    if (rc)
      return rc;
    done += chunk;
    double r = dem_solve_ratio(h->sim);
    if (r <= target) {
      if (ratio)
        *ratio = r;
      return DOLINE_OK;
    }
  }
  double r = dem_solve_ratio(h->sim);
  if (ratio)
    *ratio = r;
  return doline_error(DOLINE_ENOCONV, "hybrid: solve ratio %.3g above %.3g after %lld coupled steps", r, target,
                      (long long)max_steps);
}

int cpl_hybrid_set_guard(cpl_hybrid *h, double band_strain_limit, int stop_on_band_damage)
{
  if (!h || !(band_strain_limit > 0))
    return doline_error(DOLINE_EINVAL, "cpl_hybrid_set_guard: band strain limit %g must be > 0", band_strain_limit);
  h->par.band_strain_limit = band_strain_limit;
  h->par.stop_on_band_damage = stop_on_band_damage != 0;
  h->strain_over = 0;
  return DOLINE_OK;
}

int cpl_hybrid_get_info(const cpl_hybrid *h, cpl_hybrid_info *info)
{
  if (!h || !info)
    return doline_error(DOLINE_EINVAL, "cpl_hybrid_get_info: NULL argument");
  memset(info, 0, sizeof *info);
  info->n_band = h->n_band;
  info->n_band_forced = h->tr ? cpl_transfer_forced_count(h->tr) : 0;
  info->n_nodes = h->m;
  info->n_dofs = (size_t)h->n;
  info->n_surface = h->n_surf;
  info->n_support_grown = h->tr ? cpl_transfer_support_growth(h->tr, &info->support_growth_max) : 0;
  if (!h->tr)
    info->support_growth_max = 1.0;
  info->dt_dem = h->dt_dem;
  info->dt = h->dt;
  info->kff_max_over_m = h->kff_max;
  info->kdiag_max_over_m = h->kdiag_max;
  info->wall_force_mismatch = h->wall_mismatch;
  memcpy(info->wall_force, h->wall_force, sizeof h->wall_force);
  memcpy(info->f0_resultant, h->f0_res, sizeof h->f0_res);
  info->steps = h->steps;
  info->band_breaks = h->band_breaks;
  info->patch_breaks = dem_breaks_count(h->sim) - h->nbreak_switch;
  info->strain_events = h->strain_events;
  info->band_strain_max = h->strain_max;
  info->n_escaped = h->n_escaped;
  info->n_band_lost = h->n_band_gone;
  info->t_force = h->t_force;
  info->t_dem = h->t_dem;
  info->max_interval = h->max_interval;
  info->n_static_block = h->n_extra;
  info->t_static_block = h->t_extra;
  return DOLINE_OK;
}

int cpl_hybrid_interface_displacement(const cpl_hybrid *h, double *u_I)
{
  if (!h || !u_I)
    return doline_error(DOLINE_EINVAL, "cpl_hybrid_interface_displacement: NULL argument");
  int rc = interface_disp((cpl_hybrid *)h);
  if (rc)
    return rc;
  memcpy(u_I, h->uop, (size_t)h->n * sizeof *u_I);
  return DOLINE_OK;
}

static int cmp_dbl(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int cpl_hybrid_profile(cpl_hybrid *h, const double *x_out, size_t n_out, double window, double *u_out,
                       double edge_jump[2])
{
  if (!h || (n_out && (!x_out || !u_out)))
    return doline_error(DOLINE_EINVAL, "cpl_hybrid_profile: NULL argument");
  const bem_ground *gd = cpl_farfield_ground(h->ff);
  double *dx = malloc((h->n_surf + 1) * sizeof *dx), *du = malloc(2 * (h->n_surf + 1) * sizeof *du);
  double *bx = malloc((n_out + 2) * sizeof *bx), *bu = malloc(2 * (n_out + 2) * sizeof *bu);
  double *uI = malloc((size_t)h->n * sizeof *uI), *top = NULL;
  int rc = DOLINE_OK;
  if (!dx || !du || !bx || !bu || !uI) {
    rc = doline_error(DOLINE_ENOMEM, "cpl_hybrid_profile: no memory");
    goto done;
  }
  /* A surface particle deleted since the reference (it fell into the growing zone) gives uy
   * from the deformed free surface: the ground height above its reference x now minus then
   * (dem_surface_height). Its ux is unknown (NAN, skipped by the stitch), and so is its uy
   * where no ground is left above its x; it still counts as a sample, so that the stitch
   * reports a window too narrow only when it is. */
  size_t nd = 0;
  for (size_t k = 0; k < h->n_surf; k++) {
    dem_particle p;
    dx[nd] = h->surf_x0[2 * k];
    if (dem_particle_get(h->sim, h->surf_ids[k], &p) != DOLINE_OK) {
      doline_error_clear();
      if (!top) {
        if (!(top = malloc((h->n_surf + 1) * sizeof *top))) {
          rc = doline_error(DOLINE_ENOMEM, "cpl_hybrid_profile: no memory");
          goto done;
        }
        if ((rc = cpl_hybrid_surface_tops(h, top)))
          goto done;
      }
      du[2 * nd] = NAN;
      du[2 * nd + 1] = top[k] - h->surf_top0[k];
      nd++;
      continue;
    }
    du[2 * nd] = p.x - h->surf_x0[2 * k];
    du[2 * nd + 1] = p.y - h->surf_x0[2 * k + 1];
    nd++;
  }
  size_t nb = 0;
  bx[nb++] = gd->patch_x0;
  bx[nb++] = gd->patch_x1;
  for (size_t i = 0; i < n_out; i++)
    if (x_out[i] < gd->patch_x0 || x_out[i] > gd->patch_x1)
      bx[nb++] = x_out[i];
  qsort(bx, nb, sizeof *bx, cmp_dbl);
  if ((rc = cpl_hybrid_interface_displacement(h, uI)))
    goto done;
  if (h->uI_ref) /* the far field is linear in u_I: its surface motion since the reference */
    for (int k = 0; k < h->n; k++)
      uI[k] -= h->uI_ref[k];
  if ((rc = cpl_farfield_surface(h->ff, uI, bx, nb, bu)))
    goto done;
  cpl_profile_input in = {dx, du, nd, bx, bu, nb, gd->patch_x0, gd->patch_x1, window};
  rc = cpl_profile_stitch(&in, x_out, n_out, u_out, edge_jump);
done:
  free(top);
  free(dx);
  free(du);
  free(bx);
  free(bu);
  free(uI);
  return rc;
}

int cpl_hybrid_profile_reset(cpl_hybrid *h)
{
  if (!h)
    return doline_error(DOLINE_EINVAL, "cpl_hybrid_profile_reset: NULL argument");
  if (!h->uI_ref && !(h->uI_ref = malloc((size_t)(h->n ? h->n : 1) * sizeof *h->uI_ref)))
    return doline_error(DOLINE_ENOMEM, "cpl_hybrid_profile_reset: no memory");
  int rc = cpl_hybrid_interface_displacement(h, h->uI_ref);
  if (rc)
    return rc;
  size_t k = 0;
  for (size_t i = 0; i < h->n_surf; i++) {
    dem_particle p;
    if (dem_particle_get(h->sim, h->surf_ids[i], &p) != DOLINE_OK) { /* deleted: drop it */
      doline_error_clear();
      continue;
    }
    h->surf_ids[k] = h->surf_ids[i];
    h->surf_x0[2 * k] = p.x;
    h->surf_x0[2 * k + 1] = p.y;
    k++;
  }
  h->n_surf = k;
  return cpl_hybrid_surface_tops(h, h->surf_top0);
}

int cpl_hybrid_surface_tops(const cpl_hybrid *h, double *top)
{
  double *xs = malloc((h->n_surf + 1) * sizeof *xs);
  if (!xs)
    return doline_error(DOLINE_ENOMEM, "hybrid: no memory for the surface heights");
  for (size_t k = 0; k < h->n_surf; k++)
    xs[k] = h->surf_x0[2 * k];
  int rc = dem_surface_height(h->sim, h->n_surf, xs, top);
  free(xs);
  return rc;
}
