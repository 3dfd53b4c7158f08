/* The checkpoint container (doline/io.h): a round trip of named sections, 8-byte alignment,
 * argument checks, and every damage a small file can suffer: a truncation at EVERY offset and
 * a flip of EVERY bit each give DOLINE_ECORRUPT with a one-line message naming the file (CRC-32
 * detects every single-bit error, and every structural byte is checked), foreign files,
 * another format version, stray bytes, a missing section. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "doline/io.h"

static unsigned char *slurp(const char *path, size_t *n)
{
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  fseek(f, 0, SEEK_END);
  long len = ftell(f);
  fseek(f, 0, SEEK_SET);
  unsigned char *b = malloc((size_t)len + 1);
  *n = b ? fread(b, 1, (size_t)len, f) : 0;
  fclose(f);
  return b;
}

static void spit(const char *path, const void *b, size_t n)
{
  FILE *f = fopen(path, "wb");
  if (f) {
    fwrite(b, 1, n, f);
    fclose(f);
  }
}

/* Loading path fails with ECORRUPT, a message that names the file and has no newline. */
static int corrupt(const char *path, const char *must)
{
  doline_ckpt *ck = (doline_ckpt *)1;
  doline_error_clear();
  int rc = doline_ckpt_read(path, &ck);
  const char *m = doline_errmsg();
  int ok = rc == DOLINE_ECORRUPT && ck == NULL && strncmp(m, path, strlen(path)) == 0 &&
           !strchr(m, '\n') && (!must || strstr(m, must));
  if (!ok)
    fprintf(stderr, "  %s: status %d, message '%s' (wanted '%s')\n", path, rc, m, must ? must : "");
  if (rc == DOLINE_OK)
    doline_ckpt_destroy(ck);
  return ok;
}

static void put32(unsigned char *p, uint32_t v)
{
  for (int k = 0; k < 4; k++)
    p[k] = (unsigned char)(v >> (8 * k));
}

