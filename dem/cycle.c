/* dem/cycle.c: one DEM cycle (forces, gather, motion), the solve ratio, cycling to
 * equilibrium, energies. Motion is leapfrog (central differences, paper A1): velocities at
 * half steps, v(t + dt/2) = v(t - dt/2) + (F + Fd) / m dt, x(t + dt) = x(t) + v(t + dt/2) dt,
 * with local non-viscous damping Fd = -alpha |F| sign(v) per degree of freedom.
 * Per-particle forces are gathered over the incidence lists in a fixed order and every
 * reduction is summed per fixed block of DEM_BLOCK particles, then over blocks in order,
 * so the state and the solve ratio do not depend on the number of threads.
 * The blow-up check (dem.h, dem_set_blowup_limit) is folded into the motion loop: each block
 * sums q = vx^2 + vy^2 + (omega Rmin)^2 of its particles (values already in registers; NaN and
 * infinity propagate into the sum). Every q of a block is <= its sum, so a block whose sum is
 * below the limit is clean; only a block at or above it is rescanned particle by particle
 * (rare: the RMS speed of its 1024 particles must reach limit / 32). No extra pass per step. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "dem_internal.h"

int dem_anneal(dem_sim *s); /* pbond.c */

static inline double sgn(double v) { return (v > 0.0) - (v < 0.0); }

enum { BLK = 6 }; /* per-block partial sums: ratio num, den, body work, damping work, E_k, q */

/* Inlined with constant flags (see update) so the common path has no flag tests.
 * Returns 1 when the sum of q over some block is not below vlim2 (see above). (A non-finite
 * force on a free degree of freedom makes its velocity non-finite; fixed ones: fixed_bad.) */
