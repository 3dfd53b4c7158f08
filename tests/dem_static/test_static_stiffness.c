/* Issue 10, test 2: the assembled tangent stiffness K (doline/dem_static.h).
 *  a) A bonded pair: entries of K against the element matrix written out by hand
 *     (kbn Ab on the axis, kbs Ab la on the shear-rotation coupling, kbs Ab la lb - kbn Ib
 *     between the rotations), to 1e-14 relative.
 *  b) Pair and a zig-zag chain (bonds and overlapping contacts in parallel): rigid-body
 *     motions (two translations, rotation about an arbitrary point) are null vectors:
 *     max |K u| <= 1e-12 max|K| max|u| (round-off of sums of a few terms).
 *  c) The chain resting on a wall: K du equals the force change the engine's own step
 *     computes for the same imposed displacement (positions moved by du, velocities du/dt,
 *     one dem_cycle step), to 1e-6 relative. What separates them is second order: the
 *     initial-stress terms F/(k d) (overlaps 1e-7 m: ~2e-7) and the geometric change
 *     du/d (du ~ 1e-9 m); position round-off gives ~1e-7 (x ~ 1 m, du ~ 1e-9 m).
 *  d) The assembled right-hand side equals the engine's out-of-balance force of a step
 *     taken at rest, to 1e-12 relative (the force law mirrored at zero velocity). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_static.h"
#include "static_util.h"

/* max |K u| / (max |K| max |u|) for the rigid motions of the system's particles. */
static double rigid_check(dem_sim *s, const dem_static *st, const char *what)
{
  int n = dem_static_ndof(st), np = n / 3;
  const int *ids = dem_static_ids(st);
  double *u = malloc(sizeof(double) * n), *y = malloc(sizeof(double) * n), *K = util_dense_k(st, 1);
  double kmax = 0.0, worst = 0.0;
  for (int q = 0; q < n * n; q++)
    kmax = fmax(kmax, fabs(K[q]));
  const double px = 3.7, py = -1.9; /* an arbitrary centre of rotation, m */
  for (int mode = 0; mode < 3; mode++) {
    double umax = 0.0;
    for (int k = 0; k < np; k++) {
      dem_particle p;
      dem_particle_get(s, ids[k], &p);
      u[3 * k] = mode == 0 ? 1.0 : (mode == 2 ? -(p.y - py) : 0.0);
      u[3 * k + 1] = mode == 1 ? 1.0 : (mode == 2 ? (p.x - px) : 0.0);
      u[3 * k + 2] = mode == 2 ? 1.0 : 0.0;
      for (int c = 0; c < 3; c++)
        umax = fmax(umax, fabs(u[3 * k + c]));
    }
    dem_static_matvec(st, u, y);
    double ymax = 0.0;
    for (int d = 0; d < n; d++)
      ymax = fmax(ymax, fabs(y[d]));
    double rel = ymax / (kmax * umax);
    printf("%s: rigid mode %d (%s): max|K u| / (max|K| max|u|) = %.2e\n", what, mode,
           mode == 0 ? "x translation" : mode == 1 ? "y translation" : "rotation about (3.7, -1.9)",
           rel);
    worst = fmax(worst, rel);
  }
  free(u);
  free(y);
  free(K);
  return worst;
}

