/* dem/pbond.c: parallel-bond bookkeeping: break events, installation within the surface
 * gap, annealing (re-bonding), accessors. The bond force law itself is in pbond_law.h
 * (inlined into the force loop of contact.c). */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"

int dem_bonds_reserve(dem_bonds *bd, int need); /* neighbor.c */

/* The time-step stiffness sums of a bond's two particles (dem_compute_dt) with the bond
 * added (sign +1) or taken away (-1), so that annealing between rebuilds keeps the step
 * within the criterion: the automatic step falls, or under density scaling the two scaled
 * masses grow. Neither is undone by a break; the next rebuild sets them anew. A fixed step
 * (dem_set_timestep, the hybrid's coupled one) is the caller's. */
static void bond_stiffness_change(dem_sim *s, int k, double sign)
{
  dem_particles *p = &s->p;
  const int ends[2] = {s->bd.i[k], s->bd.j[k]};
  const dem_bgeom g = dem_bond_geom(&s->mix[s->bd.mix[k]], p->r[ends[0]], p->r[ends[1]]);
  const int automatic = !(s->dt_user > 0.0) && !s->density_scaling;
  const double f = s->density_scaling ? s->dt / s->safety : 0.0; /* as dem_compute_dt */
  for (int e = 0; e < 2; e++) {
    const int i = ends[e];
    p->ktr[i] = fmax(0.0, p->ktr[i] + sign * (g.knA + g.ksA));
    p->krot[i] = fmax(0.0, p->krot[i] + sign * (g.ksA * p->r[i] * p->r[i] + g.knI));
    if (sign > 0 && automatic) {
      s->dt = fmin(s->dt, s->safety * sqrt(p->m[i] / p->ktr[i]));
      s->dt = fmin(s->dt, s->safety * sqrt(p->inertia[i] / p->krot[i]));
    } else if (sign > 0 && s->density_scaling) {
      p->im[i] = fmin(p->im[i], 1.0 / (p->ktr[i] * f * f));
      p->iI[i] = fmin(p->iI[i], 1.0 / (p->krot[i] * f * f));
    }
  }
}

/* Records the breaks flagged by the last force loop (serial, in bond order). */
int dem_bond_events(dem_sim *s)
{
  dem_bonds *b = &s->bd;
  const dem_particles *p = &s->p;
  for (int k = 0; k < b->n; k++) {
    if (!b->brk[k])
      continue;
    if (s->break_first + s->nbreak == INT_MAX) /* the numbers are ints: stop, not overflow */
      return doline_error(DOLINE_ERANGE, "dem: %d bond breaks, the most this build counts", INT_MAX);
    int rc = dem_grow((void **)&s->breaks, sizeof *s->breaks, &s->break_cap, s->nbreak + 1);
    if (rc)
      return rc;
    int i = b->i[k], j = b->j[k];
    double dx = p->x[j] - p->x[i], dy = p->y[j] - p->y[i], d = sqrt(dx * dx + dy * dy);
    double li = p->r[i] + 0.5 * (d - p->r[i] - p->r[j]);
    dem_break *e = &s->breaks[s->nbreak++];
    memset(e, 0, sizeof *e); /* the padding too: snapshots and checkpoints copy the records' bytes */
    e->time = s->time;
    e->step = s->step;
    e->x = p->x[i] + li * dx / d;
    e->y = p->y[i] + li * dy / d;
    e->id_a = p->id[i] < p->id[j] ? p->id[i] : p->id[j];
    e->id_b = p->id[i] < p->id[j] ? p->id[j] : p->id[i];
    e->mode = b->brk[k];
    const dem_mix *c = &s->mix[b->mix[k]];
    dem_bgeom ge = dem_bond_geom(c, p->r[i], p->r[j]);
    double st[3];
    dem_bond_stress(c, &ge, b->fn[k], b->fs[k], b->mb[k], st);
    e->sigma = st[0];
    e->tau = st[1];
    e->fn = b->fn[k];
    e->strength = e->mode == DEM_BREAK_TENSION ? c->pb_ten : st[2];
    b->brk[k] = 0;
    if (b->pair[k] >= 0)
      s->pr.bonded[b->pair[k]] = 0;
    bond_stiffness_change(s, k, -1.0);
  }
  s->any_break = 0;
  return DOLINE_OK;
}

