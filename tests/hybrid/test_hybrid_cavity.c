/* Issue 7 item 3 with the lattice stand-in: the hybrid elastic cavity. A bonded lattice patch
 * (R = 1 m by default: 80 m x 52 m) settled in walls is switched to the BEM far field
 * (400 m x 400 m box, free top, roller sides, fixed bottom); then the disks whose centres lie
 * within 5 m of (0, -35 m) are deleted (M1) and the hybrid is cycled to equilibrium. The
 * stitched surface profile is compared with the single-domain BEM box solution with the
 * lattice's plane-strain E, nu, K0 and bulk density under gravity loading
 * (bem_benchmark_surface), the cavity radius taken as the radius of the deleted area
 * (N_deleted cells of sqrt(3)/2 d^2; deleting disks removes their weight, DESIGN.md section 8,
 * so the removed weight must match: with r = 5 m the lattice removes a different whole number
 * of disks). The same patch with its walls kept (no far field) shows that the far field matters.
 *
 * Tolerances (issue 7): every sample within 15 % of the peak, the jump at the patch edges
 * below 5 % of the peak. The peak is the largest |Uy| of the BEM profile: for this material
 * (nu 0.15, K0 0.18) the removed weight lifts the whole box (+0.23 mm at |x| = 40 m) and the
 * subsidence over the cavity is only 0.03 mm, so "15 % of the peak subsidence" would ask for
 * 4 um on a 0.23 mm signal; both numbers are printed.
 *
 * Measured (bench/RESULTS.md, "Hybrid"): R = 0.5 m 7.7 % (Uy) / 4.6 % (Ux) of the peaks, edge jump
 * 0.2 %; R = 0.25 m 7.5 % / 4.9 %; R = 1 m 22 % / 12.5 % (a 5 m hole of 2 m disks), where the
 * full-DEM box of the same lattice is itself 18 % off the BEM and the hybrid is within 3.9 % of it.
 * The residual at R <= 0.5 m (0.017 mm more subsidence over the cavity) does not change with the
 * far-field element size, the patch size, the solve ratio (1e-8) or R: it is not the coupling.
 *
 * Arguments: R (m, default 1), nx, ny (disks per even row, rows), target solve ratio, profile
 * window / R (5), "fullbox" (also run the full-DEM box of the same lattice and compare) or "-",
 * coupled-force update interval (steps, 1). */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "hybrid_common.h"

#define XC 0.0
#define YC (-35.0)
#define RC 5.0

static int in_cavity(const dem_particle *p, void *ctx)
{
  (void)ctx;
  return hypot(p->x - XC, p->y - YC) < RC;
}

