/* The hybrid's surface particles skip a loose grain (coupling/hybrid.c, pick_surface): a disk
 * that settled on the ground after the bonding has no bond, and the void's slight tilt of the
 * ground can roll it by millimetres (the 35 m box at mean radius 0.16 m, seed 2: a spike of 6.9 x
 * the BEM's peak Ux at one sample; bench/RESULTS.md session 19). On the R = 1 m lattice patch a
 * free disk is set on the middle of the top row before the switch, where it is the highest
 * particle of its bin. Checked: after the switch, moving that disk by 5 cm (no step taken)
 * leaves the stitched profile around it unchanged, bit for bit, so it is not tracked; moving the bonded
 * top-row disk under it by 1 mm moves the profile there (the test can see a tracked disk). < 1 s. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "hybrid_common.h"

enum { NX = 21 };

int main(void)
{
  lattice_spec sp;
  lattice_spec_centred(&sp);
  lattice L;
  CHECK(lattice_build(&sp, &L) == 0);
  /* the top row's middle disk, and a free disk of the same radius just above it */
  const int top = L.ny - 1, mid = (L.row_first[top] + L.row_last[top]) / 2;
  dem_particle pm;
  CHECK(dem_particle_get(L.sim, mid, &pm) == DOLINE_OK);
  int loose = -1;
  CHECK(dem_particle_add(L.sim, pm.x, pm.y + 2.0 * sp.R + 1e-3, sp.R, 0, &loose) == DOLINE_OK);
  CHECK(lattice_settle(&L, 1e-7, 1000000) == DOLINE_OK);
  dem_particle q;
  CHECK(dem_particle_get(L.sim, loose, &q) == DOLINE_OK);
  printf("loose disk at (%.4f, %.4f) m, its top %.4f m above the top row's (%.4f m)\n", q.x, q.y,
         q.y + q.r - (pm.y + pm.r), pm.y + pm.r);
  CHECK(q.y + q.r > pm.y + pm.r + sp.R); /* it stands on the ground: the highest in its bin */

  cpl_farfield *ff = NULL;
  cpl_hybrid_params hp;
  cpl_hybrid_params_default(&hp);
  hp.band_width = 5.0 * sp.R;
  cpl_hybrid *hy = NULL;
  int rc = lattice_switch(&L, &hp, &ff, &hy);
  CHECK(rc == DOLINE_OK);
  if (rc)
    return check_report("test_hybrid_surface");
  print_info(hy);

  /* the profile around the loose disk, +-2 spacings, with a window of 2 R */
  double xs[NX], u0[2 * NX], u[2 * NX];
  for (int k = 0; k < NX; k++)
    xs[k] = q.x + (k - NX / 2) * 0.2 * L.d;
  const double window = 2.0 * sp.R;
  CHECK(cpl_hybrid_profile(hy, xs, NX, window, u0, NULL) == DOLINE_OK);
  CHECK(dem_particle_set_position(L.sim, loose, q.x + 0.05, q.y, 0.0) == DOLINE_OK);
  CHECK(cpl_hybrid_profile(hy, xs, NX, window, u, NULL) == DOLINE_OK);
  double worst = 0.0;
  for (int k = 0; k < 2 * NX; k++)
    worst = fmax(worst, fabs(u[k] - u0[k]));
  printf("loose disk moved by 5 cm: largest change of the profile around it %.3g m\n", worst);
  CHECK(worst == 0.0);

  /* the bonded disk under it is tracked: 1 mm of its motion shows */
  CHECK(dem_particle_set_position(L.sim, mid, pm.x + 1e-3, pm.y, 0.0) == DOLINE_OK);
  CHECK(cpl_hybrid_profile(hy, xs, NX, window, u, NULL) == DOLINE_OK);
  double ux_max = 0.0;
  for (int k = 0; k < NX; k++)
    ux_max = fmax(ux_max, fabs(u[2 * k] - u0[2 * k]));
  printf("top-row disk under it moved by 1 mm: largest change of the profile's ux %.3g m\n", ux_max);
  CHECK(ux_max > 1e-4);

  cpl_hybrid_destroy(hy);
  cpl_farfield_destroy(ff);
  dem_destroy(L.sim);
  return check_report("test_hybrid_surface");
}
