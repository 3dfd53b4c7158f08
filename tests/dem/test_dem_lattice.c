/* Issue 4 test 4: a regular hexagonal (triangular) lattice of bonded disks under uniform
 * strain; effective 2-D Young's modulus and Poisson ratio against the closed form.
 *
 * Closed form (Cauchy-Born; e.g. Griffiths & Mustoe 2001, Int. J. Numer. Meth. Eng. 50,
 * 1759; Wang & Mora 2008 for the same triangular lattice with normal and shear springs):
 * nearest neighbours at spacing d along n_k (k = 0, 60, 120 deg), normal springs kn and
 * shear springs ks acting on the bond-centre slip. Under a symmetric strain eps all disks
 * rotate alike and the mean of n.eps.t over the three directions vanishes, so rotations stay
 * zero, the bending springs are unloaded, and the strain energy per area (A0 = sqrt(3)/2 d^2
 * per disk, t = 1 m) is
 *   W = (1/A0) sum_k [kn (d n.eps.n)^2 + ks (d n.eps.t)^2] / 2
 *     = (lambda/2)(tr eps)^2 + mu eps:eps,  lambda = sqrt(3)/4 (kn - ks), mu = sqrt(3)/4 (kn + ks),
 * using the isotropy of the 4th moments of the three directions. Hence
 *   E2D = 2 sqrt(3) kn (kn + ks) / (3 kn + ks),   nu2D = (kn - ks) / (3 kn + ks).
 * Here kn = kbn Ab, ks = kn / kappa_b. The outer rows are given the affine displacement
 * eps X (rotation held at zero), the interior relaxes to equilibrium with local damping; the
 * stress -(1/A) sum f (x) l is averaged over interior disks. Tolerance 1 % (brief); the
 * affine state is the exact equilibrium, so only the solve ratio (1e-9) limits accuracy. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "doline/dem.h"

#define NX 24
#define NY 24

int main(void)
{
  const double R = 0.5, g = 1e-4, d = 2 * R + g, h = sqrt(3.0) / 2 * d, EB = 1e9, KAPPA = 2.5;
  const double e = 1e-5; /* uniaxial strain eps_xx; the contacts stay open (e d << g) */
  dem_sim *s;
  dem_create(&s);
  dem_material m;
  dem_material_default(&m);
  m.emod = 1e9;
  m.pb_emod = EB;
  m.pb_kratio = KAPPA;
  m.pb_ten = m.pb_coh = 1e15;
  m.damp_n = 0.0;
  int mat;
  dem_material_add(s, &m, &mat);
  dem_set_gap(s, 2 * g);
  dem_set_damping(s, 0.7);
  int ids[NX * NY], inner[NX * NY];
  double X0[NX * NY];
  const int T = 1000;
  double dt;
  for (int j = 0; j < NY; j++)
    for (int i = 0; i < NX; i++) {
      int k = j * NX + i;
      X0[k] = i * d + 0.5 * d * (j & 1);
      dem_particle_add(s, X0[k], j * h, R, mat, &ids[k]);
      int edge = i < 2 || i >= NX - 2 || j < 2 || j >= NY - 2;
      inner[k] = i >= 6 && i < NX - 6 && j >= 6 && j < NY - 6;
      if (edge)
        dem_particle_fix(s, ids[k], DEM_FIX_ALL);
    }
  int nb = 0;
  dem_bonds_install(s, -1.0, &nb);
  CHECK(nb == NY * (NX - 1) + (NY - 1) * (2 * NX - 1)); /* rows + zig-zags between rows */
  dem_timestep(s, &dt);
  /* affine boundary displacement (e X, 0) applied over T steps */
  for (int k = 0; k < NX * NY; k++) {
    dem_particle p;
    dem_particle_get(s, ids[k], &p);
    if (p.fix)
      dem_particle_set_velocity(s, ids[k], e * X0[k] / (T * dt), 0.0, 0.0);
  }
  dem_cycle(s, T);
  for (int k = 0; k < NX * NY; k++)
    dem_particle_set_velocity(s, ids[k], 0.0, 0.0, 0.0);
  double ratio;
  CHECK(dem_cycle_to_equilibrium(s, 1e-9, 2000000, &ratio) == DOLINE_OK);

  /* stress over the interior disks: each bond counts 1/2 for each interior end */
  int n = dem_bond_count(s), got;
  dem_bond_info *b = malloc(sizeof *b * (size_t)n);
  dem_bonds_get(s, b, n, &got);
  int ninner = 0;
  for (int k = 0; k < NX * NY; k++)
    ninner += inner[k];
  double sxx = 0, syy = 0, sxy = 0, syx = 0;
  for (int q = 0; q < got; q++) {
    double w = 0.5 * (inner[b[q].id_a] + inner[b[q].id_b]); /* IDs are 0.. in add order */
    if (w == 0.0)
      continue;
    dem_particle pa, pb;
    dem_particle_get(s, b[q].id_a, &pa);
    dem_particle_get(s, b[q].id_b, &pb);
    double lx = pb.x - pa.x, ly = pb.y - pa.y;
    double fx = -b[q].fn * b[q].nx - b[q].fs * b[q].ny, fy = -b[q].fn * b[q].ny + b[q].fs * b[q].nx;
    sxx -= w * fx * lx;
    syy -= w * fy * ly;
    sxy -= w * fx * ly;
    syx -= w * fy * lx;
  }
  double A = ninner * sqrt(3.0) / 2 * d * d;
  sxx /= A;
  syy /= A;
  sxy /= A;
  double lam2mu = sxx / e, lam = syy / e, mu = 0.5 * (lam2mu - lam);
  double E = 4 * mu * (lam + mu) / (lam + 2 * mu), nu = lam / (lam + 2 * mu);
  double kn = EB / (2 * R) * (2 * R), ks = kn / KAPPA;
  double E_cf = 2 * sqrt(3.0) * kn * (kn + ks) / (3 * kn + ks), nu_cf = (kn - ks) / (3 * kn + ks);
  printf("lattice %dx%d, %d bonds, ratio %.2e after %lld steps\n", NX, NY, nb, ratio,
         (long long)dem_step(s));
  printf("sigma_xx %.6e Pa, sigma_yy %.6e Pa, sigma_xy %.3e Pa (tension positive)\n", sxx, syy, sxy);
  printf("E2D %.6e Pa (closed form %.6e), nu2D %.6f (closed form %.6f)\n", E, E_cf, nu, nu_cf);
  CHECK_REL(E, E_cf, 0.01);
  CHECK_REL(nu, nu_cf, 0.01);
  CHECK(fabs(sxy) < 1e-3 * fabs(sxx));
  free(b);
  dem_destroy(s);
  return check_report("test_dem_lattice");
}