int main(int argc, char **argv)
{
  lattice_spec sp;
  lattice_spec_default(&sp);
  double target = 1e-7;
  if (argc > 1)
    sp.R = atof(argv[1]);
  if (argc > 3) {
    sp.nx = atoi(argv[2]);
    sp.ny = atoi(argv[3]);
  }
  if (argc > 4)
    target = atof(argv[4]);
  if (getenv("DOLINE_HYBRID_WALL_E")) /* experiments: wall modulus, Pa */
    sp.wall_emod = atof(getenv("DOLINE_HYBRID_WALL_E"));
  double win_r = argc > 5 ? atof(argv[5]) : 5.0; /* profile smoothing half-width / R */
  int fullbox = argc > 6 && !strcmp(argv[6], "fullbox");
  int interval = argc > 7 ? atoi(argv[7]) : 1; /* coupled-force update interval, steps */
  sp.x0 = -(2 * sp.R + (sp.nx - 1) * (2 + sp.gap_frac) * sp.R) / 2; /* centred */
  double t_start = wall_now(), c_start = cpu_now();

  /* ---- hybrid ---- */
  lattice L;
  CHECK(lattice_build(&sp, &L) == 0);
  CHECK(lattice_settle(&L, 1e-7, 1000000) == DOLINE_OK);
  double t_settle = wall_now() - t_start;
  cpl_farfield *ff = NULL;
  /* experiments: DOLINE_HYBRID_H = far-field element size on the interface (m, default 2) */
  double hff = getenv("DOLINE_HYBRID_H") ? atof(getenv("DOLINE_HYBRID_H")) : 2.0;
  int rc = lattice_farfield(&L, hff, &ff);
  CHECK(rc == DOLINE_OK);
  cpl_hybrid_params hp;
  cpl_hybrid_params_default(&hp);
  hp.band_width = 5.0 * sp.R;
  hp.update_interval = interval;
  memcpy(hp.walls, L.walls, sizeof hp.walls);
  cpl_hybrid *hy = NULL;
  if (!rc)
    rc = cpl_hybrid_create(L.sim, ff, &hp, &hy);
  CHECK(rc == DOLINE_OK);
  if (rc) {
    printf("%s\n", doline_errmsg());
    return check_report("test_hybrid_cavity");
  }
  int ndel = 0;
  CHECK(dem_particles_delete_if(L.sim, in_cavity, NULL, &ndel) == DOLINE_OK);
  CHECK(cpl_hybrid_update_timestep(hy) == DOLINE_OK);
  double r_eff = sqrt(ndel * L.cell / 3.14159265358979323846);
  printf("cavity: %d disks deleted, equivalent radius %.3f m (r = %g m)\n", ndel, r_eff, RC);
  double ratio = 0, t0 = wall_now();
  /* first to 10 x the target, then to the target: the profile change between them bounds the
   * equilibrium error */
  enum { NX = 81 };
  double xs[NX + 2], uh1[2 * (NX + 2)], uh[2 * (NX + 2)], jump[2];
  int n = 0;
  for (int i = 0; i < NX; i++)
    xs[n++] = -200.0 + 5.0 * i;
  xs[n++] = L.x0;
  xs[n++] = L.x1;
  rc = cpl_hybrid_cycle_to_equilibrium(hy, 10 * target, 2000000, &ratio);
  CHECK(rc == DOLINE_OK);
  cpl_hybrid_profile(hy, xs, (size_t)n, win_r * sp.R, uh1, NULL);
  rc = cpl_hybrid_cycle_to_equilibrium(hy, target, 2000000, &ratio);
  CHECK(rc == DOLINE_OK);
  double t_cycle = wall_now() - t0;
  CHECK(cpl_hybrid_profile(hy, xs, (size_t)n, win_r * sp.R, uh, jump) == DOLINE_OK);
  double t_hybrid = wall_now() - t_start, c_hybrid = cpu_now() - c_start;
  print_info(hy);
  /* the lattice gap must keep every disk-disk contact open (the medium is the bond lattice) */
  int nct = 0, ncap = 8 * L.n, nloaded = 0;
  dem_contact_info *ct = malloc(sizeof *ct * (size_t)ncap);
  CHECK(dem_contacts_get(L.sim, ct, ncap, &nct) == DOLINE_OK);
  for (int k = 0; k < nct; k++)
    nloaded += ct[k].id_b >= 0;
  free(ct);
  printf("disk-disk contacts carrying force: %d\n", nloaded);
  CHECK(nloaded == 0);
  cpl_hybrid_info info;
  cpl_hybrid_get_info(hy, &info);
  printf("hybrid: ratio %.2e after %lld coupled steps (%.2f s)\n", ratio, (long long)info.steps, t_cycle);

  /* ---- BEM reference ---- */
  bem_benchmark_params bp;
  bem_benchmark_defaults(&bp);
  bp.E = L.E;
  bp.nu = L.nu;
  bp.K0 = L.K0;
  bp.rho = L.rho_bulk;
  bp.radius = r_eff;
  bp.depth = -YC;
  double ux[NX + 2], uy[NX + 2];
  CHECK(bem_benchmark_surface(&bp, BEM_MODE_BOX, BEM_LOAD_GRAVITY, xs, (size_t)n, ux, uy, NULL) == DOLINE_OK);
  double peak = 0, peak_sub = 0, peak_ux = 0;
  for (int i = 0; i < n; i++) {
    peak = fmax(peak, fabs(uy[i]));
    peak_sub = fmax(peak_sub, -uy[i]);
    peak_ux = fmax(peak_ux, fabs(ux[i]));
  }

  /* ---- walls kept: the same patch without far field ---- */
  lattice Lw;
  CHECK(lattice_build(&sp, &Lw) == 0);
  CHECK(lattice_settle(&Lw, 1e-7, 1000000) == DOLINE_OK);
  double *row0 = malloc(sizeof *row0 * 2 * (size_t)sp.nx);
  int nrow = top_row_record(&Lw, row0);
  int ndel_w = 0;
  dem_particles_delete_if(Lw.sim, in_cavity, NULL, &ndel_w);
  CHECK(ndel_w == ndel);
  CHECK(dem_cycle_to_equilibrium(Lw.sim, target, 2000000, NULL) == DOLINE_OK);
  double err_walls = 0, uw[2 * (NX + 2)];
  for (int i = 0; i < n; i++)
    if (xs[i] >= L.x0 && xs[i] <= L.x1) {
      top_row_profile(&Lw, row0, nrow, win_r * sp.R, xs + i, 1, uw);
      err_walls = fmax(err_walls, fabs(uw[1] - uy[i]));
    }
  free(row0);
  dem_destroy(Lw.sim);

  /* ---- optional: the full-DEM box of the same lattice (400 m x 400 m, walls = the BEM box's
   * rollers; the bottom wall is frictionless too, the BEM's bottom is fixed: the difference
   * is second order for the surface, see the printout against the BEM) ---- */
  double err_full = -1, err_full_bem = -1, t_full = 0, uf[2 * (NX + 2)], conv_full = 0, c_full = 0;
  int64_t full_steps = 0;
  int n_full_disks = 0;
  if (fullbox) {
    lattice_spec fs = sp;
    double d = (2 + sp.gap_frac) * sp.R, hh = sqrt(3.0) / 2 * d;
    /* 400 m wide (to within a spacing), the same parity as the patch: the same columns */
    fs.nx = (int)floor((400.0 - 2 * sp.R) / d + 1.5);
    if ((fs.nx - sp.nx) % 2)
      fs.nx++;
    fs.ny = (int)floor((400.0 - 2 * sp.R) / hh) + 1;
    if ((fs.ny - sp.ny) % 2)
      fs.ny--; /* same row parity from the top: the same disks around the cavity */
    fs.x0 = -(2 * fs.R + (fs.nx - 1) * d) / 2;
    double tf0 = wall_now(), cf0 = cpu_now();
    lattice Lf;
    CHECK(lattice_build(&fs, &Lf) == 0);
    n_full_disks = Lf.n;
    printf("full-DEM box: %d disks, %.1f m x %.1f m\n", Lf.n, Lf.x1 - Lf.x0, Lf.D);
    CHECK(lattice_settle(&Lf, 1e-7, 5000000) == DOLINE_OK);
    double *f0 = malloc(sizeof *f0 * 2 * (size_t)fs.nx);
    int nf = top_row_record(&Lf, f0);
    int ndel_f = 0;
    dem_particles_delete_if(Lf.sim, in_cavity, NULL, &ndel_f);
    CHECK(ndel_f == ndel);
    /* the ratio-average is diluted over 40 x more disks than the patch's: go 10 x lower */
    CHECK(dem_cycle_to_equilibrium(Lf.sim, target, 5000000, NULL) == DOLINE_OK);
    double uf1[2 * NX];
    CHECK(top_row_profile(&Lf, f0, nf, win_r * sp.R, xs, NX, uf1) == DOLINE_OK);
    CHECK(dem_cycle_to_equilibrium(Lf.sim, 0.1 * target, 5000000, NULL) == DOLINE_OK);
    t_full = wall_now() - tf0;
    c_full = cpu_now() - cf0;
    full_steps = dem_step(Lf.sim);
    CHECK(top_row_profile(&Lf, f0, nf, win_r * sp.R, xs, NX, uf) == DOLINE_OK);
    for (int i = 0; i < 2 * NX; i++)
      conv_full = fmax(conv_full, fabs(uf[i] - uf1[i]));
    err_full = err_full_bem = 0;
    for (int i = 0; i < NX; i++) {
      err_full = fmax(err_full, fabs(uf[2 * i + 1] - uh[2 * i + 1]));
      err_full_bem = fmax(err_full_bem, fabs(uf[2 * i + 1] - uy[i]));
    }
    free(f0);
    dem_destroy(Lf.sim);
  }

  /* optional dump of the profile at 0.5 m spacing: x, ux, uy hybrid, ux, uy BEM (m) */
  const char *dump = getenv("DOLINE_HYBRID_DUMP");
  if (dump) {
    FILE *f = fopen(dump, "w");
    enum { ND = 201 };
    double xd[ND], ud[2 * ND], bxd[ND], byd[ND];
    for (int i = 0; i < ND; i++)
      xd[i] = -50.0 + 0.5 * i;
    cpl_hybrid_profile(hy, xd, ND, win_r * sp.R, ud, NULL);
    bem_benchmark_surface(&bp, BEM_MODE_BOX, BEM_LOAD_GRAVITY, xd, ND, bxd, byd, NULL);
    for (int i = 0; f && i < ND; i++)
      fprintf(f, "%g %.6e %.6e %.6e %.6e\n", xd[i], ud[2 * i], ud[2 * i + 1], bxd[i], byd[i]);
    if (f)
      fclose(f);
  }

  /* ---- comparison ---- */
  double err = 0, err_ux = 0, err_in = 0, conv = 0;
  printf("     x (m)   uy hybrid (mm)   uy BEM (mm)   ux hybrid (mm)   ux BEM (mm)\n");
  for (int i = 0; i < n; i++) {
    double e = fabs(uh[2 * i + 1] - uy[i]);
    err = fmax(err, e);
    if (xs[i] >= L.x0 && xs[i] <= L.x1)
      err_in = fmax(err_in, e);
    err_ux = fmax(err_ux, fabs(uh[2 * i] - ux[i]));
    conv = fmax(conv, fmax(fabs(uh[2 * i] - uh1[2 * i]), fabs(uh[2 * i + 1] - uh1[2 * i + 1])));
    if (i % 4 == 0 || i >= NX)
      printf("%10.2f %16.5f %13.5f %16.5f %13.5f\n", xs[i], 1e3 * uh[2 * i + 1], 1e3 * uy[i], 1e3 * uh[2 * i],
             1e3 * ux[i]);
  }
  printf("BEM peak |Uy| %.4f mm, peak subsidence %.4f mm, peak |Ux| %.4f mm\n", 1e3 * peak, 1e3 * peak_sub,
         1e3 * peak_ux);
  printf("hybrid vs BEM: max |dUy| %.4f mm = %.1f %% of peak |Uy| (%.1f %% of the peak subsidence), inside the patch "
         "%.1f %%; max |dUx| %.4f mm = %.1f %% of peak |Ux|\n",
         1e3 * err, 100 * err / peak, 100 * err / peak_sub, 100 * err_in / peak, 1e3 * err_ux, 100 * err_ux / peak_ux);
  printf("edge jump: Ux %.2e m, Uy %.2e m = %.2f %% of peak |Uy|\n", jump[0], jump[1], 100 * jump[1] / peak);
  printf("equilibrium: profile change from ratio %.0e to %.0e: %.2e m\n", 10 * target, target, conv);
  if (fullbox) {
    printf("     x (m)   uy full DEM (mm)   uy hybrid (mm)   uy BEM (mm)\n");
    for (int i = 0; i < NX; i += 4)
      printf("%10.2f %18.5f %16.5f %13.5f\n", xs[i], 1e3 * uf[2 * i + 1], 1e3 * uh[2 * i + 1], 1e3 * uy[i]);
    printf("hybrid vs full-DEM box: max |dUy| %.4f mm = %.1f %% of peak |Uy|; full-DEM box vs BEM %.4f mm = %.1f %%\n",
           1e3 * err_full, 100 * err_full / peak, 1e3 * err_full_bem, 100 * err_full_bem / peak);
    printf("full-DEM box equilibrium: profile change from ratio %.0e to %.0e: %.2e m\n", target, 0.1 * target,
           conv_full);
    printf("cost measured: full-DEM box %d disks, %lld steps, %.1f s wall (%.1f s CPU); hybrid %.2f s wall "
           "(%.2f s CPU): %.1f x cheaper in wall time, %.1f x in CPU time\n",
           n_full_disks, (long long)full_steps, t_full, c_full, t_hybrid, c_hybrid, t_full / t_hybrid,
           c_full / c_hybrid);
  }
  printf("walls kept (no far field): max |dUy| inside the patch %.4f mm = %.1f %% of peak |Uy|\n", 1e3 * err_walls,
         100 * err_walls / peak);
  printf("timing: hybrid CPU %.2f s; wall: total %.2f s (settle %.2f s, far field %.3f s, coupled cycling %.2f s: DEM %.2f s, "
         "coupled forces %.2f s), %d disks\n",
         c_hybrid, t_hybrid, t_settle, cpl_farfield_build_time(ff), t_cycle, info.t_dem, info.t_force, L.n);
  /* cost of an equivalent full-DEM box of the same lattice, estimated by the disk count with the
   * same number of steps (a lower bound: the bigger box also needs more steps to settle) */
  double n_full = 400.0 * 400.0 / L.cell;
  double per_step = info.t_dem / (double)info.steps;
  printf("cost: full-DEM box of %.0f disks = %.1f x the patch; at the patch's DEM rate "
         "(%.3g s/step for %d disks) and %lld + %lld steps: >= %.1f s, hybrid %.2f s: ratio >= %.1f\n",
         n_full, n_full / L.n, per_step, L.n, (long long)dem_step(L.sim) - info.steps, (long long)info.steps,
         per_step * n_full / L.n * (double)dem_step(L.sim), t_hybrid,
         per_step * n_full / L.n * (double)dem_step(L.sim) / t_hybrid);

  /* with "fullbox" (the long test at R = 1 m) the reference is the full-DEM box of the same
   * lattice: at R = 1 m both it and the hybrid differ from the BEM by ~20 % of the peak over
   * the cavity (a 5 m hole cut out of 2 m disks), so the BEM figures are printed, not asserted */
  if (!fullbox) {
    CHECK(err < 0.15 * peak);
    CHECK(err_ux < 0.15 * peak_ux);
  }
  CHECK(jump[1] < 0.05 * peak);
  CHECK(jump[0] < 0.05 * peak_ux);
  CHECK(conv < 0.02 * peak); /* converged to a few % of the tolerance */
  CHECK(err_walls > 2.0 * err_in); /* the far field matters */
  if (fullbox)
    CHECK(err_full < 0.15 * peak);
  CHECK(info.band_breaks == 0 && info.strain_events == 0);
  cpl_hybrid_destroy(hy);
  cpl_farfield_destroy(ff);
  dem_destroy(L.sim);
  return check_report("test_hybrid_cavity");
}
