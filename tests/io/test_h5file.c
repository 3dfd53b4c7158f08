/* HDF5 run files: datasets, attributes, the case text and tables read back exactly;
 * atomic commit of an HDF5 file; garbage, truncated and missing files give clean errors. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "doline/io.h"

static void write_bytes(const char *path, const void *buf, size_t n)
{
  FILE *f = fopen(path, "wb");
  fwrite(buf, 1, n, f);
  fclose(f);
}

int main(void)
{
  char dir[] = "/tmp/doline-h5-XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  char path[256], bad[256], trunc[256];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  snprintf(bad, sizeof bad, "%s/garbage.h5", dir);
  snprintf(trunc, sizeof trunc, "%s/truncated.h5", dir);

  /* A case text longer than HDF5's 64 KiB compact attribute limit. */
  size_t ntext = 100000;
  char *text = malloc(ntext + 1);
  for (size_t i = 0; i < ntext; i++)
    text[i] = (i % 50 == 49) ? '\n' : (char)('a' + i % 26);
  text[ntext] = '\0';
  memcpy(text, "[case]\nname = t\n; 30 \xc2\xb0\n", 24); /* some UTF-8 too */

  double x[6] = {0.0, 1.5, -2.25, 1e-300, 1e300, 3.0};
  int64_t ids[6] = {0, -1, 2, INT64_MAX, INT64_MIN, 42};

  doline_h5 *h = NULL;
  CHECK(doline_h5_create(path, &h) == DOLINE_OK);
  CHECK(doline_h5_set_case_text(h, text) == DOLINE_OK);
  CHECK(doline_h5_create_group(h, "/snapshots/0001") == DOLINE_OK);
  CHECK(doline_h5_create_group(h, "/snapshots/0001") == DOLINE_OK); /* existing: fine */
  size_t d1[1] = {6}, d2[2] = {2, 3};
  CHECK(doline_h5_write_double(h, "/snapshots/0001/x", 1, d1, x, "m") == DOLINE_OK);
  CHECK(doline_h5_write_double(h, "/snapshots/0001/xy", 2, d2, x, "m") == DOLINE_OK);
  CHECK(doline_h5_write_int64(h, "/snapshots/0001/id", 1, d1, ids, NULL) == DOLINE_OK);
  CHECK(doline_h5_write_int64(h, "deep/new/groups/ids", 2, d2, ids, "1") == DOLINE_OK);
  CHECK(doline_h5_write_double(h, "/snapshots/0001/x", 1, d1, x, "m") == DOLINE_EINVAL);
  CHECK(doline_h5_write_double(h, "/r3", 3, d2, x, "m") == DOLINE_EINVAL);
  CHECK(doline_h5_set_attr(h, "/snapshots/0001", "round", "1") == DOLINE_OK);
  CHECK(doline_h5_set_attr(h, "/snapshots/0001", "round", "one") == DOLINE_OK); /* replaces */
  CHECK(doline_h5_set_attr(h, "/missing", "a", "b") == DOLINE_EINVAL);
  CHECK(strstr(doline_errmsg(), "/missing") != NULL);

  /* A per-round table appended row by row. */
  const char *cols[] = {"round", "removed_volume", "T_over_D"};
  const char *units[] = {"1", "m^3", NULL};
  CHECK(doline_h5_table_create(h, "/rounds", 3, cols, units) == DOLINE_OK);
  for (int r = 0; r < 300; r++) { /* more than one chunk (256 rows) */
    double row[3] = {r, 16.3 * r, 35.0 / (1.0 + r)};
    CHECK(doline_h5_table_append(h, "/rounds", row) == DOLINE_OK);
  }
  const char *dup[] = {"a", "a"};
  CHECK(doline_h5_table_create(h, "/t2", 2, dup, NULL) == DOLINE_EINVAL);
  CHECK(doline_h5_table_append(h, "/snapshots", x) == DOLINE_EINVAL); /* not a table */
  CHECK(doline_h5_flush(h) == DOLINE_OK);
  CHECK(doline_h5_close(h) == DOLINE_OK);

  /* Read back. */
  CHECK(doline_h5_open(path, 0, &h) == DOLINE_OK);
  char *got = NULL;
  CHECK(doline_h5_get_case_text(h, &got) == DOLINE_OK);
  CHECK(got && strcmp(got, text) == 0);
  free(got);
  CHECK(doline_h5_exists(h, "/snapshots/0001/x") == 1);
  CHECK(doline_h5_exists(h, "/snapshots/0002/x") == 0);
  CHECK(doline_h5_exists(h, "/") == 1);
  int rank = 0;
  size_t dims[2] = {0, 0};
  double *xd = NULL;
  CHECK(doline_h5_read_double(h, "/snapshots/0001/x", &rank, dims, &xd) == DOLINE_OK);
  CHECK(rank == 1 && dims[0] == 6 && xd && !memcmp(xd, x, sizeof x)); /* bit-exact */
  free(xd);
  CHECK(doline_h5_read_double(h, "/snapshots/0001/xy", &rank, dims, &xd) == DOLINE_OK);
  CHECK(rank == 2 && dims[0] == 2 && dims[1] == 3 && xd && !memcmp(xd, x, sizeof x));
  free(xd);
  int64_t *id = NULL;
  CHECK(doline_h5_read_int64(h, "/snapshots/0001/id", &rank, dims, &id) == DOLINE_OK);
  CHECK(rank == 1 && dims[0] == 6 && id && !memcmp(id, ids, sizeof ids));
  free(id);
  CHECK(doline_h5_read_int64(h, "deep/new/groups/ids", &rank, dims, &id) == DOLINE_OK);
  CHECK(rank == 2 && id && id[3] == INT64_MAX);
  free(id);
  CHECK(doline_h5_shape(h, "/snapshots/0001/xy", &rank, dims) == DOLINE_OK && rank == 2 && dims[1] == 3);
  CHECK(doline_h5_get_attr(h, "/snapshots/0001/x", "unit", &got) == DOLINE_OK && !strcmp(got, "m"));
  free(got);
  CHECK(doline_h5_get_attr(h, "/snapshots/0001/id", "unit", &got) == DOLINE_OK && !strcmp(got, ""));
  free(got);
  CHECK(doline_h5_get_attr(h, "/snapshots/0001", "round", &got) == DOLINE_OK && !strcmp(got, "one"));
  free(got);
  CHECK(doline_h5_get_attr(h, "/snapshots/0001", "nope", &got) == DOLINE_EINVAL && got == NULL);
  CHECK(doline_h5_read_double(h, "/nope", &rank, dims, &xd) == DOLINE_EINVAL && xd == NULL);
  CHECK(doline_h5_read_double(h, "/snapshots", &rank, dims, &xd) != DOLINE_OK); /* a group */

  size_t nc = 0, nr = 0;
  CHECK(doline_h5_table_size(h, "/rounds", &nc, &nr) == DOLINE_OK && nc == 3 && nr == 300);
  double *col = NULL;
  size_t n = 0;
  CHECK(doline_h5_table_column(h, "/rounds", "removed_volume", &col, &n) == DOLINE_OK && n == 300);
  CHECK(col && col[0] == 0.0 && col[299] == 16.3 * 299);
  free(col);
  CHECK(doline_h5_get_attr(h, "/rounds/removed_volume", "unit", &got) == DOLINE_OK && !strcmp(got, "m^3"));
  free(got);
  CHECK(doline_h5_table_column(h, "/rounds", "De", &col, &n) == DOLINE_EINVAL);
  /* Read-only: writing fails cleanly. */
  CHECK(doline_h5_write_double(h, "/y", 1, d1, x, "m") != DOLINE_OK);
  CHECK(doline_h5_close(h) == DOLINE_OK);

  /* Reopened for writing, a table grows on. */
  CHECK(doline_h5_open(path, 1, &h) == DOLINE_OK);
  double row[3] = {300, 1, 2};
  CHECK(doline_h5_table_append(h, "/rounds", row) == DOLINE_OK);
  CHECK(doline_h5_table_size(h, "/rounds", NULL, &nr) == DOLINE_OK && nr == 301);
  CHECK(doline_h5_close(h) == DOLINE_OK);

  /* Garbage: a clean ECORRUPT, nothing printed by HDF5. */
  char junk[4096];
  for (size_t i = 0; i < sizeof junk; i++)
    junk[i] = (char)(i * 7 + 3);
  write_bytes(bad, junk, sizeof junk);
  h = (doline_h5 *)1;
  CHECK(doline_h5_open(bad, 0, &h) == DOLINE_ECORRUPT && h == NULL);
  CHECK(strstr(doline_errmsg(), "garbage.h5") != NULL);

  /* Truncated: the first half of a valid file. */
  FILE *f = fopen(path, "rb");
  fseek(f, 0, SEEK_END);
  long size = ftell(f);
  rewind(f);
  char *buf = malloc((size_t)size);
  CHECK(fread(buf, 1, (size_t)size, f) == (size_t)size);
  fclose(f);
  write_bytes(trunc, buf, (size_t)size / 2);
  free(buf);
  int rc = doline_h5_open(trunc, 0, &h);
  if (rc == DOLINE_OK) {
    /* HDF5 may open a file cut after its superblock; reading must still fail cleanly. */
    rc = doline_h5_read_double(h, "/snapshots/0001/x", &rank, dims, &xd);
    if (rc == DOLINE_OK)
      rc = doline_h5_table_column(h, "/rounds", "round", &col, &n);
    doline_h5_close(h);
  }
  CHECK(rc != DOLINE_OK);
  CHECK(strstr(doline_errmsg(), "truncated.h5") != NULL);
  printf("truncated file: %s\n", doline_errmsg());

  /* Missing file: EIO. */
  CHECK(doline_h5_open("/nonexistent/run.h5", 0, &h) == DOLINE_EIO);
  CHECK(doline_h5_create("/nonexistent/run.h5", &h) == DOLINE_EIO);

  /* Atomic HDF5 checkpoint: written at the temporary path, then committed. */
  char chk[256];
  snprintf(chk, sizeof chk, "%s/checkpoint.h5", dir);
  doline_atomic *a = NULL;
  const char *tmp = NULL;
  CHECK(doline_atomic_begin(chk, &a, &tmp) == DOLINE_OK);
  CHECK(doline_h5_create(tmp, &h) == DOLINE_OK);
  CHECK(doline_h5_write_double(h, "x", 1, d1, x, "m") == DOLINE_OK);
  CHECK(doline_h5_close(h) == DOLINE_OK);
  CHECK(access(chk, F_OK) != 0); /* nothing at the target before the commit */
  CHECK(doline_atomic_commit(a) == DOLINE_OK);
  CHECK(doline_h5_open(chk, 0, &h) == DOLINE_OK);
  CHECK(doline_h5_read_double(h, "x", &rank, dims, &xd) == DOLINE_OK && xd && xd[2] == -2.25);
  free(xd);
  CHECK(doline_h5_close(h) == DOLINE_OK);

  unlink(path);
  unlink(bad);
  unlink(trunc);
  unlink(chk);
  CHECK(rmdir(dir) == 0);
  free(text);
  return check_report("test_h5file");
}
