/* libFuzzer harness for the checkpoint loader (doline/io.h doline_ckpt_*, issue 9). Each input
 * is loaded twice: from a file with every checksum verified, and from memory with the checksums
 * skipped (DOLINE_CKPT_SKIP_CRC) so that mutated inputs reach the length and structure checks
 * behind them; a section named "sim" then goes to the DEM snapshot loader. Any bytes must give
 * a checkpoint or a clean error with a message, never a crash, a leak or undefined behaviour. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "doline/dem.h"
#include "doline/io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Touches every byte of every section (so ASan sees any out-of-bounds pointer). */
static void walk(const doline_ckpt *ck)
{
  unsigned sum = 0;
  for (size_t k = 0; k < doline_ckpt_count(ck); k++) {
    const char *name = doline_ckpt_name(ck, k);
    const void *d = NULL;
    size_t n = 0;
    if (!name || doline_ckpt_section(ck, name, &d, &n) != DOLINE_OK)
      abort(); /* a listed section must be found */
    for (size_t i = 0; i < n; i++)
      sum += ((const unsigned char *)d)[i];
    if (!strcmp(name, "sim")) {
      dem_sim *sim = (dem_sim *)1;
      if (dem_snapshot_read_mem(&sim, d, n, "sim") == DOLINE_OK)
        dem_destroy(sim);
      else if (sim != NULL || doline_errmsg()[0] == '\0')
        abort();
    }
  }
  (void)sum;
}

static char path[64];

/* libFuzzer ends a timed run through exit(), so the scratch file goes then; after a crash it
 * stays, beside the artifact, with the input that caused it. */
static void drop_path(void)
{
  remove(path);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (!path[0]) {
    snprintf(path, sizeof path, "/tmp/doline-fuzz-ckpt-%ld.ck", (long)getpid());
    atexit(drop_path);
  }
  FILE *f = fopen(path, "wb");
  if (!f)
    return 0;
  fwrite(data, 1, size, f);
  fclose(f);
  doline_ckpt *ck = (doline_ckpt *)1;
  doline_error_clear();
  if (doline_ckpt_read(path, &ck) == DOLINE_OK) {
    walk(ck);
    doline_ckpt_destroy(ck);
  } else if (ck != NULL || doline_errmsg()[0] == '\0' || strchr(doline_errmsg(), '\n')) {
    abort(); /* a failed load leaves no checkpoint and says why in one line */
  }
  ck = (doline_ckpt *)1;
  doline_error_clear();
  if (doline_ckpt_parse(data, size, "fuzz", DOLINE_CKPT_SKIP_CRC, &ck) == DOLINE_OK) {
    walk(ck);
    doline_ckpt_destroy(ck);
  } else if (ck != NULL || doline_errmsg()[0] == '\0') {
    abort();
  }
  return 0;
}
