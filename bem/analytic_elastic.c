/* Closed-form plane-strain references: Lame, Kirsch, Kelvin, Flamant, Melan.
 * Internally tension positive, which is the same as the reported "compression negative". */
#include "doline/bem_analytic.h"
#include "doline/error.h"

#include "analytic_potentials.h"

#include <math.h>

static int check_elastic(double E, double nu)
{
  if (!(E > 0) || !isfinite(E))
    return doline_error(DOLINE_EINVAL, "Young's modulus %g Pa must be > 0", E);
  if (!(nu >= 0 && nu < 0.5))
    return doline_error(DOLINE_EINVAL, "Poisson's ratio %g must be in [0, 0.5)", nu);
  return DOLINE_OK;
}

void bem_analytic_params_default(bem_analytic_params *p)
{
  p->E = 5e9;
  p->nu = 0.39;
  p->K0 = 0.26;
  p->rho = 2100.0;
  p->g = 9.81;
  p->radius = 5.0;
  p->depth = 35.0;
  p->fixed_depth = 4.0 * 35.0; /* d/h = 4, paper 2.2 */
}

void bem_analytic_params_from_benchmark(const bem_benchmark_params *b, bem_analytic_params *p)
{
  bem_analytic_params_default(p);
  p->E = b->E;
  p->nu = b->nu;
  p->K0 = b->K0;
  p->rho = b->rho;
  p->g = b->g;
  p->radius = b->radius;
  p->depth = b->depth;
  p->fixed_depth = b->dh * b->depth;
}

int bem_analytic_geostatic(const bem_analytic_params *p, double x, double y,
                           bem_analytic_field *out)
{
  (void)x;
  out->ux = out->uy = 0;
  out->syy = p->rho * p->g * y; /* y < 0 below the surface: compressive */
  out->sxx = p->K0 * out->syy;
  out->sxy = 0;
  return DOLINE_OK;
}

/* Polar (r, theta) stress and displacement components to Cartesian. */
static void polar_to_cart(double c, double s, double ur, double ut, double srr, double stt,
                          double srt, bem_analytic_field *o)
{
  o->ux = ur * c - ut * s;
  o->uy = ur * s + ut * c;
  o->sxx = srr * c * c + stt * s * s - 2 * srt * s * c;
  o->syy = srr * s * s + stt * c * c + 2 * srt * s * c;
  o->sxy = (srr - stt) * s * c + srt * (c * c - s * s);
}

int bem_analytic_lame(double E, double nu, double a, double pressure, double x, double y,
                      bem_analytic_field *out)
{
  int rc = check_elastic(E, nu);
  if (rc)
    return rc;
  if (!(a > 0))
    return doline_error(DOLINE_EINVAL, "hole radius %g m must be > 0", a);
  double r = hypot(x, y);
  if (r < a * (1 - 1e-12))
    return doline_error(DOLINE_ERANGE, "point at r = %g m is inside the hole (a = %g m)", r, a);
  double G = E / (2 * (1 + nu));
  /* Timoshenko & Goodier (1970), Theory of Elasticity, 3rd ed., section 29 (thick cylinder
   * with outer radius -> infinity): srr = -p a^2/r^2, stt = +p a^2/r^2, ur = p a^2/(2 G r).
   * The displacement is the same in plane stress and plane strain (no volume change). */
  double q = a * a / (r * r);
  polar_to_cart(x / r, y / r, pressure * r * q / (2 * G), 0, -pressure * q, pressure * q, 0, out);
  return DOLINE_OK;
}

static int check_cavity(const bem_analytic_params *p)
{
  int rc = check_elastic(p->E, p->nu);
  if (rc)
    return rc;
  if (!(p->radius > 0))
    return doline_error(DOLINE_EINVAL, "cavity radius %g m must be > 0", p->radius);
  if (!(p->depth > p->radius))
    return doline_error(DOLINE_EINVAL, "cavity depth %g m must exceed its radius %g m",
                        p->depth, p->radius);
  if (!(p->rho >= 0 && p->g >= 0 && p->K0 >= 0))
    return doline_error(DOLINE_EINVAL, "rho %g, g %g, K0 %g must be >= 0", p->rho, p->g, p->K0);
  return DOLINE_OK;
}

