/* Issue 10, test 1 and the singular-system rules (doline/dem_static.h).
 *  a) A 200-particle bonded hexagonal lattice (radii 0.24-0.3 m), bottom row fixed, left
 *     side on a wall, under gravity: the CHOLMOD solution equals a dense LAPACK Cholesky
 *     solve (dposv) of the same matrix to 1e-10 relative (both backward stable: the
 *     difference is ~ cond(K) eps, with cond(K) ~ 1e5 here); again with a dense symmetric
 *     extra block on 24 dofs of 8 scattered particles (the hybrid's P^T K P hook), given as
 *     triplets and in dense form; a dense block naming a dof twice or asymmetric is refused;
 *     a dense block on translations only is stored without rotation rows and K gains exactly E.
 *  b) The clamped bonded chain of tests/dem/test_dem_chain.c under a tip load: the static
 *     tip deflection equals the closed form N P / Ks + P d^2 N (4 N^2 - 1) / (12 Kb) of the
 *     linear system to 1e-9 (exact but for round-off); the engine's solve ratio after the
 *     static step is reported; an extra spring to ground on the tip (extra block) gives
 *     P / (1/C + k) to 1e-9; an asymmetric extra block is refused.
 *  c) Floating particles and clusters are held (du = 0), a rattler touching one particle is
 *     regularised, a stack of unbonded disks (a mechanism) is found: counts and IDs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_static.h"
#include "static_util.h"

void dposv_(const char *uplo, const int *n, const int *nrhs, double *a, const int *lda, double *b,
            const int *ldb, int *info);

static dem_sim *lattice200(int *ids)
{
  dem_sim *s;
  dem_create(&s);
  int mat = util_material(s);
  const double R = 0.3, gap = 1e-4, rvar = 0.2;
  util_lattice(s, mat, 20, 10, R, gap, rvar, 1.0, 1.0, ids);
  for (int r = 0; r < 10; r += 2) /* the left column touches the wall with 1e-5 m overlap */
    dem_particle_set_radius(s, ids[r * 20], R);
  dem_set_gap(s, gap + 2 * R * rvar + 1e-6);
  int nb = 0;
  dem_bonds_install(s, -1.0, &nb);
  CHECK(nb > 500);
  for (int c = 0; c < 20; c++)
    dem_particle_fix(s, ids[c], DEM_FIX_ALL);
  dem_wall w = {1.0 - R + 1e-5, 0.0, 1.0 - R + 1e-5, 20.0, 0, 0, 5e9, 0, 2.5, 0.5};
  dem_wall_add(s, &w, NULL);
  dem_set_gravity(s, 0.0, -9.81);
  return s;
}

/* |du - K^-1 f| / |K^-1 f|, K^-1 f by LAPACK dposv on K (the dense upper triangle of the
 * system, overwritten; NULL: the assembled one), f the system's right-hand side. */
static double vs_dposv(const dem_static *st, double *K, const double *du)
{
  const int n = dem_static_ndof(st);
  double *own = K ? NULL : util_dense_k(st, 0), *b = malloc(sizeof(double) * n);
  memcpy(b, dem_static_rhs(st), sizeof(double) * n);
  int one = 1, info = 0;
  dposv_("U", &n, &one, K ? K : own, &n, b, &n, &info);
  CHECK(info == 0);
  double e2 = 0.0, n2 = 0.0;
  for (int d = 0; d < n; d++) {
    e2 += (du[d] - b[d]) * (du[d] - b[d]);
    n2 += b[d] * b[d];
  }
  free(own);
  free(b);
  return sqrt(e2 / n2);
}

/* with_extra: a dense symmetric positive semi-definite block E = M M^T (1e9 N/m scale) on
 * the 24 dofs of 8 particles spread over the lattice (the hybrid's P^T K P), given as the
 * full list of 576 triplets (1) or as the dense form of dem_static_opts (2; the same system,
 * so the same solution to round-off, and the same pattern). A dense block naming a dof
 * twice, or not symmetric, is refused (2). */
