/* dem/contact.c: the PFC5 linear contact law for particle pairs and particle-wall contacts
 * (DESIGN.md section 3). Normal force Fn = kn x overlap (compression only, absolute), shear
 * force incremental dFs = -ks vt dt, Coulomb-limited by mu Fn, optional viscous dashpots
 * (fraction beta of critical, c = 2 beta sqrt(m_c k), m_c = m1 m2 / (m1 + m2)). The contact
 * exists (is listed, may be bonded) while the gap is below gs + skin; it carries force only
 * while the disks overlap, and its shear history is reset when they separate.
 * The contact point is the middle of the overlap, lever arms l_i = R_i - overlap / 2. */
#include <math.h>

#include "dem_internal.h"
#include "pbond_law.h"

/* Loops over particles i, their pairs (i, j) with i first (pr_start ranges), then their
 * bonds with i first (pbond_law.h): the force on i is summed here, pairs then bonds, into
 * p->fx/fy/mz (and |F| into p->fsum when the solve ratio is wanted); the forces on j and
 * j's moments go to pr->out / bd->out (3 each) for the gather in cycle.c. Each particle
 * belongs to one iteration, so there is no race. */
static inline __attribute__((always_inline)) void forces(dem_sim *s, const int want_ratio)
{
  dem_particles *p = &s->p;
  dem_pairs *pr = &s->pr;
  const double dt = s->dt;
  const dem_mix *mix = s->mix;
  const double *restrict x = p->x, *restrict y = p->y, *restrict r = p->r;
  const double *restrict vx = p->vx, *restrict vy = p->vy, *restrict w = p->w;
  const double *restrict pkn = pr->kn, *restrict pcn = pr->cn, *restrict pcs = pr->cs;
  double *restrict ax = p->fx, *restrict ay = p->fy, *restrict am = p->mz, *restrict af = p->fsum;
  const int *restrict pj = pr->j, *restrict pm = pr->mix, *restrict pst = s->pr_start;
  double *restrict fsh = pr->fs, *restrict fnl = pr->fn;
  double *restrict out = pr->out;
  const int n = p->n;
  int any_anneal = 0, any_break = 0;
  const int have_bonds = s->bd.n > 0;
#pragma omp parallel for schedule(dynamic, DEM_CHUNK) num_threads(s->nthreads) if (DEM_PAR(n)) \
    reduction(| : any_anneal, any_break)
  for (int i = 0; i < n; i++) {
    double sx = 0.0, sy = 0.0, sm = 0.0, sf = 0.0;
    const double xi = x[i], yi = y[i], ri = r[i], vxi = vx[i], vyi = vy[i], wi = w[i];
    for (int k = pst[i]; k < pst[i + 1]; k++) {
      const int j = pj[k];
      double *o = out + 3 * (size_t)k;
      const double dx = x[j] - xi, dy = y[j] - yi, sum = ri + r[j];
      const double d2 = dx * dx + dy * dy;
      if (d2 >= sum * sum) {
        fsh[k] = 0.0;
        fnl[k] = 0.0;
        o[0] = o[1] = o[2] = 0.0;
        continue;
      }
      const dem_mix *c = &mix[pm[k]];
      const double d = sqrt(d2), inv = 1.0 / d, nx = dx * inv, ny = dy * inv, ov = sum - d;
      const double kn = pkn[k], ks = kn * c->inv_kratio;
      const double li = ri - 0.5 * ov, lj = r[j] - 0.5 * ov;
      const double dvx = vx[j] - vxi, dvy = vy[j] - vyi;
      const double vn = dvx * nx + dvy * ny;
      const double vt = -dvx * ny + dvy * nx - (wi * li + w[j] * lj);
      double fn = kn * ov;
      double fs = fsh[k] - ks * vt * dt;
      const double fmax = c->friction * fn;
      int slip = 0;
      if (fabs(fs) > fmax) {
        fs = copysign(fmax, fs);
        slip = 1;
      }
      fsh[k] = fs;
      fn -= pcn[k] * vn;
      if (!slip)
        fs -= pcs[k] * vt;
      fnl[k] = fn;
      const double fx = fn * nx - fs * ny, fy = fn * ny + fs * nx;
      o[0] = fx;
      o[1] = fy;
      o[2] = -lj * fs;
      sx -= fx;
      sy -= fy;
      sm -= li * fs;
      if (want_ratio)
        sf += sqrt(fx * fx + fy * fy);
      if (c->anneal && !pr->bonded[k]) {
        pr->anneal_req[k] = 1;
        any_anneal = 1;
      }
    }
    if (have_bonds) {
      double acc[4] = {sx, sy, sm, sf};
      any_break |= dem_bond_particle(s, i, want_ratio, acc);
      sx = acc[0];
      sy = acc[1];
      sm = acc[2];
      sf = acc[3];
    }
    ax[i] = sx;
    ay[i] = sy;
    am[i] = sm;
    if (want_ratio)
      af[i] = sf;
  }
  s->any_anneal = any_anneal;
  s->any_break = any_break;
}

void dem_forces(dem_sim *s, int want_ratio)
{
  if (want_ratio)
    forces(s, 1);
  else
    forces(s, 0);
}

void dem_wall_forces(dem_sim *s)
{
  const dem_particles *p = &s->p;
  dem_wcontacts *wc = &s->wc;
  const double dt = s->dt;
  const int nw = wc->n;
#pragma omp parallel for schedule(static) num_threads(s->nthreads) if (DEM_PAR(nw))
  for (int k = 0; k < nw; k++) {
    const int i = wc->i[k];
    const dem_wall *wl = &s->wall[wc->w[k]];
    const double ex = wl->x1 - wl->x0, ey = wl->y1 - wl->y0;
    double t = ((p->x[i] - wl->x0) * ex + (p->y[i] - wl->y0) * ey) / (ex * ex + ey * ey);
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    const double dx = wl->x0 + t * ex - p->x[i], dy = wl->y0 + t * ey - p->y[i];
    const double d2 = dx * dx + dy * dy, ri = p->r[i];
    if (d2 >= ri * ri || d2 == 0.0) {
      wc->fs[k] = wc->fn[k] = 0.0;
      wc->ox[k] = wc->oy[k] = wc->om[k] = 0.0;
      continue;
    }
    const double d = sqrt(d2), nx = dx / d, ny = dy / d, ov = ri - d;
    const double kn = dem_wall_kn(wl), ks = kn / wl->kratio, li = ri - 0.5 * ov;
    const double dvx = wl->vx - p->vx[i], dvy = wl->vy - p->vy[i];
    const double vn = dvx * nx + dvy * ny;
    const double vt = -dvx * ny + dvy * nx - p->w[i] * li;
    double fn = kn * ov, fs = wc->fs[k] - ks * vt * dt;
    const double fmax = wl->friction * fn;
    int slip = 0;
    if (fabs(fs) > fmax) {
      fs = copysign(fmax, fs);
      slip = 1;
    }
    wc->fs[k] = fs;
    const dem_mix *c = &s->mix[p->mat[i] * s->nmat + p->mat[i]];
    if (c->damp_n > 0.0 || c->damp_s > 0.0) {
      fn -= 2.0 * c->damp_n * sqrt(p->m[i] * kn) * vn;
      if (!slip)
        fs -= 2.0 * c->damp_s * sqrt(p->m[i] * ks) * vt;
    }
    wc->fn[k] = fn;
    /* force on the wall is fn n + fs t; the particle gets the opposite */
    wc->ox[k] = -(fn * nx - fs * ny);
    wc->oy[k] = -(fn * ny + fs * nx);
    wc->om[k] = -li * fs;
  }
}
