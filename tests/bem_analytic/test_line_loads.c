/* Line loads: Kelvin (full plane), Flamant (on the surface of a half-plane), Melan
 * (inside a half-plane). Resultants over arcs, free surfaces, compatibility of the
 * displacement with the stress, the surface displacement laws of Flamant (paper B5-B6,
 * Timoshenko & Goodier 1970 section 36), and the Kelvin singularity of Melan's solution. */
#include "check.h"
#include "fieldcheck.h"

#include "doline/bem_analytic.h"
#include "doline/error.h"

#include <stdio.h>

static const double E = 5e9, NU = 0.39;

typedef struct load_ctx {
  int kind; /* 0 Kelvin, 1 Flamant, 2 Melan */
  double c, fx, fy, xref, yref;
} load_ctx;

static int load_fn(void *ctx, double x, double y, bem_analytic_field *o)
{
  load_ctx *l = ctx;
  switch (l->kind) {
  case 0:
    return bem_analytic_kelvin(E, NU, l->fx, l->fy, x, y, l->xref, l->yref, o);
  case 1:
    return bem_analytic_flamant(E, NU, l->fx, l->fy, x, y, l->xref, l->yref, o);
  default:
    return bem_analytic_melan(E, NU, l->c, l->fx, l->fy, x, y, l->xref, l->yref, o);
  }
}

/* max |Hooke(grad u) - sigma| and max |div sigma| over points at distance 2..20 m from
 * the load point (xc, yc) below the surface. */
static void field_checks(load_ctx *l, double xc, double yc, double *ehk, double *ediv)
{
  *ehk = *ediv = 0;
  for (int i = 0; i < 24; i++) {
    double R = 2 + 9 * (i % 3), t = -M_PI * (i + 0.5) / 24; /* lower half around the load */
    double x = xc + R * cos(t), y = yc + R * sin(t);
    if (y > -0.5)
      continue;
    bem_analytic_field f;
    double sx = 0, sy = 0, sxy = 0, rx = 0, ry = 0;
    CHECK(load_fn(l, x, y, &f) == DOLINE_OK);
    CHECK(field_hooke(load_fn, l, x, y, 1e-3, E, NU, &sx, &sy, &sxy) == 0);
    CHECK(field_div(load_fn, l, x, y, 1e-3, 0, &rx, &ry) == 0);
    *ehk = fmax(*ehk, fmax(fabs(sx - f.sxx), fmax(fabs(sy - f.syy), fabs(sxy - f.sxy))));
    *ediv = fmax(*ediv, hypot(rx, ry));
  }
}

static void test_kelvin(void)
{
  load_ctx l = {0, 0, 3e5, -1e6, 50, -20};
  double fx = 0, fy = 0, ehk, ediv;
  /* the material inside a circle around the load: F + integral sigma.n_out = 0 */
  CHECK(field_arc_resultant(load_fn, &l, 0, 0, 3.0, 0, 2 * M_PI, 400, &fx, &fy) == 0);
  CHECK_NEAR(fx, -l.fx, 1e-9 * hypot(l.fx, l.fy));
  CHECK_NEAR(fy, -l.fy, 1e-9 * hypot(l.fx, l.fy));
  field_checks(&l, 0, 0, &ehk, &ediv);
  printf("kelvin: resultant (%.6g, %.6g) N/m, Hooke err %.2e Pa, div %.2e Pa/m\n", fx, fy, ehk,
         ediv);
  /* stresses are F/(2 pi R) ~ 1e4..1e5 Pa; 4th-order steps of 1 mm at R >= 2 m: truncation
   * ~ s (d/R)^4 ~ 1e-8 Pa; rounding of u (1e-16 * 1e-4 m) / d times 2G ~ 1e-3 Pa */
  CHECK(ehk <= 1e-1);
  CHECK(ediv <= 1e-1);
  bem_analytic_field f;
  CHECK(load_fn(&l, l.xref, l.yref, &f) == DOLINE_OK);
  CHECK(f.ux == 0 && f.uy == 0);
}

