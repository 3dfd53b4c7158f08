/* Issue 4 test 2: one parallel bond between two disks driven kinematically (both particles
 * fixed, velocities prescribed), against Potyondy & Cundall (2004) / DESIGN.md section 3:
 * kbn = Eb / (R1 + R2), Rb = lambda min(R1, R2), Ab = 2 Rb t, Ib = 2 Rb^3 t / 3 (t = 1 m);
 * axial stiffness kbn Ab, shear stiffness kbn Ab / kappa_b, bending stiffness kbn Ib;
 * tensile failure at Fn = sigma_c Ab; pure bending failure at beta |M| Rb / Ib = sigma_c;
 * shear failure at tau = c - (Fn / Ab) tan(phi) under compression.
 * Tolerance 1e-6 relative: the loads approach the strengths in increments of 5e-7 of the
 * strength per step, and the gap (1 mm) keeps the linear contact inactive throughout. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "doline/dem.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const double G = 1e-3, DT = 1e-4, EB = 1e9, KB = 2.5, SIGC = 1e6, COH = 2e6;
static const double PHI = 30.0 * M_PI / 180.0, BETA = 0.8;

static dem_sim *pair(double r1, double r2, int *a, int *b)
{
  dem_sim *s;
  dem_create(&s);
  dem_material m;
  dem_material_default(&m);
  m.emod = 1e9;
  m.pb_emod = EB;
  m.pb_kratio = KB;
  m.pb_ten = SIGC;
  m.pb_coh = COH;
  m.pb_phi = PHI;
  m.pb_mcf = BETA;
  m.damp_n = 0.0;
  int mat;
  dem_material_add(s, &m, &mat);
  dem_set_gap(s, 2.0 * G);
  dem_set_timestep(s, DT);
  dem_particle_add(s, 0.0, 0.0, r1, mat, a);
  dem_particle_add(s, r1 + r2 + G, 0.0, r2, mat, b);
  dem_particle_fix(s, *a, DEM_FIX_ALL);
  dem_particle_fix(s, *b, DEM_FIX_ALL);
  int nb = 0;
  CHECK(dem_bonds_install(s, -1.0, &nb) == DOLINE_OK);
  CHECK(nb == 1);
  return s;
}

static dem_bond_info bond(dem_sim *s)
{
  dem_bond_info bi = {0};
  int n = 0;
  dem_bonds_get(s, &bi, 1, &n);
  CHECK(n == 1);
  return bi;
}

/* Cycles with the given velocities until the bond breaks (at most max steps). */
static int until_break(dem_sim *s, int a, int b, double va[3], double vb[3], int max)
{
  dem_particle_set_velocity(s, a, va[0], va[1], va[2]);
  dem_particle_set_velocity(s, b, vb[0], vb[1], vb[2]);
  for (int k = 0; k < max; k++) {
    dem_cycle(s, 1);
    if (dem_breaks_count(s) > 0)
      return 1;
  }
  return 0;
}

static void stiffness(void)
{
  int a, b;
  double r1 = 0.5, r2 = 0.4, rb = fmin(r1, r2), ab = 2 * rb, kbn = EB / (r1 + r2);
  dem_sim *s = pair(r1, r2, &a, &b);
  /* axial: open by u = 100 v dt */
  dem_particle_set_velocity(s, b, 1e-4, 0.0, 0.0);
  dem_cycle(s, 100);
  dem_particle pa, pb;
  dem_particle_get(s, a, &pa);
  dem_particle_get(s, b, &pb);
  double u = pb.x - pa.x - (r1 + r2 + G);
  dem_bond_info bi = bond(s);
  CHECK_REL(bi.fn / u, kbn * ab, 1e-6);
  CHECK_REL(-pb.fx, bi.fn, 1e-12); /* tension pulls b back */
  printf("axial stiffness %.9e N/m (closed form %.9e)\n", bi.fn / u, kbn * ab);
  /* shear: slide b along +y by w; Fs on b = -kbs Ab w */
  dem_particle_set_velocity(s, b, 0.0, 1e-4, 0.0);
  dem_cycle(s, 100);
  dem_particle_get(s, b, &pb);
  bi = bond(s);
  CHECK_REL(-bi.fs / pb.y, kbn * ab / KB, 1e-6);
  printf("shear stiffness %.9e N/m (closed form %.9e)\n", -bi.fs / pb.y, kbn * ab / KB);
  dem_destroy(s);

  /* bending: equal disks rotated in opposite senses (no shear at the bond centre) */
  r1 = r2 = 0.5;
  double ib = 2 * pow(r1, 3) / 3;
  kbn = EB / (r1 + r2);
  s = pair(r1, r2, &a, &b);
  dem_particle_set_velocity(s, a, 0.0, 0.0, -1e-3);
  dem_particle_set_velocity(s, b, 0.0, 0.0, 1e-3);
  dem_cycle(s, 100);
  dem_particle_get(s, a, &pa);
  dem_particle_get(s, b, &pb);
  bi = bond(s);
  double dth = pb.theta - pa.theta;
  CHECK_REL(-bi.moment / dth, kbn * ib, 1e-6);
  CHECK(fabs(bi.fs) < 1e-9 * fabs(bi.moment));
  printf("bending stiffness %.9e N m/rad (closed form %.9e)\n", -bi.moment / dth, kbn * ib);
  dem_destroy(s);
}

