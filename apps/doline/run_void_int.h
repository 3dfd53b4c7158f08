/* Private to run_void.c, run_void_load.c, run_void_elastic.c and run_void_sites.c: the load the void releases in the DEM (the forces
 * the deleted particles exerted on the remaining ones) and the diagnostic BEM rows built from
 * it (issue 5 item 1: which part of the DEM-BEM difference is the load, which the boundary
 * conditions of the box, which the medium).
 *
 * Superposition (DESIGN.md section 4): the continuum's excavation perturbation is the
 * remaining body loaded on the cavity wall by -sigma0 . n (the traction the removed material
 * exerted, with the sign flipped). The DEM's exact counterpart is the set of contact and bond
 * forces F_i of the deleted particles D on the remaining ones R, at their contact points,
 * removed: the perturbation load -F_i. Their resultant is the weight of D (D was in
 * equilibrium), their first harmonic the stress D carried. */
#ifndef DOLINE_APP_RUN_VOID_INT_H
#define DOLINE_APP_RUN_VOID_INT_H

#include <stddef.h>
#include <stdint.h>

#include "doline/bem.h"
#include "doline/dem.h"
#include "doline/dem_assembly.h"
#include "doline/dem_static.h"
#include "doline/dem_voids.h"
#include "doline/io.h"

/* Harmonics of the released force distribution kept for the BEM load: the surface response
 * to harmonic k of a load on a circle of radius r at depth h falls like (r/h)^k, so 16 is far
 * more than the profile sees; the 64 quadratic cavity elements resolve them. */
#define RUN_VOID_HARMONICS 16

typedef struct run_released {
  int ndeleted;            /* particles whose centre is in the zone */
  double mass;             /* kg (per metre of thickness) of the deleted particles */
  double area;             /* m^2: their pi R^2 */
  int ninter;              /* force-carrying D-R contacts and bonds */
  int nwall;               /* R particles touching D */
  double Fx, Fy;           /* resultant force of D on R, N/m (-> (0, -mass g)) */
  double moment;           /* moment of those forces about the zone centre, N m/m */
  double couple;           /* sum of the bond couples of D on R, N m/m (not given to the BEM) */
  double r_load, r_load_sd;/* |F|-weighted mean and s.d. of the contact points' radius, m */
  double r_centre;         /* mean radius of the centres of the R particles touching D, m */
  double sxx, syy, sxy;    /* the stress of D from the first harmonic (compression negative), Pa */
  /* Fourier coefficients of the force per radian f(theta) of D on R (N/m per rad), x and y:
   * f(theta) = c[0] + sum_k (c[k] cos k theta + s[k] sin k theta) */
  double cx[RUN_VOID_HARMONICS + 1], sx[RUN_VOID_HARMONICS + 1];
  double cy[RUN_VOID_HARMONICS + 1], sy[RUN_VOID_HARMONICS + 1];
  /* each interaction: the remaining particle's ID and the contact point's angle (rad) about
   * the zone centre (malloc'ed; run_released_free) */
  int *rid;
  double *theta;
  double *f; /* force on it (fx, fy, N/m) and moment about its centre (N m/m), 3 per interaction */
} run_released;

/* The forces the particles of zone z (centre in the zone) exert on the others, from the
 * current contacts and bonds (call it before the void, in equilibrium). */
int run_void_released(dem_sim *sim, const dem_zone *z, run_released *out);
void run_released_free(run_released *rl);

/* The hole's compliance by load mode, on a copy of the sim after the void: a load on the
 * particles that touched the deleted ones, shared by the angle each interaction spans
 * (Voronoi in angle), relaxed with the static solver; the surface particles' mean uy within
 * +-hw of the zone's x (m), against the BEM box (roller bottom) with the same load on a
 * cavity of radius rl->r_load, averaged at the same particles' x:
 *   mode 0 "weight": the weight of the deleted particles, upwards (the uplift part);
 *   mode 1 "pressure": a uniform inward pull p = -(sxx + syy)/2 of rl (the closure part);
 *   mode 2 "restore": the released forces themselves put back (F_i with their moments about
 *            the particles' centres): an elastic void response is undone exactly (dem_uy[2]
 *            against -(the void's own Uy) passed in as void_uy; bem_uy[2] = -void_uy);
 *   mode 3 "smooth": the released load's Fourier series to k = 2 only (weight, uniform
 *            stress and its gradient: what a smooth geostatic field releases), sampled at
 *            the interactions' angles times their spans, removed;
 *   mode 4 "no moments": the released forces removed as forces at the particles' centres,
 *            without their moments (a Cauchy continuum's traction has no couple), against
 *            the BEM with the whole load (bemload). */
typedef struct run_hole_test {
  double dem_uy[5], bem_uy[5]; /* m */
  double p;                    /* Pa */
  int nsurf;                   /* surface particles averaged */
} run_hole_test;
/* Equilibria of both tests: solver (dynamic -> static+dynamic: the load is elastic) to the
 * solve ratio `ratio` within max_steps (the case's round_ratio, round_max_steps); a cap
 * reached is logged and the state reached used. */
int run_void_hole_test(const dem_sim *sim, dem_solver solver, double ratio, int64_t max_steps, const dem_zone *z,
                       const run_released *rl, double g,
                       double x0, double x1, int nbins, double hw, const bem_benchmark_params *bp,
                       double void_uy, run_hole_test *out);

