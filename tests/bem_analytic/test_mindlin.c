/* Mindlin's gravity-loaded tunnel in a half-plane (Verruijt & Booker complex-variable
 * solution): free tunnel wall and ground surface, series convergence, equilibrium with
 * gravity, displacement-stress compatibility, the fixed point, symmetry, the Flamant-Melan
 * far field (paper B6) and the deep-tunnel limit (Kirsch). */
#include "check.h"
#include "fieldcheck.h"

#include "doline/bem_analytic.h"
#include "doline/error.h"

#include <stdio.h>

static int mindlin_fn(void *ctx, double x, double y, bem_analytic_field *o)
{
  return bem_analytic_mindlin_eval(ctx, x, y, o);
}

static double max_wall_traction(const bem_analytic_mindlin *m, const bem_analytic_params *p)
{
  double worst = 0;
  for (int i = 0; i < 128; i++) {
    double t = 2 * M_PI * (i + 0.37) / 128, n1 = cos(t), n2 = sin(t), tx, ty;
    bem_analytic_field f;
    CHECK(bem_analytic_mindlin_eval(m, p->radius * n1, -p->depth + p->radius * n2, &f) == 0);
    field_traction(&f, n1, n2, &tx, &ty);
    worst = fmax(worst, hypot(tx, ty));
  }
  return worst;
}

static double max_surface_traction(const bem_analytic_mindlin *m)
{
  double worst = 0;
  for (int i = -100; i <= 100; i++) {
    double x = 10.0 * i + 0.3;
    bem_analytic_field f;
    CHECK(bem_analytic_mindlin_eval(m, x, 0, &f) == 0);
    worst = fmax(worst, hypot(f.syy, f.sxy));
  }
  return worst;
}

/* The benchmark with Mindlin's three gravity cases and the paper's K0. */
static void test_boundaries(void)
{
  bem_analytic_params p;
  bem_analytic_params_default(&p);
  double S = p.rho * p.g * p.depth;
  const double K0s[4] = {0.26, 1.0, 0.39 / (1 - 0.39), 0.0};
  for (int k = 0; k < 4; k++) {
    p.K0 = K0s[k];
    bem_analytic_mindlin *m = NULL;
    CHECK(bem_analytic_mindlin_create(&p, 0, &m) == DOLINE_OK);
    if (!m)
      return;
    int N = 0;
    double res = 1, coef[41];
    CHECK(bem_analytic_mindlin_info(m, &N, &res, coef) == DOLINE_OK);
    CHECK(N == 40);
    double cmax = 0;
    for (int i = 0; i <= N; i++)
      cmax = fmax(cmax, coef[i]);
    double wt = max_wall_traction(m, &p), st = max_surface_traction(m);
    printf("mindlin K0 = %.3f: bc misfit %.2e, |coef| k=1 %.2e k=10 %.2e k=20 %.2e k=40 %.2e, "
           "wall traction %.2e Pa, surface traction %.2e Pa (rho g h = %.4g Pa)\n",
           p.K0, res, coef[1], coef[10], coef[20], coef[40], wt, st, S);
    /* the series converges geometrically (~alpha^k, alpha = 0.07 here), so 40 terms are
     * at rounding level: the misfit of the traction integrals between collocation points
     * and the tractions themselves are a few 1e-15 of their scale, times the h/r ~ 7
     * amplification of the z conj(phi') term; 1e-10 leaves margin for other platforms */
    CHECK(res <= 1e-10);
    CHECK(coef[N] <= 1e-12 * cmax);
    CHECK(coef[20] <= 1e-12 * cmax);
    CHECK(wt <= 1e-9 * S);
    CHECK(st <= 1e-9 * S);
    bem_analytic_mindlin_destroy(m);
  }
}

