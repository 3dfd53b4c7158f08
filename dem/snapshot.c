/* dem/snapshot.c: binary snapshot and restart of the complete engine state (issue 4 item 7).
 *
 * The file holds the internal state exactly as it is between two cycles: particles in their
 * internal (cell-sorted) order with the ID map, materials, walls, the pair list with shear
 * histories, bonds with forces and moments, wall contacts, positions at the last rebuild,
 * break events, step, time, time step and energy accumulators. Derived data (incidence lists,
 * per-pair stiffnesses) are rebuilt by dem_relink without re-sorting, so a restarted run
 * follows the same rebuild schedule and summation order as the uninterrupted one: the states
 * agree bitwise on the same build and thread count (the thread count never matters here).
 * Layout: "DOLDEM02", counts, scalars, arrays, CRC-32 of all preceding bytes ("DOLDEM01", the
 * layout before the first break number, is read too: its records start at break 0). Written
 * atomically (doline_atomic_*), or to memory (the same bytes, e.g. a section of a checkpoint,
 * doline/io.h). The format is for restart on the same build, not archival. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"
#include "doline/io.h"

int dem_relink(dem_sim *s);                                     /* neighbor.c */
int dem_lists_reserve(dem_sim *s, int npair, int nbond, int nwc); /* neighbor.c */

static const char MAGIC[8] = {'D', 'O', 'L', 'D', 'E', 'M', '0', '2'}; /* 02: break_first */
static const char MAGIC_V1[8] = {'D', 'O', 'L', 'D', 'E', 'M', '0', '1'};

enum { NI = 18, ND = 13 };

/* The bytes go to an atomic file (a != NULL) or to a growing memory buffer: one encoder
 * (emit) serves dem_snapshot_write and dem_snapshot_write_mem. */
typedef struct writer {
  doline_atomic *a;
  unsigned char *mem;
  size_t len, cap;
  uint32_t crc;
  int rc;
} writer;

static void put(writer *w, const void *p, size_t n)
{
  if (w->rc || n == 0)
    return;
  w->crc = doline_crc32(w->crc, p, n);
  if (w->a) {
    w->rc = doline_atomic_write(w->a, p, n);
    return;
  }
  if (n > w->cap - w->len) {
    size_t nc = w->cap ? w->cap : 1 << 16;
    while (nc - w->len < n)
      nc *= 2;
    unsigned char *q = realloc(w->mem, nc);
    if (!q) {
      w->rc = doline_error(DOLINE_ENOMEM, "out of memory for %zu bytes", nc);
      return;
    }
    w->mem = q;
    w->cap = nc;
  }
  memcpy(w->mem + w->len, p, n);
  w->len += n;
}

typedef struct reader {
  const unsigned char *p;
  size_t left;
  int bad;
} reader;

static void get(reader *r, void *dst, size_t n)
{
  if (r->bad || n == 0)
    return;
  if (n > r->left) {
    r->bad = 1;
    return;
  }
  memcpy(dst, r->p, n);
  r->p += n;
  r->left -= n;
}

#define PARTICLE_DOUBLES(p)                                                                  \
  {p->x, p->y, p->th, p->vx, p->vy, p->w, p->fx, p->fy, p->mz, p->r, p->m, p->inertia, p->im, \
   p->iI, p->ex, p->ey, p->em, p->x0, p->y0, p->ktr, p->krot}