static void pair_entries(void)
{
  dem_sim *s;
  dem_create(&s);
  int mat = util_material(s);
  const double r1 = 0.3, r2 = 0.22, g = 1e-4, phi = 0.7, d = r1 + r2 + g;
  int a, b;
  dem_particle_add(s, 0.1, 0.2, r1, mat, &a);
  dem_particle_add(s, 0.1 + d * cos(phi), 0.2 + d * sin(phi), r2, mat, &b);
  dem_set_gap(s, 2 * g);
  int nb = 0;
  dem_bonds_install(s, -1.0, &nb);
  CHECK(nb == 1);
  dem_static *st;
  dem_static_create(&st);
  dem_static_opts o;
  dem_static_opts_default(&o);
  o.raw = 1;
  CHECK(dem_static_assemble(st, s, &o) == DOLINE_OK);
  CHECK(dem_static_ndof(st) == 6);
  const int *ids = dem_static_ids(st);
  int ia = ids[0] == a ? 0 : 3, ib = 3 - ia; /* dof offsets of a and b */
  double *K = util_dense_k(st, 1);
  /* hand-written element (header of dem_static.h): Rb = min R, Ab = 2 Rb, Ib = 2 Rb^3 / 3,
   * kbn = Eb / (R1 + R2), kbs = kbn / 2.5, la = R1 + g/2, lb = R2 + g/2 */
  const double Eb = 5e9, rb = r2, Ab = 2 * rb, Ib = 2 * rb * rb * rb / 3, kbn = Eb / (r1 + r2);
  const double kN = kbn * Ab, kS = kN / 2.5, kR = kbn * Ib, la = r1 + g / 2, lb = r2 + g / 2;
  const double nx = cos(phi), ny = sin(phi), tx = -ny, ty = nx;
#define KK(r, c) K[(r) + (size_t)(c) * 6]
  CHECK_REL(KK(ia + 0, ia + 0), kN * nx * nx + kS * tx * tx, 1e-14);
  CHECK_REL(KK(ia + 0, ib + 1), -(kN * nx * ny + kS * tx * ty), 1e-14);
  CHECK_REL(KK(ia + 1, ia + 2), kS * ty * la, 1e-14);   /* (-t_y)(-la) */
  CHECK_REL(KK(ib + 0, ib + 2), -kS * tx * lb, 1e-14);  /* (t_x)(-lb) */
  CHECK_REL(KK(ia + 2, ia + 2), kS * la * la + kR, 1e-14);
  CHECK_REL(KK(ib + 2, ib + 2), kS * lb * lb + kR, 1e-14);
  CHECK_REL(KK(ia + 2, ib + 2), kS * la * lb - kR, 1e-14);
  CHECK_REL(KK(ia + 2, ib + 0), -kS * la * tx, 1e-14);  /* (-la)(t_x) */
#undef KK
  printf("pair: kbn Ab = %.6e N/m, kbs Ab = %.6e N/m, kbn Ib = %.6e N m/rad; K(th_a, th_b) = %.6e\n",
         kN, kS, kR, K[(ia + 2) + (size_t)(ib + 2) * 6]);
  CHECK(rigid_check(s, st, "pair") <= 1e-12);
  free(K);
  dem_static_destroy(st);
  dem_destroy(s);
}

/* A zig-zag chain of 6 disks: neighbours overlap by 1e-7 m and are bonded (bond and contact
 * in parallel); with_wall: disk 0 rests on a floor wall with 1e-7 m overlap. */
static dem_sim *chain(int with_wall, int *ids)
{
  dem_sim *s;
  dem_create(&s);
  int mat = util_material(s);
  const double ov = 1e-7;
  double x = 0.4, y = 0.31;
  double rr[6] = {0.31, 0.26, 0.3, 0.22, 0.28, 0.25};
  dem_particle_add(s, x, rr[0] - (with_wall ? ov : -1.0), rr[0], mat, &ids[0]);
  y = rr[0] - (with_wall ? ov : -1.0);
  for (int k = 1; k < 6; k++) {
    double ang = (k & 1) ? 0.5 : -0.3, d = rr[k - 1] + rr[k] - ov;
    x += d * cos(ang);
    y += d * sin(ang);
    dem_particle_add(s, x, y, rr[k], mat, &ids[k]);
  }
  if (with_wall) {
    dem_wall w = {-5.0, 0.0, 10.0, 0.0, 0, 0, 5e9, 0, 2.5, 0.5};
    dem_wall_add(s, &w, NULL);
  }
  dem_set_gap(s, 1e-4);
  dem_set_timestep(s, 1e-6);
  int nb = 0;
  dem_bonds_install(s, -1.0, &nb);
  CHECK(nb == 5);
  return s;
}

static void chain_rigid(void)
{
  int ids[6];
  dem_sim *s = chain(0, ids);
  dem_static *st;
  dem_static_create(&st);
  dem_static_opts o;
  dem_static_opts_default(&o);
  o.raw = 1;
  CHECK(dem_static_assemble(st, s, &o) == DOLINE_OK);
  const dem_static_report *r = dem_static_get_report(st);
  CHECK(r->nbonds == 5 && r->ncontacts == 5 && r->nwall == 0);
  CHECK(rigid_check(s, st, "chain (bonds + contacts)") <= 1e-12);
  dem_static_destroy(st);
  dem_destroy(s);
}

