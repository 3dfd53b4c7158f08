/* dem/assembly_deposit.c: geometric deposition of disks (placement DEM_PLACE_DEPOSIT of
 * dem_assembly_generate, doline/dem_assembly.h). Each disk is dropped at a random x above
 * the disks already placed, falls vertically to the first disk (or the floor) it meets and
 * rolls down over the disks (steepest descent, no friction) until it rests stably: on the
 * floor, on a disk and a side wall, or in the cradle of two disks (the upward vector in the
 * cone of the two contact normals, i.e. two compressive forces carry its weight). The result
 * is a packing that is stable disk by disk under gravity and contact-connected down to the
 * floor, so gravity settling only has to find the elastic compression and the few
 * rearrangements of the frictional packing, instead of ~1 s of granular compaction after a
 * placement without gravity (bench/RESULTS.md "DEM assembly: fast generation"; the A2 end
 * state is the same: a gravity-settled packing of the same radii). The geometry uses radii
 * shrunk by (1 - DEP_EPS), so the contacts it creates overlap by DEP_EPS (Ra + Rb) with
 * the true radii and are active (carry force, enter the static stiffness) from the start. */
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_rng.h>

#include "dem_internal.h"

#define DEP_EPS 1e-7
#define DEP_MAXMOVES 10000 /* roll/fall events per disk before it is left where it is */

typedef struct dep {
  double X0, X1, Y0;           /* walls: left, right, floor */
  double cell;                 /* grid cell (>= 2 rmax (1 + eps)) */
  int nx, ny;                  /* grid size (ny rows grow) */
  int *head, *next;            /* cell lists */
  double *x, *y, *r;           /* placed disks (radii shrunk by 1 - DEP_EPS in r) */
  int *coltop;                 /* highest occupied row per column (-1: empty) */
  double rmax;
} dep;

static int grow_rows(dep *d, int need)
{
  if (need < d->ny)
    return 0;
  int ny = d->ny;
  while (ny <= need)
    ny = ny * 3 / 2 + 8;
  int *h = realloc(d->head, sizeof(int) * (size_t)d->nx * (size_t)ny);
  if (!h)
    return -1;
  for (size_t c = (size_t)d->nx * (size_t)d->ny; c < (size_t)d->nx * (size_t)ny; c++)
    h[c] = -1;
  d->head = h;
  d->ny = ny;
  return 0;
}

static int insert(dep *d, int k)
{
  int ix = (int)((d->x[k] - d->X0) / d->cell), iy = (int)((d->y[k] - d->Y0) / d->cell);
  ix = ix < 0 ? 0 : (ix >= d->nx ? d->nx - 1 : ix);
  iy = iy < 0 ? 0 : iy;
  if (grow_rows(d, iy))
    return -1;
  size_t c = (size_t)iy * (size_t)d->nx + (size_t)ix;
  d->next[k] = d->head[c];
  d->head[c] = k;
  if (iy > d->coltop[ix])
    d->coltop[ix] = iy;
  return 0;
}

/* Vertical fall of a disk of radius r at x from height ytop (centre): the landing height and
 * the disk hit (-1: the floor). Disks whose contact height is above ytop + tol are passed
 * (they are beside or above the disk); `skip` is never hit. */
static double fall(const dep *d, double x, double r, double ytop, int skip, int *hit)
{
  const int ix = (int)((x - d->X0) / d->cell);
  int jx0 = ix - 1 < 0 ? 0 : ix - 1, jx1 = ix + 1 >= d->nx ? d->nx - 1 : ix + 1;
  int top = -1;
  for (int jx = jx0; jx <= jx1; jx++)
    top = d->coltop[jx] > top ? d->coltop[jx] : top;
  double best = d->Y0 + r;
  *hit = -1;
  const double tol = 1e-9 * (1.0 + fabs(ytop));
  for (int iy = top; iy >= 0; iy--) {
    /* disks of this row and below give contact heights below (row top) + r + rmax */
    if (best >= d->Y0 + (iy + 1) * d->cell + r + d->rmax)
      break;
    for (int jx = jx0; jx <= jx1; jx++)
      for (int q = d->head[(size_t)iy * (size_t)d->nx + (size_t)jx]; q >= 0; q = d->next[q]) {
        if (q == skip)
          continue;
        double dx = x - d->x[q], D = r + d->r[q];
        if (fabs(dx) >= D)
          continue;
        double yc = d->y[q] + sqrt(D * D - dx * dx);
        if (yc > ytop + tol || yc <= best)
          continue;
        best = yc;
        *hit = q;
      }
  }
  return best;
}

