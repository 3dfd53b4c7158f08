/* Issue 4 test 3: a straight chain of N + 1 bonded rigid disks (radius R, centre spacing
 * d = 2R + g), disk 0 clamped, transverse tip load P on disk N, cycled to equilibrium.
 *
 * Closed form (a discrete Timoshenko-like beam of rigid links and joint springs; cf. the
 * lattice-spring beam analyses of e.g. Potyondy & Cundall 2004 sect. 3, or Griffiths &
 * Mustoe 2001, Int. J. Numer. Meth. Eng. 50, 1759): joint k (between disks k-1 and k) has
 * a bending spring K_b = kbn Ib and a shear spring K_s = kbs Ab acting at the bond centre,
 * d/2 from both centres. Statics of the part beyond joint k: shear force P, so the shear
 * slip is P / K_s; moment about the joint centre P (N - k + 1/2) d = K_b (theta_k - theta_k-1),
 * so theta_k = (P d / K_b)(k N - k^2 / 2). The slip is dy - d/2 (theta_k-1 + theta_k), hence
 *   y_N = N P / K_s + (d/2) sum_k (theta_k-1 + theta_k) = N P / K_s + P d^2 N (4 N^2 - 1) / (12 K_b).
 * (For N -> infinity the bending term is the Euler-Bernoulli P L^3 / (3 EI) with EI = K_b d.)
 * Tolerance 1 % (brief); the equilibrium at solve ratio 1e-9 and the geometric nonlinearity
 * ((y/L)^2 ~ 1e-6) contribute far less. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "doline/dem.h"

static void chain(int N, double kappa, int scaling)
{
  const double R = 0.5, g = 1e-4, d = 2 * R + g, EB = 1e9, P = 1e3;
  dem_sim *s;
  dem_create(&s);
  dem_material m;
  dem_material_default(&m);
  m.emod = 1e9;
  m.pb_emod = EB;
  m.pb_kratio = kappa;
  m.pb_ten = m.pb_coh = 1e15;
  m.damp_n = 0.0;
  int mat, id0 = 0, tip = 0;
  dem_material_add(s, &m, &mat);
  dem_set_gap(s, 2 * g);
  dem_set_damping(s, 0.7);
  dem_set_density_scaling(s, scaling); /* quasi-static: dt = 1 s, inertia from stiffness */
  for (int k = 0; k <= N; k++)
    dem_particle_add(s, k * d, 0.0, R, mat, k == 0 ? &id0 : &tip);
  dem_particle_fix(s, id0, DEM_FIX_ALL);
  int nb = 0;
  dem_bonds_install(s, -1.0, &nb);
  CHECK(nb == N);
  dem_particle_apply(s, tip, 0.0, P, 0.0);
  double ratio = 1.0;
  int rc = dem_cycle_to_equilibrium(s, 1e-9, 5000000, &ratio);
  CHECK(rc == DOLINE_OK);
  dem_particle pt;
  dem_particle_get(s, tip, &pt);
  double kbn = EB / (2 * R), ab = 2 * R, ib = 2 * R * R * R / 3;
  double Ks = kbn * ab / kappa, Kb = kbn * ib;
  double want = N * P / Ks + P * d * d * N * (4.0 * N * N - 1.0) / (12.0 * Kb);
  double eb = P * pow(N * d, 3) / (3.0 * Kb * d);
  double dt;
  dem_timestep(s, &dt);
  CHECK(dem_density_scaling(s) == scaling);
  if (scaling)
    CHECK(dt == 1.0);
  printf("%s", scaling ? "density scaling on, " : "");
  printf("N %d kappa_b %.1f: tip deflection %.9e m, closed form %.9e m (Euler-Bernoulli only "
         "%.6e m), ratio %.2e after %lld steps\n", N, kappa, pt.y, want, eb, ratio,
         (long long)dem_step(s));
  CHECK_REL(pt.y, want, 0.01);
  dem_destroy(s);
}

int main(void)
{
  chain(2, 2.5, 0);  /* shear springs give 1/6 of the deflection */
  chain(4, 10.0, 0); /* 16 % from the shear springs */
  chain(10, 2.5, 0);
  chain(10, 2.5, 1); /* the static answer does not depend on the (scaled) inertia */
  return check_report("test_dem_chain");
}
