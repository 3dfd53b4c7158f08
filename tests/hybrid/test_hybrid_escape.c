/* Particles that leave the DEM patch (coupling/hybrid.c, remove_escaped): the far field holds
 * no particles, so a disk below the patch's bottom or beyond its sides would fall for ever.
 * On the R = 1 m lattice patch switched to the far field, a free disk is added 3 m below the
 * bottom and one 2 m beyond the right side at the surface; the check runs at every 1000th
 * coupled step since the switch. Checked: nothing is deleted before step 1000; at step 1000
 * exactly those two are (n_escaped 2, the count down by 2, the band intact, its breaks 0), the
 * cycling goes on; the count survives cpl_hybrid_pack / cpl_hybrid_restore, and a state packed
 * before the count existed (the same bytes without its last 8) restores with 0.
 * A band particle (row 1, middle), its bonds removed, is moved 3 m below the bottom one step
 * before the check at step 3000: it moves the interface nodes (by > 1 mm) until it is deleted
 * at step 3000 (n_escaped 3, n_band_lost 1); then the nodes are back (within 5 % of that
 * motion from before it moved: what is left is the kick its one step gave the others; measured
 * 1.3 %), the cycling goes on without it, and a packed state keeps it gone (the restored
 * hybrid's interface displacement is the same, bit for bit, and it cycles); a state without the
 * list, or with a band index out of range, is refused on that sim. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "doline/dem_assembly.h"
#include "doline/io.h"
#include "hybrid_common.h"

int main(void)
{
  lattice_spec sp;
  lattice_spec_centred(&sp);
  cpl_hybrid_params hp;
  cpl_hybrid_params_default(&hp);
  hp.band_width = 5.0 * sp.R;
  lattice L;
  cpl_farfield *ff;
  cpl_hybrid *hy;
  int rc = lattice_hybrid(&sp, &L, 1e-7, 1000000, &hp, &ff, &hy);
  CHECK(rc == DOLINE_OK);
  if (rc)
    return check_report("test_hybrid_escape");
  cpl_hybrid_info in0, in;
  cpl_hybrid_get_info(hy, &in0);
  CHECK(in0.steps == 0 && in0.n_escaped == 0);
  int n0 = dem_particle_count(L.sim);
  /* two free disks (the lattice's are bonded: moving one would stretch its bonds) */
  int a = -1, b = -1;
  CHECK(dem_particle_add(L.sim, 0.0, -L.D - 3.0, sp.R, 0, &a) == DOLINE_OK);
  CHECK(dem_particle_add(L.sim, L.x1 + 2.0, -1.0, sp.R, 0, &b) == DOLINE_OK);
  n0 += 2;
  rc = cpl_hybrid_cycle(hy, 999);
  CHECK(rc == DOLINE_OK);
  if (rc)
    printf("%s\n", doline_errmsg());
  cpl_hybrid_get_info(hy, &in);
  CHECK(in.n_escaped == 0 && dem_particle_count(L.sim) == n0);
  CHECK(cpl_hybrid_cycle(hy, 1) == DOLINE_OK);
  cpl_hybrid_get_info(hy, &in);
  printf("after %lld steps: %d escaped, %d -> %d particles, band %zu (was %zu), band breaks %d\n",
         (long long)in.steps, in.n_escaped, n0, dem_particle_count(L.sim), in.n_band, in0.n_band, in.band_breaks);
  CHECK(in.n_escaped == 2 && dem_particle_count(L.sim) == n0 - 2);
  dem_particle q;
  CHECK(dem_particle_get(L.sim, a, &q) != DOLINE_OK && dem_particle_get(L.sim, b, &q) != DOLINE_OK);
  doline_error_clear();
  CHECK(in.n_band == in0.n_band && in.band_breaks == 0);
  CHECK(cpl_hybrid_cycle(hy, 1000) == DOLINE_OK); /* the band and transfer still work */
  cpl_hybrid_get_info(hy, &in);
  CHECK(in.n_escaped == 2 && dem_particle_count(L.sim) == n0 - 2);

  /* the count in the packed state, and a state without it */
  void *blob = NULL;
  size_t nb = 0;
  CHECK(cpl_hybrid_pack(hy, &blob, &nb) == DOLINE_OK);
  cpl_hybrid *h2 = NULL, *h3 = NULL;
  CHECK(blob && cpl_hybrid_restore(L.sim, ff, blob, nb, &h2) == DOLINE_OK);
  cpl_hybrid_info i2 = {0}, i3 = {0};
  if (h2)
    cpl_hybrid_get_info(h2, &i2);
  CHECK(h2 && i2.n_escaped == 2 && i2.steps == in.steps);
  CHECK(blob && cpl_hybrid_restore(L.sim, ff, blob, nb - 8, &h3) == DOLINE_OK);
  if (h3)
    cpl_hybrid_get_info(h3, &i3);
  CHECK(h3 && i3.n_escaped == 0 && i3.steps == in.steps);
  cpl_hybrid_destroy(h2);
  cpl_hybrid_destroy(h3);
  free(blob);
  blob = NULL;

  /* a band particle that leaves the patch */
  const size_t nI = cpl_farfield_size(ff);
  double *u0 = calloc(nI, sizeof *u0), *u1 = calloc(nI, sizeof *u1), *u2 = calloc(nI, sizeof *u2),
         *u4 = calloc(nI, sizeof *u4);
  CHECK(cpl_hybrid_cycle(hy, 999) == DOLINE_OK); /* to step 2999 */
  CHECK(cpl_hybrid_interface_displacement(hy, u0) == DOLINE_OK);
  int qb = L.row_first[1] + (L.row_last[1] - L.row_first[1]) / 2, nrem = 0;
  /* the static solve's far-field block, built while the particle is in the band */
  size_t m0 = 0, m1 = 0;
  const int64_t *dofs = NULL;
  const double *E = NULL;
  CHECK(cpl_hybrid_static_block(hy, &m0, &dofs, &E) == DOLINE_OK && m0 == 2 * in0.n_band);
  dem_particle pq;
  CHECK(dem_particle_get(L.sim, qb, &pq) == DOLINE_OK);
  const double yq = -L.D - 3.0, zero = 0.0;
  CHECK(dem_bonds_remove_of(L.sim, 1, &qb, &nrem) == DOLINE_OK && nrem > 0);
  CHECK(dem_set_field(L.sim, DEM_Y, 1, &qb, &yq) == DOLINE_OK && dem_set_field(L.sim, DEM_VY, 1, &qb, &zero) == DOLINE_OK);
  CHECK(cpl_hybrid_interface_displacement(hy, u1) == DOLINE_OK);
  int n1 = dem_particle_count(L.sim);
  CHECK(cpl_hybrid_cycle(hy, 1) == DOLINE_OK); /* step 3000: the check */
  CHECK(cpl_hybrid_interface_displacement(hy, u2) == DOLINE_OK);
  cpl_hybrid_get_info(hy, &in);
  double d01 = 0, d02 = 0;
  for (size_t k = 0; k < nI; k++) {
    d01 = fmax(d01, fabs(u1[k] - u0[k]));
    d02 = fmax(d02, fabs(u2[k] - u0[k]));
  }
  printf("band particle %d (y %.3f m) moved to y %.1f m (%d bonds removed): interface moved by %.3g m; after the "
         "check at step %lld: %d escaped, %d of the band, %d -> %d particles, interface %.3g m from before\n",
         qb, pq.y, yq, nrem, d01, (long long)in.steps, in.n_escaped, in.n_band_lost, n1, dem_particle_count(L.sim),
         d02);
  CHECK(d01 > 1e-3);
  CHECK(in.n_escaped == 3 && in.n_band_lost == 1 && dem_particle_count(L.sim) == n1 - 1);
  CHECK(dem_particle_get(L.sim, qb, &pq) != DOLINE_OK);
  doline_error_clear();
  CHECK(d02 < 0.05 * d01); /* what is left is the one step's kick of the others */
  CHECK(cpl_hybrid_cycle(hy, 1000) == DOLINE_OK); /* goes on without it */
  /* the block is built again without it (it named a deleted particle: every static solve
   * was refused) */
  CHECK(cpl_hybrid_static_block(hy, &m1, &dofs, &E) == DOLINE_OK && m1 == m0 - 2);
  int named = 0;
  for (size_t k = 0; dofs && k < m1; k++)
    named += dofs[k] / 3 == qb;
  CHECK(named == 0);
  CHECK(cpl_hybrid_static_solve(hy, NULL, 1, 1e-9, NULL) == DOLINE_OK);
  CHECK(cpl_hybrid_pack(hy, &blob, &nb) == DOLINE_OK);
  cpl_hybrid *h4 = NULL;
  rc = blob ? cpl_hybrid_restore(L.sim, ff, blob, nb, &h4) : DOLINE_EINVAL;
  CHECK(rc == DOLINE_OK);
  if (rc)
    printf("restore: %s\n", doline_errmsg());
  cpl_hybrid_info i4 = {0};
  if (h4) {
    cpl_hybrid_get_info(h4, &i4);
    CHECK(i4.n_band_lost == 1 && i4.n_escaped == 3);
    CHECK(cpl_hybrid_interface_displacement(hy, u2) == DOLINE_OK &&
          cpl_hybrid_interface_displacement(h4, u4) == DOLINE_OK);
    int same = 1;
    for (size_t k = 0; k < nI; k++)
      same &= memcmp(&u2[k], &u4[k], sizeof u2[k]) == 0;
    CHECK(same);
    CHECK(cpl_hybrid_cycle(h4, 10) == DOLINE_OK);
  }
  /* a state without its gone list (its last 8 bytes) does not fit a sim that lacks the particle */
  if (blob && nb >= 8) {
    cpl_hybrid *h6 = NULL;
    CHECK(cpl_hybrid_restore(L.sim, ff, blob, nb - 8, &h6) == DOLINE_ECORRUPT && h6 == NULL);
    printf("without the gone list: %s\n", doline_errmsg());
    doline_error_clear();
  }
  /* a damaged gone list is refused: a band index out of range */
  if (blob && nb >= 4) {
    int32_t bad = 1 << 30;
    memcpy((char *)blob + nb - 4, &bad, 4);
    cpl_hybrid *h5 = NULL;
    CHECK(cpl_hybrid_restore(L.sim, ff, blob, nb, &h5) == DOLINE_ECORRUPT && h5 == NULL);
    doline_error_clear();
  }
  cpl_hybrid_destroy(h4);
  free(blob);
  free(u0), free(u1), free(u2), free(u4);
  cpl_hybrid_destroy(hy);
  cpl_farfield_destroy(ff);
  dem_destroy(L.sim);
  return check_report("test_hybrid_escape");
}
