/* doline/bem_analytic.h: closed-form and series reference solutions of plane-strain
 * elastostatics that the BEM (and the hybrid) are checked against.
 *
 *   Lame      pressurised circular hole in an infinite plane
 *   Kirsch    circular excavation in an infinite plane under far-field P (vertical)
 *             and K0 P (horizontal): excavation-induced displacement, total stress
 *   Kelvin    line force in an infinite plane
 *   Flamant   line force on the surface of a half-plane
 *   Melan     line force inside a half-plane with a traction-free surface
 *   Mindlin   circular tunnel in a gravity-loaded half-plane (Mindlin 1940), with the
 *             Verruijt & Booker (2000) complex-variable displacement solution
 *
 * Conventions (all functions): SI units, plane strain, x to the right, y up; every
 * reported stress is compression negative (i.e. tension positive, the paper's
 * convention); displacements in m, stresses in Pa. Each result is a bem_analytic_field.
 * Half-plane problems (Flamant, Melan, Mindlin) put the ground surface at y = 0 with the
 * body in y < 0; the full-plane problems (Lame, Kirsch, Kelvin) take (x, y) relative
 * to the hole centre or the load point.
 *
 * Half-plane problems with a net force diverge logarithmically at infinity (paper B3),
 * so their displacements are always given relative to a reference ("fixed") point. */
#ifndef DOLINE_BEM_ANALYTIC_H
#define DOLINE_BEM_ANALYTIC_H

#include <stddef.h>

#include "doline/bem.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Parameters of the gravity-loaded cavity problems (Kirsch, Mindlin). */
typedef struct bem_analytic_params {
  double E;           /* Young's modulus, Pa (plane-strain pair with nu) */
  double nu;          /* Poisson's ratio, -, 0 <= nu < 0.5 */
  double K0;          /* initial horizontal / vertical stress ratio, - */
  double rho;         /* density, kg/m^3 */
  double g;           /* gravity acceleration, m/s^2 */
  double radius;      /* cavity radius r, m */
  double depth;       /* depth h of the cavity centre below the ground surface, m (> radius) */
  double fixed_depth; /* depth d of the Mindlin fixed point on the axis x = 0, m (> 0) */
} bem_analytic_params;

/* One sample of a solution. */
typedef struct bem_analytic_field {
  double ux, uy;        /* displacement, m */
  double sxx, syy, sxy; /* stress, Pa, compression negative */
} bem_analytic_field;

/* The paper's benchmark (Table 1, Fig. 5): E 5 GPa, nu 0.39, K0 0.26, rho 2100 kg/m^3,
 * g 9.81 m/s^2, r 5 m, h 35 m, d = 4 h = 140 m. */
void bem_analytic_params_default(bem_analytic_params *p);

/* The analytical parameters of the BEM benchmark b (same material, cavity and loading; the
 * Mindlin fixed point at depth b->dh x b->depth), so that BEM and references always agree. */
void bem_analytic_params_from_benchmark(const bem_benchmark_params *b, bem_analytic_params *p);

/* Geostatic initial stress at (x, y), y <= 0 below the surface: syy = rho g y,
 * sxx = K0 syy, sxy = 0 (compression negative); displacements zero. */
int bem_analytic_geostatic(const bem_analytic_params *p, double x, double y,
                           bem_analytic_field *out);

/* Lame: hole of radius a (m) in an infinite plane, internal pressure pressure (Pa,
 * positive pushes the wall outward), zero far-field stress. (x, y) relative to the
 * centre, r >= a. Displacement from the unloaded state. DOLINE_ERANGE inside the hole. */
int bem_analytic_lame(double E, double nu, double a, double pressure, double x, double y,
                      bem_analytic_field *out);

/* Kirsch: hole of radius p->radius in an infinite plane under far-field vertical stress
 * P = -rho g h (the geostatic value at the cavity centre, compression negative) and
 * horizontal K0 P. Returns the excavation-induced displacement (relative to the state
 * before excavation) and the total stress at (x, y) relative to the hole centre, r >= a.
 * Only radius, E, nu, K0, rho, g, depth are used (depth sets P). */
int bem_analytic_kirsch(const bem_analytic_params *p, double x, double y,
                        bem_analytic_field *out);

/* Kirsch profile along the line y = +h above the centre (the ground-surface level):
 * ux[i], uy[i] (m) at x[i] (m). Any output pointer may be NULL. */
int bem_analytic_kirsch_surface(const bem_analytic_params *p, size_t n, const double *x,
                                double *ux, double *uy);