int bem_analytic_kirsch(const bem_analytic_params *p, double x, double y,
                        bem_analytic_field *out)
{
  int rc = check_cavity(p);
  if (rc)
    return rc;
  double a = p->radius, r = hypot(x, y);
  if (r < a * (1 - 1e-12))
    return doline_error(DOLINE_ERANGE, "point at r = %g m is inside the hole (a = %g m)", r, a);
  double G = p->E / (2 * (1 + p->nu)), nu = p->nu, K = p->K0;
  /* Brady & Brown (2006), Rock Mechanics for Underground Mining, 3rd ed., section 7.2,
   * Kirsch equations with the vertical field stress p (compression positive) and the
   * horizontal K p, theta measured from the horizontal x axis (this is also paper B1-B2):
   *   srr = p/2 [(1+K)(1 - a^2/r^2) - (1-K)(1 - 4a^2/r^2 + 3a^4/r^4) cos 2t]
   *   stt = p/2 [(1+K)(1 + a^2/r^2) + (1-K)(1 + 3a^4/r^4) cos 2t]
   *   srt = p/2 [(1-K)(1 + 2a^2/r^2 - 3a^4/r^4) sin 2t]
   *   ur  = -p a^2/(4 G r) [(1+K) - (1-K)(4(1-nu) - a^2/r^2) cos 2t]
   *   ut  = -p a^2/(4 G r) [(1-K)(2(1-2nu) + a^2/r^2) sin 2t]
   * The displacements are those induced by the excavation (plane strain). Here
   * p = rho g h > 0; stresses are negated on output (compression negative); u keeps its
   * sign (ur < 0 is towards the hole). */
  double pc = p->rho * p->g * p->depth;
  double c = x / r, s = y / r;
  double c2 = c * c - s * s, s2 = 2 * s * c;
  double q = a * a / (r * r), q2 = q * q;
  double srr = 0.5 * pc * ((1 + K) * (1 - q) - (1 - K) * (1 - 4 * q + 3 * q2) * c2);
  double stt = 0.5 * pc * ((1 + K) * (1 + q) + (1 - K) * (1 + 3 * q2) * c2);
  double srt = 0.5 * pc * ((1 - K) * (1 + 2 * q - 3 * q2) * s2);
  double f = -pc * a * a / (4 * G * r);
  double ur = f * ((1 + K) - (1 - K) * (4 * (1 - nu) - q) * c2);
  double ut = f * ((1 - K) * (2 * (1 - 2 * nu) + q) * s2);
  polar_to_cart(c, s, ur, ut, -srr, -stt, -srt, out);
  return DOLINE_OK;
}

int bem_analytic_kirsch_surface(const bem_analytic_params *p, size_t n, const double *x,
                                double *ux, double *uy)
{
  for (size_t i = 0; i < n; i++) {
    bem_analytic_field f;
    int rc = bem_analytic_kirsch(p, x[i], p->depth, &f);
    if (rc)
      return rc;
    if (ux)
      ux[i] = f.ux;
    if (uy)
      uy[i] = f.uy;
  }
  return DOLINE_OK;
}

int bem_analytic_kirsch_surface_diff(const bem_analytic_params *p, size_t n, const double *x,
                                     double dx, double *dux, double *duy)
{
  if (!(dx > 0))
    return doline_error(DOLINE_EINVAL, "sample spacing dx %g m must be > 0", dx);
  for (size_t i = 0; i < n; i++) {
    bem_analytic_field a, b;
    int rc = bem_analytic_kirsch(p, x[i] + 0.5 * dx, p->depth, &a);
    if (!rc)
      rc = bem_analytic_kirsch(p, x[i] - 0.5 * dx, p->depth, &b);
    if (rc)
      return rc;
    if (dux)
      dux[i] = a.ux - b.ux;
    if (duy)
      duy[i] = a.uy - b.uy;
  }
  return DOLINE_OK;
}

/* ---- Potentials ---------------------------------------------------------------- */

void ana_pot_stress(const ana_pot *p, double complex z, double *sxx, double *syy, double *sxy)
{
  double T = 4 * creal(p->Phi);
  double complex D = 2 * (conj(z) * p->dPhi + p->Psi);
  *sxx = 0.5 * (T - creal(D));
  *syy = 0.5 * (T + creal(D));
  *sxy = 0.5 * cimag(D);
}

