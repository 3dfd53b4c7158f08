/* dem/neighbor.c: cell grid, sorting of particles by cell, Verlet half list with skin,
 * wall-contact candidates, history transfer by stable-ID keys, incidence (CSR) lists,
 * the time step. Everything here runs at rebuilds only, never per step. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"

static int grow_set(void **ptrs[], const size_t *elem, int count, int *cap, int need)
{
  if (need <= *cap)
    return DOLINE_OK;
  int nc = *cap ? *cap : 64;
  while (nc < need)
    nc = nc + nc / 2 + 64;
  for (int k = 0; k < count; k++) {
    void *q = realloc(*ptrs[k], elem[k] * (size_t)nc);
    if (!q)
      return doline_error(DOLINE_ENOMEM, "dem: cannot grow a list to %d entries", nc);
    *ptrs[k] = q;
  }
  *cap = nc;
  return DOLINE_OK;
}

static int pairs_reserve(dem_pairs *pr, int need)
{
  void **p[] = {(void **)&pr->i, (void **)&pr->j, (void **)&pr->mix, (void **)&pr->bonded,
                (void **)&pr->anneal_req, (void **)&pr->fs, (void **)&pr->fn, (void **)&pr->out,
                (void **)&pr->kn, (void **)&pr->cn, (void **)&pr->cs};
  size_t e[] = {4, 4, 4, 1, 1, 8, 8, 24, 8, 8, 8};
  return grow_set(p, e, 11, &pr->cap, need);
}

int dem_bonds_reserve(dem_bonds *bd, int need);
int dem_bonds_reserve(dem_bonds *bd, int need)
{
  void **p[] = {(void **)&bd->i, (void **)&bd->j, (void **)&bd->mix, (void **)&bd->pair,
                (void **)&bd->state, (void **)&bd->brk, (void **)&bd->fn, (void **)&bd->fs,
                (void **)&bd->mb, (void **)&bd->out, (void **)&bd->kbn};
  size_t e[] = {4, 4, 4, 4, 1, 1, 8, 8, 8, 24, 8};
  return grow_set(p, e, 11, &bd->cap, need);
}

static int wc_reserve(dem_wcontacts *wc, int need)
{
  void **p[] = {(void **)&wc->i, (void **)&wc->w, (void **)&wc->fs, (void **)&wc->fn,
                (void **)&wc->ox, (void **)&wc->oy, (void **)&wc->om};
  size_t e[] = {4, 4, 8, 8, 8, 8, 8};
  return grow_set(p, e, 7, &wc->cap, need);
}

static void *buf(void **p, size_t *cap, size_t need)
{
  if (need <= *cap)
    return *p;
  size_t nc = *cap ? *cap : 4096;
  while (nc < need)
    nc += nc / 2;
  void *q = realloc(*p, nc);
  if (!q)
    return NULL;
  *p = q;
  *cap = nc;
  return q;
}

typedef struct hist_entry {
  uint64_t key;
  double fs;
} hist_entry;

static int cmp_hist(const void *a, const void *b)
{
  uint64_t x = ((const hist_entry *)a)->key, y = ((const hist_entry *)b)->key;
  return (x > y) - (x < y);
}

static const hist_entry *find_hist(const hist_entry *h, int n, uint64_t key)
{
  int lo = 0, hi = n - 1;
  while (lo <= hi) {
    int mid = (lo + hi) / 2;
    if (h[mid].key == key)
      return &h[mid];
    if (h[mid].key < key)
      lo = mid + 1;
    else
      hi = mid - 1;
  }
  return NULL;
}

/* Removes broken bonds, keeping the order of the rest. */
static void bonds_compact(dem_sim *s)
{
  dem_bonds *b = &s->bd;
  int k = 0;
  for (int q = 0; q < b->n; q++) {
    if (!b->state[q])
      continue;
    if (k != q) {
      b->i[k] = b->i[q];
      b->j[k] = b->j[q];
      b->mix[k] = b->mix[q];
      b->state[k] = 1;
      b->fn[k] = b->fn[q];
      b->fs[k] = b->fs[q];
      b->mb[k] = b->mb[q];
    }
    b->brk[k] = 0;
    k++;
  }
  b->n = k;
}

/* perm and iperm share one capacity. */
static int perm_reserve(dem_sim *s, int need)
{
  if (need <= s->perm_cap)
    return DOLINE_OK;
  int nc = need + need / 2 + 64;
  int *a = realloc(s->perm, sizeof(int) * (size_t)nc);
  if (!a)
    return doline_error(DOLINE_ENOMEM, "dem: cannot grow the permutation");
  s->perm = a;
  int *b = realloc(s->iperm, sizeof(int) * (size_t)nc);
  if (!b)
    return doline_error(DOLINE_ENOMEM, "dem: cannot grow the permutation");
  s->iperm = b;
  s->perm_cap = nc;
  return DOLINE_OK;
}

