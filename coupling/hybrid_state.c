/* The hybrid driver's state as a checkpoint blob and back (doline/coupling.h,
 * cpl_hybrid_pack / cpl_hybrid_restore; issue 9: a hybrid run resumed in its rounds).
 *
 * Layout (native byte order, no padding): the 8-byte tag, then the counts (int32 n, uint64
 * m, n_all, n_band, n_surf, int32 has_uI_ref), the parameters field by field, the switch-time
 * candidates (n_all int32 IDs, 2 n_all positions; then, from tag 003 on, the wall-touching ones:
 * int32 count, that many int32 candidate indices; a 002 state has none), fw and fw_tan (3 n_band
 * each), the surface particles (n_surf int32 IDs, 2 n_surf positions, n_surf ground heights),
 * uI_ref (n, if any), the scalars, then int32 n_escaped and the band particles gone (int32
 * count, that many int32 band indices); a state packed before either ends earlier and reads as
 * none. What follows from these (P, the band, the buffers) is rebuilt by cpl_hybrid_setup_band
 * exactly as at the switch; the masses come from the sim (a gone band particle has none). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "doline/coupling.h"
#include "doline/io.h"
#include "hybrid_int.h"

/* 002: nbreak_switch; 003: the wall-touching candidates (002 still read: it has none) */
static const char TAG[8] = {'D', 'L', 'H', 'Y', 'B', '0', '0', '3'};
static const char TAG_002[8] = {'D', 'L', 'H', 'Y', 'B', '0', '0', '2'};

typedef struct cursor {
  unsigned char *p;       /* write: the blob (NULL: only count) */
  const unsigned char *q; /* read */
  size_t at, size;
  int short_read;
} cursor;

static void put(cursor *c, const void *v, size_t n)
{
  if (c->p && n)
    memcpy(c->p + c->at, v, n);
  c->at += n;
}

static void get(cursor *c, void *v, size_t n)
{
  if (c->short_read || n > c->size - c->at) {
    c->short_read = 1;
    if (n)
      memset(v, 0, n);
    return;
  }
  if (n)
    memcpy(v, c->q + c->at, n);
  c->at += n;
}

static void put_i32(cursor *c, int v)
{
  int32_t x = (int32_t)v;
  put(c, &x, sizeof x);
}

static void put_u64(cursor *c, size_t v)
{
  uint64_t x = (uint64_t)v;
  put(c, &x, sizeof x);
}

static int get_i32(cursor *c)
{
  int32_t x = 0;
  get(c, &x, sizeof x);
  return (int)x;
}

static uint64_t get_u64(cursor *c)
{
  uint64_t x = 0;
  get(c, &x, sizeof x);
  return x;
}

/* The parameters, field by field (the struct's padding stays out of the blob). */
static void put_params(cursor *c, const cpl_hybrid_params *p)
{
  put(c, &p->band_width, sizeof(double));
  put(c, &p->support_radius, sizeof(double));
  for (int k = 0; k < 3; k++)
    put_i32(c, p->walls[k]);
  put_i32(c, p->update_interval);
  put(c, &p->dt_safety, sizeof(double));
  put(c, &p->band_strain_limit, sizeof(double));
  put_i32(c, p->stop_on_band_damage);
  put(c, &p->surface_bin, sizeof(double));
}

static void get_params(cursor *c, cpl_hybrid_params *p)
{
  get(c, &p->band_width, sizeof(double));
  get(c, &p->support_radius, sizeof(double));
  for (int k = 0; k < 3; k++)
    p->walls[k] = get_i32(c);
  p->update_interval = get_i32(c);
  get(c, &p->dt_safety, sizeof(double));
  get(c, &p->band_strain_limit, sizeof(double));
  p->stop_on_band_damage = get_i32(c);
  get(c, &p->surface_bin, sizeof(double));
}

static void put_ids(cursor *c, const int *ids, size_t n)
{
  for (size_t i = 0; i < n; i++)
    put_i32(c, ids[i]);
}

static void get_ids(cursor *c, int *ids, size_t n)
{
  for (size_t i = 0; i < n && !c->short_read; i++)
    ids[i] = get_i32(c);
}

