/* A damaged restart snapshot never loads: truncated at 10 offsets and with 10 single-bit
 * flips, every load fails cleanly with DOLINE_ECORRUPT and a message, and leaves no
 * simulation behind (issue 9 item 2; run under ASan with the unit tests). CRC-32 detects
 * every single-bit error, so no flip may pass. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "doline/dem.h"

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

static void spit(const char *path, const unsigned char *b, size_t n)
{
  FILE *f = fopen(path, "wb");
  if (f) {
    fwrite(b, 1, n, f);
    fclose(f);
  }
}

/* Loads path and checks the failure is clean. */
static void expect_corrupt(const char *path, const char *what)
{
  dem_sim *s = (dem_sim *)1;
  doline_error_clear();
  int rc = dem_snapshot_read(&s, path);
  CHECK(rc == DOLINE_ECORRUPT);
  CHECK(s == NULL);
  CHECK(doline_errmsg()[0] != '\0');
  if (rc != DOLINE_ECORRUPT)
    fprintf(stderr, "  %s: status %d (%s)\n", what, rc, doline_errmsg());
  if (rc == DOLINE_OK && s)
    dem_destroy(s);
}

int main(int argc, char **argv)
{
  char dir[] = "/tmp/doline-damageXXXXXX";
  if (!mkdtemp(dir))
    return 1;
  char good[256], bad[256];
  snprintf(good, sizeof good, "%s/good.snap", dir);
  snprintf(bad, sizeof bad, "%s/bad.snap", dir);

  /* A small bonded stack on a floor wall under gravity, with shear history and bond forces. */
  dem_sim *sim = NULL;
  dem_material mat;
  dem_material_default(&mat);
  int m, id;
  CHECK(dem_create(&sim) == DOLINE_OK && dem_material_add(sim, &mat, &m) == DOLINE_OK);
  for (int j = 0; j < 4; j++)
    for (int i = 0; i < 6; i++)
      CHECK(dem_particle_add(sim, 0.64 * i + 0.32 * (j & 1), 0.32 + 0.5543 * j, 0.32, m, &id) == DOLINE_OK);
  dem_wall floor = {-1.0, 0.0, 5.0, 0.0, 0, 0, 5e9, 0, 2.5, 0.5};
  int w;
  CHECK(dem_wall_add(sim, &floor, &w) == DOLINE_OK);
  int nb = 0;
  CHECK(dem_set_gravity(sim, 0, -9.81) == DOLINE_OK);
  CHECK(dem_bonds_install(sim, 1e-3, &nb) == DOLINE_OK && nb > 20);
  CHECK(dem_cycle(sim, 200) == DOLINE_OK);
  CHECK(dem_snapshot_write(sim, good) == DOLINE_OK);
  dem_destroy(sim);

  size_t n = 0;
  unsigned char *b = slurp(good, &n);
  CHECK(b != NULL && n > 100);
  if (!b)
    return check_report("test_dem_snapshot_damage");
  /* The intact file loads. */
  CHECK(dem_snapshot_read(&sim, good) == DOLINE_OK);
  CHECK(sim && dem_particle_count(sim) == 24);
  dem_destroy(sim);
  /* A fuzzing seed: the body without its 4-byte checksum (tests/fuzz appends it again). */
  if (argc > 1)
    spit(argv[1], b, n - 4);

  /* 10 truncations: empty, inside the magic, just after it, spread over the file, one short. */
  size_t cut[10] = {0, 3, 8, 9, n / 8, n / 4, n / 2, 3 * n / 4, n - 5, n - 1};
  for (int k = 0; k < 10; k++) {
    spit(bad, b, cut[k]);
    char what[64];
    snprintf(what, sizeof what, "truncated at %zu of %zu", cut[k], n);
    expect_corrupt(bad, what);
  }
  /* 10 single-bit flips at pseudo-random places (magic, header, body, checksum). */
  unsigned s = 2026u;
  for (int k = 0; k < 10; k++) {
    s = s * 1664525u + 1013904223u;
    size_t at = k == 0 ? 2 : (k == 9 ? n - 2 : (s >> 8) % n);
    unsigned char bit = (unsigned char)(1u << ((s >> 4) & 7));
    b[at] ^= bit;
    spit(bad, b, n);
    char what[64];
    snprintf(what, sizeof what, "bit flip at byte %zu", at);
    expect_corrupt(bad, what);
    b[at] ^= bit;
  }
  /* A file that does not exist is an I/O error, not a crash. */
  sim = (dem_sim *)1;
  CHECK(dem_snapshot_read(&sim, "/nonexistent/x.snap") == DOLINE_EIO && sim == NULL);
  free(b);
  unlink(good);
  unlink(bad);
  rmdir(dir);
  return check_report("test_dem_snapshot_damage");
}
