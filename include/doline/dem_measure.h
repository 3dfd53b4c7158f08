/* doline/dem_measure.h: measurement in a DEM assembly (paper B5.2): measurement circles
 * (average stress with PFC's porosity correction, porosity, strain rate, principal stresses),
 * the surface particle line and topographic profile, extensometers, marker particles and
 * histories.
 *
 * STRESS SIGN: every stress reported here is COMPRESSION NEGATIVE (the paper's convention).
 *
 * Average stress of a measurement circle (Potyondy & Cundall 2004 eq. 12-13, PFC manual):
 *   sigma = (1 - n) / sum_p A_p  sum_{p in circle} sum_{c of p} (x_c - x_p) (x) F_c,p
 * over the particles p whose centre lies in the circle (A_p = pi R_p^2 their areas, n the
 * porosity of the circle, x_c the contact point, F_c,p the force of contact c on p: linear
 * contact with dashpot, parallel bond force, wall contacts). For a contact between two
 * particles of the circle this is -(F (x) L) with L the branch vector and F the force on its
 * end, the paper's sigma = -(1/V) sum F (x) L; the factor (1 - n)/sum A_p replaces 1/V and
 * corrects for particles cut by the circle. Bond moments are not part of the formula; the
 * tensor is symmetrised. Contact forces are evaluated from the current geometry and the
 * stored shear/bond histories (identical to the forces of the last step up to the last
 * position update), so measurements are valid at any time, also right after a deletion.
 *
 * Porosity: n = 1 - (area of the particles inside the circle, disks cut exactly) / (pi r^2).
 * Strain rate: the velocity gradient L minimising sum_p |(v_p - v_mean) - L (x_p - x_mean)|^2
 * over the particles of the circle (least squares, paper B5.2); rate = sym(L), spin = skew. */
#ifndef DOLINE_DEM_MEASURE_H
#define DOLINE_DEM_MEASURE_H

#include "doline/dem.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct dem_mcircle {
  double x, y, r;            /* circle centre and radius, m */
  double sxx, syy, sxy;      /* average stress, Pa, COMPRESSION NEGATIVE */
  double s1, s3;             /* principal stresses, Pa: s1 most compressive (<= s3) */
  double tau_max;            /* (s3 - s1) / 2 >= 0, Pa */
  double angle;              /* direction of s1 from +x, rad, in (-pi/2, pi/2] */
  double porosity;           /* (-) */
  double dxx, dyy, dxy;      /* strain rate (sym. velocity gradient), 1/s */
  double spin;               /* (dvy/dx - dvx/dy) / 2, 1/s */
  int nparticles;            /* particles with centre in the circle */
  int ncontacts;             /* force-carrying contacts and bonds of those particles */
} dem_mcircle;

/* Measures n circles (centres xc[k], yc[k], radii rc[k]) in one pass over the contacts. */
int dem_measure_circles(dem_sim *sim, int n, const double *xc, const double *yc,
                        const double *rc, dem_mcircle *out);
int dem_measure_circle(dem_sim *sim, double x, double y, double r, dem_mcircle *out);

/* Principal values of a symmetric 2-D stress (compression negative): s1 <= s3. */
void dem_principal(double sxx, double syy, double sxy, double *s1, double *s3, double *angle);

/* Topographic profile: at each of nbins bin centres x_k = x0 + (k + 1/2)(x1 - x0)/nbins the
 * height of the highest disk surface above it (y_p + sqrt(R^2 - (x_k - x_p)^2)); NAN where no
 * disk covers x_k. */
int dem_surface_profile(const dem_sim *sim, double x0, double x1, int nbins, double *y);
/* The same at n arbitrary abscissae x (any order): y[k] the height of the highest disk surface
 * above x[k], NAN where no disk covers it. The deformed free surface: where the surface
 * particles of a profile have fallen into a void and were deleted, the ground is still there. */
int dem_surface_height(const dem_sim *sim, size_t n, const double *x, double *y);

/* ---- trackers: marker particles, the surface particle line ---- */

/* A set of particle IDs with reference positions (captured at creation or reset). */
typedef struct dem_tracker dem_tracker;