static void test_flamant(void)
{
  double P = 1e6; /* downward line load, N/m */
  load_ctx l = {1, 0, 0, -P, 0, -100};
  double G = E / (2 * (1 + NU)), fx = 0, fy = 0, ehk, ediv;
  /* half-disc under the load: F + integral over the semicircle of sigma.n_out = 0 */
  for (int s = 0; s < 2; s++) {
    l.fx = s ? 4e5 : 0;
    CHECK(field_arc_resultant(load_fn, &l, 0, 0, 7.0, -M_PI, 0, 400, &fx, &fy) == 0);
    printf("flamant: semicircle resultant (%.9g, %.9g) N/m for load (%g, %g)\n", fx, fy, l.fx,
           l.fy);
    CHECK_NEAR(fx, -l.fx, 1e-8 * P);
    CHECK_NEAR(fy, -l.fy, 1e-8 * P);
    field_checks(&l, 0, 0, &ehk, &ediv);
    printf("flamant: Hooke err %.2e Pa, div %.2e Pa/m\n", ehk, ediv);
    CHECK(ehk <= 1e-1); /* stresses ~ P/(pi R) ~ 1e4..1e5 Pa, same budget as Kelvin */
    CHECK(ediv <= 1e-1);
    /* free surface away from the load */
    for (int i = 1; i <= 10; i++) {
      bem_analytic_field f;
      CHECK(load_fn(&l, (i % 2 ? 1 : -1) * 3.0 * i, 0, &f) == DOLINE_OK);
      CHECK_NEAR(f.syy, 0, 1e-10 * P);
      CHECK_NEAR(f.sxy, 0, 1e-10 * P);
    }
  }
  l.fx = 0;
  /* Boussinesq-Flamant radial field, Timoshenko & Goodier section 33:
   * srr = -2 P cos(t)/(pi r), t from the downward vertical, stt = srt = 0 */
  {
    bem_analytic_field f;
    double x = 3, y = -4, r = 5, c = 4.0 / 5, nx = x / r, ny = y / r;
    CHECK(load_fn(&l, x, y, &f) == DOLINE_OK);
    double srr = f.sxx * nx * nx + f.syy * ny * ny + 2 * f.sxy * nx * ny;
    double stt = f.sxx * ny * ny + f.syy * nx * nx - 2 * f.sxy * nx * ny;
    CHECK_REL(srr, -2 * P * c / (M_PI * r), 1e-12);
    CHECK_NEAR(stt, 0, 1e-10 * P);
  }
  /* surface displacements (paper B6; T & G section 36): for x1, x2 on the same side
   * uy(x1) - uy(x2) = (1 - nu) P/(pi G) ln(x1/x2); ux jumps by (1 - 2 nu) P/(2 G) */
  bem_analytic_field a, b, c, d;
  CHECK(load_fn(&l, 10, 0, &a) == DOLINE_OK);
  CHECK(load_fn(&l, 40, 0, &b) == DOLINE_OK);
  CHECK(load_fn(&l, -10, 0, &c) == DOLINE_OK);
  CHECK(load_fn(&l, -40, 0, &d) == DOLINE_OK);
  double want = (1 - NU) * P / (M_PI * G) * log(10.0 / 40.0);
  printf("flamant: uy(10) - uy(40) = %.6e m (B6: %.6e), ux(-10) - ux(10) = %.6e m\n",
         a.uy - b.uy, want, c.ux - a.ux);
  CHECK_REL(a.uy - b.uy, want, 1e-12);
  CHECK_REL(c.uy - d.uy, want, 1e-12);
  CHECK_REL(c.ux - a.ux, (1 - 2 * NU) * P / (2 * G), 1e-12);
  CHECK_NEAR(a.ux, b.ux, 1e-16);
  CHECK(load_fn(&l, 0, -100, &a) == DOLINE_OK);
  CHECK(a.ux == 0 && a.uy == 0); /* relative to the reference point */
  CHECK(bem_analytic_flamant(E, NU, 0, -P, 1, 1, 0, -1, &a) == DOLINE_ERANGE);
}

