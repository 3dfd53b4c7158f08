/* Checkpoints of doline run (run_model.h, issue 9): DIR/checkpoint.ck and the one before it,
 * DIR/checkpoint.prev.ck, in the container of doline/io.h.
 *
 * Write order: the new checkpoint goes complete (atomically: temporary file, fsync, rename)
 * to DIR/checkpoint.new.ck, then checkpoint.ck is renamed to checkpoint.prev.ck and
 * checkpoint.new.ck to checkpoint.ck, then the directory is fsync'ed. A crash before the first
 * rename leaves the old pair; between the renames, checkpoint.prev.ck is the newest complete
 * one (checkpoint.ck is missing and the reader falls back); after, the new pair. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "run_model.h"

#define RUN_CHECKPOINT_NEW "checkpoint.new.ck"

/* "meta": magic, stage, round, doline version; fixed size, little-endian round. */
static const char META_MAGIC[8] = {'D', 'O', 'L', 'R', 'U', 'N', 'M', '1'};
enum { META_STAGE = 32, META_VERSION = 32, META_SIZE = 8 + META_STAGE + 8 + META_VERSION };

static void meta_encode(unsigned char m[META_SIZE], const char *stage, long long round)
{
  memset(m, 0, META_SIZE);
  memcpy(m, META_MAGIC, 8);
  snprintf((char *)m + 8, META_STAGE, "%s", stage);
  unsigned long long r = (unsigned long long)round;
  for (int k = 0; k < 8; k++)
    m[8 + META_STAGE + k] = (unsigned char)(r >> (8 * k));
  snprintf((char *)m + 8 + META_STAGE + 8, META_VERSION, "%s", doline_version());
}

static int meta_decode(const char *path, const unsigned char *m, size_t n, run_checkpoint *ck)
{
  if (n != META_SIZE || memcmp(m, META_MAGIC, 8))
    return doline_error(DOLINE_ECORRUPT, "%s: section 'meta': not a doline run checkpoint (%zu bytes)", path, n);
  const char *stage = (const char *)m + 8, *version = (const char *)m + 8 + META_STAGE + 8;
  if (!memchr(stage, '\0', META_STAGE) || !stage[0] || !memchr(version, '\0', META_VERSION))
    return doline_error(DOLINE_ECORRUPT, "%s: section 'meta': stage or version not a string", path);
  /* snapshots are for restart on the same build (dem.h) */
  if (strcmp(version, doline_version()))
    return doline_error(DOLINE_EUNSUP, "%s: written by doline %s, this is doline %s; allowed: resume with the same build",
                        path, version, doline_version());
  unsigned long long r = 0;
  for (int k = 7; k >= 0; k--)
    r = (r << 8) | m[8 + META_STAGE + k];
  snprintf(ck->stage, sizeof ck->stage, "%s", stage);
  ck->round = (long long)r;
  return DOLINE_OK;
}

static int fsync_dir(const char *dir)
{
  int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0)
    return -1;
  int r = fsync(fd);
  close(fd);
  return r;
}

enum { MAX_EXTRA = 64 };

