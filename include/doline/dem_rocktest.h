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

#include <stdint.h>

#include "doline/dem.h"
#include "doline/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Mohr-Coulomb, sigma1 = C + sigma3 tan^2(beta), beta = 45 deg + phi/2 (Eq. B7), fitted by
 * ordinary least squares on (sigma3, sigma1) peak pairs at two or more confining stresses;
 * DOLINE_ERANGE unless C < 0 and tan^2(beta) >= 1 (phi >= 0); the *_err are standard errors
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
 * (compression negative); tension-test points (sigma3 = T > 0, sigma1 = 0) may be included.
 * Two or more distinct sigma3 are needed; DOLINE_ERANGE unless m lies in [0.01, 1e6] (a flat
 * envelope, m -> 0, would give an unbounded T = sigma0/m). */
typedef struct dem_hoek_brown {
  double ucs;      /* Pa, negative: -sigma0 */
  double m;        /* material constant */
  double tensile;  /* Pa, positive: the paper's T ~ sigma0 / m */
  double ucs_over_t; /* |UCS| / T = m */
  double r2;       /* of the linearised regression */
} dem_hoek_brown;

int dem_fit_hoek_brown(const double *sigma3, const double *sigma1, size_t n, dem_hoek_brown *out);

/* The same envelope by nonlinear least squares on sigma1 itself (GSL Nelder-Mead simplex on
 * ln sigma0, ln m, started from the linearised fit): the residuals are those of the plotted
 * envelope (paper Fig. 7b), and it still fits when Hoek's regression gives a non-positive
 * intercept (low-friction data whose (sigma1 - sigma3)^2 grows faster than linearly).
 * r2 is that of sigma1. Used for Table 4. */
int dem_fit_hoek_brown_nls(const double *sigma3, const double *sigma1, size_t n, dem_hoek_brown *out);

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

/* ======================================================================================
 * Simulated rock tests (paper 2.4.2, Fig. 4b; dem/rocktest.c) and the calibration of one
 * material over several assemblies (paper Table 4; dem/rocktest_cal.c).
 *
 * Sample: dem_assembly_generate (paper A2: placement at porosity n, radius expansion, gravity
 * settling at low friction, friction restored) in a W x H box WITHOUT bonds; its settled
 * particles are copied into each test, so every test of one seed starts from the same
 * packing. A test then runs with gravity OFF (a rock test measures the material, not its
 * weight: rho g H would be 0.2 MPa over 8 m, as large as the mud's strength):
 *  1. four walls touching the packing (E_w, wall friction 0.01): platens (bottom, top) and
 *     lateral walls; the walls are servo-controlled to the isotropic stress p and cycled
 *     to equilibrium (confinement BEFORE bonding, as the paper's 5.3 says). A target below
 *     the stress the sample's weight left in it (rho_b g H / 2, ~85 kPa) is reached in halving
 *     stages, so the sample does not spring apart; the unconfined test (p = 0, and direct
 *     tension) is bonded under unconfined_seat (1 kPa) and unloaded to 0 after bonding;
 *  2. parallel bonds installed within the surface gap (zero initial force);
 *  3. biaxial: the platens move towards each other at the axial strain rate while the
 *     lateral walls stay servo-controlled to p; direct tension: the walls are taken away and
 *     the particles of a top and a bottom band (grips) move apart at prescribed velocity,
 *     fixed in x, y and rotation.
 * The "servo": a stress-controlled wall is a rigid body of mass M driven by the sample's force
 * against the target force -p L and integrated per step with local damping (integral control:
 * no stress lag at a steady wall velocity); M = f N (k_w dt^2 + c_w dt) keeps it stable against
 * N = L / (2 rmin) stiff wall contacts (k_w = 2 E_w) and their dashpots (dem/rocktest.c). At a
 * zero target a wall that carries no force stops (nothing pushes it, nothing should pull it;
 * without this it kept the speed of its last contact and drifted away from the sample).
 * All reported stresses are COMPRESSION NEGATIVE; strains are
 * extension positive (compressive strain negative). */

typedef enum dem_rocktest_kind { DEM_TEST_BIAXIAL = 0, DEM_TEST_TENSION = 1 } dem_rocktest_kind;