/* Differences of the Kirsch profile between neighbouring samples (the paper's dU):
 * dux[i] = ux(x[i] + dx/2) - ux(x[i] - dx/2), likewise duy, at y = +h; dx > 0 (m). */
int bem_analytic_kirsch_surface_diff(const bem_analytic_params *p, size_t n, const double *x,
                                     double dx, double *dux, double *duy);

/* Kelvin: line force (fx, fy) (N/m) at the origin of an infinite plane; (x, y) relative
 * to the force. Displacement relative to the point (xref, yref) (m), which must differ
 * from the origin. */
int bem_analytic_kelvin(double E, double nu, double fx, double fy, double x, double y,
                        double xref, double yref, bem_analytic_field *out);

/* Flamant: line force (fx, fy) (N/m, +x right, +y up; a downward load has fy < 0) on the
 * surface of the half-plane y < 0 at the origin. Displacement relative to the reference
 * point (xref, yref), y <= 0, (xref, yref) != (0, 0); points on the surface (y = 0) are
 * taken as the limit from inside the body. */
int bem_analytic_flamant(double E, double nu, double fx, double fy, double x, double y,
                         double xref, double yref, bem_analytic_field *out);

/* Melan: line force (fx, fy) (N/m) at (0, -c), c > 0 (m) inside the half-plane y < 0
 * with a traction-free surface y = 0. Displacement relative to (xref, yref). */
int bem_analytic_melan(double E, double nu, double c, double fx, double fy, double x,
                       double y, double xref, double yref, bem_analytic_field *out);

/* Mindlin's problem: a traction-free circular tunnel (radius r, centre at (0, -h)) in an
 * elastic half-plane with a traction-free surface y = 0, excavated from the geostatic
 * state syy0 = rho g y, sxx0 = K0 syy0. Solved by the complex-variable method of
 * Verruijt & Booker (2000): initial stress + Melan's solution for the weight of the
 * removed material + a Laurent-series solution on the conformal annulus. The solution
 * is computed once by _create and evaluated anywhere in the body afterwards. */
typedef struct bem_analytic_mindlin bem_analytic_mindlin;

/* nterms: number of Laurent terms of each sign in each potential (0 = enough for the
 * tunnel's depth: alpha^N ~ 1e-14, at least 40; 4 <= nterms <= 400). Fails with
 * DOLINE_EINVAL on bad parameters, DOLINE_ENOMEM, DOLINE_ENUMERIC if the series solve is not
 * finite or misfits the boundary by more than 1e-4 of rho g h r (too few terms). */
int bem_analytic_mindlin_create(const bem_analytic_params *p, int nterms,
                                bem_analytic_mindlin **out);
void bem_analytic_mindlin_destroy(bem_analytic_mindlin *m);

/* Total stress (compression negative) and excavation-induced displacement at (x, y),
 * y < 0 outside the tunnel, relative to the fixed point (0, -fixed_depth):
 * u(x, y) - u(0, -d). DOLINE_ERANGE outside the body. */
int bem_analytic_mindlin_eval(const bem_analytic_mindlin *m, double x, double y,
                              bem_analytic_field *out);

/* The same with the displacement relative to an arbitrary reference point (xref, yref). */
int bem_analytic_mindlin_eval_ref(const bem_analytic_mindlin *m, double x, double y,
                                  double xref, double yref, bem_analytic_field *out);

/* Surface profile: ux[i], uy[i] (m) at (x[i], 0) relative to the fixed point. Any output
 * pointer may be NULL. */
int bem_analytic_mindlin_surface(const bem_analytic_mindlin *m, size_t n, const double *x,
                                 double *ux, double *uy);

/* Surface displacement differences U(x + dx/2, 0) - U(x - dx/2, 0) (m), dx > 0 (m); they do
 * not depend on the fixed point (paper B3). Any output pointer may be NULL. */
int bem_analytic_mindlin_surface_diff(const bem_analytic_mindlin *m, size_t n, const double *x,
                                      double dx, double *dux, double *duy);

/* Diagnostics of the series solution. nterms: the truncation used; bc_residual: largest
 * boundary-condition misfit over both boundaries, relative to rho g h r (the scale of
 * the traction integrals); coef[k] for k = 0..nterms: the largest magnitude of the
 * order-k coefficients (scaled so that each term has unit size on its critical circle),
 * relative to rho g h r. coef may be NULL; otherwise it has nterms + 1 entries. */
int bem_analytic_mindlin_info(const bem_analytic_mindlin *m, int *nterms,
                              double *bc_residual, double *coef);

#ifdef __cplusplus
}
#endif
#endif
