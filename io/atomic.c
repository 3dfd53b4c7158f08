/* Atomic file replacement: temporary file in the target's directory, fsync, rename,
 * fsync of the directory (doline/io.h). POSIX rename() replaces the target atomically, so a
 * reader or a crash sees either the old or the new file, never a mixture. */
#define _POSIX_C_SOURCE 200809L
#include "doline/io.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

struct doline_atomic {
  char *path;     /* target */
  char *tmp;      /* temporary file next to it */
  char *dir;      /* directory of both, for the final fsync */
  FILE *f;
};

static char *dup_str(const char *s)
{
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d)
    memcpy(d, s, n);
  return d;
}

static void free_handle(doline_atomic *a)
{
  if (!a)
    return;
  if (a->f)
    fclose(a->f);
  free(a->path);
  free(a->tmp);
  free(a->dir);
  free(a);
}

int doline_atomic_begin(const char *path, doline_atomic **out, const char **tmp_path)
{
  if (!path || !*path || !out)
    return doline_error(DOLINE_EINVAL, "atomic write: empty path or NULL handle");
  *out = NULL;
  if (tmp_path)
    *tmp_path = NULL;
  size_t len = strlen(path);
  if (path[len - 1] == '/')
    return doline_error(DOLINE_EINVAL, "atomic write: '%s' names a directory", path);
  doline_atomic *a = calloc(1, sizeof *a);
  if (!a)
    return doline_error(DOLINE_ENOMEM, "atomic write: out of memory");
  a->path = dup_str(path);
  const char *slash = strrchr(path, '/');
  size_t dlen = slash ? (size_t)(slash - path) : 0;
  a->dir = malloc(dlen + 2);
  a->tmp = malloc(len + 32);
  if (!a->path || !a->dir || !a->tmp) {
    free_handle(a);
    return doline_error(DOLINE_ENOMEM, "atomic write: out of memory");
  }
  if (slash) {
    memcpy(a->dir, path, dlen ? dlen : 1); /* "/x" -> dir "/" */
    a->dir[dlen ? dlen : 1] = '\0';
  } else {
    strcpy(a->dir, ".");
  }
  const char *base = slash ? slash + 1 : path;
  /* Our own unique name (not mkstemp) so the file gets 0666 minus umask like any other. */
  unsigned seed = (unsigned)getpid() ^ (unsigned)time(NULL) ^ (unsigned)(size_t)a;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; attempt++) {
    seed = seed * 1103515245u + 12345u;
    snprintf(a->tmp, len + 32, "%.*s.%s.tmp.%06x", (int)(base - path), path, base,
             (seed >> 8) & 0xFFFFFFu);
    fd = open(a->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST)
      break;
  }
  if (fd < 0) {
    int e = errno;
    free_handle(a);
    return doline_error(DOLINE_EIO, "%s: cannot create temporary file: %s", path, strerror(e));
  }
  a->f = fdopen(fd, "wb");
  if (!a->f) {
    int e = errno;
    close(fd);
    unlink(a->tmp);
    free_handle(a);
    return doline_error(DOLINE_EIO, "%s: cannot open temporary file: %s", path, strerror(e));
  }
  *out = a;
  if (tmp_path)
    *tmp_path = a->tmp;
  return DOLINE_OK;
}

FILE *doline_atomic_stream(doline_atomic *a) { return a ? a->f : NULL; }

int doline_atomic_write(doline_atomic *a, const void *buf, size_t n)
{
  if (!a || !a->f || (!buf && n))
    return doline_error(DOLINE_EINVAL, "atomic write: NULL handle or buffer");
  if (n && fwrite(buf, 1, n, a->f) != n)
    return doline_error(DOLINE_EIO, "%s: writing temporary file %s: %s", a->path, a->tmp,
                        strerror(errno));
  return DOLINE_OK;
}

void doline_atomic_abort(doline_atomic *a)
{
  if (!a)
    return;
  if (a->f) {
    fclose(a->f);
    a->f = NULL;
  }
  unlink(a->tmp);
  free_handle(a);
}

static int fsync_path(const char *p, int flags)
{
  int fd = open(p, flags | O_CLOEXEC);
  if (fd < 0)
    return -1;
  int r = fsync(fd);
  int e = errno;
  close(fd);
  errno = e;
  return r;
}

int doline_atomic_commit(doline_atomic *a)
{
  if (!a)
    return doline_error(DOLINE_EINVAL, "atomic write: NULL handle");
  const char *step = NULL;
  int e = 0;
  if (a->f) {
    if (fflush(a->f) != 0) {
      step = "flushing";
    } else if (fsync(fileno(a->f)) != 0) {
      step = "fsync of";
    }
    if (step)
      e = errno;
    if (fclose(a->f) != 0 && !step) {
      step = "closing";
      e = errno;
    }
    a->f = NULL;
  }
  /* Another library (HDF5) may have rewritten the file by name: sync it by name too. */
  if (!step && fsync_path(a->tmp, O_RDONLY) != 0) {
    step = "fsync of";
    e = errno;
  }
  if (!step && rename(a->tmp, a->path) != 0) {
    step = "renaming";
    e = errno;
  }
  if (step) {
    unlink(a->tmp);
    int code = doline_error(DOLINE_EIO, "%s: %s temporary file %s failed: %s", a->path, step,
                            a->tmp, strerror(e));
    free_handle(a);
    return code;
  }
  /* The rename is durable only once the directory entry is on disk. */
  if (fsync_path(a->dir, O_RDONLY | O_DIRECTORY) != 0 && errno != EINVAL) {
    e = errno;
    int code = doline_error(DOLINE_EIO, "%s: fsync of directory %s failed: %s", a->path, a->dir,
                            strerror(e));
    free_handle(a);
    return code;
  }
  free_handle(a);
  return DOLINE_OK;
}

int doline_write_atomic(const char *path, const void *buf, size_t n)
{
  doline_atomic *a;
  int rc = doline_atomic_begin(path, &a, NULL);
  if (rc)
    return rc;
  rc = doline_atomic_write(a, buf, n);
  if (rc) {
    doline_atomic_abort(a);
    return rc;
  }
  return doline_atomic_commit(a);
}
