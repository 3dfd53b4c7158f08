/* Checkpoint container (doline/io.h, issue 9): named binary sections with a header, a CRC-32
 * per section and one over the header, written atomically.
 *
 * Layout (all integers little-endian, every part a multiple of 8 bytes so sections land
 * 8-byte aligned in the loaded buffer):
 *   magic "DOLINECK" | u32 version | u32 nsec | u64 data_bytes
 *   nsec entries:   u32 name_len | u32 crc | u64 size | name | zero pad to 8
 *   u32 header_crc (CRC-32 of every header byte before it) | u32 zero
 *   section data in entry order, each zero-padded to 8 bytes
 * The loader reads the file once, checks every count and length against the bytes left before
 * it allocates or dereferences anything, then the header CRC, the announced total length and
 * each section's CRC (which covers its padding too: no byte of the file goes unchecked). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "doline/io.h"

static const char MAGIC[8] = {'D', 'O', 'L', 'I', 'N', 'E', 'C', 'K'};

enum { FIXED = 24, ENTRY_MIN = 24, TAIL = 8, MAX_SECTIONS = 4096 };

typedef struct section {
  char name[DOLINE_CKPT_NAME_MAX + 1];
  const unsigned char *data;
  size_t size;
} section;

struct doline_ckpt {
  char *path;
  unsigned char *buf; /* the whole file; sections point into it */
  size_t nsec;
  section *sec;
};

static size_t pad8(size_t n) { return (8 - (n & 7)) & 7; }

static void put32(unsigned char *p, uint32_t v)
{
  for (int k = 0; k < 4; k++)
    p[k] = (unsigned char)(v >> (8 * k));
}

static void put64(unsigned char *p, uint64_t v)
{
  for (int k = 0; k < 8; k++)
    p[k] = (unsigned char)(v >> (8 * k));
}

static uint32_t get32(const unsigned char *p)
{
  uint32_t v = 0;
  for (int k = 3; k >= 0; k--)
    v = (v << 8) | p[k];
  return v;
}

static uint64_t get64(const unsigned char *p)
{
  uint64_t v = 0;
  for (int k = 7; k >= 0; k--)
    v = (v << 8) | p[k];
  return v;
}

/* Names go into messages and file headers: a short word of [A-Za-z0-9_.-]. */
static int name_ok(const char *s, size_t n)
{
  if (n == 0 || n > DOLINE_CKPT_NAME_MAX)
    return 0;
  for (size_t k = 0; k < n; k++) {
    unsigned char c = (unsigned char)s[k];
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
          c == '.' || c == '-'))
      return 0;
  }
  return 1;
}

static int all_zero(const unsigned char *p, size_t n)
{
  for (size_t k = 0; k < n; k++)
    if (p[k])
      return 0;
  return 1;
}

