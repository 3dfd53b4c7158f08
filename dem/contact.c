/* dem/contact.c: the PFC5 linear contact law for particle pairs and particle-wall contacts
 * (DESIGN.md section 3). Normal force Fn = kn x overlap (compression only, absolute), shear
 * force incremental dFs = -ks vt dt, Coulomb-limited by mu Fn, optional viscous dashpots
 * (fraction beta of critical, c = 2 beta sqrt(m_c k), m_c = m1 m2 / (m1 + m2)). The contact
 * exists (is listed, may be bonded) while the gap is below gs + skin; it carries force only
 * while the disks overlap, and its shear history is reset when they separate.
 * The contact point is the middle of the overlap, lever arms l_i = R_i - overlap / 2. */
#include <math.h>

#include "dem_internal.h"

void dem_pair_forces(dem_sim *s)
{
  const dem_particles *p = &s->p;
  dem_pairs *pr = &s->pr;
  const double dt = s->dt;
  const dem_mix *mix = s->mix;
  const double *restrict x = p->x, *restrict y = p->y, *restrict r = p->r;
  const double *restrict vx = p->vx, *restrict vy = p->vy, *restrict w = p->w;
  const double *restrict m = p->m;
  const int *restrict pi = pr->i, *restrict pj = pr->j, *restrict pm = pr->mix;
  double *restrict fsh = pr->fs, *restrict fnl = pr->fn;
  double *restrict ox = pr->ox, *restrict oy = pr->oy, *restrict oi = pr->oi, *restrict oj = pr->oj;
  const int np = pr->n;
  int any_anneal = 0;
#pragma omp parallel for schedule(static) num_threads(s->nthreads) reduction(| : any_anneal)
  for (int k = 0; k < np; k++) {
    const int i = pi[k], j = pj[k];
    const double dx = x[j] - x[i], dy = y[j] - y[i], sum = r[i] + r[j];
    const double d2 = dx * dx + dy * dy;
    if (d2 >= sum * sum) {
      fsh[k] = 0.0;
      fnl[k] = 0.0;
      ox[k] = oy[k] = oi[k] = oj[k] = 0.0;
      continue;
    }
    const dem_mix *c = &mix[pm[k]];
    const double d = sqrt(d2), inv = 1.0 / d, nx = dx * inv, ny = dy * inv, ov = sum - d;
    const double kn = dem_pair_kn(c, r[i], r[j]), ks = kn * c->inv_kratio;
    const double li = r[i] - 0.5 * ov, lj = r[j] - 0.5 * ov;
    const double dvx = vx[j] - vx[i], dvy = vy[j] - vy[i];
    const double vn = dvx * nx + dvy * ny;
    const double vt = -dvx * ny + dvy * nx - (w[i] * li + w[j] * lj);
    double fn = kn * ov;
    double fs = fsh[k] - ks * vt * dt;
    const double fmax = c->friction * fn;
    int slip = 0;
    if (fabs(fs) > fmax) {
      fs = copysign(fmax, fs);
      slip = 1;
    }
    fsh[k] = fs;
    if (c->damp_n > 0.0 || c->damp_s > 0.0) {
      const double mc = m[i] * m[j] / (m[i] + m[j]);
      fn -= 2.0 * c->damp_n * sqrt(mc * kn) * vn;
      if (!slip)
        fs -= 2.0 * c->damp_s * sqrt(mc * ks) * vt;
    }
    fnl[k] = fn;
    ox[k] = fn * nx - fs * ny;
    oy[k] = fn * ny + fs * nx;
    oi[k] = -li * fs;
    oj[k] = -lj * fs;
    if (c->anneal && !pr->bonded[k]) {
      pr->anneal_req[k] = 1;
      any_anneal = 1;
    }
  }
  s->any_anneal = any_anneal;
}

void dem_wall_forces(dem_sim *s)
{
  const dem_particles *p = &s->p;
  dem_wcontacts *wc = &s->wc;
  const double dt = s->dt;
  const int nw = wc->n;
#pragma omp parallel for schedule(static) num_threads(s->nthreads)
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
