/* Internal to libdoline-bem: Kolosov-Muskhelishvili potentials shared by the analytical
 * references (analytic_elastic.c, analytic_mindlin.c).
 *
 * Muskhelishvili (1953), "Some basic problems of the mathematical theory of elasticity",
 * sections 32-41 (plane strain, tension positive = compression negative):
 *   sxx + syy             = 4 Re Phi(z)
 *   syy - sxx + 2 i sxy   = 2 [ conj(z) Phi'(z) + Psi(z) ]
 *   2 G (ux + i uy)       = kappa phi(z) - z conj(Phi(z)) - conj(psi(z))
 *   phi + z conj(phi') + conj(psi) = i * integral (tx + i ty) ds   (body on the left)
 * with Phi = phi', Psi = psi', kappa = 3 - 4 nu. */
#ifndef DOLINE_BEM_ANALYTIC_POTENTIALS_H
#define DOLINE_BEM_ANALYTIC_POTENTIALS_H

#include <complex.h>

#ifndef M_PI /* strict C11 <math.h> does not define it */
#define M_PI 3.14159265358979323846
#endif

typedef struct ana_pot {
  double complex phi;  /* phi(z), N/m */
  double complex Phi;  /* phi'(z), Pa */
  double complex dPhi; /* phi''(z), Pa/m */
  double complex psi;  /* psi(z), N/m */
  double complex Psi;  /* psi'(z), Pa */
} ana_pot;

/* Melan (1932) line force (fx, fy) at z0 = -i c, c > 0, in the half-plane y < 0 with a
 * free surface (see analytic_elastic.c for the derivation). Principal logarithms. */
void ana_melan_pot(double kappa, double c, double fx, double fy, double complex z,
                   ana_pot *p);

/* Stress (compression negative) of potentials at z. */
void ana_pot_stress(const ana_pot *p, double complex z, double *sxx, double *syy,
                    double *sxy);

/* 2 G (ux + i uy) of potentials at z. */
double complex ana_pot_disp2G(const ana_pot *p, double kappa, double complex z);

#endif