static void cholmod_vs_dense(int with_extra)
{
  int ids[200];
  dem_sim *s = lattice200(ids);
  dem_static *st;
  dem_static_create(&st);
  dem_static_opts o;
  dem_static_opts_default(&o);
  int64_t ei[576], ej[576], dd[24];
  double ev[576], M[24][24], dv[576];
  if (with_extra) {
    static const int pick[8] = {25, 47, 63, 88, 120, 141, 177, 199};
    for (int a = 0; a < 24; a++)
      for (int b = 0; b < 24; b++)
        M[a][b] = 2.0 * util_u01((uint32_t)(1000 + 24 * a + b)) - 1.0;
    for (int a = 0; a < 24; a++)
      for (int b = 0; b < 24; b++) {
        double v = 0.0;
        for (int c = 0; c < 24; c++)
          v += M[a][c] * M[b][c];
        ei[24 * a + b] = DEM_STATIC_DOF(ids[pick[a / 3]], a % 3);
        ej[24 * a + b] = DEM_STATIC_DOF(ids[pick[b / 3]], b % 3);
        ev[24 * a + b] = 1e8 * v;
        dd[a] = ei[24 * a];
        dv[a + 24 * b] = 1e8 * v;
      }
    if (with_extra == 1) {
      o.nextra = 576;
      o.extra_i = ei;
      o.extra_j = ej;
      o.extra_v = ev;
    } else {
      o.ndense = 24;
      o.dense_dofs = dd;
      o.dense_v = dv;
      /* refused: a dof twice, an asymmetric entry */
      int64_t keep = dd[5];
      dd[5] = dd[4];
      int rc = dem_static_assemble(st, s, &o);
      printf("dense block naming a dof twice: rc %d (%s)\n", rc, doline_errmsg());
      CHECK(rc == DOLINE_EINVAL);
      dd[5] = keep;
      dv[3 + 24 * 7] *= 1.001;
      rc = dem_static_assemble(st, s, &o);
      printf("asymmetric dense block: rc %d (%s)\n", rc, doline_errmsg());
      CHECK(rc == DOLINE_EINVAL);
      dv[3 + 24 * 7] = dv[7 + 24 * 3];
    }
  }
  CHECK(dem_static_assemble(st, s, &o) == DOLINE_OK);
  CHECK(dem_static_factorize(st) == DOLINE_OK);
  int n = dem_static_ndof(st);
  double *du = malloc(sizeof(double) * n);
  CHECK(dem_static_solve_rhs(st, NULL, du) == DOLINE_OK);
  const dem_static_report *r = dem_static_get_report(st);
  const double rel = vs_dposv(st, NULL, du);
  printf("lattice: %d particles, %d dofs (%d held), %d bonds, %d wall contacts, nnz %lld, "
         "factor %lld; |f| = %.4e N\n", r->nparticles, n, r->nheld_dof, r->nbonds, r->nwall,
         (long long)r->nnz, (long long)r->nnz_factor, r->fnorm);
  printf("CHOLMOD vs dense dposv%s: |du_chol - du_dense| / |du_dense| = %.2e; CHOLMOD residual "
         "|K du - f| / |f| = %.2e\n", with_extra == 1 ? " (with a 24-dof extra block as triplets)" :
         with_extra == 2 ? " (with the 24-dof extra block in dense form)" : "", rel, r->residual);
  CHECK(rel <= 1e-10);
  CHECK(r->residual <= 1e-12);
  CHECK(r->nwall == 5 && r->nfloating == 0 && r->nregularised == 0 && r->nmechanism == 0);
  CHECK(r->nheld_dof == 60);
  CHECK(r->nnz == (with_extra ? 6069 + 9 * 28 : 6069)); /* 28 new 3x3 blocks among 8 particles */
  free(du);
  dem_static_destroy(st);
  dem_destroy(s);
}

/* A dense block on translations only (ux, uy of the same 8 particles: the hybrid's far field),
 * which the pattern stores as 2 x 2 blocks (no rotation rows): K with it minus K without it
 * is E at E's dofs to round-off and zero elsewhere, the pattern grows by 4 entries per new
 * particle pair, and the solution equals dposv on the same matrix. (Held dofs are identity
 * rows scaled by the median diagonal, which E moves: they are left out of the difference.) */
