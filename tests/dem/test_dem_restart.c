/* Issue 4 test 7: stopping at step N, writing a snapshot and resuming from it gives the
 * bitwise-identical state at step 2N as the uninterrupted run (same build, same threads).
 * The run has neighbour rebuilds with cell sorting, walls with friction, dashpots, local
 * damping, shear histories and bonds (some breaking) live across the snapshot. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "doline/dem.h"
#include "doline/io.h"

#define NX 30
#define NY 20
#define NSTEP 1500

static double lcg(uint64_t *st)
{
  *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*st >> 11) / 9007199254740992.0;
}

static dem_sim *setup(void)
{
  dem_sim *s;
  dem_create(&s);
  dem_material m;
  dem_material_default(&m);
  m.pb_ten = 2e5;
  m.pb_coh = 2e5;
  m.emod = 1e8;
  m.pb_emod = 1e8;
  int mat;
  dem_material_add(s, &m, &mat);
  dem_set_gravity(s, 0.0, -9.81);
  dem_set_damping(s, 0.3);
  dem_set_gap(s, 0.01);
  dem_wall w = {-1, 0, 30, 0, 0, 0, 5e9, 0, 2.5, 0.3};
  dem_wall_add(s, &w, NULL);
  w = (dem_wall){-0.5, -1, -0.5, 40, 0.05, 0, 5e9, 0, 2.5, 0.3}; /* a moving wall */
  dem_wall_add(s, &w, NULL);
  uint64_t st = 3;
  for (int j = 0; j < NY; j++)
    for (int i = 0; i < NX; i++)
      dem_particle_add(s, 0.64 * i + 0.32 * (j & 1), 0.3 + 0.56 * j, 0.24 + 0.06 * lcg(&st),
                       mat, NULL);
  dem_cycle(s, 1000);
  dem_bonds_install(s, -1.0, NULL);
  return s;
}

/* A snapshot's bytes edited in place: its trailing CRC-32 made right again. */
static void set_crc(unsigned char *buf, size_t size)
{
  uint32_t crc = doline_crc32(0, buf, size - 4);
  memcpy(buf + size - 4, &crc, sizeof crc);
}

static void state(dem_sim *s, double *out, int *n)
{
  int np = dem_particle_count(s);
  const dem_field f[] = {DEM_X, DEM_Y, DEM_THETA, DEM_VX, DEM_VY, DEM_OMEGA, DEM_FX, DEM_FY,
                         DEM_MOMENT};
  for (int k = 0; k < 9; k++)
    dem_get_field(s, f[k], np, NULL, out + (size_t)k * np);
  *n = 9 * np;
}