int run_checkpoint_write_sections(const char *dir, const char *stage, long long round,
                                  const dem_sim *sim, size_t n, const char *const *names,
                                  const void *const *data, const size_t *sizes)
{
  if (!dir || !sim || !stage || !stage[0] || strlen(stage) >= META_STAGE)
    return doline_error(DOLINE_EINVAL, "checkpoint: no directory or sim, or stage '%s' not 1-%d characters",
                        stage ? stage : "(null)", META_STAGE - 1);
  if (n > MAX_EXTRA || (n && (!names || !data || !sizes)))
    return doline_error(DOLINE_EINVAL, "checkpoint: %zu sections (allowed: at most %d) or NULL arrays", n,
                        MAX_EXTRA);
  for (size_t k = 0; k < n; k++)
    if (!names[k] || !strcmp(names[k], "meta") || !strcmp(names[k], "sim"))
      return doline_error(DOLINE_EINVAL, "checkpoint: section name '%s' is reserved or NULL",
                          names[k] ? names[k] : "(null)");
  char cur[4200], prev[4200], nxt[4200];
  snprintf(cur, sizeof cur, "%s/%s", dir, RUN_CHECKPOINT);
  snprintf(prev, sizeof prev, "%s/%s", dir, RUN_CHECKPOINT_PREV);
  snprintf(nxt, sizeof nxt, "%s/%s", dir, RUN_CHECKPOINT_NEW);
  void *snap = NULL;
  size_t snap_n = 0;
  int rc = dem_snapshot_write_mem(sim, &snap, &snap_n);
  if (rc)
    return doline_error_prefix(rc, "checkpoint %s: ", cur);
  unsigned char meta[META_SIZE];
  meta_encode(meta, stage, round);
  const char *nm[MAX_EXTRA + 2] = {"meta", "sim"};
  const void *dt[MAX_EXTRA + 2] = {meta, snap};
  size_t sz[MAX_EXTRA + 2] = {META_SIZE, snap_n};
  for (size_t k = 0; k < n; k++) {
    nm[k + 2] = names[k];
    dt[k + 2] = sizes[k] ? data[k] : NULL;
    sz[k + 2] = sizes[k];
  }
  rc = doline_ckpt_write(nxt, n + 2, nm, dt, sz);
  free(snap);
  if (rc)
    return rc;
  if (rename(cur, prev) != 0 && errno != ENOENT) {
    int e = errno;
    unlink(nxt);
    return doline_error(DOLINE_EIO, "checkpoint: renaming %s to %s: %s", cur, prev, strerror(e));
  }
  if (rename(nxt, cur) != 0) {
    int e = errno;
    return doline_error(DOLINE_EIO, "checkpoint: renaming %s to %s: %s", nxt, cur, strerror(e));
  }
  if (fsync_dir(dir) != 0 && errno != EINVAL)
    return doline_error(DOLINE_EIO, "checkpoint: fsync of directory %s: %s", dir, strerror(errno));
  return DOLINE_OK;
}

int run_checkpoint_write(const char *dir, const char *stage, long long round, const dem_sim *sim,
                         const void *model_blob, size_t model_size, const void *driver_blob,
                         size_t driver_size)
{
  if ((model_size && !model_blob) || (driver_size && !driver_blob))
    return doline_error(DOLINE_EINVAL, "checkpoint: blob of %zu bytes without data", model_size ? model_size : driver_size);
  const char *names[2] = {"model", "driver"};
  const void *data[2] = {model_blob, driver_blob};
  size_t sizes[2] = {model_size, driver_size};
  return run_checkpoint_write_sections(dir, stage, round, sim, 2, names, data, sizes);
}

void run_checkpoint_free(run_checkpoint *ck)
{
  if (!ck)
    return;
  dem_destroy(ck->sim);
  free(ck->model);
  free(ck->driver);
  doline_ckpt_destroy(ck->file);
  memset(ck, 0, sizeof *ck);
}

int run_checkpoint_section(const run_checkpoint *ck, const char *name, const void **data, size_t *size)
{
  if (!ck || !ck->file)
    return doline_error(DOLINE_EINVAL, "checkpoint: none read");
  return doline_ckpt_section(ck->file, name, data, size);
}

int run_checkpoint_get(void *ck, const char *name, const void **data, size_t *size)
{
  return run_checkpoint_section(ck, name, data, size);
}

/* An optional section (absent: empty). */
static int copy_section(const doline_ckpt *f, const char *name, void **out, size_t *n)
{
  const void *d = NULL;
  *out = NULL;
  *n = 0;
  for (size_t k = 0; k < doline_ckpt_count(f); k++)
    if (!strcmp(doline_ckpt_name(f, k), name))
      doline_ckpt_section(f, name, &d, n);
  if (!d)
    return DOLINE_OK;
  if (*n == 0)
    return DOLINE_OK;
  if (!(*out = malloc(*n)))
    return doline_error(DOLINE_ENOMEM, "%s: out of memory for section '%s'", doline_ckpt_path(f), name);
  memcpy(*out, d, *n);
  return DOLINE_OK;
}

/* One file, every section checked; ck filled only on success. */
static int read_one(const char *path, run_checkpoint *ck)
{
  memset(ck, 0, sizeof *ck);
  doline_ckpt *f = NULL;
  int rc = doline_ckpt_read(path, &f);
  if (rc)
    return rc;
  const void *d = NULL;
  size_t n = 0;
  char label[4300];
  if (!(rc = doline_ckpt_section(f, "meta", &d, &n)))
    rc = meta_decode(path, d, n, ck);
  if (!rc && !(rc = doline_ckpt_section(f, "sim", &d, &n))) {
    snprintf(label, sizeof label, "%s section 'sim'", path);
    rc = dem_snapshot_read_mem(&ck->sim, d, n, label);
  }
  if (!rc)
    rc = copy_section(f, "model", &ck->model, &ck->model_size);
  if (!rc)
    rc = copy_section(f, "driver", &ck->driver, &ck->driver_size);
  ck->file = f;
  if (rc) {
    run_checkpoint_free(ck);
    return rc;
  }
  snprintf(ck->path, sizeof ck->path, "%s", path);
  return DOLINE_OK;
}