int dem_tracker_create(const dem_sim *sim, int n, const int *ids, dem_tracker **t);
/* Markers at the particles nearest to the points (xy[2k], xy[2k+1]). */
int dem_tracker_create_near(const dem_sim *sim, int n, const double *xy, dem_tracker **t);
/* The surface particle line: per x bin (as dem_surface_profile) the particle with the highest
 * top y + R among the BONDED ones (at least one intact bond) whose centre lies in the bin, or
 * among all there if none is bonded (bins without particles get ID -1). An unbonded grain on
 * top of a bonded ground is loose (it settled after the bonding, often on one contact): the
 * void's slight tilt of the ground can roll it by millimetres, a spike in the profile of many
 * times the ground's motion; an assembly without bonds keeps its highest particles. */
int dem_tracker_create_surface(const dem_sim *sim, double x0, double x1, int nbins,
                               dem_tracker **t);
/* A tracker as it was saved (IDs, -1 for an empty bin, and reference positions, e.g. from
 * dem_tracker_ids and dem_tracker_reference before a checkpoint); the sim is not consulted:
 * particles gone since give NAN in dem_tracker_get as always. */
int dem_tracker_restore(int n, const int *ids, const double *x0, const double *y0, dem_tracker **t);
void dem_tracker_destroy(dem_tracker *t);
int dem_tracker_size(const dem_tracker *t);
const int *dem_tracker_ids(const dem_tracker *t);
/* Takes the current positions as the new reference. */
int dem_tracker_reset(dem_tracker *t, const dem_sim *sim);
/* Current positions x, y and displacements ux, uy from the reference, m (any may be NULL).
 * Deleted particles (and empty bins) give NAN; *ngone (may be NULL) counts them. */
int dem_tracker_get(const dem_tracker *t, const dem_sim *sim, double *x, double *y, double *ux,
                    double *uy, int *ngone);
/* Reference positions, m. */
int dem_tracker_reference(const dem_tracker *t, double *x0, double *y0);
/* The surface particle line's deformed free surface. dem_tracker_surface_tops: the ground
 * height (dem_surface_height) above each slot's reference x now, m; taken with the reference,
 * it is top0 of dem_tracker_get_surface, which gives what dem_tracker_get gives, except that a
 * particle deleted since (fallen into a void) gets uy = ground height above its reference x now
 * minus top0 (ux stays NAN): the ground's subsidence where its surface particle is gone. */
int dem_tracker_surface_tops(const dem_tracker *t, const dem_sim *sim, double *top0);
int dem_tracker_get_surface(const dem_tracker *t, const dem_sim *sim, const double *top0, double *ux,
                            double *uy, int *ngone);

/* ---- extensometers ---- */

typedef struct dem_extensometer {
  int id_a, id_b;        /* particle IDs */
  double l0;             /* reference length |x_b - x_a|, m */
  double ex, ey;         /* reference unit direction from a to b */
} dem_extensometer;

/* Reference state of the pair now. */
int dem_extensometer_init(const dem_sim *sim, int id_a, int id_b, dem_extensometer *e);
/* Pair of particles nearest to (x, y) and to (x + dx, y + dy). */
int dem_extensometer_near(const dem_sim *sim, double x, double y, double dx, double dy,
                          dem_extensometer *e);
/* Strain along the reference direction: ((x_b - x_a) . e - l0) / l0 (extension positive), and
 * the length strain (|x_b - x_a| - l0) / l0 (length may be NULL). */
int dem_extensometer_strain(const dem_sim *sim, const dem_extensometer *e, double *strain,
                            double *length);

/* ---- histories ---- */

/* A table of named columns, one row appended per call. */
typedef struct dem_history dem_history;

int dem_history_create(dem_history **h);
void dem_history_destroy(dem_history *h);
/* Appends a row: values[k] under names[k]. A new name adds a column (earlier rows NAN);
 * columns not given in this row get NAN. */
int dem_history_append(dem_history *h, int n, const char *const *names, const double *values);
int dem_history_rows(const dem_history *h);
int dem_history_columns(const dem_history *h);
const char *dem_history_name(const dem_history *h, int col); /* NULL if out of range */
/* The column's values (rows entries), valid until the next append; NULL if unknown. */
const double *dem_history_column(const dem_history *h, const char *name);

#ifdef __cplusplus
}
#endif
#endif
