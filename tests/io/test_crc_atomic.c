/* CRC-32 against its published check value, and atomic writes: a commit replaces the file
 * whole, an uncommitted write (a simulated crash) leaves the old file intact. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <sys/wait.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "doline/io.h"

static char *slurp(const char *path, size_t *n)
{
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  char *buf = malloc(1 << 20);
  *n = fread(buf, 1, 1 << 20, f);
  fclose(f);
  return buf;
}

/* Files in dir whose name starts with prefix (the temporary files left behind). */
static int count_prefix(const char *dir, const char *prefix)
{
  DIR *d = opendir(dir);
  int n = 0;
  struct dirent *e;
  while (d && (e = readdir(d)))
    n += !strncmp(e->d_name, prefix, strlen(prefix));
  if (d)
    closedir(d);
  return n;
}

int main(void)
{
  /* CRC-32/ISO-HDLC check value (Catalogue of parametrised CRC algorithms). */
  CHECK(doline_crc32(0, "123456789", 9) == 0xCBF43926u);
  CHECK(doline_crc32(0, "", 0) == 0u);
  /* Known value: CRC-32 of "The quick brown fox jumps over the lazy dog" is 0x414FA339. */
  const char *fox = "The quick brown fox jumps over the lazy dog";
  CHECK(doline_crc32(0, fox, strlen(fox)) == 0x414FA339u);
  /* Incremental in two chunks gives the same value as one pass. */
  CHECK(doline_crc32(doline_crc32(0, "12345", 5), "6789", 4) == 0xCBF43926u);

  char dir[] = "/tmp/doline-atomic-XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  char path[256];
  snprintf(path, sizeof path, "%s/state.chk", dir);

  /* First write creates the file. */
  const char *v1 = "checkpoint version 1\n";
  CHECK(doline_write_atomic(path, v1, strlen(v1)) == DOLINE_OK);
  size_t n = 0;
  char *got = slurp(path, &n);
  CHECK(got && n == strlen(v1) && !memcmp(got, v1, n));
  free(got);

  /* A crash before commit: data written to the temporary file, never committed. */
  doline_atomic *a = NULL;
  const char *tmp = NULL;
  CHECK(doline_atomic_begin(path, &a, &tmp) == DOLINE_OK);
  CHECK(tmp && strstr(tmp, dir) == tmp); /* same directory, so rename is atomic */
  CHECK(doline_atomic_write(a, "half-written garbage", 20) == DOLINE_OK);
  fflush(doline_atomic_stream(a));
  got = slurp(path, &n);
  CHECK(got && n == strlen(v1) && !memcmp(got, v1, n)); /* old file intact meanwhile */
  free(got);
  doline_atomic_abort(a);
  got = slurp(path, &n);
  CHECK(got && n == strlen(v1) && !memcmp(got, v1, n)); /* and after the abort */
  free(got);
  CHECK(count_prefix(dir, ".state.chk.tmp.") == 0);   /* abort removed the temporary */

  /* A real crash: a child process begins a write, writes, and dies without committing. */
  pid_t pid = fork();
  if (pid == 0) {
    doline_atomic *c = NULL;
    if (doline_atomic_begin(path, &c, NULL) == DOLINE_OK) {
      doline_atomic_write(c, "torn", 4);
      fflush(doline_atomic_stream(c));
    }
    _exit(0); /* no commit, no abort, no atexit handlers */
  }
  int st = 0;
  CHECK(pid > 0 && waitpid(pid, &st, 0) == pid && WIFEXITED(st));
  got = slurp(path, &n);
  CHECK(got && n == strlen(v1) && !memcmp(got, v1, n));
  free(got);
  CHECK(count_prefix(dir, ".state.chk.tmp.") == 1); /* the crash leaves only a stray temporary */
  DIR *dd = opendir(dir);
  struct dirent *de;
  while (dd && (de = readdir(dd))) /* clean it up as a restart would */
    if (!strncmp(de->d_name, ".state.chk.tmp.", 15)) {
      char stray[512];
      snprintf(stray, sizeof stray, "%s/%s", dir, de->d_name);
      unlink(stray);
    }
  if (dd)
    closedir(dd);

  /* Streaming write and commit replaces the content whole. */
  CHECK(doline_atomic_begin(path, &a, NULL) == DOLINE_OK);
  char big[100000];
  for (size_t i = 0; i < sizeof big; i++)
    big[i] = (char)('a' + i % 26);
  CHECK(doline_atomic_write(a, big, 50000) == DOLINE_OK);
  fwrite(big + 50000, 1, 50000, doline_atomic_stream(a));
  CHECK(doline_atomic_commit(a) == DOLINE_OK);
  got = slurp(path, &n);
  CHECK(got && n == sizeof big && !memcmp(got, big, n));
  CHECK(got && doline_crc32(0, got, n) == doline_crc32(0, big, sizeof big));
  free(got);
  CHECK(count_prefix(dir, ".state.chk.tmp.") == 0);

  /* A writer that recreates the temporary by name (as HDF5 does) is committed too. */
  CHECK(doline_atomic_begin(path, &a, &tmp) == DOLINE_OK);
  FILE *f = fopen(tmp, "wb");
  fputs("by name\n", f);
  fclose(f);
  CHECK(doline_atomic_commit(a) == DOLINE_OK);
  got = slurp(path, &n);
  CHECK(got && n == 8 && !memcmp(got, "by name\n", 8));
  free(got);

  /* Errors: a missing directory gives DOLINE_EIO with the path in the message. */
  CHECK(doline_write_atomic("/nonexistent-dir/x.chk", "x", 1) == DOLINE_EIO);
  CHECK(strstr(doline_errmsg(), "/nonexistent-dir/x.chk") != NULL);
  CHECK(doline_atomic_begin("", &a, NULL) == DOLINE_EINVAL);
  doline_atomic_abort(NULL);

  unlink(path);
  CHECK(rmdir(dir) == 0);
  return check_report("test_crc_atomic");
}
