/* Issue 10, the hybrid part: the static solve with the far field on the band (E = P^T K P as
 * the extra block of the CHOLMOD system, cpl_hybrid_static_solve) against coupled dynamic
 * relaxation of the same state. A bonded lattice patch (R = 1 m, 80 m x 52 m; its disk-disk
 * contacts stay open, so the medium is linear) is settled in walls and switched to the far
 * field; the driver is packed with a snapshot of the sim and restored on a copy, so both
 * solvers start from one state. In both, the disks within 5 m of (0, -35 m) are deleted (M1);
 * then copy A relaxes dynamically to the solve ratio 1e-9, copy B takes static steps.
 *
 * Checked:
 *  - E is symmetric (to round-off: K is symmetrised) and positive for a smooth band motion;
 *  - the static solution's stitched surface profile and interface displacement equal the
 *    dynamic one's to 0.5 % of their peaks (the dynamic relaxation at 1e-9 is itself within
 *    ~1e-3 of its limit: the profile change between 1e-8 and 1e-9 is printed and bounds it);
 *  - the static steps reach a solve ratio <= 1e-9 in at most 3 steps, and cost less CPU than
 *    the dynamic relaxation (the figure is printed; bench/RESULTS.md has the measured one). */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "hybrid_common.h"

static int in_cavity(const dem_particle *p, void *ctx)
{
  (void)ctx;
  return hypot(p->x, p->y + 35.0) < 5.0;
}

enum { NX = 81 };

static void samples(const lattice *L, double *xs, int *n)
{
  *n = 0;
  for (int i = 0; i < NX; i++)
    xs[(*n)++] = -200.0 + 5.0 * i;
  xs[(*n)++] = L->x0;
  xs[(*n)++] = L->x1;
}

