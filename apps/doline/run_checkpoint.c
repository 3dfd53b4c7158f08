/* Checkpoints of doline run (run_model.h, issue 9): DIR/checkpoint.ck and the one before it,
 * DIR/checkpoint.prev.ck, in the container of doline/io.h.
 *
 * Write order: the new checkpoint goes complete (atomically: temporary file, fsync, rename)
 * to DIR/checkpoint.new.ck, then checkpoint.ck is renamed to checkpoint.prev.ck and
 * checkpoint.new.ck to checkpoint.ck, then the directory is fsync'ed. A crash before the first
 * rename leaves the old pair; between the renames, checkpoint.prev.ck is the newest complete
 * one (checkpoint.ck is missing and the reader falls back); after, the new pair. */
#define _POSIX_C_SOURCE 200809L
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