/* The wall-touching candidates (a count, then their indices) into h->cand_forced. */
static int get_forced(cursor *c, cpl_hybrid *h)
{
  int nf = get_i32(c);
  if (c->short_read || nf < 0 || (size_t)nf > h->n_all || (size_t)nf > (c->size - c->at) / 4)
    return doline_error(DOLINE_ECORRUPT, "hybrid state: %d wall-touching particles (of %zu) out of range", nf, h->n_all);
  h->cand_forced = calloc(h->n_all ? h->n_all : 1, 1);
  if (!h->cand_forced)
    return doline_error(DOLINE_ENOMEM, "hybrid state: no memory");
  for (int k = 0; k < nf; k++) {
    int i = get_i32(c);
    if (i < 0 || (size_t)i >= h->n_all || h->cand_forced[i])
      return doline_error(DOLINE_ECORRUPT, "hybrid state: wall-touching particle %d out of range or twice", i);
    h->cand_forced[i] = 1;
  }
  return DOLINE_OK;
}

/* The scalars, in one place for both directions (rd: 1 reads into h, 0 writes from it). */
static void scalars(cursor *c, cpl_hybrid *h, int rd)
{
  double *d[] = {&h->dt_dem, &h->dt, &h->kff_max, &h->kdiag_max, &h->wall_mismatch, &h->strain_max, &h->t_force,
                 &h->t_dem};
  int *iv[] = {&h->nbreak_seen, &h->band_breaks, &h->strain_events, &h->strain_over, &h->max_interval,
               &h->nbreak_switch};
  for (size_t k = 0; k < sizeof d / sizeof d[0]; k++)
    rd ? get(c, d[k], sizeof(double)) : put(c, d[k], sizeof(double));
  rd ? get(c, h->wall_force, sizeof h->wall_force) : put(c, h->wall_force, sizeof h->wall_force);
  rd ? get(c, h->f0_res, sizeof h->f0_res) : put(c, h->f0_res, sizeof h->f0_res);
  rd ? get(c, &h->steps, sizeof h->steps) : put(c, &h->steps, sizeof h->steps);
  for (size_t k = 0; k < sizeof iv / sizeof iv[0]; k++) {
    if (rd)
      *iv[k] = get_i32(c);
    else
      put_i32(c, *iv[k]);
  }
}

static void write_all(cursor *c, const cpl_hybrid *h)
{
  put(c, TAG, sizeof TAG);
  put_i32(c, h->n);
  put_u64(c, h->m);
  put_u64(c, h->n_all);
  put_u64(c, h->n_band);
  put_u64(c, h->n_surf);
  put_i32(c, h->uI_ref != NULL);
  put_params(c, &h->par);
  put_ids(c, h->cand_ids, h->n_all);
  put(c, h->cand_xy, 2 * h->n_all * sizeof(double));
  int nf = 0;
  for (size_t i = 0; h->cand_forced && i < h->n_all; i++)
    nf += h->cand_forced[i] != 0;
  put_i32(c, nf);
  for (size_t i = 0; h->cand_forced && i < h->n_all; i++)
    if (h->cand_forced[i])
      put_i32(c, (int)i);
  put(c, h->fw, 3 * h->n_band * sizeof(double));
  put(c, h->fw_tan, 3 * h->n_band * sizeof(double));
  put_ids(c, h->surf_ids, h->n_surf);
  put(c, h->surf_x0, 2 * h->n_surf * sizeof(double));
  put(c, h->surf_top0, h->n_surf * sizeof(double));
  if (h->uI_ref)
    put(c, h->uI_ref, (size_t)h->n * sizeof(double));
  scalars(c, (cpl_hybrid *)h, 0);
  put_i32(c, h->n_escaped); /* last: a state from before it (no such field) reads as 0 */
  /* after it, the band particles gone (count, band indices): a state without them has none */
  put_i32(c, h->n_band_gone);
  for (size_t b = 0; b < h->n_band; b++)
    if (h->band_gone[b])
      put_i32(c, (int32_t)b);
}