int dem_bond_append(dem_sim *s, int i, int j, int pair)
{
  dem_bonds *b = &s->bd;
  int rc = dem_bonds_reserve(b, b->n + 1);
  if (rc)
    return rc;
  int k = b->n++;
  b->i[k] = i < j ? i : j;
  b->j[k] = i < j ? j : i;
  b->mix[k] = s->p.mat[b->i[k]] * s->nmat + s->p.mat[b->j[k]];
  b->pair[k] = pair;
  b->state[k] = 1;
  b->brk[k] = 0;
  b->fn[k] = b->fs[k] = b->mb[k] = 0.0;
  b->kbn[k] = s->mix[b->mix[k]].pb_emod / (s->p.r[b->i[k]] + s->p.r[b->j[k]]);
  b->out[3 * k] = b->out[3 * k + 1] = b->out[3 * k + 2] = 0.0;
  if (pair >= 0)
    s->pr.bonded[pair] = 1;
  s->bonds_dirty = 1;
  return DOLINE_OK;
}

/* Annealing (paper B5.1 step 2): touching pairs of one annealing material without a bond
 * get a new bond with zero force. */
int dem_anneal(dem_sim *s);
int dem_anneal(dem_sim *s)
{
  const int clean = !s->bonds_dirty && !s->anneal_full_csr, nb0 = s->bd.n;
  for (int k = 0; k < s->pr.n; k++) {
    if (!s->pr.anneal_req[k])
      continue;
    s->pr.anneal_req[k] = 0;
    if (s->pr.bonded[k])
      continue;
    int rc = dem_bond_append(s, s->pr.i[k], s->pr.j[k], k);
    if (rc)
      return rc;
    bond_stiffness_change(s, s->bd.n - 1, 1.0);
  }
  s->any_anneal = 0;
  return clean ? dem_bond_csr_appended(s, nb0) : dem_bond_csr(s);
}

int dem_bonds_install(dem_sim *s, double gap, int *n)
{
  if (gap < 0.0)
    gap = s->gs;
  int rc, fresh = s->dirty;
  if (s->dirty && (rc = dem_rebuild(s)))
    return rc;
  if (gap > s->gs + s->skin)
    return doline_error(DOLINE_ERANGE, "dem: bonding gap %g m exceeds gs + skin = %g m", gap,
                        s->gs + s->skin);
  /* the pair list holds what was within gs + skin at the last rebuild, and each particle may
   * since have moved skin / 2: complete for gaps up to gs, so a wider gap needs a fresh list */
  if (!fresh && gap > s->gs && (rc = dem_rebuild(s)))
    return rc;
  const dem_particles *p = &s->p;
  int cnt = 0;
  for (int k = 0; k < s->pr.n; k++) {
    if (s->pr.bonded[k])
      continue;
    int i = s->pr.i[k], j = s->pr.j[k];
    double d = hypot(p->x[j] - p->x[i], p->y[j] - p->y[i]);
    if (d - p->r[i] - p->r[j] > gap)
      continue;
    if ((rc = dem_bond_append(s, i, j, k)))
      return rc;
    cnt++;
  }
  if ((rc = dem_bond_csr(s)))
    return rc;
  if ((rc = dem_compute_dt(s)))
    return rc;
  if (n)
    *n = cnt;
  return DOLINE_OK;
}