static void translational_block(void)
{
  static const int pick[8] = {25, 47, 63, 88, 120, 141, 177, 199};
  int ids[200];
  dem_sim *s = lattice200(ids);
  dem_static *st;
  dem_static_create(&st);
  dem_static_opts o;
  dem_static_opts_default(&o);
  CHECK(dem_static_assemble(st, s, &o) == DOLINE_OK);
  const int n = dem_static_ndof(st);
  const int64_t nnz0 = dem_static_get_report(st)->nnz;
  double *K0 = util_dense_k(st, 0);
  int64_t dd[16];
  double M[16][16], dv[256];
  for (int a = 0; a < 16; a++) {
    dd[a] = DEM_STATIC_DOF(ids[pick[a / 2]], a % 2);
    for (int b = 0; b < 16; b++)
      M[a][b] = 2.0 * util_u01((uint32_t)(5000 + 16 * a + b)) - 1.0;
  }
  double emax = 0.0;
  for (int a = 0; a < 16; a++)
    for (int b = 0; b < 16; b++) {
      double x = 0.0;
      for (int c = 0; c < 16; c++)
        x += M[a][c] * M[b][c];
      dv[a + 16 * b] = 1e8 * x;
      emax = fmax(emax, fabs(dv[a + 16 * b]));
    }
  o.ndense = 16;
  o.dense_dofs = dd;
  o.dense_v = dv;
  CHECK(dem_static_assemble(st, s, &o) == DOLINE_OK);
  CHECK(dem_static_ndof(st) == n);
  double *K1 = util_dense_k(st, 0);
  /* system dof of each block dof: particle order of the assembly */
  int sys[16];
  const int *sid = dem_static_ids(st);
  for (int a = 0; a < 16; a++) {
    sys[a] = -1;
    for (int k = 0; k < n / 3; k++)
      if (sid[k] == dd[a] / 3)
        sys[a] = 3 * k + (int)(dd[a] % 3);
    CHECK(sys[a] >= 0);
  }
  for (int a = 0; a < 16; a++)
    for (int b = 0; b < 16; b++)
      if (sys[a] <= sys[b])
        K0[sys[a] + (size_t)sys[b] * n] += dv[a + 16 * b];
  const unsigned char *held = dem_static_held(st);
  double worst = 0.0;
  for (int c = 0; c < n; c++)
    for (int q = 0; q <= c; q++)
      if (!held[q] && !held[c])
        worst = fmax(worst, fabs(K1[q + (size_t)c * n] - K0[q + (size_t)c * n]));
  const dem_static_report *r = dem_static_get_report(st);
  CHECK(dem_static_factorize(st) == DOLINE_OK);
  double *du = malloc(sizeof(double) * n);
  CHECK(dem_static_solve_rhs(st, NULL, du) == DOLINE_OK);
  const double rel = vs_dposv(st, K1, du);
  printf("translational dense block (16 dofs): nnz %lld -> %lld (+%lld), |K_with - K_without - E| %.2e "
         "of max |E| %.3g; CHOLMOD vs dposv %.2e, residual %.2e\n", (long long)nnz0, (long long)r->nnz,
         (long long)(r->nnz - nnz0), worst / emax, emax, rel, r->residual);
  CHECK(r->nnz == nnz0 + 4 * 28); /* 28 new particle pairs, each ux, uy x ux, uy */
  CHECK(worst <= 1e-12 * emax);
  CHECK(rel <= 1e-10);
  CHECK(r->residual <= 1e-12);
  free(K0);
  free(K1);
  free(du);
  dem_static_destroy(st);
  dem_destroy(s);
}