int cpl_hybrid_pack(const cpl_hybrid *h, void **blob, size_t *size)
{
  if (!h || !blob || !size)
    return doline_error(DOLINE_EINVAL, "cpl_hybrid_pack: NULL argument");
  cursor c = {0};
  write_all(&c, h); /* counts the bytes */
  unsigned char *p = malloc(c.at);
  if (!p)
    return doline_error(DOLINE_ENOMEM, "cpl_hybrid_pack: no memory for %zu bytes", c.at);
  cursor w = {.p = p};
  write_all(&w, h);
  *blob = p;
  *size = w.at;
  return DOLINE_OK;
}

/* Everything a blob's counts imply must fit the bytes there are, before any allocation. */
static int counts_fit(size_t size, uint64_t n_all, uint64_t n_band, uint64_t n_surf, int has_ref, int n)
{
  const uint64_t big = (uint64_t)1 << 40;
  if (n_all > big || n_band > n_all || n_surf > n_all)
    return 0;
  uint64_t need = n_all * (4 + 16) + n_band * 48 + n_surf * (4 + 24) + (has_ref ? (uint64_t)n * 8 : 0);
  return need <= size;
}

int cpl_hybrid_restore(dem_sim *sim, cpl_farfield *ff, const void *blob, size_t size, cpl_hybrid **out)
{
  if (!sim || !ff || !blob || !out)
    return doline_error(DOLINE_EINVAL, "cpl_hybrid_restore: NULL argument");
  *out = NULL;
  cursor c = {.q = blob, .size = size};
  char tag[sizeof TAG];
  get(&c, tag, sizeof tag);
  const int v002 = !c.short_read && !memcmp(tag, TAG_002, sizeof tag);
  if (c.short_read || (memcmp(tag, TAG, sizeof TAG) && !v002))
    return doline_error(DOLINE_ECORRUPT, "hybrid state: %zu bytes that are not a hybrid driver's state", size);
  int n = get_i32(&c);
  uint64_t m = get_u64(&c), n_all = get_u64(&c), n_band = get_u64(&c), n_surf = get_u64(&c);
  int has_ref = get_i32(&c);
  if (c.short_read || n != (int)cpl_farfield_size(ff) || m != cpl_farfield_node_count(ff))
    return doline_error(DOLINE_ECORRUPT, "hybrid state: %d interface dofs and %llu nodes, the far field has %zu and %zu",
                        n, (unsigned long long)m, cpl_farfield_size(ff), cpl_farfield_node_count(ff));
  if (!counts_fit(size - c.at, n_all, n_band, n_surf, has_ref, n) || (has_ref != 0 && has_ref != 1))
    return doline_error(DOLINE_ECORRUPT, "hybrid state: %llu particles, %llu in the band, %llu on the surface do not fit "
                        "in %zu bytes", (unsigned long long)n_all, (unsigned long long)n_band,
                        (unsigned long long)n_surf, size);
  cpl_hybrid_params par;
  get_params(&c, &par);
  if (c.short_read || !(par.band_width > 0) || par.update_interval < 1 || !(par.dt_safety > 0 && par.dt_safety <= 1) ||
      !(par.band_strain_limit > 0))
    return doline_error(DOLINE_ECORRUPT, "hybrid state: parameters out of range (band width %g m, update interval %d, "
                        "dt safety %g, band strain limit %g)", par.band_width, par.update_interval, par.dt_safety,
                        par.band_strain_limit);
  cpl_hybrid *h = cpl_hybrid_alloc(sim, ff, &par);
  if (!h)
    return doline_error_prefix(DOLINE_ENOMEM, "cpl_hybrid_restore: ");
  size_t n1 = n_all ? (size_t)n_all : 1;
  h->n_all = (size_t)n_all;
  h->cand_ids = malloc(n1 * sizeof *h->cand_ids);
  h->cand_xy = malloc(2 * n1 * sizeof *h->cand_xy);
  int rc = h->cand_ids && h->cand_xy ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "hybrid state: no memory");
  if (!rc) {
    get_ids(&c, h->cand_ids, h->n_all);
    get(&c, h->cand_xy, 2 * h->n_all * sizeof(double));
    rc = v002 ? DOLINE_OK : get_forced(&c, h);
  }
  if (!rc) {
    /* P and the band again from the switch-time positions: the band must come out the same */
    rc = cpl_hybrid_setup_band(h, 1);
    if (rc == DOLINE_OK && h->n_band != n_band)
      rc = doline_error(DOLINE_ECORRUPT, "hybrid state: the switch-time positions give %zu band particles, the state "
                        "%llu", h->n_band, (unsigned long long)n_band);
    else if (rc && rc != DOLINE_ENOMEM)
      rc = doline_error_prefix(DOLINE_ECORRUPT, "hybrid state does not fit the sim: ");
  }
  if (!rc) {
    get(&c, h->fw, 3 * h->n_band * sizeof(double));
    get(&c, h->fw_tan, 3 * h->n_band * sizeof(double));
    size_t s1 = n_surf ? (size_t)n_surf : 1;
    h->n_surf = (size_t)n_surf;
    h->surf_ids = malloc(s1 * sizeof *h->surf_ids);
    h->surf_x0 = malloc(2 * s1 * sizeof *h->surf_x0);
    h->surf_top0 = malloc(s1 * sizeof *h->surf_top0);
    if (has_ref)
      h->uI_ref = malloc((size_t)(n ? n : 1) * sizeof *h->uI_ref);
    if (!h->surf_ids || !h->surf_x0 || !h->surf_top0 || (has_ref && !h->uI_ref))
      rc = doline_error(DOLINE_ENOMEM, "hybrid state: no memory");
  }
  if (!rc) {
    get_ids(&c, h->surf_ids, h->n_surf);
    get(&c, h->surf_x0, 2 * h->n_surf * sizeof(double));
    get(&c, h->surf_top0, h->n_surf * sizeof(double));
    if (has_ref)
      get(&c, h->uI_ref, (size_t)n * sizeof(double));
    scalars(&c, h, 1);
    if (!c.short_read && c.at < size)
      h->n_escaped = get_i32(&c);
    if (!c.short_read && c.at < size) {
      int ng = get_i32(&c);
      if (ng < 0 || (size_t)ng > h->n_band || ng > h->n_escaped || size - c.at < 4 * (size_t)ng)
        rc = doline_error(DOLINE_ECORRUPT, "hybrid state: %d band particles gone (of %zu, %d escaped) out of range",
                          ng, h->n_band, h->n_escaped);
      for (int g = 0; g < ng && !rc; g++) {
        int b = get_i32(&c);
        if (b < 0 || (size_t)b >= h->n_band || h->band_gone[b])
          rc = doline_error(DOLINE_ECORRUPT, "hybrid state: gone band particle %d out of range or twice", b);
        else
          h->band_gone[b] = 1;
      }
      h->n_band_gone = rc ? 0 : ng;
    }
    /* the band particles missing from the sim are exactly the gone ones */
    for (size_t b = 0; b < h->n_band && !rc; b++)
      if ((isnan(h->band_mass[b]) != 0) != (h->band_gone[b] != 0))
        rc = doline_error(DOLINE_ECORRUPT, "hybrid state: band particle %d is %s in the sim but %s in the state",
                          h->band_ids[b], h->band_gone[b] ? "present" : "missing", h->band_gone[b] ? "gone" : "not gone");
    if (c.short_read || c.at != size)
      rc = doline_error(DOLINE_ECORRUPT, "hybrid state: %zu bytes, the counts in it need %zu", size, c.at);
    else if (!(h->dt > 0) || !isfinite(h->dt) || h->max_interval < 1 || h->steps < 0 || h->n_escaped < 0)
      rc = doline_error(DOLINE_ECORRUPT, "hybrid state: time step %g s, interval %d, steps %lld, escaped %d out of "
                        "range", h->dt, h->max_interval, (long long)h->steps, h->n_escaped);
  }
  /* the coupled step was in force when the state was packed; the snapshot has it too, and
   * then it is left alone (setting it would mark the sim's lists for a rebuild) */
  double dt_now = 0.0;
  if (!rc && (dem_timestep(sim, &dt_now) != DOLINE_OK || dt_now != h->dt)) {
    doline_error_clear();
    rc = dem_set_timestep(sim, h->dt);
  }
  if (rc) {
    cpl_hybrid_destroy(h);
    return rc;
  }
  *out = h;
  return DOLINE_OK;
}