static void chain_fd(void)
{
  int ids[6];
  dem_sim *s = chain(1, ids);
  dem_set_gravity(s, 0.0, -9.81);
  for (int k = 0; k < 6; k++)
    dem_particle_fix(s, ids[k], DEM_FIX_ALL); /* the engine moves them only by their velocity */
  double f0[18], f1[18];
  CHECK(dem_cycle(s, 1) == DOLINE_OK);
  double fx[6], fy[6], mz[6];
  dem_get_field(s, DEM_FX, 6, ids, fx);
  dem_get_field(s, DEM_FY, 6, ids, fy);
  dem_get_field(s, DEM_MOMENT, 6, ids, mz);
  for (int k = 0; k < 6; k++)
    f0[3 * k] = fx[k], f0[3 * k + 1] = fy[k], f0[3 * k + 2] = mz[k];

  dem_static *st;
  dem_static_create(&st);
  dem_static_opts o;
  dem_static_opts_default(&o);
  o.raw = 1;
  CHECK(dem_static_assemble(st, s, &o) == DOLINE_OK);
  const dem_static_report *r = dem_static_get_report(st);
  CHECK(r->nbonds == 5 && r->ncontacts == 5 && r->nwall == 1);
  const int *sid = dem_static_ids(st);
  int pos[6]; /* system particle of ids[k] */
  for (int k = 0; k < 6; k++)
    for (int q = 0; q < 6; q++)
      if (sid[q] == ids[k])
        pos[k] = q;
  /* d) right-hand side against the engine's step at rest */
  const double *rhs = dem_static_rhs(st);
  double e2 = 0.0, n2 = 0.0;
  for (int k = 0; k < 6; k++)
    for (int c = 0; c < 3; c++) {
      double a = rhs[3 * pos[k] + c], b = f0[3 * k + c];
      e2 += (a - b) * (a - b);
      n2 += b * b;
    }
  printf("rhs vs engine out-of-balance force at rest: rel. difference %.2e (|f| = %.4e)\n",
         sqrt(e2 / n2), sqrt(n2));
  CHECK(sqrt(e2 / n2) <= 1e-12);

  /* c) finite difference with the engine's force law */
  double du[18], kdu[18], dt = 0.0;
  dem_timestep(s, &dt);
  for (int k = 0; k < 6; k++)
    for (int c = 0; c < 3; c++)
      du[3 * pos[k] + c] = 1e-9 * (2.0 * util_u01((uint32_t)(3 * k + c + 77)) - 1.0) / (c == 2 ? 0.3 : 1.0);
  dem_static_matvec(st, du, kdu);
  double x[6], y[6], th[6], vx[6], vy[6], w[6];
  dem_get_field(s, DEM_X, 6, ids, x);
  dem_get_field(s, DEM_Y, 6, ids, y);
  dem_get_field(s, DEM_THETA, 6, ids, th);
  for (int k = 0; k < 6; k++) {
    const double *u = du + 3 * pos[k];
    x[k] += u[0];
    y[k] += u[1];
    th[k] += u[2];
    vx[k] = u[0] / dt;
    vy[k] = u[1] / dt;
    w[k] = u[2] / dt;
  }
  dem_set_field(s, DEM_X, 6, ids, x);
  dem_set_field(s, DEM_Y, 6, ids, y);
  dem_set_field(s, DEM_THETA, 6, ids, th);
  dem_set_field(s, DEM_VX, 6, ids, vx);
  dem_set_field(s, DEM_VY, 6, ids, vy);
  dem_set_field(s, DEM_OMEGA, 6, ids, w);
  CHECK(dem_cycle(s, 1) == DOLINE_OK);
  dem_get_field(s, DEM_FX, 6, ids, fx);
  dem_get_field(s, DEM_FY, 6, ids, fy);
  dem_get_field(s, DEM_MOMENT, 6, ids, mz);
  for (int k = 0; k < 6; k++)
    f1[3 * k] = fx[k], f1[3 * k + 1] = fy[k], f1[3 * k + 2] = mz[k];
  e2 = n2 = 0.0;
  for (int k = 0; k < 6; k++)
    for (int c = 0; c < 3; c++) {
      double df = f1[3 * k + c] - f0[3 * k + c], want = -kdu[3 * pos[k] + c];
      e2 += (df - want) * (df - want);
      n2 += want * want;
    }
  printf("finite difference (|du| ~ 1e-9 m): |dF_engine + K du| / |K du| = %.2e (|K du| = %.4e)\n",
         sqrt(e2 / n2), sqrt(n2));
  CHECK(sqrt(e2 / n2) <= 1e-6);
  dem_static_destroy(st);
  dem_destroy(s);
}

int main(void)
{
  pair_entries();
  chain_rigid();
  chain_fd();
  return check_report("test_static_stiffness");
}
