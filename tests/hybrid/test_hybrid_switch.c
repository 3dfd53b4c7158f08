/* Issue 7 item 2: equilibrium at the switch. A bonded lattice patch (80 m x 52 m, R = 1 m)
 * settled under gravity in roller walls is switched to the BEM far field (400 m x 400 m box
 * minus the patch); cycling on, the solve ratio stays at its level and the ground surface
 * moves less than 1 % of the benchmark's peak subsidence (0.074 mm, DESIGN.md section 8).
 * Also checked here: the settled lattice's K0 against the uniaxial-strain value nu/(1 - nu)
 * of its plane-strain pair (lattice.h), the weight on the bottom wall against the patch mass,
 * the per-particle wall forces against the wall totals, and the sign of the coupling: after
 * a downward kick of the whole patch the far field pushes it back to where it was (a wrong
 * sign is a negative stiffness and runs away); and the switch from frictional walls (mu 0.5), whose
 * shear forces go through the tangential path of the wall removal. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "hybrid_common.h"

#define NSURF 64

int main(void)
{
  lattice_spec sp;
  lattice_spec_default(&sp);
  lattice L;
  CHECK(lattice_build(&sp, &L) == 0);
  double t0 = wall_now();
  CHECK(lattice_settle(&L, 1e-7, 400000) == DOLINE_OK);
  double t_settle = wall_now() - t0;
  double ratio_settled = dem_solve_ratio(L.sim);

  /* weight and K0 from the wall reactions */
  double fx[3], fy[3];
  for (int k = 0; k < 3; k++)
    dem_wall_force(L.sim, L.walls[k], &fx[k], &fy[k]);
  double mass = 0, *mm = malloc(sizeof *mm * (size_t)L.n);
  dem_get_field(L.sim, DEM_MASS, L.n, NULL, mm);
  for (int i = 0; i < L.n; i++)
    mass += mm[i];
  free(mm);
  double W = L.x1 - L.x0, weight = mass * 9.81;
  /* F_side = int_0^D K0 rho_b g z dz = K0 rho_b g D^2 / 2 with rho_b g D W = weight */
  double K0_left = 2.0 * fabs(fx[0]) * W / (weight * L.D), K0_right = 2.0 * fabs(fx[2]) * W / (weight * L.D);
  /* The walls are springs (kn = 2 Ew per contact), so the patch widens a little, eps_xx > 0,
   * and the state is not exactly uniaxial strain. Plane elasticity of the lattice gives
   * sigma_xx = K0 sigma_yy + E2D eps_xx exactly (E2D = (lambda + 2 mu) - lambda^2 / (lambda + 2 mu)),
   * so with eps_xx measured row by row the side thrust is predicted as
   *   F_side = K0 weight D / (2 W) - E2D int eps_xx dy. */
  double int_eps = 0;
  for (int j = 0; j < L.ny; j++) {
    dem_particle a, b;
    dem_particle_get(L.sim, L.row_first[j], &a);
    dem_particle_get(L.sim, L.row_last[j], &b);
    int_eps += (b.x - a.x - L.row_len0[j]) / L.row_len0[j] * L.h;
  }
  double F_pred = L.K0 * weight * L.D / (2 * W) - L.E2D * int_eps;
  printf("lattice: E2D %.4g Pa nu2D %.4f -> plane strain E %.4g Pa nu %.4f, K0 %.4f, rho_bulk %.1f kg/m^3\n",
         L.E2D, L.nu2D, L.E, L.nu, L.K0, L.rho_bulk);
  printf("bottom wall %.6g N vs weight %.6g N; K0 from the side walls %.4f / %.4f (uniaxial strain %.4f)\n",
         -fy[1], weight, K0_left, K0_right, L.K0);
  printf("side walls widen the patch by int eps_xx dy = %.3e m: predicted side thrust %.6g N, measured %.6g / %.6g N\n",
         int_eps, F_pred, fabs(fx[0]), fabs(fx[2]));
  CHECK_REL(-fy[1], weight, 1e-4); /* the bottom carries the weight (side walls frictionless) */
  /* 2 % (measured 1.4 %): the continuum formula ignores the discrete boundary rows (only the
   * even rows touch the walls, the top and bottom half rows, edge cells part-empty: the mass is
   * 1.7 % below rho_bulk W D); without the eps_xx term the gap is 7 % */
  CHECK_REL(fabs(fx[0]), F_pred, 0.02);
  CHECK_REL(fabs(fx[2]), F_pred, 0.02);

  cpl_farfield *ff = NULL;
  cpl_hybrid_params hp;
  cpl_hybrid_params_default(&hp);
  hp.band_width = 2.5 * sp.R * 2;
  cpl_hybrid *hy = NULL;
  int rc = lattice_switch(&L, &hp, &ff, &hy);
  CHECK(rc == DOLINE_OK);
  if (rc)
    return check_report("test_hybrid_switch");
  print_info(hy);
  cpl_hybrid_info in;
  cpl_hybrid_get_info(hy, &in);
  CHECK(in.wall_force_mismatch < 1e-9 * weight);
  CHECK(in.dt < in.dt_dem);
  /* the far field's geostatic load carries the same weight and (with the lattice's K0) the same side thrust */
  /* (2.5 %: the lattice's edge cells are part-empty, so its mass is 1.7 % below rho_bulk W D;
   * 10 % on the sides: that and the 7 % lower side thrust of the compliant walls above) */
  CHECK_REL(in.f0_resultant[1][1], weight, 0.025);
  CHECK_REL(in.f0_resultant[0][0], in.wall_force[0][0], 0.10);

  double xs[NSURF], u0[2 * NSURF], u1[2 * NSURF];
  for (int i = 0; i < NSURF; i++)
    xs[i] = -200.0 + 400.0 * i / (NSURF - 1);
  CHECK(cpl_hybrid_profile(hy, xs, NSURF, 3.0, u0, NULL) == DOLINE_OK);
  t0 = wall_now();
  const int NSTEP = 20000;
  CHECK(cpl_hybrid_cycle(hy, NSTEP) == DOLINE_OK);
  double t_cyc = wall_now() - t0;
  double ratio_after = dem_solve_ratio(L.sim);
  CHECK(cpl_hybrid_profile(hy, xs, NSURF, 3.0, u1, NULL) == DOLINE_OK);
  double drift = 0;
  for (int i = 0; i < 2 * NSURF; i++)
    drift = fmax(drift, fabs(u1[i]));
  printf("switch: ratio %.2e before, %.2e after %d coupled steps (%.2f s; settling took %.2f s)\n", ratio_settled,
         ratio_after, NSTEP, t_cyc, t_settle);
  print_info(hy);
  printf("switch: largest surface displacement since the switch %.3e m (limit 1 %% of 0.074 mm = 7.4e-7 m)\n",
         drift);
  CHECK(drift < 7.4e-7);
  /* "stays at its level": a settled state perturbed by removing the walls would rise by
   * orders of magnitude; allow a factor 3 of the settled ratio */
  CHECK(ratio_after < 3.0 * ratio_settled);

  /* sign: kick the whole patch down at 1 mm/s and let the far field push it back */
  int *ids = malloc(sizeof *ids * (size_t)L.n);
  dem_particle_ids(L.sim, ids);
  for (int i = 0; i < L.n; i++)
    dem_particle_set_velocity(L.sim, ids[i], 0.0, -1e-3, 0.0);
  double umin = 0;
  for (int k = 0; k < 100; k++) {
    cpl_hybrid_cycle(hy, 20);
    cpl_hybrid_profile(hy, xs + NSURF / 2, 1, 3.0, u1, NULL);
    umin = fmin(umin, u1[1]);
  }
  double ratio = 0;
  rc = cpl_hybrid_cycle_to_equilibrium(hy, ratio_settled, 400000, &ratio);
  CHECK(rc == DOLINE_OK);
  cpl_hybrid_profile(hy, xs, NSURF, 3.0, u1, NULL);
  double back = 0;
  for (int i = 0; i < 2 * NSURF; i++)
    back = fmax(back, fabs(u1[i]));
  printf("sign: kick 1 mm/s down, deepest surface excursion %.3e m, back to %.3e m at ratio %.2e\n", umin, back,
         ratio);
  CHECK(umin < -1e-7);           /* the kick moved it */
  CHECK(back < 0.05 * -umin);    /* and the far field pushed it back */
  free(ids);
  cpl_hybrid_destroy(hy);
  dem_destroy(L.sim);

  /* frictional walls (mu 0.5, the full-DEM box's walls during settling are 0.01): the walls
   * hold shear forces at the switch; the switch applies their tangential part in the step the
   * walls slide away (coupling.h), so the state stays put */
  lattice_spec sf = sp;
  sf.wall_friction = 0.5;
  lattice Lf;
  CHECK(lattice_build(&sf, &Lf) == 0);
  CHECK(lattice_settle(&Lf, 1e-7, 400000) == DOLINE_OK);
  double shear = 0;
  for (int k = 0; k < 3; k += 2) {
    double wx, wy;
    dem_wall_force(Lf.sim, Lf.walls[k], &wx, &wy);
    shear += fabs(wy);
  }
  memcpy(hp.walls, Lf.walls, sizeof hp.walls);
  CHECK(cpl_hybrid_create(Lf.sim, ff, &hp, &hy) == DOLINE_OK);
  CHECK(cpl_hybrid_profile(hy, xs, NSURF, 3.0, u0, NULL) == DOLINE_OK);
  CHECK(cpl_hybrid_cycle(hy, 5000) == DOLINE_OK);
  CHECK(cpl_hybrid_profile(hy, xs, NSURF, 3.0, u1, NULL) == DOLINE_OK);
  double drift_f = 0;
  for (int i = 0; i < 2 * NSURF; i++)
    drift_f = fmax(drift_f, fabs(u1[i]));
  printf("frictional walls: vertical wall shear at the switch %.4g N (%.2f %% of the weight), surface motion "
         "after 5000 coupled steps %.3e m\n", shear, 100 * shear / weight, drift_f);
  CHECK(shear > 1e-4 * weight); /* the test means something */
  CHECK(drift_f < 7.4e-7);
  cpl_hybrid_destroy(hy);
  dem_destroy(Lf.sim);
  cpl_farfield_destroy(ff);
  return check_report("test_hybrid_switch");
}