/* Doubling the number of terms: results stable, errors falling geometrically. */
static void test_convergence(void)
{
  bem_analytic_params p;
  bem_analytic_params_default(&p);
  double v[4][4];
  /* from 6 terms: 4 misfit the boundary by more than the 1e-4 that _create accepts */
  const int Ns[4] = {6, 12, 24, 48};
  for (int k = 0; k < 4; k++) {
    bem_analytic_mindlin *m = NULL;
    CHECK(bem_analytic_mindlin_create(&p, Ns[k], &m) == DOLINE_OK);
    if (!m)
      return;
    bem_analytic_field f;
    CHECK(bem_analytic_mindlin_eval(m, 0, 0, &f) == 0);
    v[k][0] = f.uy;
    CHECK(bem_analytic_mindlin_eval(m, 20, 0, &f) == 0);
    v[k][1] = f.ux;
    CHECK(bem_analytic_mindlin_eval(m, 0, -p.depth + p.radius, &f) == 0);
    v[k][2] = f.sxx; /* crown hoop stress */
    CHECK(bem_analytic_mindlin_eval(m, p.radius, -p.depth, &f) == 0);
    v[k][3] = f.syy; /* sidewall hoop stress */
    bem_analytic_mindlin_destroy(m);
  }
  const char *name[4] = {"Uy(0)", "Ux(20)", "crown s_tt", "side s_tt"};
  for (int j = 0; j < 4; j++) {
    double e6 = fabs(v[0][j] - v[3][j]), e12 = fabs(v[1][j] - v[3][j]),
           e24 = fabs(v[2][j] - v[3][j]);
    printf("mindlin convergence %-10s N=6 %.12g, 12 %.12g, 24 %.12g, 48 %.12g "
           "(|err| vs N=48: %.2e %.2e %.2e)\n",
           name[j], v[0][j], v[1][j], v[2][j], v[3][j], e6, e12, e24);
    /* geometric convergence: the doubling from 6 to 12 gains at least a decade (alpha^6 =
     * 1.4e-7 at h/r = 7), 24 terms are at rounding level */
    CHECK(e12 <= 0.1 * e6 || e12 <= 1e-12 * fabs(v[3][j]));
    CHECK(e24 <= 1e-11 * fabs(v[3][j]));
  }
}

static void test_field_equations(void)
{
  bem_analytic_params p;
  bem_analytic_params_default(&p);
  bem_analytic_mindlin *m = NULL;
  CHECK(bem_analytic_mindlin_create(&p, 0, &m) == DOLINE_OK);
  if (!m)
    return;
  double ediv = 0, ehk = 0, rg = p.rho * p.g, S = rg * p.depth;
  int npt = 0;
  for (int i = 0; i < 40; i++) {
    double R = p.radius * (1.2 + 1.4 * (i % 4)), t = 2 * M_PI * (i + 0.5) / 40;
    double x = R * cos(t), y = -p.depth + R * sin(t);
    if (i >= 32) { /* a few near the surface and far out */
      x = 30.0 * (i - 32) - 80;
      y = -1.0 - 2 * (i % 3);
    }
    double rx = 0, ry = 0, sx = 0, sy = 0, sxy = 0;
    bem_analytic_field f, g0;
    CHECK(field_div(mindlin_fn, m, x, y, 1e-2, -rg, &rx, &ry) == 0);
    CHECK(field_hooke(mindlin_fn, m, x, y, 1e-2, p.E, p.nu, &sx, &sy, &sxy) == 0);
    CHECK(bem_analytic_mindlin_eval(m, x, y, &f) == 0);
    CHECK(bem_analytic_geostatic(&p, x, y, &g0) == 0);
    ediv = fmax(ediv, hypot(rx, ry));
    ehk = fmax(ehk, fmax(fabs(sx - (f.sxx - g0.sxx)),
                         fmax(fabs(sy - (f.syy - g0.syy)), fabs(sxy - (f.sxy - g0.sxy)))));
    npt++;
  }
  printf("mindlin: %d points, max |div s + rho g| %.2e Pa/m (rho g = %.4g), "
         "max |Hooke(grad u) - (s - s0)| %.2e Pa\n", npt, ediv, rg, ehk);
  /* 4th-order differences with d = 1 cm at >= 1 m from the wall: truncation
   * ~ S (d/1 m)^4 / 1 m ~ 1e-3 Pa/m; rounding ~ 1e-15 S / d ~ 1e-7 Pa/m.
   * 1e-6 rho g (0.02 Pa/m) and 1e-7 S (0.07 Pa) are sharp but safe. */
  CHECK(ediv <= 1e-6 * rg);
  CHECK(ehk <= 1e-7 * S);
  bem_analytic_mindlin_destroy(m);
}