static void tensile(void)
{
  int a, b;
  double r = 0.5, ab = 2 * r, kna = EB / (2 * r) * ab, ustar = SIGC * ab / kna;
  dem_sim *s = pair(r, r, &a, &b);
  double va[3] = {0, 0, 0}, vb[3] = {0.999 * ustar / (1000 * DT), 0, 0};
  CHECK(!until_break(s, a, b, va, vb, 1000));
  vb[0] = 5e-7 * ustar / DT;
  CHECK(until_break(s, a, b, va, vb, 100000));
  const dem_break *e = dem_breaks(s);
  CHECK(e[0].mode == DEM_BREAK_TENSION);
  CHECK(e[0].fn >= SIGC * ab);
  CHECK_REL(e[0].fn, SIGC * ab, 1e-6);
  CHECK(dem_bond_count(s) == 0);
  printf("tensile failure at Fn = %.9e N (sigma_c Ab = %.9e N)\n", e[0].fn, SIGC * ab);
  dem_destroy(s);
}

static void bending(void)
{
  int a, b;
  double r = 0.5, rb = r, ib = 2 * pow(rb, 3) / 3, kni = EB / (2 * r) * ib;
  double mstar = SIGC * ib / (BETA * rb), thstar = mstar / kni;
  dem_sim *s = pair(r, r, &a, &b);
  double w = 0.999 * thstar / (1000 * DT) / 2;
  double va[3] = {0, 0, -w}, vb[3] = {0, 0, w};
  CHECK(!until_break(s, a, b, va, vb, 1000));
  dem_bond_info bi = bond(s);
  CHECK(bi.sigma < SIGC);
  va[2] = -(vb[2] = 2.5e-7 * thstar / DT);
  CHECK(until_break(s, a, b, va, vb, 100000));
  const dem_break *e = dem_breaks(s);
  CHECK(e[0].mode == DEM_BREAK_TENSION);
  CHECK(fabs(e[0].fn) < 1e-9 * SIGC);
  CHECK(e[0].sigma >= SIGC);
  CHECK_REL(e[0].sigma, SIGC, 1e-6); /* sigma = beta |M| Rb / Ib at pure bending */
  printf("bending failure at beta|M|Rb/Ib = %.9e Pa (sigma_c %.9e Pa)\n", e[0].sigma, SIGC);
  dem_destroy(s);
}

static void shear(void)
{
  int a, b;
  double r = 0.5, ab = 2 * r, kna = EB / (2 * r) * ab, ksa = kna / KB;
  dem_sim *s = pair(r, r, &a, &b);
  /* compress by 1e-4 m (< gap: the contact stays open): Fn = -kna 1e-4 */
  double va[3] = {0, 0, 0}, vb[3] = {-1e-4 / (100 * DT), 0, 0};
  CHECK(!until_break(s, a, b, va, vb, 100));
  double fn0 = bond(s).fn;
  CHECK_REL(fn0, -kna * 1e-4, 1e-6);
  double tauc = COH - (fn0 / ab) * tan(PHI), wstar = tauc * ab / ksa;
  vb[0] = 0.0;
  vb[1] = 0.99 * wstar / (1000 * DT); /* the normal force drifts slightly (n rotates) */
  CHECK(!until_break(s, a, b, va, vb, 1000));
  vb[1] = 5e-7 * wstar / DT;
  CHECK(until_break(s, a, b, va, vb, 100000));
  const dem_break *e = dem_breaks(s);
  CHECK(e[0].mode == DEM_BREAK_SHEAR);
  double str = COH - (e[0].fn / ab) * tan(PHI); /* with the normal force at break */
  CHECK_REL(e[0].strength, str, 1e-12);
  CHECK(e[0].tau >= str);
  CHECK_REL(e[0].tau, str, 1e-6);
  CHECK(e[0].strength > COH); /* compression raised the strength */
  printf("shear failure at tau = %.9e Pa (c - sigma tan phi = %.9e Pa, sigma %.6e Pa)\n",
         e[0].tau, str, e[0].fn / ab);
  dem_destroy(s);
}

int main(void)
{
  stiffness();
  tensile();
  bending();
  shear();
  return check_report("test_dem_pbond_pair");
}
