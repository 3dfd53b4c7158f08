/* dem/pbond_law.h: the parallel-bond law (PFC5 linearpbond, Potyondy & Cundall 2004;
 * DESIGN.md section 3) for the bonds of one particle, inlined into the force loop of
 * contact.c so that pairs and bonds share one pass and one barrier per step.
 * Incremental force and moment: dFn = kbn Ab dun (tension positive, dun the opening),
 * dFs = -kbs Ab dus, dM = -kbn Ib dtheta; failure when sigma = Fn/Ab + beta |M| Rb/Ib
 * >= sigma_c (tension) or tau = |Fs|/Ab >= c - (Fn/Ab) tan(phi) (shear). The bond centre is
 * the middle of the gap (lever arms l_i = R_i + g/2). A broken bond stops acting in the step
 * it breaks. Bonds are sorted by first particle: bstart[i]..bstart[i+1]-1 have i first; the
 * force on i is added to acc (x, y, moment, |F|) in bond order, the force on j and j's
 * moment go to bd->out (3 per bond) for the gather in cycle.c. Returns 1 if a bond broke. */
#ifndef DOLINE_DEM_PBOND_LAW_H
#define DOLINE_DEM_PBOND_LAW_H

#include <math.h>

#include "dem_internal.h"

static inline __attribute__((always_inline)) int dem_bond_particle(dem_sim *s, const int i,
                                                                  const int want_ratio,
                                                                  double acc[4])
{
  dem_particles *p = &s->p;
  dem_bonds *b = &s->bd;
  const double dt = s->dt;
  const int *restrict bst = s->bstart;
  const double *restrict x = p->x, *restrict y = p->y, *restrict r = p->r;
  const double *restrict vx = p->vx, *restrict vy = p->vy, *restrict w = p->w;
  const int *restrict bj = b->j, *restrict bm = b->mix;
  double *restrict bfn = b->fn, *restrict bfs = b->fs, *restrict bmb = b->mb, *restrict out = b->out;
  unsigned char *restrict state = b->state;
  const double *restrict kbn = b->kbn;
  const dem_mix *mix = s->mix;
  int any = 0;
  double sx = 0.0, sy = 0.0, sm = 0.0, sf = 0.0;
  const double xi = x[i], yi = y[i], ri = r[i], vxi = vx[i], vyi = vy[i], wi = w[i];
    for (int k = bst[i]; k < bst[i + 1]; k++) {
      double *o = out + 3 * (size_t)k;
      if (!state[k]) {
        o[0] = o[1] = o[2] = 0.0;
        continue;
      }
      const int j = bj[k];
      const dem_mix *c = &mix[bm[k]];
      const double rj = r[j], dx = x[j] - xi, dy = y[j] - yi;
      const double d = sqrt(dx * dx + dy * dy), inv = 1.0 / d, nx = dx * inv, ny = dy * inv;
      const double g = d - ri - rj, li = ri + 0.5 * g, lj = rj + 0.5 * g;
      /* Rb = lambda min(R1, R2), Ab = 2 Rb, Ib = 2 Rb^3 / 3 (t = 1 m); kbn precomputed */
      const double rb = c->pb_rmul * (ri < rj ? ri : rj), ab = 2.0 * rb;
      const double knA = kbn[k] * ab, ksA = knA * c->pb_inv_kratio;
      const double knI = kbn[k] * (2.0 / 3.0) * rb * rb * rb;
      const double dvx = vx[j] - vxi, dvy = vy[j] - vyi;
      const double vn = dvx * nx + dvy * ny;
      const double vt = -dvx * ny + dvy * nx - (wi * li + w[j] * lj);
      const double fn = bfn[k] + knA * vn * dt;
      const double fs = bfs[k] - ksA * vt * dt;
      const double mb = bmb[k] - knI * (w[j] - wi) * dt;
      bfn[k] = fn;
      bfs[k] = fs;
      bmb[k] = mb;
      /* failure tests multiplied through by 2 Rb^2 > 0 (no division per step):
       * sigma >= sigma_c  <=>  Fn Rb + 3 beta |M| >= 2 sigma_c Rb^2;
       * tau >= c - (Fn/Ab) tan(phi)  <=>  |Fs| >= c Ab - Fn tan(phi) */
      const int ten = fn * rb + 3.0 * c->pb_mcf * fabs(mb) >= 2.0 * c->pb_ten * rb * rb;
      const int shr = fabs(fs) >= c->pb_coh * ab - fn * c->pb_tanphi;
      if (ten || shr) {
        b->brk[k] = ten ? DEM_BREAK_TENSION : DEM_BREAK_SHEAR;
        state[k] = 0;
        o[0] = o[1] = o[2] = 0.0;
        any = 1;
        continue;
      }
      /* force on j: -Fn n (tension pulls j back) + Fs t; moments -l Fs -/+ M */
      const double fx = -fn * nx - fs * ny, fy = -fn * ny + fs * nx;
      o[0] = fx;
      o[1] = fy;
      o[2] = -lj * fs + mb;
      sx -= fx;
      sy -= fy;
      sm += -li * fs - mb;
      if (want_ratio)
        sf += sqrt(fx * fx + fy * fy);
    }
  acc[0] += sx;
  acc[1] += sy;
  acc[2] += sm;
  acc[3] += sf;
  return any;
}

#endif
