/* Kelvin fundamental solution of 2-D plane-strain elastostatics.
 * Brebbia & Dominguez, "Boundary Elements: An Introductory Course" (2nd ed. 1992), 2-D
 * elastostatics (with alpha = 1, beta = 2, gamma = 4 for two dimensions):
 *   U_ij = 1/(8 pi mu (1-nu)) [ (3-4nu) ln(1/r) d_ij + r_i r_j ]
 *   T_ij = -1/(4 pi (1-nu) r) { dr/dn [ (1-2nu) d_ij + 2 r_i r_j ] - (1-2nu)(r_i n_j - r_j n_i) }
 *   D_kij = 1/(4 pi (1-nu) r) [ (1-2nu)(d_ki r_j + d_kj r_i - d_ij r_k) + 2 r_i r_j r_k ]
 *   S_kij = mu/(2 pi (1-nu) r^2) { 2 dr/dn [ (1-2nu) d_ij r_k + nu (d_ik r_j + d_jk r_i)
 *           - 4 r_i r_j r_k ] + 2 nu (n_i r_j r_k + n_j r_i r_k)
 *           + (1-2nu)(2 n_k r_i r_j + n_j d_ik + n_i d_jk) - (1-4nu) n_k d_ij }
 * with r = x - xi (field minus source), r_i = dr/dx_i, n the outward normal at x.
 * Stress identity: sigma_ij(xi) = int D_kij t_k dG - int S_kij u_k dG. */
#define _POSIX_C_SOURCE 200809L
#include "bem_internal.h"

#include <math.h>

void bem_kelvin_init(bem_kelvin *k, double E, double nu)
{
  k->mu = E / (2.0 * (1.0 + nu));
  k->nu = nu;
  k->cu = 1.0 / (8.0 * M_PI * k->mu * (1.0 - nu));
  k->cu1 = 3.0 - 4.0 * nu;
  k->ct = -1.0 / (4.0 * M_PI * (1.0 - nu));
  k->cd = 1.0 / (4.0 * M_PI * (1.0 - nu));
  k->cs = k->mu / (2.0 * M_PI * (1.0 - nu));
}

void bem_kelvin_UT(const bem_kelvin *k, double rx, double ry, double nx, double ny,
                   double U[2][2], double T[2][2])
{
  double r2 = rx * rx + ry * ry, r = sqrt(r2);
  double d[2] = {rx / r, ry / r}, n[2] = {nx, ny};
  double lg = -log(r), drdn = d[0] * nx + d[1] * ny, a = 1.0 - 2.0 * k->nu;
  double ctr = k->ct / r;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) {
      double dij = i == j ? 1.0 : 0.0;
      U[i][j] = k->cu * (k->cu1 * lg * dij + d[i] * d[j]);
      T[i][j] = ctr * (drdn * (a * dij + 2.0 * d[i] * d[j]) - a * (d[i] * n[j] - d[j] * n[i]));
    }
}

void bem_kelvin_DS(const bem_kelvin *k, double rx, double ry, double nx, double ny,
                   double D[2][3], double S[2][3])
{
  double r2 = rx * rx + ry * ry, r = sqrt(r2);
  double d[2] = {rx / r, ry / r}, n[2] = {nx, ny};
  double nu = k->nu, a = 1.0 - 2.0 * nu, drdn = d[0] * nx + d[1] * ny;
  static const int ci[3] = {0, 1, 0}, cj[3] = {0, 1, 1};
  double cd = k->cd / r, cs = k->cs / r2;
  for (int kk = 0; kk < 2; kk++)
    for (int c = 0; c < 3; c++) {
      int i = ci[c], j = cj[c];
      double dki = kk == i, dkj = kk == j, dij = i == j;
      D[kk][c] = cd * (a * (dki * d[j] + dkj * d[i] - dij * d[kk]) + 2.0 * d[i] * d[j] * d[kk]);
      S[kk][c] = cs * (2.0 * drdn * (a * dij * d[kk] + nu * (dki * d[j] + dkj * d[i]) - 4.0 * d[i] * d[j] * d[kk])
                       + 2.0 * nu * (n[i] * d[j] * d[kk] + n[j] * d[i] * d[kk])
                       + a * (2.0 * n[kk] * d[i] * d[j] + n[j] * dki + n[i] * dkj)
                       - (1.0 - 4.0 * nu) * n[kk] * dij);
    }
}