static double chain_tip(int N, double kextra, int asym, int iters, int *rc_out, double *ratio1)
{
  const double R = 0.5, g = 1e-4, d = 2 * R + g, P = 1e3;
  dem_sim *s;
  dem_create(&s);
  dem_material m;
  dem_material_default(&m);
  m.emod = 1e9;
  m.pb_emod = 1e9;
  m.pb_ten = m.pb_coh = 1e15;
  m.damp_n = 0.0;
  int mat, id0 = 0, tip = 0;
  dem_material_add(s, &m, &mat);
  dem_set_gap(s, 2 * g);
  dem_set_damping(s, 0.7);
  for (int k = 0; k <= N; k++)
    dem_particle_add(s, k * d, 0.0, R, mat, k == 0 ? &id0 : &tip);
  dem_particle_fix(s, id0, DEM_FIX_ALL);
  dem_bonds_install(s, -1.0, NULL);
  dem_particle_apply(s, tip, 0.0, P, 0.0);
  dem_static_opts o;
  dem_static_opts_default(&o);
  o.iterations = iters;
  int64_t ei[2] = {DEM_STATIC_DOF(tip, 1), DEM_STATIC_DOF(tip, 1)};
  int64_t ej[2] = {DEM_STATIC_DOF(tip, 1), DEM_STATIC_DOF(tip - 1, 1)};
  double ev[2] = {kextra, 1.0};
  if (kextra > 0.0) {
    o.nextra = asym ? 2 : 1;
    o.extra_i = ei;
    o.extra_j = ej;
    o.extra_v = ev;
  }
  dem_static_report rep;
  *rc_out = dem_static_solve(s, &o, &rep);
  dem_particle pt;
  dem_particle_get(s, tip, &pt);
  if (ratio1) {
    *ratio1 = rep.ratio_after;
    dem_cycle(s, 1);
    printf("chain N %d, %d static steps: solve ratio after the first %.2e, after the last %.2e "
           "(own), %.2e (engine, one step); assembly %.1e s, factorisation %.1e s\n", N,
           rep.iterations, rep.ratio_first, rep.ratio_after, dem_solve_ratio(s), rep.t_assemble,
           rep.t_factorize);
  }
  dem_destroy(s);
  return pt.y;
}

static void chain_closed_form(void)
{
  const int N = 10;
  const double R = 0.5, g = 1e-4, d = 2 * R + g, P = 1e3, EB = 1e9;
  double kbn = EB / (2 * R), ab = 2 * R, ib = 2 * R * R * R / 3;
  double Ks = kbn * ab / 2.5, Kb = kbn * ib;
  double want = N * P / Ks + P * d * d * N * (4.0 * N * N - 1.0) / (12.0 * Kb);
  int rc = 0;
  double ratio = 0.0;
  /* one static step is the linear solution; the default (up to 3 steps, re-linearised)
   * is the engine's nonlinear equilibrium, which differs by ~rotation^2 (~1e-7 here) */
  double y = chain_tip(N, 0.0, 0, 1, &rc, NULL);
  CHECK(rc == DOLINE_OK);
  printf("chain N %d: static tip deflection %.12e m, closed form %.12e m (rel %.1e)\n", N, y,
         want, fabs(y - want) / want);
  CHECK_REL(y, want, 1e-9);
  double y3 = chain_tip(N, 0.0, 0, 0, &rc, &ratio);
  CHECK(rc == DOLINE_OK);
  printf("chain N %d: re-linearised static tip deflection %.12e m (rel to linear %.1e)\n", N, y3,
         fabs(y3 - want) / want);
  CHECK(ratio <= 1e-9);
  CHECK_REL(y3, want, 1e-6);
  const double k = 3.0 * P / want; /* a spring to ground three times the chain's stiffness */
  double y2 = chain_tip(N, k, 0, 1, &rc, NULL);
  CHECK(rc == DOLINE_OK);
  CHECK_REL(y2, P / (P / want + k), 1e-9);
  y2 = chain_tip(N, k, 0, 0, &rc, NULL); /* re-linearised: extra force carried by the driver */
  CHECK(rc == DOLINE_OK);
  double want2 = P / (P / want + k);
  printf("chain + extra spring %.4e N/m on the tip: %.12e m, want %.12e m\n", k, y2, want2);
  CHECK_REL(y2, want2, 1e-6);
  chain_tip(N, k, 1, 1, &rc, NULL);
  printf("asymmetric extra block: rc %d (%s)\n", rc, doline_errmsg());
  CHECK(rc == DOLINE_EINVAL);
}

