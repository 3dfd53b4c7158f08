/* Issue 10, test 3: a bonded block (40 x 20 hexagonal lattice, radii 0.24-0.3 m, bonds
 * only, surface gaps >= 1e-4 m) on a fixed bottom row, under gravity from rest.
 *  a) The static solution and dynamic relaxation (local damping 0.7, to solve ratio 1e-6)
 *     agree: displacement field within 1 % of the largest displacement. The static step
 *     leaves the engine's solve ratio tiny (printed); cycling to 1e-6 afterwards takes few
 *     steps, against the steps of relaxation from rest.
 *  b) A cavity (particles within 1.6 m of the block centre) removed from the equilibrium:
 *     the load on the rest (dem_static_excavate) equals the removed weight, upwards, to
 *     1e-6 (the removed particles were in equilibrium to ratio 1e-9); the static increment
 *     and the dynamic relaxation of the same removal agree within 1 % of the largest
 *     increment, with the dynamic side relaxed to 1e-6, 1e-7 and 1e-8 in turn (the increment
 *     is small against the total forces the ratio is measured on; the printed differences
 *     show the dynamic side converging to the static one).
 *  d) From a moving state (300 dynamic steps), the static solve takes the engine's pending
 *     increments and reaches the same equilibrium as from rest, to 1e-5 of the displacement:
 *     the incremental (hypoelastic) bond law is path-dependent at the order rotation x strain
 *     (2.4e-6 seen); dropping the pending increment v dt (tried) gives 2.3e-3.
 *  e) The block on a frictional floor wall (wall springs): static vs dynamic within 1 %.
 *  c) dem_static_equilibrate (static predictor, then dem_cycle_to_equilibrium) reports its
 *     steps: none or one check of 10 steps are needed after the predictor. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_static.h"
#include "static_util.h"

enum { NX = 40, NY = 20, NP = NX * NY };

static dem_sim *block(int *ids)
{
  dem_sim *s;
  dem_create(&s);
  int mat = util_material(s);
  const double R = 0.3, gap = 1e-4, rvar = 0.2;
  util_lattice(s, mat, NX, NY, R, gap, rvar, 0.0, 0.0, ids);
  dem_set_gap(s, gap + 2 * R * rvar + 1e-6);
  dem_bonds_install(s, -1.0, NULL);
  for (int c = 0; c < NX; c++)
    dem_particle_fix(s, ids[c], DEM_FIX_ALL);
  dem_set_gravity(s, 0.0, -9.81);
  dem_set_damping(s, 0.7);
  dem_set_threads(s, 2);
  return s;
}

static void positions(dem_sim *s, int n, const int *ids, double *x, double *y)
{
  dem_get_field(s, DEM_X, n, ids, x);
  dem_get_field(s, DEM_Y, n, ids, y);
}

/* max |(a1 - a0) - (b1 - b0)| / max |b1 - b0| over the particles listed */
static double field_diff(int n, const double *ax0, const double *ay0, const double *ax1,
                         const double *ay1, const double *bx0, const double *by0,
                         const double *bx1, const double *by1, double *umax)
{
  double e = 0.0, m = 0.0;
  for (int k = 0; k < n; k++) {
    double ux = ax1[k] - ax0[k], uy = ay1[k] - ay0[k];
    double vx = bx1[k] - bx0[k], vy = by1[k] - by0[k];
    e = fmax(e, hypot(ux - vx, uy - vy));
    m = fmax(m, hypot(vx, vy));
  }
  *umax = m;
  return e / m;
}

typedef struct zone {
  double x, y, r;
} zone;

static int in_zone(const dem_particle *p, void *ctx)
{
  const zone *z = ctx;
  return hypot(p->x - z->x, p->y - z->y) < z->r;
}