/* Sorts particles by grid cell (counting sort), permuting every particle array. */
static int sort_by_cell(dem_sim *s, double rmax)
{
  dem_particles *p = &s->p;
  int n = p->n;
  double xmin = INFINITY, ymin = INFINITY, xmax = -INFINITY, ymax = -INFINITY;
  /* every position checked: fmin/fmax skip a NaN, which would then become a cell index */
  for (int i = 0; i < n; i++) {
    const double xi = p->x[i], yi = p->y[i];
    if (!isfinite(xi) || !isfinite(yi))
      return doline_error(DOLINE_ENUMERIC, "dem: particle %lld at (%g, %g): position not finite (blow-up?)",
                          (long long)p->id[i], xi, yi);
    xmin = fmin(xmin, xi);
    xmax = fmax(xmax, xi);
    ymin = fmin(ymin, yi);
    ymax = fmax(ymax, yi);
  }
  double cell = 2.0 * rmax + s->gs + s->skin;
  /* Cap the number of cells (a stray particle must not make the grid huge). */
  for (;;) {
    double nx = floor((xmax - xmin) / cell) + 1.0, ny = floor((ymax - ymin) / cell) + 1.0;
    if (nx * ny <= 4.0 * n + 64.0)
      break;
    cell *= 1.5;
  }
  s->cell = cell;
  s->gx0 = xmin;
  s->gy0 = ymin;
  s->gnx = (int)floor((xmax - xmin) / cell) + 1;
  s->gny = (int)floor((ymax - ymin) / cell) + 1;
  int nc = s->gnx * s->gny;
  int rc;
  if ((rc = dem_grow((void **)&s->cell_start, sizeof(int), &s->cell_cap, nc + 1)))
    return rc;
  if ((rc = perm_reserve(s, n)))
    return rc;
  int *cs = s->cell_start, *perm = s->perm, *cellof = s->iperm;
  memset(cs, 0, sizeof(int) * (size_t)(nc + 1));
  for (int i = 0; i < n; i++) {
    int cx = (int)((p->x[i] - xmin) / cell), cy = (int)((p->y[i] - ymin) / cell);
    if (cx >= s->gnx) cx = s->gnx - 1;
    if (cy >= s->gny) cy = s->gny - 1;
    cellof[i] = cy * s->gnx + cx;
    cs[cellof[i] + 1]++;
  }
  for (int c = 0; c < nc; c++)
    cs[c + 1] += cs[c];
  /* perm[new] = old, stable within a cell */
  {
    int *pos;
    if ((rc = dem_grow((void **)&s->pr_start, sizeof(int), &s->pr_start_cap, (nc > n ? nc : n) + 1)))
      return rc;
    pos = s->pr_start;
    memcpy(pos, cs, sizeof(int) * (size_t)nc);
    for (int i = 0; i < n; i++)
      perm[pos[cellof[i]]++] = i;
  }
  for (int k = 0; k < n; k++)
    s->iperm[perm[k]] = k; /* iperm[old] = new (cellof no longer needed) */

  double *tmp = buf(&s->scratch, &s->scratch_bytes, sizeof(double) * (size_t)n);
  if (!tmp)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the sort buffer");
  double *d[] = {p->x, p->y, p->th, p->vx, p->vy, p->w, p->fx, p->fy, p->mz, p->r, p->m,
                 p->inertia, p->im, p->iI, p->ex, p->ey, p->em, p->x0, p->y0, p->ktr, p->krot};
  for (size_t a = 0; a < sizeof d / sizeof d[0]; a++) {
    for (int k = 0; k < n; k++)
      tmp[k] = d[a][perm[k]];
    memcpy(d[a], tmp, sizeof(double) * (size_t)n);
  }
  int *ti = (int *)tmp;
  for (int k = 0; k < n; k++)
    ti[k] = p->id[perm[k]];
  memcpy(p->id, ti, sizeof(int) * (size_t)n);
  for (int k = 0; k < n; k++)
    ti[k] = p->mat[perm[k]];
  memcpy(p->mat, ti, sizeof(int) * (size_t)n);
  unsigned char *tc = (unsigned char *)tmp;
  for (int k = 0; k < n; k++)
    tc[k] = p->fix[perm[k]];
  memcpy(p->fix, tc, (size_t)n);
  for (int k = 0; k < n; k++)
    s->idx[p->id[k]] = k;
  for (int q = 0; q < s->bd.n; q++) {
    s->bd.i[q] = s->iperm[s->bd.i[q]];
    s->bd.j[q] = s->iperm[s->bd.j[q]];
  }
  return DOLINE_OK;
}

