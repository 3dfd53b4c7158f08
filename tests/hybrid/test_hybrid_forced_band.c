/* A particle touching an interface wall whose centre lies beyond the band width joins the band
 * (coupling/hybrid.c, flag_wall_touching): a deposited patch's rough top can stand a disk
 * against a side wall above the far field's ground, farther from the top interface node than
 * the band width, and its wall force must be carried after the switch like every other.
 * On the R = 1 m lattice patch with a 2.78 m band, a free disk of radius 2 m leans against the
 * left wall on the top row's first disk (its centre ~2.8 m from the top node). Checked: the
 * switch succeeds with that one disk forced into the band (before, it refused: "touches
 * interface wall 0 but lies outside the band"); the per-particle wall forces add up to the wall
 * totals (mismatch < 1e-9 of the left wall's force); after 3000 coupled steps the disk has
 * moved < 10 um (held by its wall force, now an external force like every band disk's;
 * measured 0.06 um); a packed state restores with the same band (the forced set in it) and the
 * same interface displacement, bit for bit; the same bytes as a tag-002 state (no forced set)
 * no longer fit the sim's band and are refused. ~2 s. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "hybrid_common.h"

/* Offset of the forced set in a packed state: tag, counts, parameters, the candidates (see
 * coupling/hybrid_state.c). */
static size_t forced_offset(size_t n_all)
{
  return 8 + 4 + 4 * 8 + 4 + (2 * 8 + 3 * 4 + 4 + 2 * 8 + 4 + 8) + n_all * (4 + 16);
}

int main(void)
{
  lattice_spec sp;
  lattice_spec_centred(&sp);
  lattice L;
  CHECK(lattice_build(&sp, &L) == 0);
  /* the top row (odd) starts half a spacing in from the wall: its first disk's centre is at
   * x0 + 2R + gap/2, so a 2R disk touching the wall sits just left of its top and leans on the
   * wall (it presses on it with the gap/2 lean: overlap ~2.5e-8 m) */
  const double R2 = 2.0 * sp.R, top = -sp.R;
  int id = -1;
  CHECK(dem_particle_add(L.sim, L.x0 + R2, top + 3.0 * sp.R + 1e-3, R2, 0, &id) == DOLINE_OK);
  CHECK(lattice_settle(&L, 1e-7, 1000000) == DOLINE_OK);
  dem_particle q0;
  CHECK(dem_particle_get(L.sim, id, &q0) == DOLINE_OK);
  double d_top = hypot(q0.x - L.x0, q0.y);
  printf("free disk at (%.4f, %.4f) m, %.3f m from the top interface node, %.2e m from the wall\n", q0.x, q0.y, d_top,
         q0.x - q0.r - L.x0);
  CHECK(d_top > 2.8);
  CHECK(q0.x - q0.r - L.x0 < 0); /* it presses on the wall */

  cpl_farfield *ff = NULL;
  cpl_hybrid_params hp;
  cpl_hybrid_params_default(&hp);
  /* two columns at the sides (the odd rows start 2.0025 m in), two rows at the bottom (the second
   * at 2.74 m): the linear fit needs both; the free disk is 2.825 m from the top node */
  hp.band_width = 2.78 * sp.R;
  cpl_hybrid *hy = NULL;
  int rc = lattice_switch(&L, &hp, &ff, &hy);
  CHECK(rc == DOLINE_OK);
  if (rc)
    return check_report("test_hybrid_forced_band");
  print_info(hy);
  cpl_hybrid_info in;
  cpl_hybrid_get_info(hy, &in);
  printf("band %zu particles, %zu of them forced\n", in.n_band, in.n_band_forced);
  CHECK(in.n_band_forced == 1);
  CHECK(in.wall_force_mismatch < 1e-9 * hypot(in.wall_force[0][0], in.wall_force[0][1]));

  CHECK(cpl_hybrid_cycle(hy, 3000) == DOLINE_OK);
  dem_particle q1;
  CHECK(dem_particle_get(L.sim, id, &q1) == DOLINE_OK);
  double moved = hypot(q1.x - q0.x, q1.y - q0.y);
  printf("after 3000 coupled steps the free disk moved %.3g m\n", moved);
  CHECK(moved < 1e-5);

  void *blob = NULL;
  size_t nb = 0;
  CHECK(cpl_hybrid_pack(hy, &blob, &nb) == DOLINE_OK);
  cpl_hybrid *h2 = NULL;
  rc = blob ? cpl_hybrid_restore(L.sim, ff, blob, nb, &h2) : DOLINE_EINVAL;
  CHECK(rc == DOLINE_OK);
  if (rc)
    printf("restore: %s\n", doline_errmsg());
  const size_t nI = cpl_farfield_size(ff);
  double *u1 = calloc(nI, sizeof *u1), *u2 = calloc(nI, sizeof *u2);
  if (h2) {
    cpl_hybrid_info i2;
    cpl_hybrid_get_info(h2, &i2);
    CHECK(i2.n_band == in.n_band && i2.n_band_forced == 1);
    CHECK(cpl_hybrid_interface_displacement(hy, u1) == DOLINE_OK &&
          cpl_hybrid_interface_displacement(h2, u2) == DOLINE_OK);
    CHECK(memcmp(u1, u2, nI * sizeof *u1) == 0);
  }
  /* as a 002 state: the tag, and the forced set (a count, then that many candidate indices:
   * every disk touching an interface wall) cut out */
  size_t at = forced_offset((size_t)dem_particle_count(L.sim));
  int32_t nf = -1;
  if (blob && nb > at + 4)
    memcpy(&nf, (char *)blob + at, 4);
  printf("forced set at byte %zu of %zu: %d wall-touching disks\n", at, nb, (int)nf);
  CHECK(nf > 1 && (size_t)nf < in.n_band && at + 4 + 4 * (size_t)nf < nb);
  if (nf > 1 && at + 4 + 4 * (size_t)nf < nb) {
    size_t cut = 4 + 4 * (size_t)nf;
    unsigned char *old = malloc(nb - cut);
    memcpy(old, blob, at);
    memcpy(old + at, (char *)blob + at + cut, nb - at - cut);
    old[7] = '2';
    cpl_hybrid *h3 = NULL;
    CHECK(cpl_hybrid_restore(L.sim, ff, old, nb - cut, &h3) == DOLINE_ECORRUPT && h3 == NULL);
    printf("as a 002 state: %s\n", doline_errmsg());
    CHECK(strstr(doline_errmsg(), "band particles") != NULL);
    doline_error_clear();
    free(old);
  }
  free(u1), free(u2), free(blob);
  cpl_hybrid_destroy(h2);
  cpl_hybrid_destroy(hy);
  cpl_farfield_destroy(ff);
  dem_destroy(L.sim);
  return check_report("test_hybrid_forced_band");
}
