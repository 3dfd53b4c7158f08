/* The frame test of run_void_elastic.c (run_void_int.h; issue 5 item 1) on the bonded
 * hexagonal lattice of tests/hybrid/lattice.h, whose plane tensor is known (Cauchy-Born, the
 * moduli in lattice.h): isotropic, C11 = C22 = E2D / (1 - nu2D^2), C12 = C21 = nu2D C11,
 * C66 = E2D / (2 (1 + nu2D)).
 * The patch (80 m x 52 m, 1 180 disks) is far larger than the frame (r = 8 m): the test cuts
 * each copy down to the frame's disks (rf + 4 rmax; the rest only ever touches held disks),
 * which is what lets it run on the 390 000-particle benchmark; the tensor must still be the
 * lattice's. Tolerance: the measurement circle (r = 6 m, ~30 disks) cuts the lattice's cells
 * at its edge and the held frame's disks next to it are not in the affine state of an infinite
 * lattice; measured 0.15 % below Cauchy-Born (C11 7.350 against 7.361 GPa), 1 % allowed. The
 * same tensor at two places of the patch and for either sign of the strain (linear bonds). */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "lattice.h"
#include "run_void_int.h"

int main(void)
{
  lattice_spec sp;
  lattice_spec_default(&sp);
  lattice L;
  CHECK(lattice_build(&sp, &L) == 0);
  /* no gravity: the lattice as built is the stress-free equilibrium (bonds at their rest
   * length, the gap keeps the contacts open), so the frame test's stress change is the
   * strain's alone */
  CHECK(dem_set_gravity(L.sim, 0.0, 0.0) == DOLINE_OK);
  double C11 = L.E2D / (1 - L.nu2D * L.nu2D), C12 = L.nu2D * C11, C66 = L.E2D / (2 * (1 + L.nu2D));
  double xc[2] = {-10.0, 12.0}, yc[2] = {-20.0, -28.0};
  for (int s = 0; s < 2; s++) {
    run_frame_test ft;
    double strain = s ? -1e-5 : 1e-5;
    CHECK(run_void_frame_test(L.sim, DEM_SOLVER_STATIC_DYNAMIC, 1e-9, 200000, 2, xc, yc, 8.0, sp.R, strain, &ft) ==
          DOLINE_OK);
    printf("frame test, strain %g: C11 %.4g C22 %.4g C12 %.4g C21 %.4g C66 %.4g GPa; Cauchy-Born C11 %.4g C12 %.4g C66 %.4g GPa\n",
           strain, ft.C11 / 1e9, ft.C22 / 1e9, ft.C12 / 1e9, ft.C21 / 1e9, ft.C66 / 1e9, C11 / 1e9, C12 / 1e9, C66 / 1e9);
    CHECK_REL(ft.C11, C11, 0.01);
    CHECK_REL(ft.C22, C11, 0.01);
    CHECK_REL(ft.C12, C12, 0.01 * C11 / C12);
    CHECK_REL(ft.C21, C12, 0.01 * C11 / C12);
    CHECK_REL(ft.C66, C66, 0.01);
    CHECK(ft.sd_C22 < 0.005 * C11 && ft.sd_C66 < 0.005 * C66); /* the two places agree */
    /* the isotropic projection of an isotropic tensor is the lattice's plane-strain pair */
    CHECK_REL(ft.E_ps, L.E, 0.01);
    CHECK_NEAR(ft.nu_ps, L.nu, 0.005);
  }
  /* the frame circle must hold particles: too small a one is refused */
  run_frame_test bad;
  CHECK(run_void_frame_test(L.sim, DEM_SOLVER_STATIC_DYNAMIC, 1e-9, 200000, 1, xc, yc, 3.0, sp.R, 1e-5, &bad) ==
        DOLINE_ERANGE);
  doline_error_clear();
  dem_destroy(L.sim);
  return check_report("test_run_dem_frame");
}
