/* Lame and Kirsch references: boundary conditions, far field, equilibrium,
 * compatibility, the K0 = 1 reduction of Kirsch to Lame, and the DESIGN.md section 8
 * benchmark number Uy(0) = -0.218 mm. */
#include "check.h"
#include "fieldcheck.h"

#include "doline/bem_analytic.h"
#include "doline/error.h"

#include <stdio.h>

typedef struct lame_ctx {
  double E, nu, a, p;
} lame_ctx;

static int lame_fn(void *ctx, double x, double y, bem_analytic_field *o)
{
  lame_ctx *c = ctx;
  return bem_analytic_lame(c->E, c->nu, c->a, c->p, x, y, o);
}

static int kirsch_fn(void *ctx, double x, double y, bem_analytic_field *o)
{
  return bem_analytic_kirsch(ctx, x, y, o);
}

/* Field points around a hole of radius a: r in [1.2 a, 4 a], 16 directions. */
#define NPT 48
static void points(double a, double *px, double *py)
{
  for (int i = 0; i < NPT; i++) {
    double r = a * (1.2 + 2.8 * (i % 3) / 2.0), t = 2 * M_PI * (i + 0.3) / NPT;
    px[i] = r * cos(t);
    py[i] = r * sin(t);
  }
}

static void test_lame(void)
{
  lame_ctx c = {5e9, 0.39, 5.0, 1e6};
  double G = c.E / (2 * (1 + c.nu));
  bem_analytic_field f;
  /* wall: sigma_rr = -p (the pressure), sigma_rt = 0, ur = p a / (2 G) */
  double worst_bc = 0;
  for (int i = 0; i < 32; i++) {
    double t = 2 * M_PI * i / 32, n1 = cos(t), n2 = sin(t);
    CHECK(bem_analytic_lame(c.E, c.nu, c.a, c.p, c.a * n1, c.a * n2, &f) == DOLINE_OK);
    double tx, ty;
    field_traction(&f, n1, n2, &tx, &ty);
    /* traction on the hole side (normal -e_r) must be the pressure pushing outward */
    worst_bc = fmax(worst_bc, hypot(-tx - c.p * n1, -ty - c.p * n2));
    CHECK_REL(f.ux * n1 + f.uy * n2, c.p * c.a / (2 * G), 1e-12);
  }
  CHECK(worst_bc <= 1e-9 * c.p);
  CHECK(bem_analytic_lame(c.E, c.nu, c.a, c.p, 1e4 * c.a, 0, &f) == DOLINE_OK);
  CHECK(fabs(f.sxx) + fabs(f.syy) <= 2.1e-8 * c.p); /* p a^2/r^2 = 1e-8 p */
  CHECK(bem_analytic_lame(c.E, c.nu, c.a, c.p, 0.5 * c.a, 0, &f) == DOLINE_ERANGE);

  double px[NPT], py[NPT], ediv = 0, ehk = 0;
  points(c.a, px, py);
  for (int i = 0; i < NPT; i++) {
    double rx = 0, ry = 0, sx = 0, sy = 0, sxy = 0;
    CHECK(field_div(lame_fn, &c, px[i], py[i], 1e-2, 0, &rx, &ry) == 0);
    ediv = fmax(ediv, hypot(rx, ry));
    CHECK(field_hooke(lame_fn, &c, px[i], py[i], 1e-2, c.E, c.nu, &sx, &sy, &sxy) == 0);
    CHECK(bem_analytic_lame(c.E, c.nu, c.a, c.p, px[i], py[i], &f) == DOLINE_OK);
    ehk = fmax(ehk, fmax(fabs(sx - f.sxx), fmax(fabs(sy - f.syy), fabs(sxy - f.sxy))));
  }
  printf("lame: wall traction err %.2e Pa, max |div s| %.2e Pa/m, max |Hooke(grad u) - s| %.2e Pa\n",
         worst_bc, ediv, ehk);
  /* 4th-order differences with d = 1 cm at r >= 6 m: truncation ~ p (d/r)^4 / r ~ 1e-8 p/m;
   * rounding ~ 1e-16 p / d = 1e-14 p/m. 1e-6 p/m (and 1e-6 p) leaves two decades. */
  CHECK(ediv <= 1e-6 * c.p);
  CHECK(ehk <= 1e-6 * c.p);
}