static int build_pairs(dem_sim *s, const hist_entry *h, int nh)
{
  dem_particles *p = &s->p;
  dem_pairs *pr = &s->pr;
  int n = p->n, nx = s->gnx, ny = s->gny, rc;
  const int *cs = s->cell_start;
  double ext = s->gs + s->skin;
  if ((rc = dem_grow((void **)&s->pr_start, sizeof(int), &s->pr_start_cap, n + 1)))
    return rc;
  pr->n = 0;
  for (int c = 0; c < nx * ny; c++) {
    int cx = c % nx, cy = c / nx;
    static const int off[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    for (int i = cs[c]; i < cs[c + 1]; i++) {
      s->pr_start[i] = pr->n;
      double xi = p->x[i], yi = p->y[i], ri = p->r[i];
      for (int st = -1; st < 4; st++) {
        int c2, j0, j1;
        if (st < 0) {
          j0 = i + 1;
          j1 = cs[c + 1];
        } else {
          int ax = cx + off[st][0], ay = cy + off[st][1];
          if (ax < 0 || ax >= nx || ay >= ny)
            continue;
          c2 = ay * nx + ax;
          j0 = cs[c2];
          j1 = cs[c2 + 1];
        }
        for (int j = j0; j < j1; j++) {
          double dx = p->x[j] - xi, dy = p->y[j] - yi, rc2 = ri + p->r[j] + ext;
          if (dx * dx + dy * dy >= rc2 * rc2)
            continue;
          if (pr->n == pr->cap && (rc = pairs_reserve(pr, pr->n + 1)))
            return rc;
          int k = pr->n++;
          pr->i[k] = i < j ? i : j; /* forward cells hold larger indices, so i < j */
          pr->j[k] = i < j ? j : i;
          pr->mix[k] = p->mat[i] * s->nmat + p->mat[j];
          {
            const dem_mix *cm = &s->mix[pr->mix[k]];
            const double kn = dem_pair_kn(cm, ri, p->r[j]), mc = p->m[i] * p->m[j] / (p->m[i] + p->m[j]);
            pr->kn[k] = kn;
            pr->cn[k] = 2.0 * cm->damp_n * sqrt(mc * kn);
            pr->cs[k] = 2.0 * cm->damp_s * sqrt(mc * kn * cm->inv_kratio);
          }
          pr->bonded[k] = 0;
          pr->anneal_req[k] = 0;
          pr->fn[k] = 0.0;
          pr->out[3 * k] = pr->out[3 * k + 1] = pr->out[3 * k + 2] = 0.0;
          const hist_entry *e = nh ? find_hist(h, nh, dem_key(p->id[i], p->id[j])) : NULL;
          pr->fs[k] = e ? e->fs : 0.0;
        }
      }
    }
  }
  s->pr_start[n] = pr->n;
  return DOLINE_OK;
}

/* Closest point of wall w to (x, y): distance and unit normal from the point to the wall. */
static double wall_dist(const dem_wall *w, double x, double y)
{
  double ex = w->x1 - w->x0, ey = w->y1 - w->y0;
  double t = ((x - w->x0) * ex + (y - w->y0) * ey) / (ex * ex + ey * ey);
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return hypot(w->x0 + t * ex - x, w->y0 + t * ey - y);
}

static int build_wall_contacts(dem_sim *s, const hist_entry *h, int nh)
{
  dem_particles *p = &s->p;
  dem_wcontacts *wc = &s->wc;
  int rc, n = p->n;
  if ((rc = dem_grow((void **)&s->wc_off, sizeof(int), &s->off_cap, n + 1)))
    return rc;
  wc->n = 0;
  for (int i = 0; i < n; i++) {
    s->wc_off[i] = wc->n;
    for (int w = 0; w < s->nwall; w++) {
      if (wall_dist(&s->wall[w], p->x[i], p->y[i]) - p->r[i] >= s->gs + s->skin)
        continue;
      if (wc->n == wc->cap && (rc = wc_reserve(wc, wc->n + 1)))
        return rc;
      int k = wc->n++;
      wc->i[k] = i;
      wc->w[k] = w;
      wc->fn[k] = 0.0;
      wc->ox[k] = wc->oy[k] = wc->om[k] = 0.0;
      const hist_entry *e =
          nh ? find_hist(h, nh, ((uint64_t)(uint32_t)p->id[i] << 20) | (uint64_t)w) : NULL;
      wc->fs[k] = e ? e->fs : 0.0;
    }
  }
  s->wc_off[n] = wc->n;
  return DOLINE_OK;
}

/* off[q]..off[q+1]-1: where the items with key q start, for keys in [0, n) (off has n + 1). */
static void key_offsets(const int *key, int count, int n, int *off)
{
  memset(off, 0, sizeof(int) * (size_t)(n + 1));
  for (int k = 0; k < count; k++)
    off[key[k] + 1]++;
  for (int i = 0; i < n; i++)
    off[i + 1] += off[i];
}

/* The items 0..count-1 grouped by key in increasing item order (a stable counting sort):
 * key_offsets into off, then out[off[q]..off[q+1]-1] the items with key q; pos: n ints of
 * scratch. */
static void key_csr(const int *key, int count, int n, int *off, int *pos, int *out)
{
  key_offsets(key, count, n, off);
  if (n > 0)
    memcpy(pos, off, sizeof(int) * (size_t)n);
  for (int k = 0; k < count; k++)
    out[pos[key[k]]++] = k;
}

/* Pair incidence CSR: for every particle its pairs in increasing pair index. */
static int build_csr(dem_sim *s)
{
  int n = s->p.n, np = s->pr.n, rc;
  int *off = realloc(s->inc_off, sizeof(int) * (size_t)(n + 1));
  if (!off)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the incidence list");
  s->inc_off = off;
  if ((rc = dem_grow((void **)&s->inc, sizeof(int), &s->inc_cap, np + 1)))
    return rc;
  key_csr(s->pr.j, np, n, off, s->perm, s->inc); /* perm is free after sorting; n ints */
  return DOLINE_OK;
}

/* The j-side bond incidence: binc_off[j]..binc_off[j+1]-1 in binc list, in increasing order,
 * the bonds whose second particle is j (binc_off and binc allocated for n + 1 and bonds + 1). */
static int bond_incidence(dem_sim *s)
{
  const dem_bonds *bd = &s->bd;
  const int n = s->p.n, nb = bd->n;
  int *off = s->binc_off;
  int *pos = buf(&s->scratch, &s->scratch_bytes, sizeof(int) * (size_t)(n > 0 ? n : 1));
  if (!pos)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the bond incidence list");
  key_csr(bd->j, nb, n, off, pos, s->binc);
  return DOLINE_OK;
}

int dem_bond_csr(dem_sim *s)
{
  int n = s->p.n, nb = s->bd.n, rc;
  dem_bonds *bd = &s->bd;
  if ((rc = dem_grow((void **)&s->bstart, sizeof(int), &s->bstart_cap, n + 1)))
    return rc;
  int *off = realloc(s->binc_off, sizeof(int) * (size_t)(n + 1));
  if (!off)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the bond incidence list");
  s->binc_off = off;
  if ((rc = dem_grow((void **)&s->binc, sizeof(int), &s->binc_cap, nb + 1)))
    return rc;
  /* stable counting sort of the bonds by first particle (they stay in this order) */
  int *st = s->bstart;
  memset(st, 0, sizeof(int) * (size_t)(n + 1));
  int sorted = 1;
  for (int k = 0; k < nb; k++) {
    st[bd->i[k] + 1]++;
    if (k && bd->i[k] < bd->i[k - 1])
      sorted = 0;
  }
  for (int i = 0; i < n; i++)
    st[i + 1] += st[i];
  if (!sorted) {
    int *dst = malloc(sizeof(int) * (size_t)nb), *pos = malloc(sizeof(int) * (size_t)(n + 1));
    double *tmp = malloc(sizeof(double) * 3 * (size_t)nb);
    if (!dst || !pos || !tmp) {
      free(dst);
      free(pos);
      free(tmp);
      return doline_error(DOLINE_ENOMEM, "dem: cannot sort the bonds");
    }
    memcpy(pos, st, sizeof(int) * (size_t)n);
    for (int k = 0; k < nb; k++)
      dst[k] = pos[bd->i[k]]++;
    int *ia[] = {bd->i, bd->j, bd->mix, bd->pair};
    for (int a = 0; a < 4; a++) {
      int *t = (int *)tmp;
      for (int k = 0; k < nb; k++)
        t[dst[k]] = ia[a][k];
      memcpy(ia[a], t, sizeof(int) * (size_t)nb);
    }
    unsigned char *ca[] = {bd->state, bd->brk};
    for (int a = 0; a < 2; a++) {
      unsigned char *t = (unsigned char *)tmp;
      for (int k = 0; k < nb; k++)
        t[dst[k]] = ca[a][k];
      memcpy(ca[a], t, (size_t)nb);
    }
    double *da[] = {bd->fn, bd->fs, bd->mb};
    for (int a = 0; a < 3; a++) {
      for (int k = 0; k < nb; k++)
        tmp[dst[k]] = da[a][k];
      memcpy(da[a], tmp, sizeof(double) * (size_t)nb);
    }
    for (int k = 0; k < nb; k++)
      memcpy(tmp + 3 * (size_t)dst[k], bd->out + 3 * (size_t)k, 3 * sizeof(double));
    memcpy(bd->out, tmp, sizeof(double) * 3 * (size_t)nb);
    free(dst);
    free(pos);
    free(tmp);
  }
  for (int k = 0; k < nb; k++)
    bd->kbn[k] = s->mix[bd->mix[k]].pb_emod / (s->p.r[bd->i[k]] + s->p.r[bd->j[k]]);
  if ((rc = bond_incidence(s)))
    return rc;
  /* link bonds to their pair entries and flag bonded pairs */
  for (int k = 0; k < s->pr.n; k++)
    s->pr.bonded[k] = 0;
  for (int b = 0; b < nb; b++) {
    int a = s->bd.i[b] < s->bd.j[b] ? s->bd.i[b] : s->bd.j[b];
    int c = s->bd.i[b] < s->bd.j[b] ? s->bd.j[b] : s->bd.i[b];
    s->bd.pair[b] = -1;
    if (!s->pr_start || s->pr.n == 0)
      continue;
    for (int k = s->pr_start[a]; k < s->pr_start[a + 1]; k++)
      if (s->pr.j[k] == c) {
        s->bd.pair[b] = k;
        if (s->bd.state[b])
          s->pr.bonded[k] = 1;
        break;
      }
  }
  s->bonds_dirty = 0;
  return DOLINE_OK;
}

/* The bond lists after bonds were appended to a sorted list (annealing, every few steps of a
 * bonded mud): the tail [nb0, n) is merged into place, stably (old bonds before new ones of the
 * same first particle), which is the order dem_bond_csr's counting sort gives, so the state is
 * bitwise the same; kbn, pair and the pair flags are already set by dem_bond_append and move
 * with their bonds. Then bstart and the j-side incidence are recounted. O(bonds) without
 * allocation (the merge tail lives in the permutation scratch), against the full sort, the
 * stiffness recompute and the pair relink of dem_bond_csr. */
int dem_bond_csr_appended(dem_sim *s, int nb0)
{
  dem_bonds *bd = &s->bd;
  const int n = s->p.n, nb = bd->n, m = nb - nb0;
  if (nb0 < 0 || m < 0 || m > 64 || !s->bstart || s->bstart_cap < n + 1 || !s->binc_off)
    return dem_bond_csr(s);
  int rc;
  if ((rc = dem_grow((void **)&s->binc, sizeof(int), &s->binc_cap, nb + 1)))
    return rc;
  if (m == 0) {
    s->bonds_dirty = 0;
    return DOLINE_OK;
  }
  /* one tail record: i, j, mix, pair, state | fn, fs, mb, kbn, out[3] */
  typedef struct tailrec {
    int i, j, mix, pair;
    unsigned char state;
    double fn, fs, mb, kbn, out[3];
  } tailrec;
  tailrec *t = buf(&s->scratch, &s->scratch_bytes, sizeof(tailrec) * (size_t)m);
  if (!t)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the bond merge buffer");
  for (int q = 0; q < m; q++) {
    const int k = nb0 + q;
    tailrec r = {bd->i[k], bd->j[k], bd->mix[k], bd->pair[k], bd->state[k], bd->fn[k], bd->fs[k], bd->mb[k],
                 bd->kbn[k], {bd->out[3 * k], bd->out[3 * k + 1], bd->out[3 * k + 2]}};
    /* stable insertion sort by first particle */
    int z = q;
    while (z > 0 && t[z - 1].i > r.i) {
      t[z] = t[z - 1];
      z--;
    }
    t[z] = r;
  }
  /* backward merge: position d takes the larger first particle; on a tie the new bond */
  int a = nb0 - 1, b = m - 1;
  for (int d = nb - 1; b >= 0; d--) {
    if (a >= 0 && bd->i[a] > t[b].i) {
      bd->i[d] = bd->i[a];
      bd->j[d] = bd->j[a];
      bd->mix[d] = bd->mix[a];
      bd->pair[d] = bd->pair[a];
      bd->state[d] = bd->state[a];
      bd->brk[d] = bd->brk[a];
      bd->fn[d] = bd->fn[a];
      bd->fs[d] = bd->fs[a];
      bd->mb[d] = bd->mb[a];
      bd->kbn[d] = bd->kbn[a];
      memcpy(bd->out + 3 * (size_t)d, bd->out + 3 * (size_t)a, 3 * sizeof(double));
      a--;
    } else {
      const tailrec *r = &t[b--];
      bd->i[d] = r->i;
      bd->j[d] = r->j;
      bd->mix[d] = r->mix;
      bd->pair[d] = r->pair;
      bd->state[d] = r->state;
      bd->brk[d] = 0;
      bd->fn[d] = r->fn;
      bd->fs[d] = r->fs;
      bd->mb[d] = r->mb;
      bd->kbn[d] = r->kbn;
      memcpy(bd->out + 3 * (size_t)d, r->out, 3 * sizeof(double));
    }
  }
  key_offsets(bd->i, nb, n, s->bstart);
  /* (the merge tail is spent: bond_incidence reuses its scratch) */
  if ((rc = bond_incidence(s)))
    return rc;
  s->bonds_dirty = 0;
  return DOLINE_OK;
}

/* Stiffness sums per particle and the time step (PFC: dt = safety x min sqrt(m / k_tran),
 * sqrt(I / k_rot) over particles), with the optional density scaling. */
int dem_compute_dt(dem_sim *s)
{
  dem_particles *p = &s->p;
  int n = p->n;
  for (int i = 0; i < n; i++)
    p->ktr[i] = p->krot[i] = 0.0;
  for (int k = 0; k < s->pr.n; k++) {
    int i = s->pr.i[k], j = s->pr.j[k];
    const dem_mix *x = &s->mix[s->pr.mix[k]];
    double kn = dem_pair_kn(x, p->r[i], p->r[j]), ks = kn * x->inv_kratio;
    p->ktr[i] += kn + ks;
    p->ktr[j] += kn + ks;
    p->krot[i] += ks * p->r[i] * p->r[i];
    p->krot[j] += ks * p->r[j] * p->r[j];
  }
  for (int b = 0; b < s->bd.n; b++) {
    if (!s->bd.state[b])
      continue;
    int i = s->bd.i[b], j = s->bd.j[b];
    dem_bgeom g = dem_bond_geom(&s->mix[s->bd.mix[b]], p->r[i], p->r[j]);
    p->ktr[i] += g.knA + g.ksA;
    p->ktr[j] += g.knA + g.ksA;
    p->krot[i] += g.ksA * p->r[i] * p->r[i] + g.knI;
    p->krot[j] += g.ksA * p->r[j] * p->r[j] + g.knI;
  }
  for (int k = 0; k < s->wc.n; k++) {
    int i = s->wc.i[k];
    const dem_wall *w = &s->wall[s->wc.w[k]];
    double kn = dem_wall_kn(w), ks = kn / w->kratio;
    p->ktr[i] += kn + ks;
    p->krot[i] += ks * p->r[i] * p->r[i];
  }
  if (s->density_scaling) {
    double dt = s->dt_user > 0.0 ? s->dt_user : 1.0, f = dt / s->safety;
    for (int i = 0; i < n; i++) {
      if (p->ktr[i] > 0.0) {
        p->im[i] = 1.0 / (p->ktr[i] * f * f);
        p->iI[i] = 1.0 / (p->krot[i] > 0.0 ? p->krot[i] * f * f : p->inertia[i]);
      } else {
        /* no neighbour listed: the masses of one self-contact, as the unscaled step assumes
         * below. With its real mass the scaled step (1 s) would drop it g dt^2 = 9.8 m at once. */
        const dem_mix *x = &s->mix[p->mat[i] * s->nmat + p->mat[i]];
        const double kn = dem_pair_kn(x, p->r[i], p->r[i]), ks = kn * x->inv_kratio;
        p->im[i] = 1.0 / fmax(p->m[i], (kn + ks) * f * f);
        p->iI[i] = 1.0 / fmax(p->inertia[i], ks * p->r[i] * p->r[i] * f * f);
      }
    }
    s->dt = dt;
    return DOLINE_OK;
  }
  for (int i = 0; i < n; i++) {
    p->im[i] = 1.0 / p->m[i];
    p->iI[i] = 1.0 / p->inertia[i];
  }
  if (s->dt_user > 0.0) {
    s->dt = s->dt_user;
    return DOLINE_OK;
  }
  double dt = INFINITY;
  for (int i = 0; i < n; i++) {
    if (p->ktr[i] > 0.0)
      dt = fmin(dt, sqrt(p->m[i] / p->ktr[i]));
    if (p->krot[i] > 0.0)
      dt = fmin(dt, sqrt(p->inertia[i] / p->krot[i]));
  }
  if (!isfinite(dt)) { /* no contacts at all: assume one self-contact per particle */
    for (int i = 0; i < n; i++) {
      const dem_mix *x = &s->mix[p->mat[i] * s->nmat + p->mat[i]];
      double kn = dem_pair_kn(x, p->r[i], p->r[i]);
      dt = fmin(dt, sqrt(p->m[i] / (kn * (1.0 + x->inv_kratio))));
    }
  }
  if (!isfinite(dt))
    dt = 1.0;
  s->dt = s->safety * dt;
  return DOLINE_OK;
}

int dem_rebuild(dem_sim *s)
{
  dem_particles *p = &s->p;
  int n = p->n, rc;
  if (s->nmat == 0 && n > 0)
    return doline_error(DOLINE_EINVAL, "dem: no material defined");
  double rmax = 0.0, rsum = 0.0;
  for (int i = 0; i < n; i++) {
    rmax = fmax(rmax, p->r[i]);
    rsum += p->r[i];
  }
  if (!s->skin_set)
    s->skin = n ? 0.1 * rsum / n : 0.1;
  bonds_compact(s);

  /* save the shear histories by stable-ID key (before indices change) */
  int nh = 0;
  for (int k = 0; k < s->pr.n; k++)
    nh += s->pr.fs[k] != 0.0;
  int nwh = 0;
  for (int k = 0; k < s->wc.n; k++)
    nwh += s->wc.fs[k] != 0.0;
  hist_entry *h = buf(&s->hist, &s->hist_bytes, sizeof(hist_entry) * (size_t)(nh + nwh + 1));
  if (!h)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the history buffer");
  nh = 0;
  for (int k = 0; k < s->pr.n; k++)
    if (s->pr.fs[k] != 0.0) {
      h[nh].key = dem_key(p->id[s->pr.i[k]], p->id[s->pr.j[k]]);
      h[nh++].fs = s->pr.fs[k];
    }
  hist_entry *hw = h + nh;
  nwh = 0;
  for (int k = 0; k < s->wc.n; k++)
    if (s->wc.fs[k] != 0.0) {
      hw[nwh].key = ((uint64_t)(uint32_t)p->id[s->wc.i[k]] << 20) | (uint64_t)s->wc.w[k];
      hw[nwh++].fs = s->wc.fs[k];
    }
  qsort(h, (size_t)nh, sizeof *h, cmp_hist);
  qsort(hw, (size_t)nwh, sizeof *hw, cmp_hist);

  if (n > 0) {
    if ((rc = sort_by_cell(s, rmax)))
      return rc;
    if ((rc = build_pairs(s, h, nh)))
      return rc;
  } else {
    s->pr.n = 0;
  }
  if ((rc = build_wall_contacts(s, hw, nwh)))
    return rc;
  if ((rc = build_csr(s)))
    return rc;
  if ((rc = dem_bond_csr(s)))
    return rc;
  if ((rc = dem_compute_dt(s)))
    return rc;
  for (int i = 0; i < n; i++) {
    p->x0[i] = p->x[i];
    p->y0[i] = p->y[i];
  }
  for (int w = 0; w < s->nwall; w++) {
    s->wall_x0[w] = s->wall[w].x0;
    s->wall_y0[w] = s->wall[w].y0;
  }
  int nblk = (n + DEM_BLOCK - 1) / DEM_BLOCK + 1;
  if ((rc = dem_grow((void **)&s->blk, sizeof(double), &s->blk_cap, 8 * nblk)))
    return rc;
  s->dirty = 0;
  s->rebuilds++;
  return DOLINE_OK;
}

/* Removes the particles flagged in del[] (by current index), keeping the order of the rest;
 * pair and wall-contact lists are remapped (entries of deleted particles dropped) so that the
 * next rebuild still finds their histories; bonds of deleted particles are removed. */
int dem_compact(dem_sim *s, const unsigned char *del)
{
  dem_particles *p = &s->p;
  int n = p->n, rc;
  if ((rc = perm_reserve(s, n + 1)))
    return rc;
  int *map = s->perm, m = 0;
  for (int i = 0; i < n; i++)
    map[i] = del[i] ? -1 : m++;
  double *d[] = {p->x, p->y, p->th, p->vx, p->vy, p->w, p->fx, p->fy, p->mz, p->r, p->m,
                 p->inertia, p->im, p->iI, p->ex, p->ey, p->em, p->x0, p->y0, p->ktr, p->krot};
  for (int i = 0; i < n; i++) {
    if (map[i] < 0) {
      s->idx[p->id[i]] = -1;
      continue;
    }
    int k = map[i];
    if (k == i)
      continue;
    for (size_t a = 0; a < sizeof d / sizeof d[0]; a++)
      d[a][k] = d[a][i];
    p->id[k] = p->id[i];
    p->mat[k] = p->mat[i];
    p->fix[k] = p->fix[i];
  }
  p->n = m;
  for (int k = 0; k < m; k++)
    s->idx[p->id[k]] = k;
  int q = 0;
  for (int k = 0; k < s->pr.n; k++) {
    int i = map[s->pr.i[k]], j = map[s->pr.j[k]];
    if (i < 0 || j < 0)
      continue;
    s->pr.i[q] = i;
    s->pr.j[q] = j;
    s->pr.fs[q] = s->pr.fs[k];
    s->pr.fn[q] = s->pr.fn[k];
    s->pr.mix[q] = s->pr.mix[k];
    s->pr.bonded[q] = s->pr.bonded[k];
    s->pr.anneal_req[q] = 0;
    s->pr.kn[q] = s->pr.kn[k];
    s->pr.cn[q] = s->pr.cn[k];
    s->pr.cs[q] = s->pr.cs[k];
    memmove(s->pr.out + 3 * (size_t)q, s->pr.out + 3 * (size_t)k, 3 * sizeof(double));
    q++;
  }
  s->pr.n = q;
  q = 0;
  for (int k = 0; k < s->wc.n; k++) {
    int i = map[s->wc.i[k]];
    if (i < 0)
      continue;
    s->wc.i[q] = i;
    s->wc.w[q] = s->wc.w[k];
    s->wc.fs[q] = s->wc.fs[k];
    s->wc.fn[q] = s->wc.fn[k];
    s->wc.ox[q] = s->wc.ox[k];
    s->wc.oy[q] = s->wc.oy[k];
    s->wc.om[q] = s->wc.om[k];
    q++;
  }
  s->wc.n = q;
  for (int b = 0; b < s->bd.n; b++) {
    int i = map[s->bd.i[b]], j = map[s->bd.j[b]];
    if (i < 0 || j < 0) {
      s->bd.state[b] = 0;
      s->bd.i[b] = s->bd.j[b] = 0;
    } else {
      s->bd.i[b] = i;
      s->bd.j[b] = j;
    }
  }
  bonds_compact(s);
  s->dirty = 1;
  return DOLINE_OK;
}

int dem_lists_reserve(dem_sim *s, int npair, int nbond, int nwc);
int dem_lists_reserve(dem_sim *s, int npair, int nbond, int nwc)
{
  int rc;
  if ((rc = pairs_reserve(&s->pr, npair)) || (rc = dem_bonds_reserve(&s->bd, nbond)) ||
      (rc = wc_reserve(&s->wc, nwc)))
    return rc;
  return DOLINE_OK;
}

/* Rebuilds the derived lists (pair ranges, incidence CSR, wall-contact ranges, bond CSR,
 * per-pair stiffness and dashpot coefficients) from restored pair/bond/wall-contact lists,
 * WITHOUT sorting or re-listing (restart: the next steps must be those of the original run). */
int dem_relink(dem_sim *s);
int dem_relink(dem_sim *s)
{
  dem_particles *p = &s->p;
  int n = p->n, rc;
  if ((rc = perm_reserve(s, n + 1)) ||
      (rc = dem_grow((void **)&s->pr_start, sizeof(int), &s->pr_start_cap, n + 1)) ||
      (rc = dem_grow((void **)&s->wc_off, sizeof(int), &s->off_cap, n + 1)))
    return rc;
  memset(s->pr_start, 0, sizeof(int) * (size_t)(n + 1));
  for (int k = 0; k < s->pr.n; k++) {
    if (k && s->pr.i[k] < s->pr.i[k - 1])
      return doline_error(DOLINE_ECORRUPT, "dem: pair list not ordered by first particle");
    s->pr_start[s->pr.i[k] + 1]++;
  }
  for (int i = 0; i < n; i++)
    s->pr_start[i + 1] += s->pr_start[i];
  memset(s->wc_off, 0, sizeof(int) * (size_t)(n + 1));
  for (int k = 0; k < s->wc.n; k++)
    s->wc_off[s->wc.i[k] + 1]++;
  for (int i = 0; i < n; i++)
    s->wc_off[i + 1] += s->wc_off[i];
  for (int k = 0; k < s->pr.n; k++) {
    int i = s->pr.i[k], j = s->pr.j[k];
    s->pr.mix[k] = p->mat[i] * s->nmat + p->mat[j];
    const dem_mix *cm = &s->mix[s->pr.mix[k]];
    const double kn = dem_pair_kn(cm, p->r[i], p->r[j]), mc = p->m[i] * p->m[j] / (p->m[i] + p->m[j]);
    s->pr.kn[k] = kn;
    s->pr.cn[k] = 2.0 * cm->damp_n * sqrt(mc * kn);
    s->pr.cs[k] = 2.0 * cm->damp_s * sqrt(mc * kn * cm->inv_kratio);
    s->pr.bonded[k] = 0;
    s->pr.anneal_req[k] = 0;
    s->pr.out[3 * k] = s->pr.out[3 * k + 1] = s->pr.out[3 * k + 2] = 0.0;
  }
  for (int k = 0; k < s->bd.n; k++) {
    s->bd.brk[k] = 0;
    s->bd.out[3 * k] = s->bd.out[3 * k + 1] = s->bd.out[3 * k + 2] = 0.0;
  }
  if ((rc = build_csr(s)) || (rc = dem_bond_csr(s)))
    return rc;
  int nblk = (n + DEM_BLOCK - 1) / DEM_BLOCK + 1;
  return dem_grow((void **)&s->blk, sizeof(double), &s->blk_cap, 8 * nblk);
}
