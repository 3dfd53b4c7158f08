/* libFuzzer harness for the DEM snapshot (restart) loader. The input is the snapshot body;
 * the harness appends its correct CRC-32 so that the fuzzer reaches the parser behind the
 * checksum (a damaged checksum alone is tested in tests/dem_output). Any bytes must give a
 * simulation or a clean error, never a crash, a leak or undefined behaviour. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "doline/dem.h"
#include "doline/io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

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
    snprintf(path, sizeof path, "/tmp/doline-fuzz-snap-%ld.bin", (long)getpid());
    atexit(drop_path);
  }
  FILE *f = fopen(path, "wb");
  if (!f)
    return 0;
  uint32_t crc = doline_crc32(0, data, size);
  fwrite(data, 1, size, f);
  fwrite(&crc, 1, sizeof crc, f);
  fclose(f);
  dem_sim *sim = (dem_sim *)1;
  int rc = dem_snapshot_read(&sim, path);
  if (rc == DOLINE_OK) {
    (void)dem_particle_count(sim);
    dem_destroy(sim);
  } else if (sim != NULL || doline_errmsg()[0] == '\0') {
    abort(); /* a failed load leaves no simulation and says why */
  }
  return 0;
}