static inline __attribute__((always_inline)) int update_impl(dem_sim *s, const int want_ratio,
                                                             const int track, const int applied,
                                                             const double vlim2, const double rmin)
{
  dem_particles *p = &s->p;
  const dem_pairs *pr = &s->pr;
  const dem_bonds *bd = &s->bd;
  const dem_wcontacts *wc = &s->wc;
  const int n = p->n, nblk = (n + DEM_BLOCK - 1) / DEM_BLOCK;
  const double dt = s->dt, alpha = s->alpha, gx = s->grav[0], gy = s->grav[1];
  const double lim2 = 0.25 * s->skin * s->skin;
  const int *restrict inc = s->inc, *restrict ioff = s->inc_off;
  const int *restrict binc = s->binc, *restrict boff = s->binc_off;
  const int *restrict woff = s->wc_off;
  const double *restrict po = pr->out, *restrict bo = bd->out;
  double *restrict blk = s->blk;
  int moved = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(s->nthreads) if (DEM_PAR(n)) reduction(| : moved)
  for (int b = 0; b < nblk; b++) {
    double num = 0.0, den = 0.0, eb = 0.0, ed = 0.0, ek = 0.0, qs = 0.0;
    const int i1 = (b + 1) * DEM_BLOCK < n ? (b + 1) * DEM_BLOCK : n;
    for (int i = b * DEM_BLOCK; i < i1; i++) {
      /* fixed order: i-side sums of the force loops, then pairs and bonds with i second */
      double fx = p->fx[i], fy = p->fy[i], mz = p->mz[i], fsum = want_ratio ? p->fsum[i] : 0.0;
      for (int q = ioff[i]; q < ioff[i + 1]; q++) {
        const double *o = po + 3 * (size_t)inc[q];
        fx += o[0];
        fy += o[1];
        mz += o[2];
        if (want_ratio)
          fsum += sqrt(o[0] * o[0] + o[1] * o[1]);
      }
      for (int q = boff[i]; q < boff[i + 1]; q++) {
        const double *o = bo + 3 * (size_t)binc[q];
        fx += o[0];
        fy += o[1];
        mz += o[2];
        if (want_ratio)
          fsum += sqrt(o[0] * o[0] + o[1] * o[1]);
      }
      for (int k = woff[i]; k < woff[i + 1]; k++) {
        fx += wc->ox[k];
        fy += wc->oy[k];
        mz += wc->om[k];
        if (want_ratio)
          fsum += sqrt(wc->ox[k] * wc->ox[k] + wc->oy[k] * wc->oy[k]);
      }
      const double bx = p->m[i] * gx + (applied ? p->ex[i] : 0.0);
      const double by = p->m[i] * gy + (applied ? p->ey[i] : 0.0);
      fx += bx;
      fy += by;
      if (applied)
        mz += p->em[i];
      p->fx[i] = fx;
      p->fy[i] = fy;
      p->mz[i] = mz;
      const unsigned fix = p->fix[i];
      if (want_ratio && !fix) {
        num += sqrt(fx * fx + fy * fy);
        den += fsum + sqrt(bx * bx + by * by);
      }
      const double vx0 = p->vx[i], vy0 = p->vy[i], w0 = p->w[i];
      double vx1 = vx0, vy1 = vy0, w1 = w0, dfx = 0.0, dfy = 0.0, dm = 0.0;
      if (!(fix & DEM_FIX_X)) {
        dfx = -alpha * fabs(fx) * sgn(vx0);
        vx1 = vx0 + (fx + dfx) * p->im[i] * dt;
      }
      if (!(fix & DEM_FIX_Y)) {
        dfy = -alpha * fabs(fy) * sgn(vy0);
        vy1 = vy0 + (fy + dfy) * p->im[i] * dt;
      }
      if (!(fix & DEM_FIX_ROT)) {
        dm = -alpha * fabs(mz) * sgn(w0);
        w1 = w0 + (mz + dm) * p->iI[i] * dt;
      }
      p->vx[i] = vx1;
      p->vy[i] = vy1;
      p->w[i] = w1;
      p->x[i] += vx1 * dt;
      p->y[i] += vy1 * dt;
      p->th[i] += w1 * dt;
      const double ddx = p->x[i] - p->x0[i], ddy = p->y[i] - p->y0[i];
      if (!(ddx * ddx + ddy * ddy <= lim2)) /* also true for NaN */
        moved = 1;
      const double wr = w1 * rmin;
      qs += vx1 * vx1 + vy1 * vy1 + wr * wr;
      if (track) {
        const double ax = 0.5 * (vx0 + vx1), ay = 0.5 * (vy0 + vy1), aw = 0.5 * (w0 + w1);
        eb += (bx * ax + by * ay + (applied ? p->em[i] * aw : 0.0)) * dt;
        ed += (dfx * ax + dfy * ay + dm * aw) * dt;
        ek += 0.5 * p->m[i] * (ax * ax + ay * ay) + 0.5 * p->inertia[i] * aw * aw;
      }
    }
    blk[BLK * b + 0] = num;
    blk[BLK * b + 1] = den;
    blk[BLK * b + 2] = eb;
    blk[BLK * b + 3] = ed;
    blk[BLK * b + 4] = ek;
    blk[BLK * b + 5] = qs;
  }
  if (moved)
    s->dirty = 1;
  if (want_ratio) {
    double num = 0.0, den = 0.0;
    for (int b = 0; b < nblk; b++) {
      num += blk[BLK * b];
      den += blk[BLK * b + 1];
    }
    s->ratio = den > 0.0 ? num / den : 0.0;
  }
  if (track) {
    double ek = 0.0;
    for (int b = 0; b < nblk; b++) {
      s->e_body += blk[BLK * b + 2];
      s->e_damp += blk[BLK * b + 3];
      ek += blk[BLK * b + 4];
    }
    s->e_kin_sync = ek;
  }
  int bad = 0;
  for (int b = 0; b < nblk; b++)
    bad |= !(blk[BLK * b + 5] < vlim2);
  return bad;
}

/* The displacement limit f (dem.h): default when not set, <= 0 off. */
static double blowup_f(const dem_sim *s)
{
  return s->blowup_f == 0.0 ? DEM_BLOWUP_DEFAULT : s->blowup_f;
}

/* The limit of this step: vlim2 = (f Rmin / dt)^2, and *rmin = Rmin (the lever arm that turns
 * the rotation rate into a surface speed). Infinite when the runaway test is off, so that only
 * NaN and infinity fail. */