static void emit(const dem_sim *s, writer *w)
{
  const dem_particles *p = &s->p;
  int n = p->n;
  int64_t iv[NI] = {s->skin_set, s->density_scaling, s->track_energy, s->par_min, s->dirty,
                    s->rebuilds, s->bonds_dirty, s->any_applied, s->next_id, n, s->pr.n,
                    s->bd.n, s->wc.n, s->nmat, s->nwall, s->nbreak, s->step, s->break_first};
  double dv[ND] = {s->grav[0], s->grav[1], s->alpha, s->dt_user, s->safety, s->gs, s->skin,
                   s->time, s->dt, s->ratio, s->e_body, s->e_damp, s->e_wall};
  put(w, MAGIC, sizeof MAGIC);
  put(w, iv, sizeof iv);
  put(w, dv, sizeof dv);
  put(w, &s->e_kin_sync, sizeof(double));
  put(w, s->idx, sizeof(int) * (size_t)s->next_id);
  put(w, p->id, sizeof(int) * (size_t)n);
  put(w, p->mat, sizeof(int) * (size_t)n);
  put(w, p->fix, (size_t)n);
  double *pd[] = PARTICLE_DOUBLES(p);
  for (size_t k = 0; k < sizeof pd / sizeof pd[0]; k++)
    put(w, pd[k], sizeof(double) * (size_t)n);
  put(w, s->mat, sizeof(dem_material) * (size_t)s->nmat);
  put(w, s->wall, sizeof(dem_wall) * (size_t)s->nwall);
  put(w, s->wall_x0, sizeof(double) * (size_t)s->nwall);
  put(w, s->wall_y0, sizeof(double) * (size_t)s->nwall);
  put(w, s->wall_fx, sizeof(double) * (size_t)s->nwall);
  put(w, s->wall_fy, sizeof(double) * (size_t)s->nwall);
  size_t np = (size_t)s->pr.n, nb = (size_t)s->bd.n, nw = (size_t)s->wc.n;
  put(w, s->pr.i, sizeof(int) * np);
  put(w, s->pr.j, sizeof(int) * np);
  put(w, s->pr.fs, sizeof(double) * np);
  put(w, s->pr.fn, sizeof(double) * np);
  put(w, s->bd.i, sizeof(int) * nb);
  put(w, s->bd.j, sizeof(int) * nb);
  put(w, s->bd.mix, sizeof(int) * nb);
  put(w, s->bd.state, nb);
  put(w, s->bd.fn, sizeof(double) * nb);
  put(w, s->bd.fs, sizeof(double) * nb);
  put(w, s->bd.mb, sizeof(double) * nb);
  put(w, s->wc.i, sizeof(int) * nw);
  put(w, s->wc.w, sizeof(int) * nw);
  put(w, s->wc.fs, sizeof(double) * nw);
  put(w, s->wc.fn, sizeof(double) * nw);
  put(w, s->breaks, sizeof(dem_break) * (size_t)s->nbreak);
  uint32_t crc = w->crc;
  put(w, &crc, sizeof crc);
}

int dem_snapshot_write(const dem_sim *s, const char *path)
{
  if (!path)
    return doline_error(DOLINE_EINVAL, "dem: snapshot path is NULL");
  writer w = {0};
  int rc = doline_atomic_begin(path, &w.a, NULL);
  if (rc)
    return doline_error_prefix(rc, "dem: snapshot %s: ", path);
  emit(s, &w);
  if (w.rc) {
    doline_atomic_abort(w.a);
    return doline_error_prefix(w.rc, "dem: snapshot %s: ", path);
  }
  rc = doline_atomic_commit(w.a);
  if (rc)
    return doline_error_prefix(rc, "dem: snapshot %s: ", path);
  return DOLINE_OK;
}

int dem_snapshot_write_mem(const dem_sim *s, void **buf, size_t *size)
{
  if (!s || !buf || !size)
    return doline_error(DOLINE_EINVAL, "dem: snapshot to memory: NULL argument");
  *buf = NULL;
  *size = 0;
  writer w = {0};
  emit(s, &w);
  if (w.rc) {
    free(w.mem);
    return doline_error_prefix(w.rc, "dem: snapshot to memory: ");
  }
  *buf = w.mem;
  *size = w.len;
  return DOLINE_OK;
}

