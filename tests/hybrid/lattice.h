/* A bonded hexagonal lattice patch settled under gravity inside walls: the stand-in for a
 * generated assembly in the hybrid tests (assembly generation is another issue).
 *
 * Disks of radius R on a triangular lattice of spacing d = 2R + gap, rows horizontal, every
 * neighbour pair bonded (Table-1-like: E* = Eb = 5 GPa, kappa = 2.5, strengths 1e15 Pa unless
 * weakened). The small gap keeps the linear contacts open (they carry force only when disks
 * overlap, dem/contact.c) so the medium is the pure bond lattice, linear in tension and
 * compression; the gap exceeds the largest bond shortening of these tests (strain < 5e-4).
 *
 * Lattice moduli (Cauchy-Born; tests/dem/test_dem_lattice.c derives them): kn = kbn Ab = Eb,
 * ks = kn / kappa_b,
 *   E2D = 2 sqrt(3) kn (kn + ks) / (3 kn + ks),  nu2D = (kn - ks) / (3 kn + ks),
 * plane-strain pair (DESIGN.md section 8) nu = nu2D / (1 + nu2D), E = E2D (1 - nu^2);
 * uniaxial-strain K0 = lambda / (lambda + 2 mu) = nu2D = nu / (1 - nu);
 * bulk density rho pi R^2 / (sqrt(3)/2 d^2) (one disk per hexagonal cell).
 *
 * The patch [x0, x0 + W] x [-D, 0]: even rows touch the side walls (x0 and x1 = x0 + W), the
 * bottom row touches the bottom wall (y = -D), the top of the top row is y = 0. Walls 0, 1, 2
 * are left, bottom, right, frictionless by default (rollers), modulus Ew, extending 2 d past the
 * corners. */
#ifndef DOLINE_TEST_LATTICE_H
#define DOLINE_TEST_LATTICE_H

#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>

#include "doline/dem.h"

typedef struct lattice_spec {
  double R;          /* m */
  double x0;         /* m: left side */
  int nx;            /* disks in an even row */
  int ny;            /* rows */
  double rho;        /* particle density, kg/m^3 */
  double Eb;         /* Pa (contact E* the same) */
  double kappa;      /* - */
  double gap_frac;   /* gap / R */
  double weak_band;  /* m: disks within this of the sides/bottom get material 1 (0: none) */
  double weak_strength; /* Pa: tensile strength and cohesion of material 1 */
  double wall_emod;  /* Pa: wall contact modulus (kn = 2 Ew per contact) */
  double wall_friction; /* -: wall friction (0: rollers) */
} lattice_spec;

typedef struct lattice {
  dem_sim *sim;
  double d, h;          /* spacing, row height, m */
  double x0, x1, D;     /* patch, m */
  double E2D, nu2D, E, nu, K0, rho_bulk; /* Pa, -, Pa (plane strain), -, -, kg/m^3 */
  double cell;          /* m^2: area per disk */
  int n;                /* disks */
  int ny;               /* rows */
  int row_first[1024], row_last[1024]; /* IDs of the first and last disk of each row */
  double row_len0[1024];               /* m: their centre distance as built */
  int walls[3];
} lattice;

static inline void lattice_spec_default(lattice_spec *s)
{
  s->R = 1.0;
  s->x0 = -40.0;
  s->nx = 40;
  s->ny = 30;
  s->rho = 2500.0;
  s->Eb = 5e9;
  s->kappa = 2.5;
  s->gap_frac = 0.005;
  s->weak_band = 0.0;
  s->weak_strength = 1e3;
  s->wall_emod = 5e9;
  s->wall_friction = 0.0;
}

/* Builds the lattice, bonds it and its walls; returns 0 on success. */
static inline int lattice_build(const lattice_spec *sp, lattice *L)
{
  const double R = sp->R, g = sp->gap_frac * R, d = 2 * R + g, h = sqrt(3.0) / 2 * d;
  L->d = d;
  L->h = h;
  L->x0 = sp->x0;
  L->x1 = sp->x0 + 2 * R + (sp->nx - 1) * d;
  L->D = 2 * R + (sp->ny - 1) * h;
  double kn = sp->Eb, ks = kn / sp->kappa;
  L->E2D = 2 * sqrt(3.0) * kn * (kn + ks) / (3 * kn + ks);
  L->nu2D = (kn - ks) / (3 * kn + ks);
  L->nu = L->nu2D / (1 + L->nu2D);
  L->E = L->E2D * (1 - L->nu * L->nu);
  L->K0 = L->nu / (1 - L->nu);
  L->cell = sqrt(3.0) / 2 * d * d;
  L->rho_bulk = sp->rho * 3.14159265358979323846 * R * R / L->cell;
  int rc = dem_create(&L->sim);
  if (rc)
    return rc;
  dem_material m;
  dem_material_default(&m);
  m.density = sp->rho;
  m.emod = sp->Eb;
  m.kratio = sp->kappa;
  m.pb_emod = sp->Eb;
  m.pb_kratio = sp->kappa;
  m.pb_ten = m.pb_coh = 1e15;
  m.friction = 0.5;
  int mat = 0, weak = 0;
  if ((rc = dem_material_add(L->sim, &m, &mat)))
    return rc;
  m.pb_ten = m.pb_coh = sp->weak_strength;
  if ((rc = dem_material_add(L->sim, &m, &weak)))
    return rc;
  dem_set_gap(L->sim, 2 * g);
  dem_set_threads(L->sim, 1); /* the tests time the hybrid against a full box: same footing, no oversubscription */
  dem_set_damping(L->sim, 0.7);
  dem_set_gravity(L->sim, 0.0, -9.81);
  L->n = 0;
  L->ny = sp->ny;
  if (sp->ny > 1024)
    return 1;
  for (int j = 0; j < sp->ny; j++) {
    double y = -L->D + R + j * h;
    int odd = j & 1, nrow = odd ? sp->nx - 1 : sp->nx;
    for (int i = 0; i < nrow; i++) {
      double x = sp->x0 + R + i * d + (odd ? 0.5 * d : 0.0);
      double dist = fmin(fmin(x - L->x0, L->x1 - x), y + L->D);
      int mm = sp->weak_band > 0 && dist <= sp->weak_band ? weak : mat;
      int id = -1;
      if ((rc = dem_particle_add(L->sim, x, y, R, mm, &id)))
        return rc;
      if (i == 0)
        L->row_first[j] = id;
      if (i == nrow - 1)
        L->row_last[j] = id;
      L->n++;
    }
  }
  for (int j = 0; j < sp->ny; j++)
    L->row_len0[j] = (((j & 1) ? sp->nx - 1 : sp->nx) - 1) * d;
  if ((rc = dem_bonds_install(L->sim, -1.0, NULL)))
    return rc;
  double e = 2 * d;
  dem_wall w = {0};
  w.emod = sp->wall_emod;
  w.kratio = sp->kappa;
  w.friction = sp->wall_friction;
  const double seg[3][4] = {{L->x0, e, L->x0, -L->D - e},        /* left, top to bottom */
                            {L->x0 - e, -L->D, L->x1 + e, -L->D}, /* bottom */
                            {L->x1, -L->D - e, L->x1, e}};        /* right, bottom to top */
  for (int k = 0; k < 3; k++) {
    w.x0 = seg[k][0];
    w.y0 = seg[k][1];
    w.x1 = seg[k][2];
    w.y1 = seg[k][3];
    if ((rc = dem_wall_add(L->sim, &w, &L->walls[k])))
      return rc;
  }
  return 0;
}

#endif