int doline_ckpt_write(const char *path, size_t n, const char *const *names,
                      const void *const *data, const size_t *sizes)
{
  if (!path || (n && (!names || !data || !sizes)))
    return doline_error(DOLINE_EINVAL, "checkpoint: NULL path or section arrays");
  if (n > MAX_SECTIONS)
    return doline_error(DOLINE_EINVAL, "checkpoint %s: %zu sections; allowed: at most %d", path, n,
                        MAX_SECTIONS);
  size_t hlen = FIXED + TAIL;
  uint64_t dlen = 0;
  for (size_t k = 0; k < n; k++) {
    size_t nl = names[k] ? strlen(names[k]) : 0;
    if (!name_ok(names[k] ? names[k] : "", nl))
      return doline_error(DOLINE_EINVAL, "checkpoint %s: section %zu name '%s'; allowed: 1-%d of A-Z a-z 0-9 _ . -",
                          path, k, names[k] ? names[k] : "(null)", DOLINE_CKPT_NAME_MAX);
    for (size_t j = 0; j < k; j++)
      if (!strcmp(names[j], names[k]))
        return doline_error(DOLINE_EINVAL, "checkpoint %s: duplicate section name '%s'", path, names[k]);
    if (sizes[k] && !data[k])
      return doline_error(DOLINE_EINVAL, "checkpoint %s: section '%s' has NULL data", path, names[k]);
    hlen += 16 + nl + pad8(nl); /* u32 name_len, u32 crc, u64 size, name, pad */
    dlen += sizes[k] + pad8(sizes[k]);
  }
  unsigned char *h = calloc(1, hlen);
  if (!h)
    return doline_error(DOLINE_ENOMEM, "checkpoint %s: out of memory for the header", path);
  memcpy(h, MAGIC, 8);
  put32(h + 8, DOLINE_CKPT_VERSION);
  put32(h + 12, (uint32_t)n);
  put64(h + 16, dlen);
  size_t at = FIXED;
  static const unsigned char zeros[8] = {0};
  for (size_t k = 0; k < n; k++) {
    size_t nl = strlen(names[k]);
    uint32_t crc = doline_crc32(0, data[k], sizes[k]);
    crc = doline_crc32(crc, zeros, pad8(sizes[k]));
    put32(h + at, (uint32_t)nl);
    put32(h + at + 4, crc);
    put64(h + at + 8, (uint64_t)sizes[k]);
    memcpy(h + at + 16, names[k], nl);
    at += 16 + nl + pad8(nl);
  }
  put32(h + at, doline_crc32(0, h, at));
  doline_atomic *a = NULL;
  int rc = doline_atomic_begin(path, &a, NULL);
  if (!rc)
    rc = doline_atomic_write(a, h, hlen);
  for (size_t k = 0; !rc && k < n; k++) {
    rc = doline_atomic_write(a, data[k], sizes[k]);
    if (!rc)
      rc = doline_atomic_write(a, zeros, pad8(sizes[k]));
  }
  free(h);
  if (rc) {
    doline_atomic_abort(a);
    return doline_error_prefix(rc, "checkpoint %s: ", path);
  }
  rc = doline_atomic_commit(a);
  return rc ? doline_error_prefix(rc, "checkpoint %s: ", path) : DOLINE_OK;
}

void doline_ckpt_destroy(doline_ckpt *ck)
{
  if (!ck)
    return;
  free(ck->path);
  free(ck->buf);
  free(ck->sec);
  free(ck);
}