double complex ana_pot_disp2G(const ana_pot *p, double kappa, double complex z)
{
  return kappa * p->phi - z * conj(p->Phi) - conj(p->psi);
}

static void pot_field(const ana_pot *p, double G, double kappa, double complex z,
                      bem_analytic_field *o)
{
  ana_pot_stress(p, z, &o->sxx, &o->syy, &o->sxy);
  double complex u = ana_pot_disp2G(p, kappa, z) / (2 * G);
  o->ux = creal(u);
  o->uy = cimag(u);
}

/* Kelvin line force F = fx + i fy at the origin of the full plane, Muskhelishvili (1953)
 * section 57: phi = A log z, psi = -kappa conj(A) log z with A = -F / (2 pi (1 + kappa)).
 * (Single-valued displacement needs psi's log coefficient -kappa conj(A); the jump of
 * phi + z conj(phi') + conj(psi) around the point is then i F.) */
static void kelvin_pot(double kappa, double complex F, double complex z, ana_pot *p)
{
  double complex A = -F / (2 * M_PI * (1 + kappa));
  double complex L = clog(z);
  p->phi = A * L;
  p->Phi = A / z;
  p->dPhi = -A / (z * z);
  p->psi = -kappa * conj(A) * L;
  p->Psi = -kappa * conj(A) / z;
}

int bem_analytic_kelvin(double E, double nu, double fx, double fy, double x, double y,
                        double xref, double yref, bem_analytic_field *out)
{
  int rc = check_elastic(E, nu);
  if (rc)
    return rc;
  if ((x == 0 && y == 0) || (xref == 0 && yref == 0))
    return doline_error(DOLINE_ERANGE, "Kelvin solution is singular at the load point");
  double G = E / (2 * (1 + nu)), kappa = 3 - 4 * nu;
  ana_pot p, q;
  kelvin_pot(kappa, fx + I * fy, x + I * y, &p);
  kelvin_pot(kappa, fx + I * fy, xref + I * yref, &q);
  pot_field(&p, G, kappa, x + I * y, out);
  double complex uref = ana_pot_disp2G(&q, kappa, xref + I * yref) / (2 * G);
  out->ux -= creal(uref);
  out->uy -= cimag(uref);
  return DOLINE_OK;
}

/* log of w for w in the closed lower half-plane, argument in [-pi, 0]: the surface y = 0
 * is reached from inside the body y < 0. */
static double complex clog_lower(double complex w)
{
  double t = atan2(cimag(w), creal(w));
  if (t > 0)
    t -= 2 * M_PI;
  return log(cabs(w)) + I * t;
}

/* Flamant: force F at the surface point z = 0 of the half-plane y < 0.
 * Muskhelishvili (1953) section 93: for the lower half-plane with a free surface,
 * Psi(z) = -Phi(z) - conj(Phi(conj z)) - z Phi'(z) with Phi continued across y = 0.
 * A point force at the boundary gives Phi = C/z, hence Psi = -conj(C)/z and
 * phi = C log z, psi = -conj(C) log z; the jump of phi + z conj(phi') + conj(psi) over a
 * small half-circle around the load (body on the left) is -2 pi i C = i F, so
 * C = -F/(2 pi). For a downward load P this is Timoshenko & Goodier (1970) section 33:
 * srr = -2 P cos(t)/(pi r) about the downward vertical, Boussinesq-Flamant. */
int bem_analytic_flamant(double E, double nu, double fx, double fy, double x, double y,
                         double xref, double yref, bem_analytic_field *out)
{
  int rc = check_elastic(E, nu);
  if (rc)
    return rc;
  if (y > 0 || yref > 0)
    return doline_error(DOLINE_ERANGE, "Flamant half-plane is y <= 0 (got y = %g, yref = %g)",
                        y, yref);
  if ((x == 0 && y == 0) || (xref == 0 && yref == 0))
    return doline_error(DOLINE_ERANGE, "Flamant solution is singular at the load point");
  double G = E / (2 * (1 + nu)), kappa = 3 - 4 * nu;
  double complex C = -(fx + I * fy) / (2 * M_PI);
  double complex z = x + I * y, zr = xref + I * yref;
  ana_pot p;
  p.phi = C * clog_lower(z);
  p.Phi = C / z;
  p.dPhi = -C / (z * z);
  p.psi = -conj(C) * clog_lower(z);
  p.Psi = -conj(C) / z;
  pot_field(&p, G, kappa, z, out);
  /* 2 G u = kappa phi - z conj(Phi) - conj(psi) at the reference point */
  double complex Lr = clog_lower(zr);
  double complex u2 = kappa * C * Lr - zr * conj(C / zr) + C * conj(Lr);
  out->ux -= creal(u2) / (2 * G);
  out->uy -= cimag(u2) / (2 * G);
  return DOLINE_OK;
}