static int load(dem_sim *s, reader *r, const char *path)
{
  char magic[8];
  int64_t iv[NI];
  double dv[ND];
  get(r, magic, sizeof magic);
  /* "DOLDEM01" (before break_first) holds one count fewer: its records start at break 0 */
  int v1 = !r->bad && !memcmp(magic, MAGIC_V1, sizeof MAGIC_V1);
  if (r->bad || (!v1 && memcmp(magic, MAGIC, sizeof MAGIC)))
    return doline_error(DOLINE_ECORRUPT, "dem: %s is not a doline DEM snapshot", path);
  get(r, iv, sizeof(int64_t) * (v1 ? NI - 1 : NI));
  if (v1)
    iv[NI - 1] = 0;
  get(r, dv, sizeof dv);
  if (r->bad)
    return doline_error(DOLINE_ECORRUPT, "dem: snapshot %s is truncated", path);
  for (int k = 8; k < 16; k++)
    if (iv[k] < 0 || iv[k] > INT32_MAX)
      return doline_error(DOLINE_ECORRUPT, "dem: snapshot %s: bad count %lld", path,
                          (long long)iv[k]);
  if (iv[17] < 0 || iv[17] > INT32_MAX - iv[15])
    return doline_error(DOLINE_ECORRUPT, "dem: snapshot %s: bad break number %lld", path, (long long)iv[17]);
  s->skin_set = (int)iv[0];
  s->density_scaling = (int)iv[1];
  s->track_energy = (int)iv[2];
  s->par_min = (int)iv[3];
  s->rebuilds = (int)iv[5];
  s->bonds_dirty = (int)iv[6];
  s->any_applied = (int)iv[7];
  int next_id = (int)iv[8], n = (int)iv[9], np = (int)iv[10], nb = (int)iv[11];
  int nw = (int)iv[12], nmat = (int)iv[13], nwall = (int)iv[14], nbreak = (int)iv[15];
  s->step = iv[16];
  s->break_first = (int)iv[17];
  /* The counts must be consistent and their arrays must fit in the bytes that are left, so a
   * damaged or hostile file can never make the loader allocate more than the file holds (the
   * mixed-material table grows as nmat^2, hence its own bound). */
  enum { NPD = 21 }; /* entries of PARTICLE_DOUBLES */
  uint64_t need = 4u * (uint64_t)next_id + (uint64_t)n * (4 + 4 + 1 + 8 * NPD) +
                  (uint64_t)nmat * sizeof(dem_material) + (uint64_t)nwall * (sizeof(dem_wall) + 32) +
                  (uint64_t)np * 24 + (uint64_t)nb * 37 + (uint64_t)nw * 24 +
                  (uint64_t)nbreak * sizeof(dem_break) + sizeof(double);
  if (n > next_id || nmat > 1024 || need > r->left)
    return doline_error(DOLINE_ECORRUPT,
                        "dem: snapshot %s: counts (%d particles of %d IDs, %d materials, %d pairs, "
                        "%d bonds) do not fit the %zu bytes left", path, n, next_id, nmat, np, nb,
                        r->left);
  s->grav[0] = dv[0];
  s->grav[1] = dv[1];
  s->alpha = dv[2];
  s->dt_user = dv[3];
  s->safety = dv[4];
  s->gs = dv[5];
  s->skin = dv[6];
  s->time = dv[7];
  s->dt = dv[8];
  s->ratio = dv[9];
  s->e_body = dv[10];
  s->e_damp = dv[11];
  s->e_wall = dv[12];
  get(r, &s->e_kin_sync, sizeof(double));
  int rc;
  if ((rc = dem_grow((void **)&s->idx, sizeof(int), &s->idx_cap, next_id + 1)) ||
      (rc = dem_particles_reserve(s, n + 1)) ||
      (rc = dem_grow((void **)&s->mat, sizeof *s->mat, &s->mat_cap, nmat + 1)) ||
      (rc = dem_lists_reserve(s, np + 1, nb + 1, nw + 1)) ||
      (rc = dem_grow((void **)&s->breaks, sizeof *s->breaks, &s->break_cap, nbreak + 1)))
    return rc;
  s->next_id = next_id;
  s->p.n = n;
  s->nmat = nmat;
  s->pr.n = np;
  s->bd.n = nb;
  s->wc.n = nw;
  s->nbreak = nbreak;
  dem_particles *p = &s->p;
  get(r, s->idx, sizeof(int) * (size_t)next_id);
  get(r, p->id, sizeof(int) * (size_t)n);
  get(r, p->mat, sizeof(int) * (size_t)n);
  get(r, p->fix, (size_t)n);
  double *pd[] = PARTICLE_DOUBLES(p);
  _Static_assert(sizeof pd / sizeof pd[0] == NPD, "NPD must count PARTICLE_DOUBLES");
  for (size_t k = 0; k < sizeof pd / sizeof pd[0]; k++)
    get(r, pd[k], sizeof(double) * (size_t)n);
  get(r, s->mat, sizeof(dem_material) * (size_t)nmat);
  /* walls through the public call (allocates the side arrays), then overwrite */
  for (int k = 0; k < nwall && !r->bad; k++) {
    dem_wall wl;
    get(r, &wl, sizeof wl);
    if (!r->bad && (rc = dem_wall_add(s, &wl, NULL)))
      return rc;
  }
  get(r, s->wall_x0, sizeof(double) * (size_t)nwall);
  get(r, s->wall_y0, sizeof(double) * (size_t)nwall);
  get(r, s->wall_fx, sizeof(double) * (size_t)nwall);
  get(r, s->wall_fy, sizeof(double) * (size_t)nwall);
  get(r, s->pr.i, sizeof(int) * (size_t)np);
  get(r, s->pr.j, sizeof(int) * (size_t)np);
  get(r, s->pr.fs, sizeof(double) * (size_t)np);
  get(r, s->pr.fn, sizeof(double) * (size_t)np);
  get(r, s->bd.i, sizeof(int) * (size_t)nb);
  get(r, s->bd.j, sizeof(int) * (size_t)nb);
  get(r, s->bd.mix, sizeof(int) * (size_t)nb);
  get(r, s->bd.state, (size_t)nb);
  get(r, s->bd.fn, sizeof(double) * (size_t)nb);
  get(r, s->bd.fs, sizeof(double) * (size_t)nb);
  get(r, s->bd.mb, sizeof(double) * (size_t)nb);
  get(r, s->wc.i, sizeof(int) * (size_t)nw);
  get(r, s->wc.w, sizeof(int) * (size_t)nw);
  get(r, s->wc.fs, sizeof(double) * (size_t)nw);
  get(r, s->wc.fn, sizeof(double) * (size_t)nw);
  get(r, s->breaks, sizeof(dem_break) * (size_t)nbreak);
  if (r->bad)
    return doline_error(DOLINE_ECORRUPT, "dem: snapshot %s is truncated", path);
  /* index sanity before anything dereferences them */
  for (int k = 0; k < np; k++)
    if (s->pr.i[k] < 0 || s->pr.i[k] >= n || s->pr.j[k] < 0 || s->pr.j[k] >= n)
      return doline_error(DOLINE_ECORRUPT, "dem: snapshot %s: bad pair %d", path, k);
  for (int k = 0; k < nb; k++)
    if (s->bd.i[k] < 0 || s->bd.i[k] >= n || s->bd.j[k] < 0 || s->bd.j[k] >= n ||
        s->bd.mix[k] < 0 || s->bd.mix[k] >= nmat * nmat)
      return doline_error(DOLINE_ECORRUPT, "dem: snapshot %s: bad bond %d", path, k);
  for (int k = 0; k < nw; k++)
    if (s->wc.i[k] < 0 || s->wc.i[k] >= n || s->wc.w[k] < 0 || s->wc.w[k] >= nwall)
      return doline_error(DOLINE_ECORRUPT, "dem: snapshot %s: bad wall contact %d", path, k);
  for (int i = 0; i < n; i++)
    if (p->mat[i] < 0 || p->mat[i] >= nmat || p->id[i] < 0 || p->id[i] >= next_id)
      return doline_error(DOLINE_ECORRUPT, "dem: snapshot %s: bad particle %d", path, i);
  /* the ID map: each particle's ID maps back to it, and no other ID is live */
  int live = 0;
  for (int id = 0; id < next_id; id++) {
    const int i = s->idx[id];
    if (i < -1 || i >= n || (i >= 0 && p->id[i] != id))
      return doline_error(DOLINE_ECORRUPT, "dem: snapshot %s: bad ID map at ID %d", path, id);
    live += i >= 0;
  }
  if (live != n)
    return doline_error(DOLINE_ECORRUPT, "dem: snapshot %s: %d IDs map to the %d particles", path, live, n);
  for (int k = 0; k < s->wc.n; k++) /* the recomputed per-step arrays start at zero */
    s->wc.ox[k] = s->wc.oy[k] = s->wc.om[k] = 0.0;
  if ((rc = dem_mix_build(s)))
    return rc;
  if ((rc = dem_relink(s)))
    return rc;
  s->dirty = (int)iv[4]; /* after dem_wall_add, which marks the state dirty */
  return DOLINE_OK;
}