/* Parses ck->buf (len bytes); ck->path labels the messages. */
static int parse(doline_ckpt *ck, size_t len, unsigned flags)
{
  const char *f = ck->path;
  const unsigned char *b = ck->buf;
  if (len == 0)
    return doline_error(DOLINE_ECORRUPT, "%s: empty file, not a doline checkpoint", f);
  if (len < 8 || memcmp(b, MAGIC, 8)) {
    if (len < 8 && !memcmp(b, MAGIC, len))
      return doline_error(DOLINE_ECORRUPT, "%s: header: truncated (%zu bytes, the header needs at least %d)",
                          f, len, FIXED + TAIL);
    return doline_error(DOLINE_ECORRUPT, "%s: not a doline checkpoint (no DOLINECK magic in the first 8 bytes)", f);
  }
  if (len < FIXED + TAIL)
    return doline_error(DOLINE_ECORRUPT, "%s: header: truncated (%zu bytes, the header needs at least %d)",
                        f, len, FIXED + TAIL);
  uint32_t version = get32(b + 8), nsec = get32(b + 12);
  uint64_t dlen = get64(b + 16);
  if (version != DOLINE_CKPT_VERSION)
    return doline_error(DOLINE_ECORRUPT, "%s: header: format version %u; this build reads version %d",
                        f, (unsigned)version, DOLINE_CKPT_VERSION);
  size_t left = len - FIXED - TAIL;
  /* Every entry takes >= ENTRY_MIN bytes: bound the count by the bytes left before allocating. */
  if (nsec > MAX_SECTIONS || (uint64_t)nsec * ENTRY_MIN > left)
    return doline_error(DOLINE_ECORRUPT, "%s: header: truncated or damaged: %u section entries do not fit the %zu bytes of the file",
                        f, (unsigned)nsec, len);
  ck->sec = calloc(nsec ? nsec : 1, sizeof *ck->sec);
  if (!ck->sec)
    return doline_error(DOLINE_ENOMEM, "%s: out of memory for %u section entries", f, (unsigned)nsec);
  size_t at = FIXED;
  uint64_t total = 0;
  uint32_t *crcs = malloc(sizeof(uint32_t) * (nsec ? nsec : 1));
  if (!crcs)
    return doline_error(DOLINE_ENOMEM, "%s: out of memory", f);
  int rc = DOLINE_OK;
  for (uint32_t k = 0; k < nsec && !rc; k++) {
    if (len - TAIL - at < 16) {
      rc = doline_error(DOLINE_ECORRUPT, "%s: header: truncated in the entry of section %u", f, (unsigned)k);
      break;
    }
    uint32_t nl = get32(b + at);
    crcs[k] = get32(b + at + 4);
    uint64_t sz = get64(b + at + 8);
    if (nl == 0 || nl > DOLINE_CKPT_NAME_MAX) {
      rc = doline_error(DOLINE_ECORRUPT, "%s: header: section %u: name length %u; allowed: 1-%d", f,
                        (unsigned)k, (unsigned)nl, DOLINE_CKPT_NAME_MAX);
      break;
    }
    size_t need = 16 + nl + pad8(nl);
    if (need > len - TAIL - at) {
      rc = doline_error(DOLINE_ECORRUPT, "%s: header: truncated in the entry of section %u", f, (unsigned)k);
      break;
    }
    if (!name_ok((const char *)b + at + 16, nl)) {
      rc = doline_error(DOLINE_ECORRUPT, "%s: header: section %u: name has bytes outside A-Z a-z 0-9 _ . -",
                        f, (unsigned)k);
      break;
    }
    memcpy(ck->sec[k].name, b + at + 16, nl);
    ck->sec[k].name[nl] = '\0';
    if (!all_zero(b + at + 16 + nl, pad8(nl))) {
      rc = doline_error(DOLINE_ECORRUPT, "%s: header: section '%s': nonzero padding after the name", f,
                        ck->sec[k].name);
      break;
    }
    /* a bound that keeps the sums below from overflowing (whether the bytes are there is
     * checked section by section, after the header checksum) */
    if (sz > ((uint64_t)1 << 48) || sz > SIZE_MAX - 8) {
      rc = doline_error(DOLINE_ECORRUPT, "%s: header: section '%s': impossible size %llu bytes", f,
                        ck->sec[k].name, (unsigned long long)sz);
      break;
    }
    ck->sec[k].size = (size_t)sz;
    total += sz + pad8((size_t)sz);
    at += need;
  }
  if (!rc) {
    uint32_t stored = get32(b + at), got = doline_crc32(0, b, at);
    if (stored != got && !(flags & DOLINE_CKPT_SKIP_CRC))
      rc = doline_error(DOLINE_ECORRUPT, "%s: header: checksum mismatch (stored %08x, computed %08x)", f,
                        (unsigned)stored, (unsigned)got);
    else if (get32(b + at + 4) != 0)
      rc = doline_error(DOLINE_ECORRUPT, "%s: header: nonzero padding after the checksum", f);
    else if (total != dlen)
      rc = doline_error(DOLINE_ECORRUPT, "%s: header: sections add up to %llu bytes, the header says %llu",
                        f, (unsigned long long)total, (unsigned long long)dlen);
  }
  for (uint32_t k = 0; !rc && k < nsec; k++)
    for (uint32_t j = 0; j < k; j++)
      if (!strcmp(ck->sec[j].name, ck->sec[k].name)) {
        rc = doline_error(DOLINE_ECORRUPT, "%s: header: duplicate section '%s'", f, ck->sec[k].name);
        break;
      }
  at += TAIL;
  for (uint32_t k = 0; !rc && k < nsec; k++) {
    section *s = &ck->sec[k];
    size_t full = s->size + pad8(s->size);
    if (full > len - at) {
      rc = doline_error(DOLINE_ECORRUPT, "%s: section '%s' (%u of %u): truncated: %zu of %zu bytes present",
                        f, s->name, (unsigned)k + 1, (unsigned)nsec, len - at, full);
      break;
    }
    s->data = b + at;
    if (!(flags & DOLINE_CKPT_SKIP_CRC)) {
      uint32_t got = doline_crc32(0, s->data, full);
      if (got != crcs[k]) {
        rc = doline_error(DOLINE_ECORRUPT, "%s: section '%s': checksum mismatch (stored %08x, computed %08x)",
                          f, s->name, (unsigned)crcs[k], (unsigned)got);
        break;
      }
    } else if (!all_zero(s->data + s->size, pad8(s->size))) {
      rc = doline_error(DOLINE_ECORRUPT, "%s: section '%s': nonzero padding", f, s->name);
      break;
    }
    at += full;
  }
  if (!rc && at != len)
    rc = doline_error(DOLINE_ECORRUPT, "%s: %zu stray bytes after the last section", f, len - at);
  free(crcs);
  ck->nsec = nsec;
  return rc;
}