typedef struct dem_rocktest_params {
  double width, height;     /* generation box W x H, m (paper: 10 x 8) */
  double rmin, rmax;        /* radius range, m (0.24, 0.40) */
  double porosity;          /* initial (placement) porosity (-), 0.2 */
  int placement;            /* the sample's dem_assembly_params.placement: DEM_PLACE_EXPAND (0,
                             * the default: radius expansion) or DEM_PLACE_DEPOSIT (1) */
  double gap_frac;          /* surface gap gs / rmin (-), 0.021 (Table B1) */
  double wall_emod;         /* wall contact modulus E_w, Pa (Table 3: 5 GPa) */
  double wall_friction;     /* wall friction (-), 0.01 */
  double settle_gravity;    /* gravity of the generation's settling, m/s^2 (9.81); tests: 0 */
  double damping;           /* local damping alpha (-), 0.7 */
  double strain_rate;       /* axial strain rate of the platens / grips, 1/s (magnitude) */
  double strain_limit;      /* stop at this axial strain magnitude (-) */
  double peak_cutoff;       /* peak sought only up to this strain magnitude (-); the paper's
                             * mud cut-off is 0.02 (Fig. 6a); <= 0: strain_limit */
  double post_peak_strain;  /* stop once the strain passed the peak by this much ... (-) */
  double post_peak_drop;    /* ... and the stress fell by this fraction of the peak (-);
                             * with a peak_cutoff, not before the strain reached it */
  double tension_stop;      /* tension: stop when the stress fell below this fraction of the peak */
  double grip_frac;         /* tension: grip bands are this fraction of the height each (-) */
  double circle_frac;       /* measurement circle radius / min(W, H) (-), centred */
  double servo_mass;        /* stability factor f of the wall mass (>= 1), 4 */
  double servo_vmax;        /* wall velocity cap, m/s */
  int servo_interval;       /* steps between servo updates: 1 (the walls integrate per step) */
  int sample_interval;      /* steps between curve samples */
  double confine_tol;       /* confinement done when |sigma - p| <= tol |p| + 1 kPa (-) */
  double confine_ratio;     /* ... and the solve ratio <= this (-) */
  int64_t confine_steps;    /* step cap of confinement */
  int64_t max_steps;        /* step cap of the loading */
  double elastic_lo, elastic_hi; /* elastic window, fractions of the peak deviator (0.1, 0.5) */
  double style_window;      /* post-peak window of dem_curve_peak, strain (-) */
  double brittle_drop, ductile_drop; /* dem_curve_peak thresholds (-) */
  double seat_pressure;     /* Pa (<= 0): bond under min(p, seat_pressure), then unload to p;
                             * 0 (default): bond at p, the paper's procedure */
  double unconfined_seat;   /* Pa (< 0, default -1 kPa, the confinement's tolerance): the
                             * unconfined test (p = 0, and direct tension) bonds under this
                             * stress, then unloads to 0. At zero force the solve ratio says
                             * nothing (it is 0 in free flight) and the sample is not at rest */
  /* Quasi-static (strain-controlled) biaxial loading, PFC's way: strain_increment > 0 moves the
   * platens by that axial strain (magnitude) at strain_rate, stops them and cycles (lateral
   * servo on) until the solve ratio is <= increment_ratio and the lateral stress is within
   * confine_tol |p| + 1 kPa of p, at most increment_steps cycles (then the increment is counted
   * as capped); one curve row per increment, taken at that equilibrium (wall stresses averaged
   * over its last 20 cycles). 0 (default): continuous loading at strain_rate. Why: at p = 0
   * the mud is far from equilibrium at 0.002/s (held at 0.35 % strain its stress relaxes from
   * -0.021 to -0.011 MPa with 18 further breaks; the peak falls by ~20 % per halving of the rate).
   * Mud p = 0, seeds 1-10 to 3 %, bonded at rest (rt_confine): mean peak -0.0341 / -0.0351 MPa at
   * h = 2e-4 / 1e-4 (+2.8 %; per seed -1.6 to +11 %), at ~5 / ~7.5 x the cycles of the continuous
   * test, whose peak falls from -0.055 to -0.045 MPa from 0.002/s to 0.001/s; -0.1 MPa: 2.1-2.5 x
   * (tests/dem/test_rocktest_quasistatic.c). The calibration cases load the unconfined test so
   * (increment_above = 0) */
  double strain_increment;  /* axial strain per increment (-), e.g. 2e-4; 0: off */
  double increment_ratio;   /* solve ratio that ends an increment's relaxation (-), 1e-3 */
  int64_t increment_steps;  /* step cap of one relaxation, 200000 */
  double increment_above;   /* with strain_increment > 0, only the biaxial tests at a confining
                             * stress >= this (Pa, less compressive) load quasi-statically, the
                             * others continuously; default -inf: all. 0: the unconfined only */
  int density_scaling;      /* 1: density scaling in the tests (reported); default 0 */
  double stiffness_safety;  /* dem_set_timestep_safety of dem_rocktest_stiffness, 0.5 (dem_assembly's
                             * rule: with dashpots beta_n = 0.7 the central-difference limit is
                             * 0.52 of the undamped one). At the engine's 0.8 a 178-disk sample
                             * kept a local limit cycle (3 cm/s, ratio 0.07 after 4e5 steps),
                             * which swamps a 1e-5 strain step. The strength tests keep 0.8: at
                             * 0.5 their staged unloading needs more than confine_steps */
  int unbreakable;          /* 1: bond strengths set to 1e30 Pa (elastic checks) */
  int nthreads;             /* threads of one test's sim (1 recommended: 200 particles) */
} dem_rocktest_params;

