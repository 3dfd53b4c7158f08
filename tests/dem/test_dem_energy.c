/* Issue 4 test 5: undamped vibration of a free bonded hexagonal lattice (no gravity, no
 * walls, no damping, contacts open): the total energy, kinetic + bond strain
 * (1/2 Fn^2/(kbn Ab) + 1/2 Fs^2/(kbs Ab) + 1/2 M^2/(kbn Ib)), is conserved. Leapfrog is
 * symplectic, so the energy error stays bounded, O((omega dt)^2), with no secular drift;
 * the incremental bond law is exactly the gradient of that strain energy for small rotations.
 * Tolerance: max |E - E0| / E0 < 1e-4 over 1e5 steps (brief), with a smooth initial velocity
 * field (lowest modes, omega dt ~ 1e-2 at safety 0.2) plus a random rotation field. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "check.h"
#include "doline/dem.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define NX 20
#define NY 20

int main(void)
{
  const double R = 0.5, g = 1e-4, d = 2 * R + g, h = sqrt(3.0) / 2 * d;
  dem_sim *s;
  dem_create(&s);
  dem_material m;
  dem_material_default(&m);
  m.emod = 1e9;
  m.pb_emod = 1e9;
  m.pb_ten = m.pb_coh = 1e15;
  m.damp_n = 0.0;
  int mat;
  dem_material_add(s, &m, &mat);
  dem_set_gap(s, 2 * g);
  dem_set_timestep_safety(s, 0.2);
  dem_set_energy_tracking(s, 1);
  double L = NX * d, H = NY * h;
  uint64_t st = 7;
  for (int j = 0; j < NY; j++)
    for (int i = 0; i < NX; i++) {
      double x = i * d + 0.5 * d * (j & 1), y = j * h;
      int id;
      dem_particle_add(s, x, y, R, mat, &id);
      st = st * 6364136223846793005ULL + 1442695040888963407ULL;
      double rnd = (double)(st >> 11) / 9007199254740992.0 - 0.5;
      /* amplitude ~ v / omega ~ 1e-6 m << gap: the linear contacts never close */
      dem_particle_set_velocity(s, id, 1e-3 * sin(M_PI * x / L) * cos(M_PI * y / H),
                                5e-4 * sin(2 * M_PI * y / H), 1e-4 * rnd);
    }
  int nb;
  dem_bonds_install(s, -1.0, &nb);
  dem_cycle(s, 1);
  dem_energy e;
  dem_energies(s, &e);
  double E0 = e.kinetic_sync + e.strain_bond + e.strain_contact, emax = 0.0, umax = 0.0;
  for (int k = 0; k < 1000; k++) {
    dem_cycle(s, 100);
    dem_energies(s, &e);
    double E = e.kinetic_sync + e.strain_bond + e.strain_contact;
    emax = fmax(emax, fabs(E - E0) / E0);
    umax = fmax(umax, e.strain_bond / E0);
    CHECK(e.strain_contact == 0.0);
  }
  printf("%d disks, %d bonds, %lld steps: E0 %.6e J, max |E - E0|/E0 = %.3e, max strain "
         "share %.3f\n", NX * NY, nb, (long long)dem_step(s), E0, emax, umax);
  CHECK(emax < 1e-4);
  CHECK(umax > 0.1); /* energy really moved between kinetic and strain */
  dem_destroy(s);
  return check_report("test_dem_energy");
}