int main(void)
{
  lattice_spec sp;
  lattice_spec_centred(&sp);
  cpl_hybrid_params hp;
  cpl_hybrid_params_default(&hp);
  hp.band_width = 5.0 * sp.R;
  lattice L;
  cpl_farfield *ff;
  cpl_hybrid *ha, *hb = NULL;
  int rc = lattice_hybrid(&sp, &L, 1e-8, 2000000, &hp, &ff, &ha);
  CHECK(rc == DOLINE_OK);
  if (rc)
    return check_report("test_hybrid_static");
  CHECK(cpl_hybrid_cycle_to_equilibrium(ha, 1e-9, 2000000, NULL) == DOLINE_OK);

  /* the second copy: the same state through a snapshot and the driver's blob */
  void *blob = NULL, *snap = NULL;
  size_t nblob = 0, nsnap = 0;
  dem_sim *simb = NULL;
  CHECK(cpl_hybrid_pack(ha, &blob, &nblob) == DOLINE_OK && dem_snapshot_write_mem(L.sim, &snap, &nsnap) == DOLINE_OK);
  CHECK(dem_snapshot_read_mem(&simb, snap, nsnap, "copy") == DOLINE_OK);
  CHECK(simb && cpl_hybrid_restore(simb, ff, blob, nblob, &hb) == DOLINE_OK);
  free(blob);
  free(snap);
  if (!hb)
    return check_report("test_hybrid_static");

  /* ---- E: symmetric, and the far field stores energy for a band motion ---- */
  size_t m = 0;
  const int64_t *dofs = NULL;
  const double *E = NULL;
  CHECK(cpl_hybrid_static_block(hb, &m, &dofs, &E) == DOLINE_OK);
  cpl_hybrid_info in;
  cpl_hybrid_get_info(hb, &in);
  printf("far-field block: %lld nonzero of %zu x %zu dense over %zu band particles\n",
         (long long)in.n_static_block, m, m, in.n_band);
  CHECK(m == 2 * in.n_band);
  {
    int np = dem_particle_count(simb);
    double *x = malloc(sizeof(double) * (size_t)np), *y = malloc(sizeof(double) * (size_t)np);
    double *u = malloc(sizeof(double) * m);
    int *ids = malloc(sizeof(int) * (size_t)np);
    CHECK(x && y && u && ids);
    dem_particle_ids(simb, ids);
    dem_get_field(simb, DEM_X, np, NULL, x);
    dem_get_field(simb, DEM_Y, np, NULL, y);
    /* a smooth band displacement (1e-6 m scale) on the block's dofs */
    for (size_t a = 0; a < m; a++) {
      int i = 0;
      while (i < np && ids[i] != dofs[a] / 3)
        i++;
      CHECK(i < np);
      u[a] = dofs[a] % 3 == 0 ? 1e-6 * sin(0.05 * x[i]) * cos(0.03 * y[i]) : 1e-6 * cos(0.04 * x[i] + 0.3);
    }
    double asym = 0, emax = 0, uEu = 0, uu = 0;
    for (size_t b = 0; b < m; b++) {
      double Eu = 0;
      for (size_t a = 0; a < m; a++) {
        emax = fmax(emax, fabs(E[a + b * m]));
        asym = fmax(asym, fabs(E[a + b * m] - E[b + a * m]));
        Eu += E[b + a * m] * u[a];
      }
      uEu += u[b] * Eu, uu += u[b] * u[b];
    }
    printf("E: asymmetry %.2e of max |E| %.4g N/m; u^T E u / u^T u = %.4g N/m for a smooth band motion\n",
           asym / emax, emax, uEu / uu);
    CHECK(asym <= 1e-12 * emax);
    CHECK(uEu > 0);
    free(u), free(x), free(y), free(ids);
  }

  /* ---- the cavity, both ways ---- */
  int nda = 0, ndb = 0;
  CHECK(dem_particles_delete_if(L.sim, in_cavity, NULL, &nda) == DOLINE_OK);
  CHECK(dem_particles_delete_if(simb, in_cavity, NULL, &ndb) == DOLINE_OK);
  CHECK(nda == ndb && nda > 0);
  CHECK(cpl_hybrid_update_timestep(ha) == DOLINE_OK && cpl_hybrid_update_timestep(hb) == DOLINE_OK);
  double xs[NX + 2], ua8[2 * (NX + 2)], ua[2 * (NX + 2)], ub[2 * (NX + 2)];
  int n = 0;
  samples(&L, xs, &n);
  double c0 = cpu_now(), ra = 0;
  CHECK(cpl_hybrid_cycle_to_equilibrium(ha, 1e-8, 4000000, &ra) == DOLINE_OK);
  CHECK(cpl_hybrid_profile(ha, xs, (size_t)n, 5.0 * sp.R, ua8, NULL) == DOLINE_OK);
  CHECK(cpl_hybrid_cycle_to_equilibrium(ha, 1e-9, 4000000, &ra) == DOLINE_OK);
  double c_dyn = cpu_now() - c0;
  CHECK(cpl_hybrid_profile(ha, xs, (size_t)n, 5.0 * sp.R, ua, NULL) == DOLINE_OK);
  cpl_hybrid_info ia;
  cpl_hybrid_get_info(ha, &ia);
  c0 = cpu_now();
  dem_static_report rep;
  rc = cpl_hybrid_static_solve(hb, NULL, 8, 1e-9, &rep);
  double c_sta = cpu_now() - c0;
  CHECK(rc == DOLINE_OK);
  CHECK(cpl_hybrid_profile(hb, xs, (size_t)n, 5.0 * sp.R, ub, NULL) == DOLINE_OK);
  /* the true ratio of the final static state: one more static step measures it */
  dem_static_report rep2;
  CHECK(cpl_hybrid_static_solve(hb, NULL, 1, 1e-9, &rep2) == DOLINE_OK);
  printf("dynamic: %lld coupled steps to ratio %.2e, %.2f CPU s; static: %d steps, %d factorisations, ratio %.2e -> "
         "%.2e (final state %.2e), %.3f CPU s (%.0f x)\n",
         (long long)ia.steps, ra, c_dyn, rep.iterations, rep.nfactor, rep.ratio_before, rep.ratio_after,
         rep2.ratio_before, c_sta, c_dyn / c_sta);
  double peak_y = 0, peak_x = 0, dy = 0, dx = 0, conv = 0;
  for (int i = 0; i < n; i++) {
    peak_x = fmax(peak_x, fabs(ua[2 * i]));
    peak_y = fmax(peak_y, fabs(ua[2 * i + 1]));
    dx = fmax(dx, fabs(ub[2 * i] - ua[2 * i]));
    dy = fmax(dy, fabs(ub[2 * i + 1] - ua[2 * i + 1]));
    conv = fmax(conv, fabs(ua[2 * i + 1] - ua8[2 * i + 1]));
  }
  size_t ni = cpl_farfield_size(ff);
  double *uia = malloc(sizeof(double) * ni), *uib = malloc(sizeof(double) * ni), pi = 0, di = 0;
  CHECK(cpl_hybrid_interface_displacement(ha, uia) == DOLINE_OK);
  CHECK(cpl_hybrid_interface_displacement(hb, uib) == DOLINE_OK);
  for (size_t k = 0; k < ni; k++) {
    pi = fmax(pi, fabs(uia[k]));
    di = fmax(di, fabs(uib[k] - uia[k]));
  }
  printf("surface: static - dynamic max |dUy| %.3g m = %.3f %% of the peak |Uy| %.4g m, |dUx| %.3f %% of %.4g m "
         "(dynamic 1e-8 -> 1e-9 moved Uy by %.3f %%); interface: %.3f %% of its peak %.4g m\n",
         dy, 100 * dy / peak_y, peak_y, 100 * dx / peak_x, peak_x, 100 * conv / peak_y, 100 * di / pi, pi);
  CHECK(dy <= 5e-3 * peak_y);
  CHECK(dx <= 5e-3 * peak_x);
  CHECK(di <= 5e-3 * pi);
  CHECK(rep.iterations <= 3 && rep2.ratio_before <= 1e-9);
  CHECK(c_sta < c_dyn);
  free(uia);
  free(uib);
  cpl_hybrid_destroy(ha);
  cpl_hybrid_destroy(hb);
  cpl_farfield_destroy(ff);
  dem_destroy(L.sim);
  dem_destroy(simb);
  return check_report("test_hybrid_static");
}