/* Verifies the trailing CRC-32 of buf[0..len) and decodes it; path labels the messages. */
static int decode(dem_sim **out, const unsigned char *buf, size_t len, const char *path)
{
  uint32_t crc;
  if (len < sizeof MAGIC + sizeof crc)
    return doline_error(DOLINE_ECORRUPT, "dem: snapshot %s is truncated", path);
  memcpy(&crc, buf + len - sizeof crc, sizeof crc);
  if (doline_crc32(0, buf, len - sizeof crc) != crc)
    return doline_error(DOLINE_ECORRUPT, "dem: snapshot %s: checksum mismatch", path);
  dem_sim *s;
  int rc = dem_create(&s);
  if (rc)
    return rc;
  reader r = {buf, len - sizeof crc, 0};
  rc = load(s, &r, path);
  if (rc) {
    dem_destroy(s);
    return rc;
  }
  *out = s;
  return DOLINE_OK;
}

int dem_snapshot_read(dem_sim **out, const char *path)
{
  *out = NULL;
  FILE *f = fopen(path, "rb");
  if (!f)
    return doline_error(DOLINE_EIO, "dem: cannot open snapshot %s", path);
  unsigned char *buf = NULL;
  size_t len = 0, cap = 0;
  for (;;) {
    if (len == cap) {
      cap = cap ? 2 * cap : 1 << 20;
      unsigned char *q = realloc(buf, cap);
      if (!q) {
        free(buf);
        fclose(f);
        return doline_error(DOLINE_ENOMEM, "dem: cannot read snapshot %s", path);
      }
      buf = q;
    }
    size_t got = fread(buf + len, 1, cap - len, f);
    len += got;
    if (got == 0)
      break;
  }
  int err = ferror(f);
  fclose(f);
  if (err) {
    free(buf);
    return doline_error(DOLINE_EIO, "dem: error reading snapshot %s", path);
  }
  int rc = decode(out, buf, len, path);
  free(buf);
  return rc;
}

int dem_snapshot_read_mem(dem_sim **out, const void *buf, size_t size, const char *label)
{
  if (!out)
    return doline_error(DOLINE_EINVAL, "dem: snapshot from memory: NULL result pointer");
  *out = NULL;
  if (!buf && size)
    return doline_error(DOLINE_EINVAL, "dem: snapshot from memory: NULL buffer");
  return decode(out, buf, size, label ? label : "(memory)");
}