static void blowup_limits(dem_sim *s, double *vlim2, double *rmin)
{
  const double f = blowup_f(s);
  if (!(f > 0.0) || s->p.n == 0) {
    *vlim2 = INFINITY;
    *rmin = 1.0;
    return;
  }
  if (!(s->blowup_rmin > 0.0) || s->blowup_rebuilds != s->rebuilds) {
    /* radii change only through calls that force a rebuild: one scan per rebuild */
    double r = INFINITY;
    for (int i = 0; i < s->p.n; i++)
      r = s->p.r[i] < r ? s->p.r[i] : r;
    s->blowup_rmin = r;
    s->blowup_rebuilds = s->rebuilds;
  }
  const double vl = f * s->blowup_rmin / s->dt;
  *vlim2 = vl * vl;
  *rmin = s->blowup_rmin;
}

static int force_finite(const dem_particles *p, int i)
{
  return isfinite(p->fx[i]) && isfinite(p->fy[i]) && isfinite(p->mz[i]);
}

/* A non-finite force on a fixed degree of freedom changes no state (a free one makes the
 * velocity non-finite at once): tested once per dem_cycle (or dem_cycle_no_ratio) call, in its
 * last step, by this pass over the fixity bytes. */
static int fixed_bad(const dem_sim *s)
{
  const dem_particles *p = &s->p;
  int bad = 0;
  for (int i = 0; i < p->n; i++)
    if (p->fix[i])
      bad |= !force_finite(p, i);
  return bad;
}

/* After a flagged step: the first particle (storage order) that fails the test of each
 * particle, and why; DOLINE_OK when none does (the block sum alone was at the limit). */
static int blowup_report(const dem_sim *s, double vlim2, double rmin)
{
  const dem_particles *p = &s->p;
  const int off = !(blowup_f(s) > 0.0);
  for (int i = 0; i < p->n; i++) {
    const int flagged = !(s->blk[BLK * (i / DEM_BLOCK) + 5] < vlim2);
    if (!flagged && !p->fix[i])
      continue; /* a clean block; fixed particles: the force test */
    const double vx = p->vx[i], vy = p->vy[i], w = p->w[i], wr = w * rmin;
    const double q = vx * vx + vy * vy + wr * wr;
    char why[240];
    if (!force_finite(p, i)) {
      snprintf(why, sizeof why, "force or moment not finite");
    } else if (!isfinite(vx) || !isfinite(vy) || !isfinite(w)) {
      snprintf(why, sizeof why, "velocity not finite");
    } else if (q < vlim2 || !flagged) {
      continue;
    } else if (off) {
      snprintf(why, sizeof why, "speed %.4g m/s, rotation %.4g rad/s overflow", hypot(vx, vy), w);
    } else {
      snprintf(why, sizeof why, "runaway motion: speed %.4g m/s, rotation %.4g rad/s x smallest radius "
               "%.4g m: moves %.4g m in one step, limit %.3g x the smallest radius",
               hypot(vx, vy), w, rmin, sqrt(q) * s->dt, blowup_f(s));
    }
    return doline_error(DOLINE_ENUMERIC,
                        "dem: blow-up at step %lld (t = %.6g s, dt = %.4g s): particle ID %d: %s; "
                        "position (%.6g, %.6g) m, velocity (%.4g, %.4g) m/s, omega %.4g rad/s, "
                        "force (%.4g, %.4g) N, moment %.4g N m",
                        (long long)s->step, s->time, s->dt, p->id[i], why, p->x[i], p->y[i], vx, vy,
                        w, p->fx[i], p->fy[i], p->mz[i]);
  }
  return DOLINE_OK;
}

/* Motion of one step; returns the blow-up flag and the limits it was tested against. */
static int update(dem_sim *s, int want_ratio, int check_fixed, double *vlim2, double *rmin)
{
  blowup_limits(s, vlim2, rmin);
  const int bad = !want_ratio && !s->track_energy && !s->any_applied
                    ? update_impl(s, 0, 0, 0, *vlim2, *rmin)
                    : update_impl(s, want_ratio, s->track_energy, s->any_applied, *vlim2, *rmin);
  return bad | (check_fixed && fixed_bad(s));
}

int dem_set_blowup_limit(dem_sim *s, double f)
{
  if (!isfinite(f))
    return doline_error(DOLINE_ERANGE, "dem: blow-up limit %g must be finite (<= 0: off)", f);
  s->blowup_f = f > 0.0 ? f : -1.0;
  return DOLINE_OK;
}