/* Up vector = a nA + b nB with a, b >= 0: two compressive contact forces carry the weight. */
static int cradle(double nax, double nay, double nbx, double nby)
{
  double det = nax * nby - nay * nbx;
  if (fabs(det) < 1e-14)
    return 0;
  double a = (0.0 * nby - 1.0 * nbx) / det, b = (nax * 1.0 - nay * 0.0) / det;
  return a >= 0.0 && b >= 0.0;
}

/* Places disk k (radius d->r[k], shrunk) dropped at x0. Returns the number of events, or
 * -1 when it was left after DEP_MAXMOVES events (still without overlap). */
static int drop(dep *d, int k, double x0, gsl_rng *rng)
{
  const double r = d->r[k];
  double xc = fmin(fmax(x0, d->X0 + r), d->X1 - r), yc = INFINITY;
  int piv = -1, moves = 0;
  /* fall from above */
  yc = fall(d, xc, r, INFINITY, -1, &piv);
  for (moves = 0; moves < DEP_MAXMOVES; moves++) {
    if (piv < 0)
      break; /* on the floor */
    const double xa = d->x[piv], ya = d->y[piv], D = r + d->r[piv];
    double dx = xc - xa;
    int s = dx > 0.0 ? 1 : (dx < 0.0 ? -1 : (gsl_rng_uniform(rng) < 0.5 ? -1 : 1));
    /* at a side wall and rolling into it: at rest on the pivot and the wall */
    const double wtol = 1e-12 * (fabs(d->X0) + fabs(d->X1) + r);
    if ((s < 0 && xc <= d->X0 + r + wtol) || (s > 0 && xc >= d->X1 - r - wtol))
      break;
    /* angle from the vertical above the pivot, rolling towards s: phi0 .. pi/2 */
    double phi0 = atan2(fabs(dx), yc - ya);
    if (phi0 < 0.0)
      phi0 = 0.0;
    double phi_ev = M_PI / 2, ev_x = 0, ev_y = 0;
    int ev = 0, ev_q = -1; /* 0 none, 1 disk, 2 wall, 3 floor */
    /* side wall */
    {
      double xw = s > 0 ? d->X1 - r : d->X0 + r, sn = s * (xw - xa) / D;
      if (sn >= 0.0 && sn < 1.0) {
        double ph = asin(sn);
        if (ph >= phi0 - 1e-12 && ph < phi_ev)
          phi_ev = fmax(ph, phi0), ev = 2;
      }
    }
    /* floor */
    {
      double cs = (d->Y0 + r - ya) / D;
      if (cs > 0.0 && cs < 1.0) {
        double ph = acos(cs);
        if (ph >= phi0 && ph < phi_ev)
          phi_ev = ph, ev = 3;
      }
    }
    /* disks in reach of the rolling disk: |B - A| < D + r + rB */
    const int ix = (int)((xa - d->X0) / d->cell), iy = (int)((ya - d->Y0) / d->cell);
    for (int jy = iy - 2; jy <= iy + 2; jy++) {
      if (jy < 0 || jy >= d->ny)
        continue;
      for (int jx = ix - 2; jx <= ix + 2; jx++) {
        if (jx < 0 || jx >= d->nx)
          continue;
        for (int q = d->head[(size_t)jy * (size_t)d->nx + (size_t)jx]; q >= 0; q = d->next[q]) {
          if (q == piv)
            continue;
          double bx = d->x[q] - xa, by = d->y[q] - ya, L2 = bx * bx + by * by, L = sqrt(L2);
          double Db = r + d->r[q];
          if (L >= D + Db || L <= fabs(D - Db) || L == 0.0)
            continue;
          /* intersections of |c - A| = D and |c - B| = Db */
          double a = (D * D - Db * Db + L2) / (2.0 * L), h2 = D * D - a * a;
          if (h2 < 0.0)
            continue;
          double h = sqrt(h2), mx = a * bx / L, my = a * by / L;
          for (int sg = -1; sg <= 1; sg += 2) {
            double px = mx + sg * h * (-by) / L, py = my + sg * h * bx / L;
            if (py < 0.0 || s * px < 0.0)
              continue; /* below the pivot's centre line or on the other side */
            double ph = atan2(s * px, py);
            if (ph <= phi0 + 1e-9) {
              /* touching B now (just rolled off it, or just met it): an event only if the
               * path goes into B, t . (c - B) < 0 with t = dc/dphi */
              if (ph < phi0 - 1e-9)
                continue;
              const double cx = xc - d->x[q], cy = yc - d->y[q];
              if (s * cos(phi0) * cx - sin(phi0) * cy >= 0.0)
                continue;
              ph = phi0, px = xc - xa, py = yc - ya;
            }
            if (ph < phi_ev || (ev != 1 && ph <= phi_ev))
              phi_ev = ph, ev = 1, ev_q = q, ev_x = xa + px, ev_y = ya + py;
          }
        }
      }
    }
    if (ev == 0) {
      /* rolls off the pivot at its centre height and falls again */
      xc = fmin(fmax(xa + s * D, d->X0 + r), d->X1 - r);
      yc = ya;
      yc = fall(d, xc, r, yc, piv, &piv);
      continue;
    }
    if (ev == 2 || ev == 3) {
      xc = xa + s * D * sin(phi_ev);
      yc = ya + D * cos(phi_ev);
      if (ev == 2)
        xc = s > 0 ? d->X1 - r : d->X0 + r;
      else
        yc = d->Y0 + r;
      piv = -1; /* at rest (the wall or floor with the pivot) */
      break;
    }
    xc = ev_x;
    yc = ev_y;
    const double nax = (xc - xa) / D, nay = (yc - ya) / D;
    const double Db = r + d->r[ev_q], nbx = (xc - d->x[ev_q]) / Db, nby = (yc - d->y[ev_q]) / Db;
    if (cradle(nax, nay, nbx, nby)) {
      piv = -1;
      break;
    }
    piv = ev_q; /* it leaves the old pivot and rolls on the new one */
  }
  if (piv < 0 && !isfinite(yc))
    yc = d->Y0 + r;
  d->x[k] = xc;
  d->y[k] = yc;
  return moves >= DEP_MAXMOVES ? -1 : moves;
}