void dem_rocktest_params_default(dem_rocktest_params *p);

/* A settled, unbonded sample (particle centres and radii), m. */
typedef struct dem_rocktest_sample {
  int n;
  double *x, *y, *r;
  double x0, y0, x1, y1;   /* bounding box of the particle surfaces, m */
  double porosity;         /* bulk porosity after settling (assembly report) (-) */
  double bulk_density;     /* kg/m^3 */
  unsigned long seed;
  double seconds;          /* generation wall time, s */
} dem_rocktest_sample;

/* Generates the sample of one seed with material m (friction and all) by dem_assembly_generate. */
int dem_rocktest_sample_generate(const dem_material *m, const dem_rocktest_params *p,
                                 unsigned long seed, dem_rocktest_sample *out);
void dem_rocktest_sample_free(dem_rocktest_sample *s);

/* Columns of a test curve (one row per sample). */
enum {
  DEM_RT_STEP = 0,   /* cycle number since the loading started */
  DEM_RT_EA,         /* axial strain from the platens / grips (-), extension positive */
  DEM_RT_EL,         /* lateral strain from the lateral walls (biaxial) or the circle (tension) */
  DEM_RT_SA,         /* axial stress from the platen / grip forces over the width, Pa */
  DEM_RT_SL,         /* lateral stress from the lateral wall forces over the height, Pa */
  DEM_RT_CSXX,       /* measurement circle stress xx, Pa */
  DEM_RT_CSYY,       /* measurement circle stress yy (axial), Pa */
  DEM_RT_CEXX,       /* circle strain xx from the particle displacements (least squares) */
  DEM_RT_CEYY,       /* circle strain yy */
  DEM_RT_POROSITY,   /* circle porosity (-) */
  DEM_RT_BREAKS_T,   /* tensile bond breaks so far */
  DEM_RT_BREAKS_S,   /* shear bond breaks so far */
  DEM_RT_BONDS,      /* intact bonds */
  DEM_RT_NCOL
};
const char *dem_rocktest_column_name(int col);
const char *dem_rocktest_column_unit(int col);

typedef struct dem_rocktest_result {
  dem_rocktest_kind kind;
  double pressure;       /* nominal confining stress p, Pa (compression negative) */
  double sigma1, sigma3; /* peak pair in the paper's convention (B4): biaxial: axial and
                          * lateral stress at the peak (Pa, negative); tension: sigma1 = 0,
                          * sigma3 = tensile strength (Pa, positive) */
  double eps_peak;       /* axial strain at the peak (-) */
  int peak_at_cutoff;    /* 1: no peak before the cut-off (hardening); the value there is used */
  dem_peak peak;         /* of |sigma_a - sigma_a(0)| against |eps_a| (style, drop) */
  int style_ok;          /* 0 when the post-peak part was not reached */
  dem_elastic elastic;   /* from the platen stress and the wall strains (2-D and plane strain) */
  int elastic_ok;
  dem_elastic elastic_circle; /* from the circle stress yy and circle strains */
  int elastic_circle_ok;
  double servo_err_max;  /* biaxial: max |sigma_l - p| during loading up to the peak, Pa */
  double servo_err_rms;  /* rms of the same, Pa */
  int breaks_t_peak, breaks_s_peak; /* bond breaks (tension, shear) up to the peak */
  int breaks_t, breaks_s;           /* all breaks */
  int bonds0;            /* bonds installed */
  double kinetic0;       /* kinetic energy of the sample when they were installed, J per m */
  double porosity0;      /* circle porosity at the start of loading (-) */
  double width0, height0;/* sample width and height at the start of loading, m */
  double dt;             /* time step of the loading, s (tension: without the walls) */
  int64_t steps;         /* loading cycles (quasi-static: moves and relaxations) */
  int increments;        /* quasi-static loading: increments done (0 in continuous loading) */
  int increments_capped; /* ... of which the relaxation hit increment_steps */
  int64_t relax_steps;   /* ... cycles spent relaxing (the rest of steps moved the platens) */
  int64_t confine_steps; /* confinement cycles */
  int confined;          /* 1 if the confinement reached its tolerance */
  double seconds;        /* wall time of the test, s */
  size_t nrows;          /* curve rows */
  double *curve;         /* nrows x DEM_RT_NCOL, row-major (free with dem_rocktest_result_free) */
} dem_rocktest_result;

/* Runs one test on a copy of the sample. */
int dem_rocktest_run(const dem_material *m, const dem_rocktest_sample *smp,
                     const dem_rocktest_params *p, dem_rocktest_kind kind, double pressure,
                     dem_rocktest_result *out);