int run_checkpoint_read(const char *dir, run_checkpoint *ck)
{
  char cur[4200], prev[4200], why[1024];
  snprintf(cur, sizeof cur, "%s/%s", dir, RUN_CHECKPOINT);
  snprintf(prev, sizeof prev, "%s/%s", dir, RUN_CHECKPOINT_PREV);
  int rc1 = read_one(cur, ck);
  if (rc1 == DOLINE_OK)
    return DOLINE_OK;
  snprintf(why, sizeof why, "%s", doline_errmsg());
  int rc2 = read_one(prev, ck);
  if (rc2 == DOLINE_OK) {
    ck->fallback = 1;
    doline_log_warn("checkpoint %s unusable (%s); resuming from the previous one, %s (round %lld)", cur, why,
                    prev, ck->round);
    return DOLINE_OK;
  }
  char why2[1024];
  snprintf(why2, sizeof why2, "%s", doline_errmsg());
  int rc = (rc1 == DOLINE_EIO && rc2 == DOLINE_EIO) ? DOLINE_EIO : DOLINE_ECORRUPT;
  return doline_error(rc, "no usable checkpoint in %s: %s; and %s", dir, why, why2);
}

/* ---- the run_model as the "model" blob ----
 * magic "DOLMODL1" | u64 len + case path | u64 len + case text | u64 sizeof report + report |
 * y_surface, x_min, x_max (doubles). Native byte order and struct layout: the checkpoint is for
 * resuming on the same build (the meta section checks the version). */
static const char MODEL_MAGIC[8] = {'D', 'O', 'L', 'M', 'O', 'D', 'L', '1'};

typedef struct blob_reader {
  const unsigned char *p;
  size_t left;
} blob_reader;

static int take(blob_reader *r, void *dst, size_t n)
{
  if (n > r->left)
    return 0;
  if (dst)
    memcpy(dst, r->p, n);
  r->p += n;
  r->left -= n;
  return 1;
}

/* A length-prefixed string, the length checked against the bytes left before allocating. */
static int take_string(blob_reader *r, char **out)
{
  uint64_t n = 0;
  *out = NULL;
  if (!take(r, &n, sizeof n) || n > r->left)
    return 0;
  if (!(*out = malloc((size_t)n + 1)))
    return 0;
  take(r, *out, (size_t)n);
  (*out)[n] = '\0';
  return memchr(*out, '\0', (size_t)n) == NULL;
}

int run_model_pack(const run_model *m, void **blob, size_t *size)
{
  *blob = NULL;
  *size = 0;
  const char *path = doline_case_path(m->s->c), *text = doline_case_text(m->s->c);
  if (!path)
    path = "";
  if (!text)
    return doline_error(DOLINE_EINVAL, "checkpoint: the model has no case text");
  /* the case file's absolute path: the case's relative paths are resolved from its directory
   * again on --resume, which may be given from another working directory. Its directory is
   * made absolute, not the file (a symlinked case resolves from where the link lies, as the
   * run did) */
  char *abs = NULL;
  if (*path) {
    const char *slash = strrchr(path, '/');
    char *dir = run_path_dir(path), *d = dir ? realpath(dir, NULL) : NULL;
    size_t na = d ? strlen(d) + strlen(path) + 2 : 0;
    if (d && (abs = malloc(na)))
      snprintf(abs, na, "%s/%s", strcmp(d, "/") ? d : "", slash ? slash + 1 : path);
    free(dir);
    free(d);
  }
  if (abs)
    path = abs;
  uint64_t np = strlen(path), nt = strlen(text), nr = sizeof m->assembly;
  size_t n = 8 + 8 + np + 8 + nt + 8 + nr + 3 * sizeof(double);
  unsigned char *b = malloc(n), *q = b;
  if (!b) {
    free(abs);
    return doline_error(DOLINE_ENOMEM, "checkpoint: out of memory for the model (%zu bytes)", n);
  }
  memcpy(q, MODEL_MAGIC, 8), q += 8;
  memcpy(q, &np, 8), q += 8;
  memcpy(q, path, np), q += np;
  memcpy(q, &nt, 8), q += 8;
  memcpy(q, text, nt), q += nt;
  memcpy(q, &nr, 8), q += 8;
  memcpy(q, &m->assembly, nr), q += nr;
  const double v[3] = {m->y_surface, m->x_min, m->x_max};
  memcpy(q, v, sizeof v);
  free(abs);
  *blob = b;
  *size = n;
  return DOLINE_OK;
}