static int make(const char *label, doline_ckpt **out)
{
  *out = NULL;
  doline_ckpt *ck = calloc(1, sizeof *ck);
  size_t n = strlen(label) + 1;
  if (ck)
    ck->path = malloc(n);
  if (!ck || !ck->path) {
    free(ck);
    return doline_error(DOLINE_ENOMEM, "checkpoint %s: out of memory", label);
  }
  memcpy(ck->path, label, n);
  *out = ck;
  return DOLINE_OK;
}

int doline_ckpt_parse(const void *buf, size_t size, const char *label, unsigned flags,
                      doline_ckpt **out)
{
  if (!out)
    return doline_error(DOLINE_EINVAL, "checkpoint: NULL result pointer");
  *out = NULL;
  if (!buf && size)
    return doline_error(DOLINE_EINVAL, "checkpoint: NULL buffer");
  doline_ckpt *ck;
  int rc = make(label ? label : "(memory)", &ck);
  if (rc)
    return rc;
  ck->buf = malloc(size ? size : 1);
  if (!ck->buf) {
    doline_ckpt_destroy(ck);
    return doline_error(DOLINE_ENOMEM, "checkpoint %s: out of memory for %zu bytes", label, size);
  }
  if (size)
    memcpy(ck->buf, buf, size);
  rc = parse(ck, size, flags);
  if (rc) {
    doline_ckpt_destroy(ck);
    return rc;
  }
  *out = ck;
  return DOLINE_OK;
}

int doline_ckpt_read(const char *path, doline_ckpt **out)
{
  if (!out || !path)
    return doline_error(DOLINE_EINVAL, "checkpoint: NULL path or result pointer");
  *out = NULL;
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return doline_error(DOLINE_EIO, "%s: cannot open the checkpoint: %s", path, strerror(errno));
  struct stat st;
  if (fstat(fileno(fp), &st) != 0 || !S_ISREG(st.st_mode)) {
    fclose(fp);
    return doline_error(DOLINE_EIO, "%s: not a regular file", path);
  }
  doline_ckpt *ck;
  int rc = make(path, &ck);
  if (rc) {
    fclose(fp);
    return rc;
  }
  /* The buffer is the file's size (what the file holds, not what its header claims). */
  size_t len = (size_t)st.st_size;
  ck->buf = malloc(len ? len : 1);
  if (!ck->buf) {
    fclose(fp);
    doline_ckpt_destroy(ck);
    return doline_error(DOLINE_ENOMEM, "%s: out of memory for %zu bytes", path, len);
  }
  size_t got = fread(ck->buf, 1, len, fp);
  int err = ferror(fp);
  fclose(fp);
  if (err) {
    doline_ckpt_destroy(ck);
    return doline_error(DOLINE_EIO, "%s: read error", path);
  }
  rc = parse(ck, got, 0);
  if (rc) {
    doline_ckpt_destroy(ck);
    return rc;
  }
  *out = ck;
  return DOLINE_OK;
}

size_t doline_ckpt_count(const doline_ckpt *ck) { return ck ? ck->nsec : 0; }

const char *doline_ckpt_name(const doline_ckpt *ck, size_t i)
{
  return ck && i < ck->nsec ? ck->sec[i].name : NULL;
}

const char *doline_ckpt_path(const doline_ckpt *ck) { return ck ? ck->path : NULL; }

int doline_ckpt_section(const doline_ckpt *ck, const char *name, const void **data, size_t *size)
{
  if (!ck || !name)
    return doline_error(DOLINE_EINVAL, "checkpoint: NULL handle or section name");
  for (size_t k = 0; k < ck->nsec; k++)
    if (!strcmp(ck->sec[k].name, name)) {
      if (data)
        *data = ck->sec[k].data;
      if (size)
        *size = ck->sec[k].size;
      return DOLINE_OK;
    }
  return doline_error(DOLINE_ECORRUPT, "%s: no section '%s' (the checkpoint has %zu sections)", ck->path,
                      name, ck->nsec);
}