void dem_rocktest_result_free(dem_rocktest_result *r);

/* Small-strain stiffness of the bonded sample at confinement p (independent of the servo
 * and of the fitting): two tests with all walls fixed except one pair, which is moved by a
 * strain of `strain` and cycled to equilibrium (the secant stiffness of a disk network falls
 * with the amplitude: 1e-5, 1e-4, 1e-3 give E2D 0.31, 0.25, 0.22 GPa for the alluvium at -1 MPa,
 * so match the strain range it is compared with); the stress increments give the
 * in-plane stiffness C11 (xx), C22 (yy), C12, and the uniaxial-stress moduli of a test with
 * sigma_xx held constant: E2D = C22 - C12 C21 / C11, nu2D = C12 / C11 (plane-strain pair via
 * the DESIGN 8 rule in E_ps, nu_ps). Stresses from the wall forces. */
typedef struct dem_stiffness {
  double c11, c22, c12, c21; /* Pa */
  dem_elastic el;            /* E2d, nu2d, E_ps, nu_ps; n_used = 0 */
  int converged;             /* 1: in both directions the confinement met its tolerance and the
                              * bonded sample reached solve ratio 1e-7 before the strain step */
  double ratio;              /* the larger of the two solve ratios before the strain step (-) */
} dem_stiffness;
int dem_rocktest_stiffness(const dem_material *m, const dem_rocktest_sample *smp,
                           const dem_rocktest_params *p, double pressure, double strain,
                           dem_stiffness *out);

/* ---- calibration of one material (paper Table 4) ---- */

typedef struct dem_calibration_params {
  dem_rocktest_params test;
  int npressures;
  const double *pressures;  /* confining stresses, Pa, compression negative (0 allowed) */
  int tension;              /* 1: direct tension test per assembly */
  int nassemblies;          /* seeds seed0 .. seed0 + n - 1 */
  unsigned long seed0;
  double elastic_pressure;  /* E and nu of Table 4 from the test at this p, Pa */
  int nworkers;             /* tests run concurrently (threads, one sim each); 0: 1 */
  /* quasi-static check (nrate may be 0): the first assembly's biaxial tests at these
   * confining stresses again at rate_factor x the strain rate; scheduled first among the
   * others (they are the longest), so the second worker does not idle while they run */
  int nrate;
  const double *rate_pressures; /* Pa */
  double rate_factor;           /* e.g. 0.5 */
  /* progress callback after every test (may be NULL): done of total tests */
  void (*progress)(void *ctx, int done, int total, const dem_rocktest_result *last);
  void *ctx;
} dem_calibration_params;

/* mean and standard deviation over assemblies (GSL statistics; sd 0 for one assembly) */
typedef struct dem_stat { double mean, sd; int n; } dem_stat;

typedef struct dem_calibration {
  int nassemblies, npressures, tension;
  double *pressures;            /* npressures, Pa */
  dem_rocktest_sample *samples; /* nassemblies */
  dem_rocktest_result *tests;   /* nassemblies x (npressures + tension): [a][k], k = npressures
                                 * is the tension test */
  dem_mohr_coulomb *mc;         /* per assembly, compression peaks only */
  int *mc_ok;
  dem_hoek_brown *hb;           /* per assembly, compression and tension peaks (nonlinear fit) */
  int *hb_ok;
  /* Table 4 rows */
  dem_stat porosity, bulk_density;       /* of the settled samples */
  dem_stat E, nu;                        /* 2-D in-plane pair at elastic_pressure_used, Pa, - */
  double elastic_pressure_used;          /* the tested p nearest elastic_pressure, Pa (NAN: none) */
  dem_stat E_ps, nu_ps;                  /* plane-strain equivalents */
  dem_stat mc_ucs, mc_t, mc_c, mc_phi;   /* Pa, Pa, Pa, deg */
  dem_stat hb_ucs, hb_t, hb_ratio;       /* Pa, Pa, - */
  dem_stat t_direct;                     /* direct tension strength, Pa */
  dem_stat E_tension, nu_tension;        /* 2-D pair of the tension test */
  /* a row without data (no pressures: E, nu; no tension test: t_direct, E_tension, nu_tension)
   * has mean = sd = NAN and n = 0 */
  int nrate;                             /* the quasi-static check */
  double *rate_pressures;                /* nrate, Pa */
  double rate_factor;
  dem_rocktest_result *rate_tests;       /* nrate: first assembly at rate_factor x the rate */
  double seconds;
} dem_calibration;

int dem_calibrate(const dem_material *m, const dem_calibration_params *p, dem_calibration *out);
void dem_calibration_free(dem_calibration *c);

#ifdef __cplusplus
}
#endif
#endif
