/* Particles that leave the DEM patch (coupling/hybrid.c, remove_escaped): the far field holds
 * no particles, so a disk below the patch's bottom or beyond its sides would fall for ever.
 * On the R = 1 m lattice patch switched to the far field, a free disk is added 3 m below the
 * bottom and one 2 m beyond the right side at the surface; the check runs at every 1000th
 * coupled step since the switch. Checked: nothing is deleted before step 1000; at step 1000
 * exactly those two are (n_escaped 2, the count down by 2, the band intact, its breaks 0), the
 * cycling goes on; the count survives cpl_hybrid_pack / cpl_hybrid_restore, and a state packed
 * before the count existed (the same bytes without its last 4) restores with 0. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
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
  CHECK(blob && cpl_hybrid_restore(L.sim, ff, blob, nb - 4, &h3) == DOLINE_OK);
  if (h3)
    cpl_hybrid_get_info(h3, &i3);
  CHECK(h3 && i3.n_escaped == 0 && i3.steps == in.steps);
  cpl_hybrid_destroy(h2);
  cpl_hybrid_destroy(h3);
  free(blob);
  cpl_hybrid_destroy(hy);
  cpl_farfield_destroy(ff);
  dem_destroy(L.sim);
  return check_report("test_hybrid_escape");
}