int main(void)
{
  const char *path = "test_dem_restart.snap";
  dem_sim *a = setup();
  CHECK(dem_cycle(a, NSTEP) == DOLINE_OK);
  CHECK(dem_snapshot_write(a, path) == DOLINE_OK);
  CHECK(dem_cycle(a, NSTEP) == DOLINE_OK);

  dem_sim *b = NULL;
  CHECK(dem_snapshot_read(&b, path) == DOLINE_OK);
  if (!b)
    return check_report("test_dem_restart");
  CHECK(dem_step(b) == NSTEP + 1000);
  CHECK(dem_cycle(b, NSTEP) == DOLINE_OK);

  static double sa[9 * NX * NY], sb[9 * NX * NY];
  int na, nb;
  state(a, sa, &na);
  state(b, sb, &nb);
  CHECK(na == nb);
  CHECK(memcmp(sa, sb, sizeof(double) * (size_t)na) == 0);
  double ta = dem_time(a), tb = dem_time(b);
  CHECK(memcmp(&ta, &tb, sizeof ta) == 0);
  CHECK(dem_step(a) == dem_step(b));
  CHECK(dem_neighbor_rebuilds(a) == dem_neighbor_rebuilds(b));
  int ka = dem_bond_count(a), kb = dem_bond_count(b), ga, gb;
  CHECK(ka == kb);
  dem_bond_info *ba = calloc((size_t)ka + 1, sizeof *ba), *bb = calloc((size_t)kb + 1, sizeof *bb);
  dem_bonds_get(a, ba, ka, &ga);
  dem_bonds_get(b, bb, kb, &gb);
  CHECK(ga == gb && memcmp(ba, bb, sizeof *ba * (size_t)ga) == 0);
  CHECK(dem_breaks_count(a) == dem_breaks_count(b));
  CHECK(dem_breaks_count(a) > 0); /* breaks happened, before and after the snapshot */
  double fa[2], fb[2];
  dem_wall_force(a, 0, &fa[0], &fa[1]);
  dem_wall_force(b, 0, &fb[0], &fb[1]);
  CHECK(memcmp(fa, fb, sizeof fa) == 0);
  printf("%d particles, %d bonds, %d breaks, %d rebuilds, step %lld: restart bitwise %s\n",
         na / 9, ka, dem_breaks_count(a), dem_neighbor_rebuilds(a), (long long)dem_step(a),
         memcmp(sa, sb, sizeof(double) * (size_t)na) ? "DIFFERS" : "identical");

  /* a damaged file is refused */
  FILE *f = fopen(path, "r+b");
  if (f) {
    fseek(f, 100, SEEK_SET);
    fputc(0x5a, f);
    fclose(f);
  }
  dem_sim *c = NULL;
  CHECK(dem_snapshot_read(&c, path) == DOLINE_ECORRUPT);
  CHECK(c == NULL);
  remove(path);

  /* Forgetting break records (dem_breaks_forget) keeps the count and the numbering, survives a
   * snapshot, and changes nothing of the motion: run d forgets all but the last record at step
   * N, is written and read back, and at step 2N equals run a, which forgot nothing. */
  dem_sim *d = setup();
  CHECK(dem_cycle(d, NSTEP) == DOLINE_OK);
  int n1 = dem_breaks_count(d), got = 0;
  CHECK(n1 > 1);
  dem_break last;
  memcpy(&last, dem_breaks_since(d, n1 - 1, &got), sizeof last);
  CHECK(got == 1);
  CHECK(dem_breaks_forget(d, n1 + 1) == DOLINE_EINVAL); /* beyond the count */
  CHECK(dem_breaks_forget(d, n1 - 1) == DOLINE_OK);
  CHECK(dem_breaks_count(d) == n1 && dem_breaks_first(d) == n1 - 1);
  CHECK(dem_breaks_forget(d, 0) == DOLINE_EINVAL); /* already gone */
  CHECK(dem_breaks_since(d, 0, &got) == NULL && got == 0);
  const dem_break *held = dem_breaks_since(d, n1 - 1, &got);
  CHECK(held && got == 1 && memcmp(held, &last, sizeof last) == 0);
  CHECK(dem_snapshot_write(d, path) == DOLINE_OK);
  dem_destroy(d);
  d = NULL;
  CHECK(dem_snapshot_read(&d, path) == DOLINE_OK);
  remove(path);
  if (d) {
    CHECK(dem_breaks_count(d) == n1 && dem_breaks_first(d) == n1 - 1);
    held = dem_breaks_since(d, n1 - 1, &got);
    CHECK(held && got == 1 && memcmp(held, &last, sizeof last) == 0);
    CHECK(dem_cycle(d, NSTEP) == DOLINE_OK);
    static double sd[9 * NX * NY];
    int nd;
    state(d, sd, &nd);
    CHECK(nd == na && memcmp(sa, sd, sizeof(double) * (size_t)na) == 0);
    CHECK(dem_breaks_count(d) == dem_breaks_count(a));
    /* the records after the forget are those of run a */
    int nda = 0, ndd = 0;
    const dem_break *ra = dem_breaks_since(a, n1, &nda), *rd = dem_breaks_since(d, n1, &ndd);
    CHECK(nda == ndd && (nda == 0 || memcmp(ra, rd, sizeof *ra * (size_t)nda) == 0));
    printf("forgot %d of %d break records at step %d: %d breaks at step %lld, motion bitwise %s\n", n1 - 1, n1,
           NSTEP + 1000, dem_breaks_count(d), (long long)dem_step(d),
           memcmp(sa, sd, sizeof(double) * (size_t)na) ? "DIFFERS" : "identical");
    dem_destroy(d);
  }
  /* A "DOLDEM01" snapshot (the layout before the first break number: one count fewer) is still
   * read, its records numbered from 0: run a's snapshot rewritten in that layout gives run a. */
  {
    void *buf = NULL;
    size_t size = 0;
    CHECK(dem_snapshot_write_mem(a, &buf, &size) == DOLINE_OK);
    const size_t at = 8 + 17 * sizeof(int64_t); /* magic, 17 counts, then the break number */
    if (buf && size > at + 12) {
      unsigned char *v1 = malloc(size - 8);
      memcpy(v1, buf, at);
      memcpy(v1 + at, (unsigned char *)buf + at + 8, size - at - 8 - 4);
      v1[7] = '1';
      set_crc(v1, size - 8);
      dem_sim *e = NULL;
      CHECK(dem_snapshot_read_mem(&e, v1, size - 8, "v1") == DOLINE_OK);
      if (e) {
        static double se[9 * NX * NY];
        int ne;
        state(e, se, &ne);
        CHECK(ne == na && memcmp(sa, se, sizeof(double) * (size_t)na) == 0);
        CHECK(dem_breaks_first(e) == 0 && dem_breaks_count(e) == dem_breaks_count(a));
        dem_destroy(e);
      }
      free(v1);
    }
    free(buf);
  }
  /* The break numbers are ints: a run whose count reaches INT_MAX stops with DOLINE_ERANGE
   * rather than overflow. A fresh setup's snapshot (no break yet) with the first number set to
   * INT_MAX breaks bonds in the next cycles (as run a did). */
  {
    dem_sim *f0 = setup();
    void *buf = NULL;
    size_t size = 0;
    CHECK(dem_breaks_count(f0) == 0 && dem_snapshot_write_mem(f0, &buf, &size) == DOLINE_OK);
    dem_destroy(f0);
    const size_t at = 8 + 17 * sizeof(int64_t);
    if (buf && size > at + 12) {
      int64_t big = INT32_MAX;
      memcpy((unsigned char *)buf + at, &big, sizeof big);
      set_crc(buf, size);
      dem_sim *lim = NULL;
      CHECK(dem_snapshot_read_mem(&lim, buf, size, "near the limit") == DOLINE_OK);
      if (lim) {
        CHECK(dem_breaks_count(lim) == INT32_MAX);
        int rc = dem_cycle(lim, 2 * NSTEP);
        CHECK(rc == DOLINE_ERANGE && strstr(doline_errmsg(), "bond breaks"));
        CHECK(dem_breaks_count(lim) == INT32_MAX);
        printf("at the break-count limit: %s\n", doline_errmsg());
        dem_destroy(lim);
      }
    }
    free(buf);
  }
  free(ba);
  free(bb);
  dem_destroy(a);
  dem_destroy(b);
  return check_report("test_dem_restart");
}