double dem_blowup_limit(const dem_sim *s)
{
  const double f = blowup_f(s);
  return f > 0.0 ? f : 0.0;
}

/* Forces on the walls (serial, fixed order), wall work, wall motion. */
static void walls_step(dem_sim *s)
{
  const double dt = s->dt;
  for (int w = 0; w < s->nwall; w++)
    s->wall_fx[w] = s->wall_fy[w] = 0.0;
  for (int k = 0; k < s->wc.n; k++) {
    int w = s->wc.w[k];
    s->wall_fx[w] -= s->wc.ox[k];
    s->wall_fy[w] -= s->wc.oy[k];
    if (s->track_energy)
      s->e_wall += (s->wc.ox[k] * s->wall[w].vx + s->wc.oy[k] * s->wall[w].vy) * dt;
  }
  const double lim2 = 0.25 * s->skin * s->skin;
  for (int w = 0; w < s->nwall; w++) {
    dem_wall *wl = &s->wall[w];
    if (wl->vx == 0.0 && wl->vy == 0.0)
      continue;
    wl->x0 += wl->vx * dt;
    wl->x1 += wl->vx * dt;
    wl->y0 += wl->vy * dt;
    wl->y1 += wl->vy * dt;
    double dx = wl->x0 - s->wall_x0[w], dy = wl->y0 - s->wall_y0[w];
    if (dx * dx + dy * dy > lim2)
      s->dirty = 1;
  }
}

/* want_ratio: this step computes the solve ratio; last: the last step of a dem_cycle call (the
 * fixed-DOF force test) */
static int step_once(dem_sim *s, int want_ratio, int last)
{
  int rc;
  if (s->dirty && (rc = dem_rebuild(s)))
    return rc;
  if (s->bonds_dirty && (rc = dem_bond_csr(s)))
    return rc;
  dem_forces(s, want_ratio);
  dem_wall_forces(s);
  if (s->any_break && (rc = dem_bond_events(s)))
    return rc;
  if (s->any_anneal && (rc = dem_anneal(s)))
    return rc;
  double vlim2, rmin;
  const int bad = update(s, want_ratio, last, &vlim2, &rmin);
  walls_step(s);
  s->time += s->dt;
  s->step++;
  /* the step is complete (the state is the blown-up one); the message names it */
  return bad ? blowup_report(s, vlim2, rmin) : DOLINE_OK;
}

void dem_set_step_hook(dem_sim *s, void (*fn)(dem_sim *s, void *ctx), void *ctx)
{
  s->step_hook = fn;
  s->step_hook_ctx = fn ? ctx : NULL;
}

static int cycle(dem_sim *s, int64_t nsteps, int ratio)
{
  if (nsteps < 0)
    return doline_error(DOLINE_EINVAL, "dem: step count %lld must be >= 0", (long long)nsteps);
  for (int64_t k = 0; k < nsteps; k++) {
    const int last = k == nsteps - 1;
    int rc = step_once(s, ratio && last, last);
    if (rc)
      return rc;
    if (s->step_hook)
      s->step_hook(s, s->step_hook_ctx);
  }
  return DOLINE_OK;
}

int dem_cycle(dem_sim *s, int64_t nsteps)
{
  return cycle(s, nsteps, 1);
}

int dem_cycle_no_ratio(dem_sim *s, int64_t nsteps)
{
  return cycle(s, nsteps, 0);
}

int dem_cycle_to_equilibrium(dem_sim *s, double target, int64_t max_steps, double *ratio)
{
  if (!(target > 0.0) || max_steps < 0)
    return doline_error(DOLINE_EINVAL, "dem: ratio target %g must be > 0, step cap %lld >= 0",
                        target, (long long)max_steps);
  int64_t done = 0;
  while (done < max_steps) {
    int64_t chunk = max_steps - done < 10 ? max_steps - done : 10;
    int rc = dem_cycle(s, chunk);
    if (rc)
      return rc;
    done += chunk;
    if (s->ratio <= target) {
      if (ratio)
        *ratio = s->ratio;
      return DOLINE_OK;
    }
  }
  if (ratio)
    *ratio = s->ratio;
  return doline_error(DOLINE_ENOCONV, "dem: solve ratio %.3g above %.3g after %lld steps",
                      s->ratio, target, (long long)max_steps);
}

