/* doline/dem_rocktest.h: analysis of simulated rock tests (part of libdoline-dem):
 * elastic moduli from the elastic part of a curve, the post-peak character, and the
 * Mohr-Coulomb and Hoek-Brown envelopes of the paper's Appendix B4 (Eqs. B7, B8).
 *
 * Stress convention: compression negative, as in the paper. In a compression test sigma1 is
 * the axial stress (most negative) and sigma3 the confining stress; in a direct tension test
 * sigma3 is the tensile strength (positive) and sigma1 = 0. Stresses in Pa, strains
 * dimensionless (compressive strain negative), angles in degrees. */
#ifndef DOLINE_DEM_ROCKTEST_H
#define DOLINE_DEM_ROCKTEST_H

#include <stddef.h>

#include "doline/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Mohr-Coulomb, sigma1 = C + sigma3 tan^2(beta), beta = 45 deg + phi/2 (Eq. B7), fitted by
 * ordinary least squares on (sigma3, sigma1) peak pairs; the *_err are standard errors
 * propagated from the fit covariance. */
typedef struct dem_mohr_coulomb {
  double ucs, ucs_err;       /* Pa, negative: the intercept C at sigma3 = 0 */
  double tensile, tensile_err; /* Pa, positive: sigma3 at sigma1 = 0, T = -C / tan^2(beta) */
  double cohesion, cohesion_err; /* Pa, positive: c0 = |C| / (2 tan beta) */
  double phi, phi_err;       /* deg */
  double slope;              /* tan^2(beta) */
  double r2;                 /* coefficient of determination of the fit */
} dem_mohr_coulomb;

int dem_fit_mohr_coulomb(const double *sigma3, const double *sigma1, size_t n, dem_mohr_coulomb *out);

/* Hoek-Brown for intact rock (s = 1), sigma1 = sigma3 + sqrt(m sigma0 sigma3 + sigma0^2)
 * written compression positive (Eq. B8); fitted by Hoek's linear regression of
 * (sigma1 - sigma3)^2 on sigma3 (Hoek & Brown 1997, Int. J. Rock Mech. Min. Sci. 34:1165,
 * appendix), intercept sigma0^2 and slope m sigma0. Inputs are in the paper's convention
 * (compression negative); tension-test points (sigma3 = T > 0, sigma1 = 0) may be included. */
typedef struct dem_hoek_brown {
  double ucs;      /* Pa, negative: -sigma0 */
  double m;        /* material constant */
  double tensile;  /* Pa, positive: the paper's T ~ sigma0 / m */
  double ucs_over_t; /* |UCS| / T = m */
  double r2;       /* of the linearised regression */
} dem_hoek_brown;

int dem_fit_hoek_brown(const double *sigma3, const double *sigma1, size_t n, dem_hoek_brown *out);

/* Elastic part of a biaxial curve: the axial stress increment against the axial and lateral
 * strain, fitted by least squares over the samples whose deviatoric stress |s1 - s1(0)| lies
 * between lo_frac and hi_frac of its peak (e.g. 0.1 and 0.5), before the peak. For a 2-D disk
 * assembly under constant confinement this gives the in-plane pair: E2D = d sigma1 / d eps1,
 * nu2D = -d eps3 / d eps1; the plane-strain pair is nu = nu2D / (1 + nu2D), E = E2D (1 - nu^2)
 * (DESIGN.md section 8). */
typedef struct dem_elastic {
  double E2d, nu2d;   /* Pa, - */
  double E_ps, nu_ps; /* plane-strain equivalents, Pa, - */
  size_t n_used;      /* samples inside the window */
} dem_elastic;

int dem_fit_elastic(const double *eps_axial, const double *eps_lateral, const double *sigma_axial,
                    size_t n, double lo_frac, double hi_frac, dem_elastic *out);

/* Peak and post-peak character of a curve of deviatoric stress magnitudes q[i] >= 0 against
 * axial strain magnitudes e[i] (ascending). drop = (q_peak - min q after the peak within
 * `window` of strain) / q_peak; brittle if drop >= brittle_drop, ductile if drop <
 * ductile_drop, brittle-ductile between. A curve whose peak is its last sample has not shown
 * its post-peak part: DOLINE_ERANGE. */
typedef enum dem_failure_style { DEM_BRITTLE, DEM_BRITTLE_DUCTILE, DEM_DUCTILE } dem_failure_style;

typedef struct dem_peak {
  double q_peak, e_peak; /* Pa, - */
  size_t i_peak;
  double drop;           /* fraction of the peak lost after it */
  dem_failure_style style;
} dem_peak;

int dem_curve_peak(const double *e, const double *q, size_t n, double window, double brittle_drop,
                   double ductile_drop, dem_peak *out);

/* "brittle", "brittle-ductile", "ductile". */
const char *dem_failure_style_name(dem_failure_style s);

#ifdef __cplusplus
}
#endif
#endif
