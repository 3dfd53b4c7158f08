/* doline/dem_sinkhole.h: measurements of cavity growth and sinkhole collapse (paper 2.3, 3.4,
 * B5; DESIGN.md section 3 "Collapse and morphology").
 *
 * Cavity geometry. The cavity is the connected empty region around the removal zone, found on
 * a grid of square cells of size h over a window:
 *   - a cell is OPEN when its centre lies farther than the probe radius rp from every disk
 *     (a probe disk of radius rp fits there); pores between touching disks are narrower than
 *     rp (rp ~ half the smallest radius), so they are never open;
 *   - the cells above the surface profile (dem_surface_profile of the window) are SKY;
 *   - the open cells 4-connected to one another form components; of those with a cell within
 *     the seed radius of the seed point the largest (ties: the nearest) is the eroded cavity
 *     (the nearest alone would be a pore of the rubble under a fallen roof, with the cavity
 *     above it in reach); dilated by rp (every cell whose centre lies within rp of an eroded
 *     cell and outside every disk) it is the cavity;
 *   - a cavity whose eroded region touches a SKY cell is OPEN to the surface (a sinkhole, not a
 *     cavity; the flood does not enter the sky).
 * Height, width, top and bottom are the extents of the dilated cells (cell centres +- h/2).
 * Roof thickness (the overburden T of T/D_cav) = surface height at the x of the cavity's
 * highest cell minus the cavity top. Units m, m^2; unit thickness t = 1 m.
 *
 * Collapse onset (DESIGN 3, paper 3.4): the first round in which both the surface and the
 * subsurface above the zone move more than a threshold (default 0.05 m) in that round. The
 * destabilised zone (T/D_col, paper 2.3): the particles displaced more than a threshold since
 * the reference state; D_col is the width of the contiguous run of such particles around the
 * zone's axis in a horizontal band. */
#ifndef DOLINE_DEM_SINKHOLE_H
#define DOLINE_DEM_SINKHOLE_H

#include "doline/dem.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct dem_cavity_params {
  double x0, x1, y0, y1; /* search window, m (cells outside it are solid) */
  double cell;           /* grid cell size h, m (e.g. 0.25 x the smallest radius) */
  double probe;          /* probe radius rp, m (e.g. 0.5 x the smallest radius) */
  double seed_x, seed_y; /* seed point, m (e.g. the middle of the zone's flat side) */
  double seed_radius;    /* the seed cell must lie within this distance of the seed point, m */
} dem_cavity_params;

typedef struct dem_cavity {
  int found;              /* 1 when an open cell was within seed_radius of the seed */
  int open;               /* 1 when the cavity reaches the sky (open to the surface) */
  double area;            /* m^2: empty area of the dilated cavity (cells x h^2) */
  double x_left, x_right; /* m: horizontal extent */
  double y_bottom, y_top; /* m: vertical extent */
  double width, height;   /* m: x_right - x_left, y_top - y_bottom */
  double x_top;           /* m: x of the highest cell */
  double y_surface_above; /* m: surface profile height at x_top (NAN if no disk there) */
  double roof;            /* m: y_surface_above - y_top (overburden thickness T) */
  int cells;              /* dilated cavity cells */
} dem_cavity;

/* Measures the cavity (see above). A window without open cells near the seed gives
 * found = 0 and zero extents (not an error). Of several open components within seed_radius
 * the largest is the cavity. DOLINE_EINVAL for a bad or non-finite window, cell, probe or
 * seed, or a grid of more than 64 M cells; DOLINE_ENOMEM when the grid cannot be allocated. */
int dem_cavity_measure(const dem_sim *sim, const dem_cavity_params *p, dem_cavity *out);

/* Largest displacement increment |u1 - u0| over n points (ux/uy pairs), skipping points with
 * a non-finite component (deleted particles); 0 when none is finite. down_only = 1 uses the
 * downward part max(0, -(uy1 - uy0)) instead of the magnitude. */
double dem_motion_max(const double *ux0, const double *uy0, const double *ux1, const double *uy1,
                      int n, int down_only);

/* The round index of the collapse onset: the first k < n with surface[k] > threshold and
 * subsurface[k] > threshold (per-round motions, m); -1 when none. */
int dem_collapse_onset(const double *surface, const double *subsurface, int n, double threshold);

/* Destabilised zone width: particles (x[i], y[i]) with displacement magnitude umag[i] >
 * threshold and y in [y_lo, y_hi] mark bins of size bin (m) along x; the contiguous run of
 * marked bins containing (or nearest to) xc gives [*x_left, *x_right] (m, bin edges). Returns
 * the width (0 when no particle is marked). Non-finite entries are skipped. */
double dem_destabilised_width(const double *x, const double *y, const double *umag, int n,
                              double y_lo, double y_hi, double threshold, double xc, double bin,
                              double *x_left, double *x_right);

#ifdef __cplusplus
}
#endif
#endif