int dem_energies(const dem_sim *s, dem_energy *e)
{
  const dem_particles *p = &s->p;
  double ek = 0.0, ec = 0.0, eb = 0.0;
  for (int i = 0; i < p->n; i++)
    ek += 0.5 * p->m[i] * (p->vx[i] * p->vx[i] + p->vy[i] * p->vy[i]) +
          0.5 * p->inertia[i] * p->w[i] * p->w[i];
  for (int k = 0; k < s->pr.n; k++) {
    int i = s->pr.i[k], j = s->pr.j[k];
    double d = hypot(p->x[j] - p->x[i], p->y[j] - p->y[i]), ov = p->r[i] + p->r[j] - d;
    if (ov <= 0.0)
      continue;
    const dem_mix *c = &s->mix[s->pr.mix[k]];
    double kn = dem_pair_kn(c, p->r[i], p->r[j]), ks = kn * c->inv_kratio;
    ec += 0.5 * kn * ov * ov + 0.5 * s->pr.fs[k] * s->pr.fs[k] / ks;
  }
  for (int k = 0; k < s->wc.n; k++) {
    if (s->wc.fn[k] == 0.0)
      continue;
    /* the overlap from the geometry (as dem_wall_forces): wc.fn holds the dashpot's part too */
    const int i = s->wc.i[k];
    const dem_wall *w = &s->wall[s->wc.w[k]];
    const double ex = w->x1 - w->x0, ey = w->y1 - w->y0;
    double t = ((p->x[i] - w->x0) * ex + (p->y[i] - w->y0) * ey) / (ex * ex + ey * ey);
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    const double ov = p->r[i] - hypot(w->x0 + t * ex - p->x[i], w->y0 + t * ey - p->y[i]);
    if (ov <= 0.0)
      continue;
    double kn = dem_wall_kn(w), ks = kn / w->kratio;
    ec += 0.5 * kn * ov * ov + 0.5 * s->wc.fs[k] * s->wc.fs[k] / ks;
  }
  for (int k = 0; k < s->bd.n; k++) {
    if (!s->bd.state[k])
      continue;
    dem_bgeom g = dem_bond_geom(&s->mix[s->bd.mix[k]], p->r[s->bd.i[k]], p->r[s->bd.j[k]]);
    eb += 0.5 * (s->bd.fn[k] * s->bd.fn[k] / g.knA + s->bd.fs[k] * s->bd.fs[k] / g.ksA +
                 s->bd.mb[k] * s->bd.mb[k] / g.knI);
  }
  e->kinetic = ek;
  e->kinetic_sync = s->e_kin_sync;
  e->strain_contact = ec;
  e->strain_bond = eb;
  e->work_body = s->e_body;
  e->work_damping = s->e_damp;
  e->work_wall = s->e_wall;
  return DOLINE_OK;
}

/* ---- deletion ---- */

int dem_particles_delete(dem_sim *s, int n, const int *ids)
{
  if (n <= 0)
    return DOLINE_OK;
  unsigned char *del = calloc((size_t)s->p.n, 1);
  if (!del)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the deletion flags");
  for (int k = 0; k < n; k++) {
    if (ids[k] < 0 || ids[k] >= s->next_id || s->idx[ids[k]] < 0) {
      free(del);
      return doline_error(DOLINE_EINVAL, "dem: no particle with ID %d to delete", ids[k]);
    }
    del[s->idx[ids[k]]] = 1;
  }
  int rc = dem_compact(s, del);
  free(del);
  return rc;
}

int dem_particles_delete_if(dem_sim *s, int (*pred)(const dem_particle *p, void *ctx), void *ctx,
                            int *ndeleted)
{
  unsigned char *del = calloc((size_t)s->p.n + 1, 1);
  if (!del)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the deletion flags");
  int cnt = 0;
  for (int i = 0; i < s->p.n; i++) {
    dem_particle q;
    dem_particle_get(s, s->p.id[i], &q);
    if (pred(&q, ctx)) {
      del[i] = 1;
      cnt++;
    }
  }
  int rc = cnt ? dem_compact(s, del) : DOLINE_OK;
  free(del);
  if (ndeleted)
    *ndeleted = cnt;
  return rc;
}