static void test_kirsch(void)
{
  bem_analytic_params p;
  bem_analytic_params_default(&p);
  double a = p.radius, P = -p.rho * p.g * p.depth; /* far-field vertical, compression < 0 */
  bem_analytic_field f;

  /* DESIGN.md section 8: the excavation-induced Uy 35 m above the centre is -0.218 mm */
  CHECK(bem_analytic_kirsch(&p, 0, p.depth, &f) == DOLINE_OK);
  printf("kirsch: Uy(0, +h) = %.6e m, Ux = %.3e m\n", f.uy, f.ux);
  CHECK_REL(f.uy, -0.218e-3, 0.01);
  CHECK(fabs(f.ux) <= 1e-15);
  double xs[5] = {-40, -10, 0, 10, 40}, ux[5], uy[5];
  CHECK(bem_analytic_kirsch_surface(&p, 5, xs, ux, uy) == DOLINE_OK);
  /* exact identities hold to rounding: 1e-16 m is 1e-12 of the 0.2 mm scale */
  CHECK_NEAR(uy[2], f.uy, 1e-16);
  CHECK_NEAR(uy[0], uy[4], 1e-16); /* symmetric profile, antisymmetric ux */
  CHECK_NEAR(ux[1], -ux[3], 1e-16);
  CHECK(ux[3] < 0 && uy[3] < 0 && uy[3] > uy[2]); /* ground moves down and towards the axis */
  double dux[5], duy[5], xp, xm, up[2], um[2];
  CHECK(bem_analytic_kirsch_surface_diff(&p, 5, xs, 2.0, dux, duy) == DOLINE_OK);
  for (int i = 0; i < 5; i++) {
    xp = xs[i] + 1;
    xm = xs[i] - 1;
    CHECK(bem_analytic_kirsch_surface(&p, 1, &xp, &up[0], &up[1]) == DOLINE_OK);
    CHECK(bem_analytic_kirsch_surface(&p, 1, &xm, &um[0], &um[1]) == DOLINE_OK);
    CHECK_NEAR(dux[i], up[0] - um[0], 1e-16);
    CHECK_NEAR(duy[i], up[1] - um[1], 1e-16);
  }

  /* traction-free wall (total stress) */
  double worst_bc = 0;
  for (int i = 0; i < 64; i++) {
    double t = 2 * M_PI * (i + 0.1) / 64, n1 = cos(t), n2 = sin(t), tx, ty;
    CHECK(bem_analytic_kirsch(&p, a * n1, a * n2, &f) == DOLINE_OK);
    field_traction(&f, n1, n2, &tx, &ty);
    worst_bc = fmax(worst_bc, hypot(tx, ty));
  }
  printf("kirsch: wall traction max %.2e Pa (|P| = %.4g Pa)\n", worst_bc, fabs(P));
  CHECK(worst_bc <= 1e-9 * fabs(P));
  /* far field at r = 1000 a: the perturbation is at most 3 |P| a^2/r^2 = 3e-6 |P| */
  for (int i = 0; i < 8; i++) {
    double t = 2 * M_PI * (i + 0.2) / 8;
    CHECK(bem_analytic_kirsch(&p, 1e3 * a * cos(t), 1e3 * a * sin(t), &f) == DOLINE_OK);
    CHECK_NEAR(f.syy, P, 4e-6 * fabs(P));
    CHECK_NEAR(f.sxx, p.K0 * P, 4e-6 * fabs(P));
    CHECK_NEAR(f.sxy, 0, 4e-6 * fabs(P));
  }
  /* classical wall hoop stresses: sidewall (3 - K) P, crown (3 K - 1) P */
  CHECK(bem_analytic_kirsch(&p, a, 0, &f) == DOLINE_OK);
  CHECK_REL(f.syy, (3 - p.K0) * P, 1e-12);
  CHECK(bem_analytic_kirsch(&p, 0, a, &f) == DOLINE_OK);
  CHECK_REL(f.sxx, (3 * p.K0 - 1) * P, 1e-12);

  /* equilibrium and compatibility: Hooke(grad u) is the induced stress, total - far field */
  double px[NPT], py[NPT], ediv = 0, ehk = 0;
  points(a, px, py);
  for (int i = 0; i < NPT; i++) {
    double rx = 0, ry = 0, sx = 0, sy = 0, sxy = 0;
    CHECK(field_div(kirsch_fn, &p, px[i], py[i], 1e-2, 0, &rx, &ry) == 0);
    ediv = fmax(ediv, hypot(rx, ry));
    CHECK(field_hooke(kirsch_fn, &p, px[i], py[i], 1e-2, p.E, p.nu, &sx, &sy, &sxy) == 0);
    CHECK(bem_analytic_kirsch(&p, px[i], py[i], &f) == DOLINE_OK);
    ehk = fmax(ehk, fmax(fabs(sx - (f.sxx - p.K0 * P)),
                         fmax(fabs(sy - (f.syy - P)), fabs(sxy - f.sxy))));
  }
  printf("kirsch: max |div s| %.2e Pa/m, max |Hooke(grad u) - (s - s_far)| %.2e Pa\n", ediv, ehk);
  /* same error budget as Lame (d = 1 cm, r >= 6 m, 4th order): 1e-6 |P| */
  CHECK(ediv <= 1e-6 * fabs(P));
  CHECK(ehk <= 1e-6 * fabs(P));

  /* K0 = 1: the induced field is Lame's with the wall pressure P (a suction) */
  bem_analytic_params q = p;
  q.K0 = 1;
  double ek = 0;
  for (int i = 0; i < NPT; i++) {
    bem_analytic_field k, l;
    CHECK(bem_analytic_kirsch(&q, px[i], py[i], &k) == DOLINE_OK);
    CHECK(bem_analytic_lame(p.E, p.nu, a, P, px[i], py[i], &l) == DOLINE_OK);
    ek = fmax(ek, fabs(k.ux - l.ux) + fabs(k.uy - l.uy));
    CHECK_NEAR(k.sxx - P, l.sxx, 1e-9 * fabs(P));
    CHECK_NEAR(k.syy - P, l.syy, 1e-9 * fabs(P));
    CHECK_NEAR(k.sxy, l.sxy, 1e-9 * fabs(P));
  }
  CHECK(ek <= 1e-16);
  CHECK(bem_analytic_kirsch(&p, 0, 0.9 * a, &f) == DOLINE_ERANGE);
}

int main(void)
{
  test_lame();
  test_kirsch();
  return check_report("test_lame_kirsch");
}