/* Fixed point, the d/h = 11.43 shift, symmetry and the far field. */
static void test_displacements(void)
{
  bem_analytic_params p;
  bem_analytic_params_default(&p);
  double G = p.E / (2 * (1 + p.nu)), W = p.rho * p.g * M_PI * p.radius * p.radius;
  bem_analytic_mindlin *m4 = NULL, *m11 = NULL;
  CHECK(bem_analytic_mindlin_create(&p, 0, &m4) == DOLINE_OK);
  p.fixed_depth = 11.43 * p.depth;
  CHECK(bem_analytic_mindlin_create(&p, 0, &m11) == DOLINE_OK);
  if (!m4 || !m11)
    return;
  /* displacement checks that should hold exactly hold to rounding: 1e-15 m is 1e-11 of
   * the 0.1 mm scale of the field */
  bem_analytic_field f;
  CHECK(bem_analytic_mindlin_eval(m11, 0, -p.fixed_depth, &f) == 0);
  CHECK(fabs(f.ux) <= 1e-15 && fabs(f.uy) <= 1e-15);
  CHECK(bem_analytic_mindlin_eval(m4, 0, -4 * p.depth, &f) == 0);
  CHECK(fabs(f.ux) <= 1e-15 && fabs(f.uy) <= 1e-15);

  double xs[7] = {0, 10, 20, 40, 55, 100, 200}, ux4[7], uy4[7], ux11[7], uy11[7];
  CHECK(bem_analytic_mindlin_surface(m4, 7, xs, ux4, uy4) == DOLINE_OK);
  CHECK(bem_analytic_mindlin_surface(m11, 7, xs, ux11, uy11) == DOLINE_OK);
  printf("mindlin surface (x, Ux, Uy[d/h=4], Uy[d/h=11.43]) m:\n");
  for (int i = 0; i < 7; i++)
    printf("  %5.0f %+.6e %+.6e %+.6e\n", xs[i], ux4[i], uy4[i], uy11[i]);
  /* the fixed point only shifts Uy by a constant; Ux and differences are unaffected */
  for (int i = 1; i < 7; i++) {
    CHECK_NEAR(uy4[i] - uy11[i], uy4[0] - uy11[0], 1e-15);
    CHECK_NEAR(ux4[i], ux11[i], 1e-15);
  }
  CHECK(uy4[0] < 0);                /* subsidence above the cavity */
  CHECK(ux4[2] < 0);                /* ground moves towards the axis */
  CHECK(fabs(ux4[0]) <= 1e-15);
  double mx[2] = {-20, 20}, mux[2], muy[2];
  CHECK(bem_analytic_mindlin_surface(m4, 2, mx, mux, muy) == DOLINE_OK);
  CHECK_NEAR(mux[0], -mux[1], 1e-15);
  CHECK_NEAR(muy[0], muy[1], 1e-15);
  CHECK(bem_analytic_mindlin_eval(m4, 0, -80, &f) == 0);
  CHECK(fabs(f.ux) <= 1e-15);

  /* the paper's dU: independent of the fixed point, equal to the profile differences */
  double dxs[3] = {0, 20, 60}, d4x[3], d4y[3], d11x[3], d11y[3], up[2], um[2], vp[2], vm[2];
  CHECK(bem_analytic_mindlin_surface_diff(m4, 3, dxs, 1.0, d4x, d4y) == DOLINE_OK);
  CHECK(bem_analytic_mindlin_surface_diff(m11, 3, dxs, 1.0, d11x, d11y) == DOLINE_OK);
  for (int i = 0; i < 3; i++) {
    double xp = dxs[i] + 0.5, xm = dxs[i] - 0.5;
    CHECK(bem_analytic_mindlin_surface(m4, 1, &xp, &up[0], &up[1]) == DOLINE_OK);
    CHECK(bem_analytic_mindlin_surface(m4, 1, &xm, &um[0], &um[1]) == DOLINE_OK);
    CHECK(bem_analytic_mindlin_surface(m11, 1, &xp, &vp[0], &vp[1]) == DOLINE_OK);
    CHECK(bem_analytic_mindlin_surface(m11, 1, &xm, &vm[0], &vm[1]) == DOLINE_OK);
    CHECK_NEAR(d4y[i], up[1] - um[1], 1e-15);
    CHECK_NEAR(d4x[i], up[0] - um[0], 1e-15);
    CHECK_NEAR(d11y[i], d4y[i], 1e-15);
    CHECK_NEAR(d11y[i], vp[1] - vm[1], 1e-15);
  }
  CHECK_NEAR(d4y[0], 0, 1e-15); /* symmetric about the axis */
  CHECK(bem_analytic_mindlin_surface_diff(m4, 3, dxs, 0, d4x, d4y) == DOLINE_EINVAL);

  /* far field (paper B6 with the net upward force W of the removed weight):
   * Uy(x1) - Uy(x2) -> -(1 - nu) W/(pi G) ln(x1/x2); the remainder decays like 1/x */
  double fx[2] = {2000, 4000}, fuy[2];
  CHECK(bem_analytic_mindlin_surface(m4, 2, fx, NULL, fuy) == DOLINE_OK);
  double want = -(1 - p.nu) * W / (M_PI * G) * log(2.0);
  printf("mindlin far field: Uy(4000) - Uy(2000) = %.6e m, Flamant-Melan B6 %.6e m\n",
         fuy[1] - fuy[0], want);
  CHECK_REL(fuy[1] - fuy[0], want, 2e-3); /* observed 2e-4: O(h/x) corrections */
  bem_analytic_field k;
  CHECK(bem_analytic_kirsch(&p, 0, p.depth, &k) == 0);
  printf("mindlin Uy(0): d/h = 4 %.6e m, d/h = 11.43 %.6e m (Kirsch full plane %.6e m)\n",
         uy4[0], uy11[0], k.uy);
  CHECK(bem_analytic_mindlin_eval(m4, 0, -p.depth, &f) == DOLINE_ERANGE);
  CHECK(bem_analytic_mindlin_eval(m4, 0, 1, &f) == DOLINE_ERANGE);
  bem_analytic_mindlin_destroy(m4);
  bem_analytic_mindlin_destroy(m11);
}