int main(void)
{
  char dir[] = "/tmp/doline-ckptXXXXXX";
  if (!mkdtemp(dir))
    return 1;
  char good[256], bad[256];
  snprintf(good, sizeof good, "%s/good.ck", dir);
  snprintf(bad, sizeof bad, "%s/bad.ck", dir);

  /* three sections: 13 bytes (padded to 16), empty, 8 doubles */
  const char text[] = "hello, world";
  double v[8];
  for (int k = 0; k < 8; k++)
    v[k] = 1.0 / (k + 1);
  const char *names[3] = {"meta.text", "empty", "values_1"};
  const void *data[3] = {text, NULL, v};
  size_t sizes[3] = {sizeof text, 0, sizeof v};
  CHECK(doline_ckpt_write(good, 3, names, data, sizes) == DOLINE_OK);

  doline_ckpt *ck = NULL;
  CHECK(doline_ckpt_read(good, &ck) == DOLINE_OK && ck);
  CHECK(doline_ckpt_count(ck) == 3);
  CHECK(!strcmp(doline_ckpt_name(ck, 0), "meta.text") && !strcmp(doline_ckpt_name(ck, 2), "values_1"));
  CHECK(doline_ckpt_name(ck, 3) == NULL);
  CHECK(!strcmp(doline_ckpt_path(ck), good));
  const void *d = NULL;
  size_t n = 99;
  CHECK(doline_ckpt_section(ck, "meta.text", &d, &n) == DOLINE_OK && n == sizeof text &&
        !memcmp(d, text, n) && ((uintptr_t)d & 7) == 0);
  CHECK(doline_ckpt_section(ck, "empty", &d, &n) == DOLINE_OK && n == 0);
  CHECK(doline_ckpt_section(ck, "values_1", &d, &n) == DOLINE_OK && n == sizeof v &&
        !memcmp(d, v, n) && ((uintptr_t)d & 7) == 0);
  CHECK(doline_ckpt_section(ck, "nope", &d, &n) == DOLINE_ECORRUPT);
  CHECK(strstr(doline_errmsg(), "good.ck: no section 'nope'") != NULL);
  doline_ckpt_destroy(ck);
  doline_ckpt_destroy(NULL);

  size_t len = 0;
  unsigned char *b = slurp(good, &len);
  CHECK(b && len % 8 == 0);
  /* header 24 + entries (16 + 16, 16 + 8, 16 + 8) + 8 = 112, data 16 + 0 + 64 */
  CHECK(len == 112 + 80);
  if (!b)
    return check_report("test_checkpoint");

  /* the same bytes from memory; SKIP_CRC still checks the structure */
  CHECK(doline_ckpt_parse(b, len, "mem", 0, &ck) == DOLINE_OK && doline_ckpt_count(ck) == 3);
  doline_ckpt_destroy(ck);

  /* bad arguments */
  const char *dup[2] = {"a", "a"};
  const void *dd[2] = {text, text};
  size_t ds[2] = {1, 1};
  CHECK(doline_ckpt_write(bad, 2, dup, dd, ds) == DOLINE_EINVAL);
  const char *badname[1] = {"has space"};
  CHECK(doline_ckpt_write(bad, 1, badname, dd, ds) == DOLINE_EINVAL);
  const char *empty[1] = {""};
  CHECK(doline_ckpt_write(bad, 1, empty, dd, ds) == DOLINE_EINVAL);
  const void *nodata[1] = {NULL};
  CHECK(doline_ckpt_write(bad, 1, names, nodata, ds) == DOLINE_EINVAL);
  CHECK(access(bad, F_OK) != 0); /* nothing written */
  /* zero sections is a valid (empty) checkpoint */
  CHECK(doline_ckpt_write(bad, 0, NULL, NULL, NULL) == DOLINE_OK);
  CHECK(doline_ckpt_read(bad, &ck) == DOLINE_OK && doline_ckpt_count(ck) == 0);
  doline_ckpt_destroy(ck);
  CHECK(doline_ckpt_read("/nonexistent/x.ck", &ck) == DOLINE_EIO && ck == NULL);

  /* truncation at every offset */
  int all = 1;
  for (size_t cut = 0; cut < len; cut++) {
    spit(bad, b, cut);
    all &= corrupt(bad, NULL);
  }
  CHECK(all);
  spit(bad, b, 120); /* inside the data of the first section */
  CHECK(corrupt(bad, "section 'meta.text' (1 of 3): truncated: 8 of 16 bytes present"));
  spit(bad, b, len - 8);
  CHECK(corrupt(bad, "section 'values_1' (3 of 3): truncated: 56 of 64 bytes present"));
  spit(bad, b, 20);
  CHECK(corrupt(bad, "header: truncated"));
  /* every single-bit flip */
  all = 1;
  for (size_t at = 0; at < len; at++)
    for (int bit = 0; bit < 8; bit++) {
      b[at] ^= (unsigned char)(1u << bit);
      spit(bad, b, len);
      all &= corrupt(bad, NULL);
      b[at] ^= (unsigned char)(1u << bit);
    }
  CHECK(all);
  b[112 + 3] ^= 0x20; /* 'l' -> 'L' in the first section's data */
  spit(bad, b, len);
  CHECK(corrupt(bad, "section 'meta.text': checksum mismatch"));
  /* ... which SKIP_CRC lets through, while it still checks the lengths */
  CHECK(doline_ckpt_parse(b, len, "mem", DOLINE_CKPT_SKIP_CRC, &ck) == DOLINE_OK);
  doline_ckpt_destroy(ck);
  CHECK(doline_ckpt_parse(b, len - 1, "mem", DOLINE_CKPT_SKIP_CRC, &ck) == DOLINE_ECORRUPT && !ck);
  b[112 + 3] ^= 0x20;
  b[40] ^= 1; /* in the first entry's name */
  spit(bad, b, len);
  CHECK(corrupt(bad, "header: checksum mismatch"));
  CHECK(doline_ckpt_parse(b, len, "mem", DOLINE_CKPT_SKIP_CRC, &ck) == DOLINE_OK &&
        !strcmp(doline_ckpt_name(ck, 0), "leta.text"));
  doline_ckpt_destroy(ck);
  b[40] ^= 1;
  /* stray bytes after a complete file */
  unsigned char *longer = calloc(len + 8, 1);
  memcpy(longer, b, len);
  spit(bad, longer, len + 8);
  CHECK(corrupt(bad, "8 stray bytes after the last section"));
  free(longer);
  /* foreign files */
  spit(bad, "[case]\nname = x\n", 16);
  CHECK(corrupt(bad, "not a doline checkpoint"));
  spit(bad, "", 0);
  CHECK(corrupt(bad, "empty file, not a doline checkpoint"));
  /* another format version, with a correct header checksum */
  put32(b + 8, 2);
  put32(b + 104, doline_crc32(0, b, 104));
  spit(bad, b, len);
  CHECK(corrupt(bad, "header: format version 2; this build reads version 1"));
  /* a huge section count, checksum fixed: refused by its size before any allocation */
  put32(b + 8, 1);
  put32(b + 12, 0xFFFFFFFFu);
  put32(b + 104, doline_crc32(0, b, 104));
  spit(bad, b, len);
  CHECK(corrupt(bad, "header: truncated or damaged: 4294967295 section entries do not fit"));

  free(b);
  unlink(good);
  unlink(bad);
  rmdir(dir);
  return check_report("test_checkpoint");
}