int dem_bond_add(dem_sim *s, int id_a, int id_b)
{
  if (id_a < 0 || id_a >= s->next_id || s->idx[id_a] < 0 || id_b < 0 || id_b >= s->next_id ||
      s->idx[id_b] < 0 || id_a == id_b)
    return doline_error(DOLINE_EINVAL, "dem: cannot bond particles %d and %d", id_a, id_b);
  for (int k = 0; k < s->bd.n; k++)
    if (s->bd.state[k] && dem_key(s->p.id[s->bd.i[k]], s->p.id[s->bd.j[k]]) == dem_key(id_a, id_b))
      return doline_error(DOLINE_EINVAL, "dem: particles %d and %d are already bonded", id_a, id_b);
  int rc = dem_bond_append(s, s->idx[id_a], s->idx[id_b], -1);
  if (rc)
    return rc;
  s->dirty = 1; /* the next rebuild links it to its pair and updates the time step */
  return DOLINE_OK;
}

int dem_bond_count(const dem_sim *s)
{
  int c = 0;
  for (int k = 0; k < s->bd.n; k++)
    c += s->bd.state[k];
  return c;
}

void dem_bond_counts_storage(const dem_sim *s, int *cnt)
{
  memset(cnt, 0, sizeof(int) * (size_t)s->p.n);
  for (int k = 0; k < s->bd.n; k++)
    if (s->bd.state[k]) {
      cnt[s->bd.i[k]]++;
      cnt[s->bd.j[k]]++;
    }
}

int dem_particle_bond_counts(const dem_sim *s, int n, int *counts)
{
  if (n != s->p.n || (n && !counts))
    return doline_error(DOLINE_EINVAL, "dem: %d bond counts asked for %d particles", n, s->p.n);
  int *cnt = malloc(sizeof(int) * (size_t)(n ? n : 1));
  if (!cnt)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the bond counts of %d particles", n);
  dem_bond_counts_storage(s, cnt);
  int k = 0;
  for (int id = 0; id < s->next_id; id++)
    if (s->idx[id] >= 0)
      counts[k++] = cnt[s->idx[id]];
  free(cnt);
  return DOLINE_OK;
}

int dem_bonds_get(const dem_sim *s, dem_bond_info *out, int cap, int *n)
{
  const dem_particles *p = &s->p;
  int c = 0;
  for (int k = 0; k < s->bd.n; k++) {
    if (!s->bd.state[k])
      continue;
    if (c >= cap)
      return doline_error(DOLINE_ERANGE, "dem: %d bonds do not fit in %d entries",
                          dem_bond_count(s), cap);
    int i = s->bd.i[k], j = s->bd.j[k];
    if (p->id[i] > p->id[j]) {
      int t = i;
      i = j;
      j = t;
    }
    double sg = (i == s->bd.i[k]) ? 1.0 : -1.0; /* flipped pair: normal and moment flip */
    const dem_mix *mx = &s->mix[s->bd.mix[k]];
    dem_bgeom g = dem_bond_geom(mx, p->r[i], p->r[j]);
    double dx = p->x[j] - p->x[i], dy = p->y[j] - p->y[i], d = sqrt(dx * dx + dy * dy);
    double li = p->r[i] + 0.5 * (d - p->r[i] - p->r[j]);
    dem_bond_info *o = &out[c++];
    o->id_a = p->id[i];
    o->id_b = p->id[j];
    o->nx = dx / d;
    o->ny = dy / d;
    o->x = p->x[i] + li * o->nx;
    o->y = p->y[i] + li * o->ny;
    o->fn = s->bd.fn[k];
    o->fs = s->bd.fs[k]; /* t flips with n and the force on b flips: the scalar stays */
    o->moment = sg * s->bd.mb[k];
    double st[3];
    dem_bond_stress(mx, &g, s->bd.fn[k], s->bd.fs[k], s->bd.mb[k], st);
    o->sigma = st[0];
    o->tau = st[1];
  }
  *n = c;
  return DOLINE_OK;
}