static void singular_rules(void)
{
  int ids[200];
  dem_sim *s = lattice200(ids);
  int mat = 0;
  /* floating: a lone particle and a bonded pair far away; a rattler on top of the lattice
   * touching one particle (no bond); a stack of three unbonded disks on a floor wall */
  int lone, fa, fb, rat, st1, st2, st3;
  dem_particle_add(s, 50.0, 50.0, 0.3, mat, &lone);
  dem_particle_add(s, 60.0, 50.0, 0.3, mat, &fa);
  dem_particle_add(s, 60.6001, 50.0, 0.3, mat, &fb);
  dem_particle p;
  dem_particle_get(s, ids[9 * 20 + 5], &p);
  dem_particle_add(s, p.x, p.y + p.r + 0.25 - 1e-5, 0.25, mat, &rat);
  dem_wall fl = {80.0, 0.0, 90.0, 0.0, 0, 0, 5e9, 0, 2.5, 0.5};
  dem_wall_add(s, &fl, NULL);
  dem_particle_add(s, 85.0, 0.3 - 1e-5, 0.3, mat, &st1);
  dem_particle_add(s, 85.0, 0.9 - 3e-5, 0.3, mat, &st2);
  dem_particle_add(s, 85.0, 1.5 - 5e-5, 0.3, mat, &st3);
  CHECK(dem_bond_add(s, fa, fb) == DOLINE_OK);
  double x0[3];
  dem_get_field(s, DEM_X, 3, (int[]){lone, fa, fb}, x0);
  dem_static_report r;
  int rc = dem_static_solve(s, NULL, &r);
  printf("singular rules: rc %d %s\n  floating %d (IDs", rc, rc ? doline_errmsg() : "",
         r.nfloating);
  for (int k = 0; k < r.nfloating && k < DEM_STATIC_MAX_IDS; k++)
    printf(" %d", r.floating_ids[k]);
  printf("), regularised %d (IDs", r.nregularised);
  for (int k = 0; k < r.nregularised && k < DEM_STATIC_MAX_IDS; k++)
    printf(" %d", r.regularised_ids[k]);
  printf("), mechanisms %d (IDs", r.nmechanism);
  for (int k = 0; k < r.nmechanism && k < DEM_STATIC_MAX_IDS; k++)
    printf(" %d", r.mechanism_ids[k]);
  printf("), held dofs %d, kreg %.3e N/m, du_max %.3e m, residual %.2e\n", r.nheld_dof, r.kreg,
         r.du_max, r.residual);
  CHECK(rc == DOLINE_OK);
  CHECK(r.nfloating == 3);
  int seen = 0;
  for (int k = 0; k < r.nfloating; k++)
    seen += r.floating_ids[k] == lone || r.floating_ids[k] == fa || r.floating_ids[k] == fb;
  CHECK(seen == 3);
  int rseen = 0;
  for (int k = 0; k < r.nregularised; k++)
    rseen += r.regularised_ids[k] == rat || r.regularised_ids[k] == st3;
  CHECK(rseen == 2 && r.nregularised == 2);
  double x1[3];
  dem_get_field(s, DEM_X, 3, (int[]){lone, fa, fb}, x1);
  CHECK(x1[0] == x0[0] && x1[1] == x0[1] && x1[2] == x0[2]);
  dem_particle q;
  dem_particle_get(s, rat, &q);
  printf("  rattler moved by (%.3e, %.3e) m, lattice du_max %.3e m\n", q.x - p.x,
         q.y - (p.y + p.r + 0.25 - 1e-5), r.du_max);
  /* the rattler follows the lattice; nothing runs away along a mechanism */
  CHECK(hypot(q.x - p.x, q.y - (p.y + p.r + 0.25 - 1e-5)) < 3.0 * r.du_max);
  CHECK(r.du_max < 1e-3);
  int mseen = 0;
  for (int k = 0; k < r.nmechanism && k < DEM_STATIC_MAX_IDS; k++)
    mseen += r.mechanism_ids[k] == st1 || r.mechanism_ids[k] == st2 || r.mechanism_ids[k] == st3;
  CHECK(r.nmechanism >= 1 && mseen == r.nmechanism);
  dem_destroy(s);
}

int main(void)
{
  cholmod_vs_dense(0);
  cholmod_vs_dense(1);
  cholmod_vs_dense(2);
  translational_block();
  chain_closed_form();
  singular_rules();
  return check_report("test_static_cholmod");
}