/* Parses the blob; path/text/rep/v may be NULL (skipped). */
static int model_parse(const void *blob, size_t size, char **path, char **text, dem_assembly_report *rep,
                       double v[3])
{
  blob_reader r = {blob, size};
  char magic[8], *p = NULL, *t = NULL;
  uint64_t nr = 0;
  int ok = take(&r, magic, 8) && !memcmp(magic, MODEL_MAGIC, 8) && take_string(&r, &p) && take_string(&r, &t) &&
           take(&r, &nr, 8) && nr == sizeof *rep && take(&r, rep, sizeof *rep) && take(&r, v, 3 * sizeof(double)) &&
           r.left == 0;
  if (!ok) {
    free(p);
    free(t);
    return doline_error(DOLINE_ECORRUPT, "checkpoint section 'model': not a doline run model (%zu bytes)", size);
  }
  if (path)
    *path = p;
  else
    free(p);
  if (text)
    *text = t;
  else
    free(t);
  return DOLINE_OK;
}

int run_model_blob_case(const void *blob, size_t size, char **case_path, char **case_text)
{
  dem_assembly_report rep;
  double v[3];
  *case_path = *case_text = NULL;
  return model_parse(blob, size, case_path, case_text, &rep, v);
}

char *run_path_dir(const char *path)
{
  const char *slash = path ? strrchr(path, '/') : NULL;
  size_t n = !slash ? 1 : slash == path ? 1 : (size_t)(slash - path);
  char *d = malloc(n + 1);
  if (d) {
    memcpy(d, slash ? path : ".", n);
    d[n] = '\0';
  }
  return d;
}

int run_checkpoint_case(const run_checkpoint *ck, doline_case **c)
{
  *c = NULL;
  char *path = NULL, *text = NULL, *cdir = NULL;
  int rc = run_model_blob_case(ck->model, ck->model_size, &path, &text);
  if (rc)
    return doline_error_prefix(rc, "%s: ", ck->path);
  /* its paths need not exist now: a resume writes where it was and reads the box from the
   * checkpoint (a deleted [case] assembly source refused the resume) */
  rc = (cdir = run_path_dir(path)) ? doline_case_parse_string_map(text, path, cdir, NULL, 0,
                                                                  DOLINE_CASE_PATHS_UNCHECKED, c)
                                   : doline_error(DOLINE_ENOMEM, "out of memory");
  if (rc)
    doline_error_prefix(rc, "%s: the case it holds: ", ck->path);
  free(cdir);
  free(path);
  free(text);
  return rc;
}

int run_model_restore(const run_setup *s, run_model *m, run_checkpoint *ck)
{
  memset(m, 0, sizeof *m);
  double v[3];
  int rc = model_parse(ck->model, ck->model_size, NULL, NULL, &m->assembly, v);
  if (rc)
    return doline_error_prefix(rc, "%s: ", ck->path);
  if (!ck->sim)
    return doline_error(DOLINE_EINVAL, "%s: no sim to restore", ck->path);
  m->s = s;
  m->sim = ck->sim;
  ck->sim = NULL;
  m->y_surface = v[0];
  m->x_min = v[1];
  m->x_max = v[2];
  if (s->threads > 0 && (rc = dem_set_threads(m->sim, s->threads)))
    return rc;
  return DOLINE_OK;
}

int run_checkpoint_due(const run_setup *s, long long round, double *last)
{
  if (s->checkpoint_rounds <= 0)
    return 0;
  double interval = 0.0, now = doline_clock_seconds();
  doline_case_get_double(s->c, "output", "checkpoint_interval", &interval);
  int due = round > 0 && round % s->checkpoint_rounds == 0;
  if (!due && interval > 0.0 && last && now - *last >= interval)
    due = 1;
  if (due && last)
    *last = now;
  return due;
}