/* Melan: force F at z0 = -i c in the lower half-plane with a free surface. Same
 * continuation as Flamant (Muskhelishvili 1953 section 93): Phi is one meromorphic
 * function, with the Kelvin pole A/(z - z0) in y < 0 and, from
 * Phi(z) = -conj Phi(conj z) - z conj Phi'(conj z) - conj Psi(conj z) in y > 0, the image
 * poles at conj(z0). Requiring Psi to carry the full Kelvin singularity at z0,
 * Psi ~ -kappa conj(A)/(z - z0) + conj(z0) A/(z - z0)^2 (the translated Kelvin psi),
 * gives
 *   Phi(z) = A/(z - z0) + kappa A/(z - zb) + (zb - z0) conj(A)/(z - zb)^2,  zb = conj z0
 *   Psi(z) = -Phi(z) - Phib(z) - z Phi'(z),   Phib(z) = conj(Phi(conj z))
 *   phi(z) = A log(z - z0) + kappa A log(z - zb) - (zb - z0) conj(A)/(z - zb)
 *   psi(z) = -phib(z) - z Phi(z),             A = -F/(2 pi (1 + kappa)).
 * This is Melan's (1932) solution in the form of Verruijt & Booker (2000); as c -> 0 it
 * tends to Flamant's. */
void ana_melan_pot(double kappa, double c, double fx, double fy, double complex z, ana_pot *p)
{
  double complex F = fx + I * fy;
  double complex A = -F / (2 * M_PI * (1 + kappa));
  double complex Ab = conj(A);
  double complex z0 = -I * c, zb = I * c, dz = zb - z0; /* dz = 2 i c */
  double complex w = z - z0, v = z - zb;
  double complex Lw = clog(w), Lv = clog(v);
  p->Phi = A / w + kappa * A / v + dz * Ab / (v * v);
  p->dPhi = -A / (w * w) - kappa * A / (v * v) - 2 * dz * Ab / (v * v * v);
  p->phi = A * Lw + kappa * A * Lv - dz * Ab / v;
  /* Phib(z) = conj(Phi(conj z)): conj swaps z0 and zb, conj(dz) = -dz */
  double complex Phib = Ab / v + kappa * Ab / w - dz * A / (w * w);
  double complex phib = Ab * Lv + kappa * Ab * Lw + dz * A / w;
  p->Psi = -p->Phi - Phib - z * p->dPhi;
  p->psi = -phib - z * p->Phi;
}

int bem_analytic_melan(double E, double nu, double c, double fx, double fy, double x,
                       double y, double xref, double yref, bem_analytic_field *out)
{
  int rc = check_elastic(E, nu);
  if (rc)
    return rc;
  if (!(c > 0))
    return doline_error(DOLINE_EINVAL, "Melan load depth %g m must be > 0", c);
  if (y > 0 || yref > 0)
    return doline_error(DOLINE_ERANGE, "Melan half-plane is y <= 0 (got y = %g, yref = %g)",
                        y, yref);
  if ((x == 0 && y == -c) || (xref == 0 && yref == -c))
    return doline_error(DOLINE_ERANGE, "Melan solution is singular at the load point");
  double G = E / (2 * (1 + nu)), kappa = 3 - 4 * nu;
  double complex z = x + I * y, zr = xref + I * yref;
  ana_pot p, q;
  ana_melan_pot(kappa, c, fx, fy, z, &p);
  ana_melan_pot(kappa, c, fx, fy, zr, &q);
  pot_field(&p, G, kappa, z, out);
  double complex ur = ana_pot_disp2G(&q, kappa, zr) / (2 * G);
  out->ux -= creal(ur);
  out->uy -= cimag(ur);
  return DOLINE_OK;
}