/* The BEM box of bem_benchmark_model (BEM_MODE_BOX: free top, roller sides, surface y = 0,
 * cavity centre (0, -p->depth)) with
 *   bottom_roller  0: fixed bottom (bem_benchmark_model's), 1: roller bottom (the DEM box's
 *                  low-friction bottom wall);
 *   rl == NULL     the cavity of radius p->radius excavated from the geostatic state
 *                  (p->rho, p->g, p->K0), as bem_benchmark_model;
 *   rl != NULL     a cavity of radius r_cav loaded by -f(theta) / r_cav (the DEM's released
 *                  forces removed, rotated to the cavity centre's frame; no geostatic load).
 * Surface displacements ux, uy (m) at the n abscissae x (relative to the cavity's x). */
int run_void_bem_box(const bem_benchmark_params *p, int bottom_roller, const run_released *rl, double r_cav,
                     const double *x, size_t n, double *ux, double *uy, bem_info *info);

/* The plane elasticity tensor of the assembly where it stands (before the void), by a
 * frame test: on a copy, every particle is moved by the affine field of a small strain
 * (bond and contact forces updated as the engine's), those outside a circle of radius rf
 * about (xc, yc) are then held, the inside relaxed by the static solver, and the stress change
 * of the circle of radius rf - 2 rmax measured (compression negative, strain extension
 * positive). Three strains: exx, eyy, gamma_xy, each of size |strain|:
 *   C11 = dsxx/exx, C21 = dsyy/exx, C12 = dsxx/eyy, C22 = dsyy/eyy, C66 = dsxy/gamma.
 * An isotropic 2-D solid has C11 = C22 = lambda + 2G, C12 = C21 = lambda, C66 = G. The
 * oedometric step measures C22 and C12 only (and infers G = (C22 - C12)/2 from isotropy);
 * the frame test gives the shear modulus directly. Isotropic projection: K = (C11 + C22 +
 * 2 C12') / 4 (C12' = (C12 + C21)/2), G = ((C11 + C22 - 2 C12') / 4 + C66) / 2, and the
 * plane-strain pair nu = (K - G) / (2 K), E = 2 G (1 + nu) (K = lambda + G of plane strain). */
typedef struct run_frame_test {
  int nloc;                       /* locations averaged */
  double rf, strain;              /* m, (-) */
  double C11, C12, C21, C22, C66; /* Pa, means over the locations */
  double sd_C66, sd_C22;          /* s.d. over the locations, Pa */
  double K, G, E_ps, nu_ps;       /* isotropic projection, Pa, (-) */
  double G_oed;                   /* (C22 - C12) / 2: the shear modulus isotropy would give, Pa */
  double seconds;
} run_frame_test;

int run_void_frame_test(const dem_sim *sim, dem_solver solver, double ratio, int64_t max_steps, int nloc,
                        const double *xc, const double *yc, double rf,
                        double rmax, double strain, run_frame_test *out);

/* The near-field comparison (run_void_sites.c): max |a - b| of component c (0 Ux, 1 Uy) over
 * the samples with |xrel| <= RUN_NEAR_FIELD where a is finite; a, b are n (ux, uy) pairs, m. */
double run_void_near_diff(size_t n, const double *xrel, const double *a, const double *b, int c);
/* Its scales: pk[0] = peak |Ux|, pk[1] = the peak subsidence; for a profile that only rises
 * (the removed weight lifts a soft box more than the cavity closes) pk[1] = peak |Uy|, and
 * the return is 1. */
int run_void_peaks(size_t n, const double *u, double pk[2]);

/* [void] sites (run_void_sites.c): the void of run_void_execute again at sites 2..N of the
 * same assembly (x + run_site_offset(k)), each from the state before the first void (a
 * snapshot), by the same method and equilibrium; the DEM profile of every site on the same
 * samples relative to its axis, the mean and standard deviation over the sites, and the
 * near-field errors of each site and of the mean against the BEM rows (computed once, the
 * cavity on the axis of a box of the DEM box's size: the same for every site). Writes /sites,
 * /sites_mean, /sites_profile, sites.csv and sites.png; m->sim is the first site's state again
 * on return. */
typedef struct run_model run_model;
#define RUN_SITES_CSV "sites.csv"
#define RUN_SITES_PNG "sites.png"
#define RUN_SITES_MAX_ROWS 4
typedef struct run_void_sites_in {
  const dem_zone *zone;          /* the first site's zone */
  dem_void_method method;
  const dem_void_params *params;
  const dem_void_driver *driver; /* the first site's (its equilibrium acts on m->sim) */
  const void *snap;              /* dem_snapshot_write_mem of the sim before the first void */
  size_t snap_size;
  int removed;                   /* the first site's deleted (or reduced) particles */
  size_t n;                      /* samples */
  const double *xrel;            /* sample abscissae relative to the axis, m */
  const double *dem_u;           /* the first site's DEM profile (ux, uy pairs), m */
  int nrows;                     /* BEM rows (at most RUN_SITES_MAX_ROWS); the last sets the s.d.'s scale */
  const char *const *row_names;
  const double *const *row_u;    /* each 2n (ux, uy pairs), m */
} run_void_sites_in;

int run_void_sites(run_model *m, const run_void_sites_in *in, doline_h5 *h5, const char *dir);

#endif