int dem_breaks_count(const dem_sim *s) { return s->break_first + s->nbreak; }
int dem_breaks_first(const dem_sim *s) { return s->break_first; }
const dem_break *dem_breaks(const dem_sim *s) { return s->breaks; }

const dem_break *dem_breaks_since(const dem_sim *s, int from, int *n)
{
  int total = s->break_first + s->nbreak;
  if (from < s->break_first || from > total) {
    *n = 0;
    return NULL;
  }
  *n = total - from;
  return s->breaks + (from - s->break_first);
}

int dem_breaks_forget(dem_sim *s, int before)
{
  int total = s->break_first + s->nbreak;
  if (before < s->break_first || before > total)
    return doline_error(DOLINE_EINVAL, "dem: cannot forget the breaks before number %d: breaks %d to %d are held",
                        before, s->break_first, total);
  int drop = before - s->break_first;
  if (drop == 0)
    return DOLINE_OK;
  s->nbreak -= drop;
  memmove(s->breaks, s->breaks + drop, sizeof *s->breaks * (size_t)s->nbreak);
  s->break_first = before;
  /* give the memory back: an annealing material breaks millions of bonds in a long run */
  if (s->break_cap > 4096 && s->nbreak < s->break_cap / 4) {
    int cap = s->nbreak > 1024 ? 2 * s->nbreak : 1024;
    dem_break *nb = realloc(s->breaks, sizeof *nb * (size_t)cap);
    if (nb)
      s->breaks = nb, s->break_cap = cap;
  }
  return DOLINE_OK;
}

int dem_contacts_get(dem_sim *s, dem_contact_info *out, int cap, int *n)
{
  const dem_particles *p = &s->p;
  int c = 0;
  for (int k = 0; k < s->pr.n; k++) {
    int i = s->pr.i[k], j = s->pr.j[k];
    if (s->pr.fn[k] == 0.0 && s->pr.fs[k] == 0.0)
      continue;
    if (c >= cap)
      return doline_error(DOLINE_ERANGE, "dem: contacts do not fit in %d entries", cap);
    double dx = p->x[j] - p->x[i], dy = p->y[j] - p->y[i], d = sqrt(dx * dx + dy * dy);
    double ov = p->r[i] + p->r[j] - d, li = p->r[i] - 0.5 * ov;
    dem_contact_info *o = &out[c++];
    o->id_a = p->id[i];
    o->id_b = p->id[j];
    o->nx = dx / d;
    o->ny = dy / d;
    o->x = p->x[i] + li * o->nx;
    o->y = p->y[i] + li * o->ny;
    o->fn = s->pr.fn[k];
    o->fs = s->pr.fs[k];
    o->bonded = s->pr.bonded[k];
  }
  for (int k = 0; k < s->wc.n; k++) {
    if (s->wc.fn[k] == 0.0 && s->wc.fs[k] == 0.0)
      continue;
    if (c >= cap)
      return doline_error(DOLINE_ERANGE, "dem: contacts do not fit in %d entries", cap);
    int i = s->wc.i[k];
    double fx = -s->wc.ox[k], fy = -s->wc.oy[k]; /* force on the wall */
    dem_contact_info *o = &out[c++];
    o->id_a = p->id[i];
    o->id_b = -1 - s->wc.w[k];
    /* normal from the particle to the wall, recovered from fn n + fs t = F */
    double fn = s->wc.fn[k], fs = s->wc.fs[k], den = fn * fn + fs * fs;
    o->nx = den > 0 ? (fn * fx + fs * fy) / den : 0.0;
    o->ny = den > 0 ? (fn * fy - fs * fx) / den : 0.0;
    o->x = p->x[i] + p->r[i] * o->nx;
    o->y = p->y[i] + p->r[i] * o->ny;
    o->fn = fn;
    o->fs = fs;
    o->bonded = 0;
  }
  *n = c;
  return DOLINE_OK;
}