int main(void)
{
  static int ids[NP], ids_b[NP];
  static double x0[NP], y0[NP], xa[NP], ya[NP], xb[NP], yb[NP];
  dem_sim *a = block(ids), *b = block(ids_b);
  positions(a, NP, ids, x0, y0);

  /* a) static (re-linearised steps) against dynamic relaxation from rest */
  dem_static_report rep;
  int rc = dem_static_solve(a, NULL, &rep);
  CHECK(rc == DOLINE_OK);
  const double own = dem_solve_ratio(a);
  dem_cycle(a, 1);
  const double eng1 = dem_solve_ratio(a);
  printf("static: %d particles, %d bonds, %d steps; solve ratio before %.3e, after the first step "
         "%.3e, after the last %.3e (own), %.3e (engine, one step); du_max %.4e m; assembly %.3f s, "
         "analysis %.3f s, factorisation %.3f s, solve %.3f s, apply %.3f s\n", rep.nparticles,
         rep.nbonds, rep.iterations, rep.ratio_before, rep.ratio_first, own, eng1, rep.du_max,
         rep.t_assemble, rep.t_analyze, rep.t_factorize, rep.t_solve, rep.t_apply);
  CHECK(rep.ratio_first <= 1e-3);
  CHECK(eng1 <= 1e-8);
  double ratio = 0.0;
  int64_t s0 = dem_step(a);
  CHECK(dem_cycle_to_equilibrium(a, 1e-6, 100000, &ratio) == DOLINE_OK);
  const int64_t after_static = dem_step(a) - s0;
  positions(a, NP, ids, xa, ya);

  rc = dem_cycle_to_equilibrium(b, 1e-6, 5000000, &ratio);
  CHECK(rc == DOLINE_OK);
  const int64_t dyn_steps = dem_step(b);
  positions(b, NP, ids_b, xb, yb);
  double umax = 0.0;
  double rel = field_diff(NP, x0, y0, xa, ya, x0, y0, xb, yb, &umax);
  printf("gravity: static vs dynamic relaxation (ratio %.2e after %lld steps): max difference "
         "%.3e of the max displacement %.4e m; steps to 1e-6 after the static step: %lld\n",
         ratio, (long long)dyn_steps, rel, umax, (long long)after_static);
  CHECK(rel <= 0.01);
  CHECK(after_static <= 20); /* checked every 10 steps: already in equilibrium */

  /* b) the cavity increment: static (a) against dynamic (b), from the same equilibrium.
   * Both copies are first brought to the static equilibrium (bitwise the same state). */
  dem_static_opts o;
  dem_static_opts_default(&o);
  o.iterations = 5;
  o.ratio = 1e-12;
  dem_destroy(a);
  dem_destroy(b);
  a = block(ids);
  b = block(ids_b);
  CHECK(dem_static_solve(a, &o, &rep) == DOLINE_OK);
  CHECK(dem_static_solve(b, &o, &rep) == DOLINE_OK);
  printf("equilibrium before the cavity: solve ratio %.2e\n", rep.ratio_after);
  zone z = {0.5 * NX * 0.6, 0.5 * NY * 0.6 * 0.866, 1.6};
  int del[NP], nd = 0;
  double mass_removed = 0.0;
  for (int k = 0; k < NP; k++) {
    dem_particle p;
    dem_particle_get(a, ids[k], &p);
    if (in_zone(&p, &z)) {
      del[nd++] = ids[k];
      mass_removed += p.mass;
    }
  }
  int keep[NP], nk = 0;
  for (int k = 0; k < NP; k++) {
    int gone = 0;
    for (int q = 0; q < nd; q++)
      gone |= del[q] == ids[k];
    if (!gone)
      keep[nk++] = ids[k];
  }
  positions(a, nk, keep, x0, y0);
  rc = dem_static_excavate(a, nd, del, NULL, &rep);
  CHECK(rc == DOLINE_OK);
  printf("cavity: %d particles removed, weight %.6e N; load on the rest (%.6e, %.6e) N (rel. "
         "difference %.1e); static increment in %d steps, ratio after %.2e, du_max %.4e m\n", nd,
         mass_removed * 9.81, rep.load_fx, rep.load_fy,
         fabs(rep.load_fy - mass_removed * 9.81) / (mass_removed * 9.81), rep.iterations,
         rep.ratio_after, rep.du_max);
  CHECK_REL(rep.load_fy, mass_removed * 9.81, 1e-6);
  CHECK(fabs(rep.load_fx) <= 1e-6 * mass_removed * 9.81);
  positions(a, nk, keep, xa, ya);
  int ndel = 0;
  CHECK(dem_particles_delete_if(b, in_zone, &z, &ndel) == DOLINE_OK);
  CHECK(ndel == nd);
  s0 = dem_step(b);
  for (int k = 0; k < 3; k++) {
    static const double target[3] = {1e-6, 1e-7, 1e-8};
    CHECK(dem_cycle_to_equilibrium(b, target[k], 5000000, &ratio) == DOLINE_OK);
    positions(b, nk, keep, xb, yb);
    rel = field_diff(nk, x0, y0, xa, ya, x0, y0, xb, yb, &umax);
    printf("cavity: dynamic relaxation to %.0e (%lld steps): static - dynamic increment %.3e of "
           "the max increment %.4e m\n", target[k], (long long)(dem_step(b) - s0), rel, umax);
    CHECK(rel <= 0.01);
  }
  dem_destroy(a);
  dem_destroy(b);

  /* d) from a moving state: 300 dynamic steps from rest (velocities and pending increments
   * nonzero), then the static solve: the same equilibrium as from rest (bonds only, linear
   * elastic, so path-independent), to 1e-5 of the displacement (see d) above) */
  {
    static double xr[NP], yr[NP];
    a = block(ids);
    positions(a, NP, ids, x0, y0);
    CHECK(dem_static_solve(a, &o, &rep) == DOLINE_OK);
    positions(a, NP, ids, xr, yr);
    dem_destroy(a);
    a = block(ids);
    dem_cycle(a, 300);
    dem_particle pm;
    dem_particle_get(a, ids[NP - 1], &pm);
    CHECK(dem_static_solve(a, &o, &rep) == DOLINE_OK);
    positions(a, NP, ids, xa, ya);
    rel = field_diff(NP, x0, y0, xa, ya, x0, y0, xr, yr, &umax);
    printf("from a moving state (top speed %.2e m/s after 300 steps): static equilibrium differs "
           "from the one from rest by %.2e of the max displacement (%d static steps, ratio %.2e)\n",
           hypot(pm.vx, pm.vy), rel, rep.iterations, rep.ratio_after);
    CHECK(rel <= 1e-5);
    dem_destroy(a);
  }

  /* e) the block on a frictional floor wall instead of fixed particles (bottom row overlapping
   * the wall by 1e-6 m): wall springs in the static system, against the dynamics */
  {
    static int idw[NP];
    dem_sim *w[2];
    for (int k = 0; k < 2; k++) {
      dem_create(&w[k]);
      int mat = util_material(w[k]);
      util_lattice(w[k], mat, NX, NY, 0.3, 1e-4, 0.2, 0.0, 0.3 - 1e-6, idw);
      for (int c = 0; c < NX; c++) /* bottom row: radius 0.3 m, 1e-6 m into the floor */
        dem_particle_set_radius(w[k], idw[c], 0.3);
      dem_set_gap(w[k], 1e-4 + 0.12 + 1e-6);
      dem_bonds_install(w[k], -1.0, NULL);
      dem_wall fl = {-5.0, 0.0, 30.0, 0.0, 0, 0, 5e9, 0, 2.5, 0.5};
      dem_wall_add(w[k], &fl, NULL);
      dem_set_gravity(w[k], 0.0, -9.81);
      dem_set_damping(w[k], 0.7);
      dem_set_threads(w[k], 2);
    }
    positions(w[0], NP, idw, x0, y0);
    CHECK(dem_static_solve(w[0], &o, &rep) == DOLINE_OK);
    printf("floor wall: %d wall contacts, %d bonds; static steps %d, ratio %.2e, slipping after %d\n",
           rep.nwall, rep.nbonds, rep.iterations, rep.ratio_after, rep.nslip);
    CHECK(rep.nwall == NX && rep.nregularised == 0 && rep.nfloating == 0);
    positions(w[0], NP, idw, xa, ya);
    CHECK(dem_cycle_to_equilibrium(w[1], 1e-7, 5000000, &ratio) == DOLINE_OK);
    positions(w[1], NP, idw, xb, yb);
    rel = field_diff(NP, x0, y0, xa, ya, x0, y0, xb, yb, &umax);
    printf("floor wall: static vs dynamic relaxation (ratio %.1e, %lld steps): %.3e of the max "
           "displacement %.4e m\n", ratio, (long long)dem_step(w[1]), rel, umax);
    CHECK(rel <= 0.01);
    dem_destroy(w[0]);
    dem_destroy(w[1]);
  }

  /* c) solver = static+dynamic: the predictor, then the dynamics to the ratio */
  a = block(ids);
  rc = dem_static_equilibrate(a, NULL, 1e-7, 100000, &rep);
  printf("static+dynamic: %d static steps (ratio %.2e), then %lld dynamic steps to %.2e\n",
         rep.iterations, rep.ratio_after, (long long)rep.dyn_steps, rep.dyn_ratio);
  CHECK(rc == DOLINE_OK && rep.dyn_ratio <= 1e-7 && rep.dyn_steps <= 10);
  dem_destroy(a);

  /* the case-file switch: the three solvers reach the same state */
  {
    static double xs[3][NP], ys[3][NP];
    for (int k = 0; k < 3; k++) {
      dem_solver sv;
      static const char *word[3] = {"dynamic", "Static", "static+dynamic"};
      CHECK(dem_solver_parse(word[k], &sv) == DOLINE_OK && (int)sv == k);
      a = block(ids);
      positions(a, NP, ids, x0, y0);
      rc = dem_equilibrate(a, sv, NULL, 1e-6, 2000000, &rep);
      printf("solver = %s: rc %d, %d static steps, %lld dynamic steps, ratio %.2e\n",
             dem_solver_name(sv), rc, rep.iterations, (long long)rep.dyn_steps, rep.dyn_ratio);
      CHECK(rc == DOLINE_OK && rep.dyn_ratio <= 1e-6);
      positions(a, NP, ids, xs[k], ys[k]);
      dem_destroy(a);
    }
    for (int k = 1; k < 3; k++) {
      rel = field_diff(NP, x0, y0, xs[k], ys[k], x0, y0, xs[0], ys[0], &umax);
      CHECK(rel <= 0.01);
    }
    dem_solver sv;
    CHECK(dem_solver_parse("implicit", &sv) == DOLINE_EINVAL);
  }
  return check_report("test_static_gravity");
}