/* Deposits n disks of radii r[k] (in order) between the walls x = x0, x0 + width on the floor
 * y = y0; x positions from rng. Fills x, y. *nstuck counts disks left after DEP_MAXMOVES. */
int dem_assembly_deposit_(gsl_rng *rng, double x0, double y0, double width, int n, const double *r,
                          double rmax, double *x, double *y, int *nstuck)
{
  dep d = {0};
  d.X0 = x0, d.X1 = x0 + width, d.Y0 = y0;
  d.rmax = rmax;
  d.cell = 2.0 * d.rmax * (1.0 + 1e-9);
  d.nx = (int)(width / d.cell);
  if (d.nx < 1)
    d.nx = 1;
  d.cell = fmax(d.cell, width / d.nx);
  d.ny = 0;
  d.x = x, d.y = y;
  d.r = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
  d.next = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
  d.coltop = malloc(sizeof(int) * (size_t)d.nx);
  int rc = DOLINE_OK;
  if (!d.r || !d.next || !d.coltop || grow_rows(&d, 16)) {
    rc = doline_error(DOLINE_ENOMEM, "dem: cannot allocate the deposition grid");
    goto out;
  }
  for (int c = 0; c < d.nx; c++)
    d.coltop[c] = -1;
  *nstuck = 0;
  for (int k = 0; k < n; k++) {
    d.r[k] = r[k] * (1.0 - DEP_EPS);
    double xd = x0 + width * gsl_rng_uniform(rng);
    if (drop(&d, k, xd, rng) < 0)
      (*nstuck)++;
    if (insert(&d, k)) {
      rc = doline_error(DOLINE_ENOMEM, "dem: cannot grow the deposition grid");
      goto out;
    }
  }
out:
  free(d.r), free(d.next), free(d.coltop), free(d.head);
  return rc;
}
