/* A real checkpoint (a DEM sim as a snapshot section plus two blobs, as doline run writes
 * them) under damage (issue 9 item 2, run under ASan with the unit tests): truncated at 10
 * offsets and with 10 random byte changes, every load fails cleanly with DOLINE_ECORRUPT and a
 * one-line message naming the file and what is wrong; the intact one round-trips bitwise: the
 * sim restored from it continues bit for bit like the uninterrupted one.
 * With an argument DIR it also writes the fuzzing seeds DIR/sim-blobs.ck and DIR/empty.ck. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "doline/dem.h"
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

static void spit(const char *path, const unsigned char *b, size_t n)
{
  FILE *f = fopen(path, "wb");
  if (f) {
    fwrite(b, 1, n, f);
    fclose(f);
  }
}

/* A bonded stack on a floor under gravity, cycled so that it has contacts with shear
 * history, bond forces and a moving wall. */
static dem_sim *stack(void)
{
  dem_sim *s = NULL;
  dem_material m;
  dem_material_default(&m);
  int mi, id, w, nb;
  CHECK(dem_create(&s) == DOLINE_OK && dem_material_add(s, &m, &mi) == DOLINE_OK);
  for (int j = 0; j < 5; j++)
    for (int i = 0; i < 8; i++)
      CHECK(dem_particle_add(s, 0.64 * i + 0.32 * (j & 1), 0.32 + 0.5543 * j, 0.30 + 0.02 * ((i + j) % 2), mi,
                             &id) == DOLINE_OK);
  dem_wall floor = {-1.0, 0.0, 6.0, 0.0, 0, 0, 5e9, 0, 2.5, 0.5};
  dem_wall side = {5.6, -1.0, 5.6, 4.0, -0.01, 0, 5e9, 0, 2.5, 0.3};
  CHECK(dem_wall_add(s, &floor, &w) == DOLINE_OK && dem_wall_add(s, &side, &w) == DOLINE_OK);
  CHECK(dem_set_gravity(s, 0, -9.81) == DOLINE_OK && dem_set_damping(s, 0.3) == DOLINE_OK);
  CHECK(dem_bonds_install(s, 0.025, &nb) == DOLINE_OK && nb > 30);
  CHECK(dem_cycle(s, 300) == DOLINE_OK);
  return s;
}

/* The full state as bytes: a snapshot to memory is exactly that. */
static int same_state(const dem_sim *a, const dem_sim *b)
{
  void *ba = NULL, *bb = NULL;
  size_t na = 0, nb = 0;
  int ok = dem_snapshot_write_mem(a, &ba, &na) == DOLINE_OK && dem_snapshot_write_mem(b, &bb, &nb) == DOLINE_OK &&
           na == nb && memcmp(ba, bb, na) == 0;
  free(ba);
  free(bb);
  return ok;
}

static void expect_corrupt(const char *path, const char *what)
{
  doline_ckpt *ck = (doline_ckpt *)1;
  doline_error_clear();
  int rc = doline_ckpt_read(path, &ck);
  const char *m = doline_errmsg();
  CHECK(rc == DOLINE_ECORRUPT);
  CHECK(ck == NULL);
  CHECK(strncmp(m, path, strlen(path)) == 0 && strchr(m, '\n') == NULL);
  printf("  %-28s -> %s\n", what, m);
  if (rc == DOLINE_OK)
    doline_ckpt_destroy(ck);
}