static void test_melan(void)
{
  double c = 20, F = 1.6e6;
  load_ctx l = {2, c, 0, F, 0, -200};
  double fx = 0, fy = 0, ehk, ediv;
  for (int s = 0; s < 2; s++) {
    l.fx = s ? -7e5 : 0;
    /* circle around the load inside the body */
    CHECK(field_arc_resultant(load_fn, &l, 0, -c, 8.0, 0, 2 * M_PI, 400, &fx, &fy) == 0);
    printf("melan: circle resultant (%.9g, %.9g) N/m for load (%g, %g)\n", fx, fy, l.fx, l.fy);
    CHECK_NEAR(fx, -l.fx, 1e-8 * F);
    CHECK_NEAR(fy, -l.fy, 1e-8 * F);
    /* the whole half-plane: a big semicircle around the surface point above the load
     * carries the load too */
    CHECK(field_arc_resultant(load_fn, &l, 0, 0, 400.0, -M_PI, 0, 2000, &fx, &fy) == 0);
    CHECK_NEAR(fx, -l.fx, 1e-8 * F);
    CHECK_NEAR(fy, -l.fy, 1e-8 * F);
    field_checks(&l, 0, -c, &ehk, &ediv);
    printf("melan: Hooke err %.2e Pa, div %.2e Pa/m\n", ehk, ediv);
    CHECK(ehk <= 1e-1);
    CHECK(ediv <= 1e-1);
    double worst = 0;
    for (int i = -20; i <= 20; i++) {
      bem_analytic_field f;
      CHECK(load_fn(&l, 7.3 * i, 0, &f) == DOLINE_OK);
      worst = fmax(worst, fmax(fabs(f.syy), fabs(f.sxy)));
    }
    printf("melan: surface traction max %.2e Pa\n", worst);
    CHECK(worst <= 1e-10 * F);
    /* Melan - Kelvin is regular at the load: the difference of stresses at eps = 1e-3 m
     * and 1e-5 m stays O(F/c) (a missing image term would grow like 1/eps^2) */
    double dmax = 0;
    for (int k = 0; k < 8; k++) {
      double t = 2 * M_PI * (k + 0.3) / 8, e1 = 1e-3, e2 = 1e-5;
      bem_analytic_field m1, k1, m2, k2;
      CHECK(load_fn(&l, e1 * cos(t), -c + e1 * sin(t), &m1) == DOLINE_OK);
      CHECK(bem_analytic_kelvin(E, NU, l.fx, l.fy, e1 * cos(t), e1 * sin(t), 1, 0, &k1) == 0);
      CHECK(load_fn(&l, e2 * cos(t), -c + e2 * sin(t), &m2) == DOLINE_OK);
      CHECK(bem_analytic_kelvin(E, NU, l.fx, l.fy, e2 * cos(t), e2 * sin(t), 1, 0, &k2) == 0);
      double d1 = m1.syy - k1.syy, d2 = m2.syy - k2.syy;
      dmax = fmax(dmax, fabs(d1 - d2));
      CHECK(fabs(d1) <= F / c);
      CHECK(fabs(d2) <= F / c);
    }
    printf("melan: |(Melan - Kelvin)(1e-3) - (Melan - Kelvin)(1e-5)| = %.2e Pa\n", dmax);
    CHECK(dmax <= 1e-3 * F / c);
  }
  /* c -> 0 (load 1 mm deep) approaches Flamant at 10 m, to O(c/R) = 1e-4 */
  bem_analytic_field m, f;
  CHECK(bem_analytic_melan(E, NU, 1e-3, 0, -1e6, 6, -8, 0, -100, &m) == DOLINE_OK);
  CHECK(bem_analytic_flamant(E, NU, 0, -1e6, 6, -8, 0, -100, &f) == DOLINE_OK);
  CHECK_REL(m.syy, f.syy, 1e-3);
  CHECK_REL(m.sxx, f.sxx, 1e-3);
  CHECK_REL(m.uy, f.uy, 1e-3);
  CHECK(bem_analytic_melan(E, NU, c, 0, F, 0, 1, 0, -1, &m) == DOLINE_ERANGE);
}

int main(void)
{
  test_kelvin();
  test_flamant();
  test_melan();
  return check_report("test_line_loads");
}