/* Deep tunnel: near the wall Mindlin tends to Kirsch with P = -rho g h; the error is the
 * gravity gradient over the near field (~ 3 r/h of P) plus the free surface (~ (r/h)^2). */
static void test_deep_limit(void)
{
  double prev = 1;
  const double hr[3] = {10, 40, 160};
  for (int k = 0; k < 3; k++) {
    bem_analytic_params p;
    bem_analytic_params_default(&p);
    p.depth = hr[k] * p.radius;
    p.fixed_depth = 4 * p.depth;
    bem_analytic_mindlin *m = NULL;
    CHECK(bem_analytic_mindlin_create(&p, 0, &m) == DOLINE_OK);
    if (!m)
      return;
    double P = p.rho * p.g * p.depth, es = 0, eu = 0, uscale = 0;
    for (int i = 0; i < 64; i++) {
      double R = p.radius * (1 + (i % 4) * 2.0 / 3), t = 2 * M_PI * (i + 0.5) / 64;
      double x = R * cos(t), y = R * sin(t);
      bem_analytic_field fm, fk;
      CHECK(bem_analytic_mindlin_eval(m, x, -p.depth + y, &fm) == 0);
      CHECK(bem_analytic_kirsch(&p, x, y, &fk) == 0);
      es = fmax(es, fmax(fabs(fm.sxx - fk.sxx), fmax(fabs(fm.syy - fk.syy), fabs(fm.sxy - fk.sxy))));
    }
    /* displacement of the wall relative to the centre line: crown - invert closure and
     * sidewall convergence, which do not depend on the fixed point */
    bem_analytic_field a, b, c, d, ka, kb, kc, kd;
    CHECK(bem_analytic_mindlin_eval(m, 0, -p.depth + p.radius, &a) == 0);
    CHECK(bem_analytic_mindlin_eval(m, 0, -p.depth - p.radius, &b) == 0);
    CHECK(bem_analytic_mindlin_eval(m, p.radius, -p.depth, &c) == 0);
    CHECK(bem_analytic_mindlin_eval(m, -p.radius, -p.depth, &d) == 0);
    CHECK(bem_analytic_kirsch(&p, 0, p.radius, &ka) == 0);
    CHECK(bem_analytic_kirsch(&p, 0, -p.radius, &kb) == 0);
    CHECK(bem_analytic_kirsch(&p, p.radius, 0, &kc) == 0);
    CHECK(bem_analytic_kirsch(&p, -p.radius, 0, &kd) == 0);
    uscale = fabs(ka.uy - kb.uy);
    eu = fmax(fabs((a.uy - b.uy) - (ka.uy - kb.uy)), fabs((c.ux - d.ux) - (kc.ux - kd.ux)));
    printf("mindlin deep limit h/r = %4.0f: max stress diff within 3r %.3e P "
           "(x h/r = %.3f), closure diff %.3e of Kirsch closure\n",
           hr[k], es / P, es / P * hr[k], eu / uscale);
    CHECK(es <= 4.0 / hr[k] * P);
    /* the O(r/h) gradient part of the wall load (net weight plus an odd-in-y load) moves
     * crown and invert alike, so the closure error falls like (r/h)^2 (observed 0.68) */
    CHECK(eu <= 1.0 / (hr[k] * hr[k]) * uscale);
    CHECK(es / P < 0.5 * prev); /* falls with r/h */
    prev = es / P;
    bem_analytic_mindlin_destroy(m);
  }
}