int main(int argc, char **argv)
{
  char dir[] = "/tmp/doline-ckdamageXXXXXX";
  if (!mkdtemp(dir))
    return 1;
  char good[256], bad[256];
  snprintf(good, sizeof good, "%s/checkpoint.ck", dir);
  snprintf(bad, sizeof bad, "%s/damaged.ck", dir);

  dem_sim *sim = stack();
  void *snap = NULL;
  size_t snap_n = 0;
  CHECK(dem_snapshot_write_mem(sim, &snap, &snap_n) == DOLINE_OK && snap_n > 1000);
  /* the snapshot in memory is the snapshot file, byte for byte */
  char snapfile[256];
  snprintf(snapfile, sizeof snapfile, "%s/sim.snap", dir);
  CHECK(dem_snapshot_write(sim, snapfile) == DOLINE_OK);
  size_t fn = 0;
  unsigned char *fb = slurp(snapfile, &fn);
  CHECK(fb && fn == snap_n && memcmp(fb, snap, fn) == 0);
  free(fb);
  unlink(snapfile);

  const char model[] = "model state: round 3, y_surface -0.1 m";
  double driver[5] = {3.0, 0.25, -1.5e-3, 42.0, 1e-9};
  const char *names[3] = {"sim", "model", "driver"};
  const void *data[3] = {snap, model, driver};
  size_t sizes[3] = {snap_n, sizeof model, sizeof driver};
  CHECK(doline_ckpt_write(good, 3, names, data, sizes) == DOLINE_OK);
  if (argc > 1) { /* fuzzing seeds */
    char seed[512];
    snprintf(seed, sizeof seed, "%s/sim-blobs.ck", argv[1]);
    CHECK(doline_ckpt_write(seed, 3, names, data, sizes) == DOLINE_OK);
    snprintf(seed, sizeof seed, "%s/empty.ck", argv[1]);
    CHECK(doline_ckpt_write(seed, 0, NULL, NULL, NULL) == DOLINE_OK);
    snprintf(seed, sizeof seed, "%s/blobs.ck", argv[1]);
    CHECK(doline_ckpt_write(seed, 2, names + 1, data + 1, sizes + 1) == DOLINE_OK);
  }
  free(snap);

  /* the uninterrupted run goes on */
  CHECK(dem_cycle(sim, 400) == DOLINE_OK);

  /* the intact checkpoint: blobs bitwise, the sim continues bitwise */
  doline_ckpt *ck = NULL;
  CHECK(doline_ckpt_read(good, &ck) == DOLINE_OK);
  const void *d = NULL;
  size_t n = 0;
  CHECK(doline_ckpt_section(ck, "model", &d, &n) == DOLINE_OK && n == sizeof model && !memcmp(d, model, n));
  CHECK(doline_ckpt_section(ck, "driver", &d, &n) == DOLINE_OK && n == sizeof driver && !memcmp(d, driver, n));
  dem_sim *back = NULL;
  CHECK(doline_ckpt_section(ck, "sim", &d, &n) == DOLINE_OK);
  CHECK(dem_snapshot_read_mem(&back, d, n, "checkpoint.ck section 'sim'") == DOLINE_OK && back);
  doline_ckpt_destroy(ck);
  if (back) {
    CHECK(dem_step(back) == 300);
    CHECK(dem_cycle(back, 400) == DOLINE_OK);
    CHECK(dem_step(back) == dem_step(sim) && dem_time(back) == dem_time(sim));
    CHECK(same_state(back, sim));
    dem_destroy(back);
  }
  dem_destroy(sim);

  size_t len = 0;
  unsigned char *b = slurp(good, &len);
  CHECK(b && len > snap_n);
  if (!b)
    return check_report("test_checkpoint_damage");
  /* 10 truncations: empty, in the magic, in the fixed header, in the entries, just before the
   * header checksum, in the sim section (start, middle), in the blobs, one byte short. */
  size_t cut[10] = {0, 5, 20, 40, 100, 130, len / 2, len - 100, len - 30, len - 1};
  for (int k = 0; k < 10; k++) {
    spit(bad, b, cut[k]);
    char what[64];
    snprintf(what, sizeof what, "truncated at %zu of %zu", cut[k], len);
    expect_corrupt(bad, what);
  }
  /* 10 random byte changes (a random new value at a random place; the first two land in the
   * header's counts and in a section entry, the last in the last blob) */
  uint64_t r = 0x9E3779B97F4A7C15ull;
  for (int k = 0; k < 10; k++) {
    r ^= r << 13;
    r ^= r >> 7;
    r ^= r << 17;
    size_t at = k == 0 ? 13 : (k == 1 ? 60 : (k == 9 ? len - 20 : (size_t)(r % len)));
    unsigned char old = b[at], nv = (unsigned char)(old ^ (1 + (r >> 32) % 255));
    b[at] = nv;
    spit(bad, b, len);
    char what[64];
    snprintf(what, sizeof what, "byte %zu 0x%02x -> 0x%02x", at, old, nv);
    expect_corrupt(bad, what);
    b[at] = old;
  }
  /* and the restored bytes load again */
  spit(bad, b, len);
  CHECK(doline_ckpt_read(bad, &ck) == DOLINE_OK);
  doline_ckpt_destroy(ck);
  free(b);
  unlink(good);
  unlink(bad);
  rmdir(dir);
  return check_report("test_checkpoint_damage");
}
