/* Issue 7 item 2 with a generated assembly (dem_assembly_generate, paper A2; Table B1 material:
 * frictional contacts mu 0.5, dashpots 0.7 / 0, wall friction 0.01, R 0.24-0.40 m): a 30 m x 24 m
 * patch settled and bonded in its box walls is switched to the far field (400 m x 400 m box,
 * h = 1 m on the interface); after 20 000 coupled steps the surface has moved less than 1 % of
 * the benchmark's peak subsidence (0.074 mm) and the solve ratio has not risen. The far field's
 * geostatic K0 (0.4 here) need not match the assembly's locked-in horizontal stress: the switch
 * uses the wall forces, not f0 (coupling.h), and the printout shows the two side thrusts. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "doline/dem_assembly.h"
#include "hybrid_common.h"

int main(void)
{
  const double W = 30, H = 24, y0 = -24;
  dem_sim *sim = NULL;
  CHECK(dem_create(&sim) == DOLINE_OK);
  dem_set_threads(sim, 1);
  dem_material m;
  dem_material_default(&m);
  int mat = 0;
  dem_material_add(sim, &m, &mat);
  dem_assembly_params ap;
  dem_assembly_params_default(&ap);
  ap.x0 = -W / 2;
  ap.y0 = y0;
  ap.width = W;
  ap.height = H;
  ap.material = mat;
  ap.nthreads = 1;
  dem_assembly_report rep;
  double t0 = wall_now();
  int rc = dem_assembly_generate(sim, &ap, &rep);
  CHECK(rc == DOLINE_OK);
  if (rc) {
    printf("%s\n", doline_errmsg());
    return check_report("test_hybrid_assembly");
  }
  printf("assembly: %d particles, surface at %.3f m (top %.3f m), bulk density %.1f kg/m^3, %d bonds, %.1f s\n",
         rep.particles, rep.y_surface, rep.y_top, rep.bulk_density, rep.bonds, wall_now() - t0);
  double ratio0 = 0;
  CHECK(dem_cycle_to_equilibrium(sim, 1e-6, 400000, &ratio0) == DOLINE_OK);

  bem_ground gd;
  bem_ground_defaults(&gd);
  gd.mat[0] = (bem_material){5e9, 0.25, rep.bulk_density, 0.4};
  gd.has_patch = 1;
  gd.patch_x0 = -W / 2;
  gd.patch_x1 = W / 2;
  gd.patch_y0 = y0;
  gd.h = 1.0;
  cpl_farfield *ff = NULL;
  CHECK(cpl_farfield_create(&gd, &ff) == DOLINE_OK);
  cpl_hybrid_params hp;
  cpl_hybrid_params_default(&hp);
  hp.band_width = 2.0; /* ~3 mean diameters */
  hp.walls[0] = rep.walls[0]; /* the assembly's order is left, right, bottom */
  hp.walls[1] = rep.walls[2];
  hp.walls[2] = rep.walls[1];
  cpl_hybrid *hy = NULL;
  rc = ff ? cpl_hybrid_create(sim, ff, &hp, &hy) : DOLINE_EINVAL;
  CHECK(rc == DOLINE_OK);
  if (rc) {
    printf("%s\n", doline_errmsg());
    return check_report("test_hybrid_assembly");
  }
  print_info(hy);
  enum { NS = 41 };
  double xs[NS], u0[2 * NS], u1[2 * NS];
  for (int i = 0; i < NS; i++)
    xs[i] = -W / 2 + W * i / (NS - 1.0);
  CHECK(cpl_hybrid_profile(hy, xs, NS, 1.6, u0, NULL) == DOLINE_OK);
  CHECK(cpl_hybrid_cycle(hy, 20000) == DOLINE_OK);
  CHECK(cpl_hybrid_profile(hy, xs, NS, 1.6, u1, NULL) == DOLINE_OK);
  double d = 0;
  for (int i = 0; i < 2 * NS; i++)
    d = fmax(d, fabs(u1[i]));
  double ratio1 = dem_solve_ratio(sim);
  printf("switch: ratio %.2e before, %.2e after 20000 coupled steps; largest surface motion %.3e m (limit 7.4e-7 m)\n",
         ratio0, ratio1, d);
  CHECK(d < 7.4e-7);
  CHECK(ratio1 < 3.0 * ratio0);
  /* the profile's reference moved to now: the DEM part is exactly zero and the far field,
   * linear in u_I, is solved with du_I = 0 (round-off of one BEM solve at most) */
  CHECK(cpl_hybrid_profile_reset(hy) == DOLINE_OK);
  CHECK(cpl_hybrid_profile(hy, xs, NS, 1.6, u1, NULL) == DOLINE_OK);
  double d0 = 0;
  for (int i = 0; i < 2 * NS; i++)
    d0 = fmax(d0, fabs(u1[i]));
  printf("profile after cpl_hybrid_profile_reset: largest |u| %.3e m\n", d0);
  CHECK(d0 < 1e-12);
  cpl_hybrid_info in;
  cpl_hybrid_get_info(hy, &in);
  CHECK(in.band_breaks == 0 && in.strain_events == 0);
  CHECK(in.wall_force_mismatch < 1e-6 * rep.bulk_density * 9.81 * W * H);
  cpl_hybrid_destroy(hy);
  cpl_farfield_destroy(ff);
  dem_destroy(sim);
  return check_report("test_hybrid_assembly");
}