/* Global balance: the perturbation (total minus geostatic stress) over a big half-circle
 * around the surface point above the tunnel carries the weight W of the removed material
 * that the tunnel wall load releases: integral of s'.n_out = -(0, W). Melan carries W by
 * construction, so this checks that the series remainder is self-equilibrated. */
typedef struct pert_ctx {
  const bem_analytic_mindlin *m;
  const bem_analytic_params *p;
} pert_ctx;

static int pert_fn(void *ctx, double x, double y, bem_analytic_field *o)
{
  pert_ctx *c = ctx;
  bem_analytic_field g0;
  int rc = bem_analytic_mindlin_eval(c->m, x, y, o);
  if (!rc)
    rc = bem_analytic_geostatic(c->p, x, y, &g0);
  o->sxx -= g0.sxx;
  o->syy -= g0.syy;
  o->sxy -= g0.sxy;
  return rc;
}

static void test_balance(void)
{
  bem_analytic_params p;
  bem_analytic_params_default(&p);
  bem_analytic_mindlin *m = NULL;
  CHECK(bem_analytic_mindlin_create(&p, 0, &m) == DOLINE_OK);
  if (!m)
    return;
  pert_ctx c = {m, &p};
  double W = p.rho * p.g * M_PI * p.radius * p.radius, fx = 1, fy = 1;
  for (int k = 0; k < 2; k++) {
    double R = k ? 2000 : 60;
    CHECK(field_arc_resultant(pert_fn, &c, 0, 0, R, -M_PI, 0, 4000, &fx, &fy) == 0);
    printf("mindlin balance: half-circle R = %4.0f m: (%.6g, %.6g) N/m, W = %.6g N/m\n", R, fx,
           fy, W);
    /* Simpson with 4000 panels on a smooth integrand: ~1e-10 relative */
    CHECK_NEAR(fx, 0, 1e-8 * W);
    CHECK_NEAR(fy, -W, 1e-8 * W);
  }
  bem_analytic_mindlin_destroy(m);
}

static void test_errors(void)
{
  bem_analytic_params p;
  bem_analytic_params_default(&p);
  bem_analytic_mindlin *m = NULL;
  p.depth = 4;
  CHECK(bem_analytic_mindlin_create(&p, 0, &m) == DOLINE_EINVAL && !m);
  bem_analytic_params_default(&p);
  CHECK(bem_analytic_mindlin_create(&p, 2, &m) == DOLINE_EINVAL && !m);
  p.fixed_depth = p.depth;
  CHECK(bem_analytic_mindlin_create(&p, 0, &m) == DOLINE_EINVAL && !m);
  /* a shallow tunnel (h/r = 1.01): 40 terms misfit the boundary by 5e-2 and are refused; the
   * default takes enough terms (alpha^N ~ 1e-14) to meet the free surface and the crown */
  bem_analytic_params_default(&p);
  p.radius = 5, p.depth = 5.05;
  CHECK(bem_analytic_mindlin_create(&p, 40, &m) == DOLINE_ENUMERIC && !m);
  CHECK(bem_analytic_mindlin_create(&p, 0, &m) == DOLINE_OK && m);
  if (m) {
    int nt;
    double res;
    bem_analytic_field f;
    CHECK(bem_analytic_mindlin_info(m, &nt, &res, NULL) == DOLINE_OK);
    CHECK(nt > 200 && res < 1e-4);
    /* the surface above the crown is traction-free (sigma_yy of the total field vanishes) */
    CHECK(bem_analytic_mindlin_eval(m, 0, 0, &f) == 0);
    printf("mindlin h/r 1.01: %d terms, misfit %.2g; surface syy %.3g Pa\n", nt, res, f.syy);
    CHECK_NEAR(f.syy, 0, 1e-3 * p.rho * p.g * p.depth);
    bem_analytic_mindlin_destroy(m);
    m = NULL;
  }
  bem_analytic_mindlin_destroy(NULL);
}

int main(void)
{
  test_boundaries();
  test_convergence();
  test_field_equations();
  test_displacements();
  test_deep_limit();
  test_balance();
  test_errors();
  return check_report("test_mindlin");
}
