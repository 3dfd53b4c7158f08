/* dem/measure.c: measurement circles (paper B5.2; Potyondy & Cundall 2004 eq. 12-13): average
 * stress with PFC's porosity correction, porosity, least-squares strain rate, principal
 * stresses. Reported stresses are COMPRESSION NEGATIVE (the tension-positive Cauchy stress).
 *
 * Forces are recomputed from the current geometry and the stored histories (shear force,
 * bond forces), exactly as contact.c / pbond.c define them, so that a measurement is right at
 * any time (the engine's per-pair outputs are stale after a deletion until the next step). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"
#include "doline/dem_measure.h"

/* Area of the intersection of a circle (radius a) and a disk (radius b) at distance d. */
static double lens_area(double a, double b, double d)
{
  if (d >= a + b)
    return 0.0;
  double mn = a < b ? a : b;
  if (d <= fabs(a - b))
    return M_PI * mn * mn;
  double ca = (d * d + a * a - b * b) / (2.0 * d * a);
  double cb = (d * d + b * b - a * a) / (2.0 * d * b);
  ca = ca > 1.0 ? 1.0 : (ca < -1.0 ? -1.0 : ca);
  cb = cb > 1.0 ? 1.0 : (cb < -1.0 ? -1.0 : cb);
  double k = (-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b);
  return a * a * acos(ca) + b * b * acos(cb) - 0.5 * sqrt(k > 0.0 ? k : 0.0);
}

void dem_principal(double sxx, double syy, double sxy, double *s1, double *s3, double *angle)
{
  double c = 0.5 * (sxx + syy), h = 0.5 * (sxx - syy), rad = sqrt(h * h + sxy * sxy);
  if (s1)
    *s1 = c - rad;
  if (s3)
    *s3 = c + rad;
  if (angle) {
    /* 0.5 atan2(2 sxy, sxx - syy) is the direction of the larger (s3); s1 is normal to it */
    double t = 0.5 * atan2(2.0 * sxy, sxx - syy) + 0.5 * M_PI;
    if (t > 0.5 * M_PI)
      t -= M_PI;
    *angle = t;
  }
}

typedef struct acc {
  double s[4]; /* sum (x_c - x_p)_i F_j : xx, xy, yx, yy */
} acc;

/* Adds the lever-arm dyad of force (fx, fy) at lever (lx, ly) to every circle holding p. */
static inline void add_dyad(acc *a, const int *moff, const int *mlist, int p, double lx,
                            double ly, double fx, double fy, int *ncont)
{
  for (int q = moff[p]; q < moff[p + 1]; q++) {
    acc *c = &a[mlist[q]];
    c->s[0] += lx * fx;
    c->s[1] += lx * fy;
    c->s[2] += ly * fx;
    c->s[3] += ly * fy;
    ncont[mlist[q]]++;
  }
}

int dem_measure_circles(dem_sim *s, int nc, const double *xc, const double *yc, const double *rc,
                        dem_mcircle *out)
{
  if (nc <= 0)
    return DOLINE_OK;
  for (int k = 0; k < nc; k++)
    if (!(rc[k] > 0.0) || !isfinite(xc[k]) || !isfinite(yc[k]))
      return doline_error(DOLINE_EINVAL, "dem: measurement circle %d (%g, %g) radius %g m invalid",
                          k, xc[k], yc[k], rc[k]);
  double dt;
  int rc0 = dem_timestep(s, &dt); /* rebuilds if needed: the pair list covers every contact */
  if (rc0)
    return rc0;
  const dem_particles *p = &s->p;
  const int n = p->n;
  /* membership CSR: circles holding each particle centre */
  int *moff = calloc((size_t)n + 1, sizeof(int));
  acc *a = calloc((size_t)nc, sizeof(acc));
  int *ncont = calloc((size_t)nc, sizeof(int));
  double *sumA = calloc((size_t)nc, sizeof(double)), *inA = calloc((size_t)nc, sizeof(double));
  int *npart = calloc((size_t)nc, sizeof(int));
  if (!moff || !a || !ncont || !sumA || !inA || !npart) {
    free(moff), free(a), free(ncont), free(sumA), free(inA), free(npart);
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the measurement buffers");
  }
  int total = 0;
  for (int k = 0; k < nc; k++)
    for (int i = 0; i < n; i++) {
      double dx = p->x[i] - xc[k], dy = p->y[i] - yc[k], d2 = dx * dx + dy * dy;
      double reach = rc[k] + p->r[i];
      if (d2 >= reach * reach)
        continue;
      double d = sqrt(d2);
      inA[k] += lens_area(rc[k], p->r[i], d);
      if (d2 <= rc[k] * rc[k]) {
        moff[i + 1]++;
        total++;
        sumA[k] += M_PI * p->r[i] * p->r[i];
        npart[k]++;
      }
    }
  for (int i = 0; i < n; i++)
    moff[i + 1] += moff[i];
  int *mlist = malloc(sizeof(int) * (size_t)(total > 0 ? total : 1));
  int *pos = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
  if (!mlist || !pos) {
    free(moff), free(a), free(ncont), free(sumA), free(inA), free(npart), free(mlist), free(pos);
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the measurement buffers");
  }
  if (n > 0)
    memcpy(pos, moff, sizeof(int) * (size_t)n);
  for (int k = 0; k < nc; k++)
    for (int i = 0; i < n; i++) {
      double dx = p->x[i] - xc[k], dy = p->y[i] - yc[k];
      if (dx * dx + dy * dy <= rc[k] * rc[k])
        mlist[pos[i]++] = k;
    }

  /* particle-particle contacts (linear law with dashpots, as contact.c) */
  for (int k = 0; k < s->pr.n; k++) {
    int i = s->pr.i[k], j = s->pr.j[k];
    if (moff[i] == moff[i + 1] && moff[j] == moff[j + 1])
      continue;
    double dx = p->x[j] - p->x[i], dy = p->y[j] - p->y[i], sum = p->r[i] + p->r[j];
    double d2 = dx * dx + dy * dy;
    if (d2 >= sum * sum)
      continue;
    const dem_mix *c = &s->mix[s->pr.mix[k]];
    double d = sqrt(d2), nx = dx / d, ny = dy / d, ov = sum - d;
    double kn = dem_pair_kn(c, p->r[i], p->r[j]), ks = kn * c->inv_kratio;
    double li = p->r[i] - 0.5 * ov, lj = p->r[j] - 0.5 * ov;
    double fn = kn * ov, fs = s->pr.fs[k];
    if (c->damp_n > 0.0 || c->damp_s > 0.0) {
      double dvx = p->vx[j] - p->vx[i], dvy = p->vy[j] - p->vy[i];
      double vn = dvx * nx + dvy * ny;
      double vt = -dvx * ny + dvy * nx - (p->w[i] * li + p->w[j] * lj);
      double mc = p->m[i] * p->m[j] / (p->m[i] + p->m[j]);
      int slip = fabs(fs) >= c->friction * fn;
      fn -= 2.0 * c->damp_n * sqrt(mc * kn) * vn;
      if (!slip)
        fs -= 2.0 * c->damp_s * sqrt(mc * ks) * vt;
    }
    double fx = fn * nx - fs * ny, fy = fn * ny + fs * nx; /* on j */
    add_dyad(a, moff, mlist, i, li * nx, li * ny, -fx, -fy, ncont);
    add_dyad(a, moff, mlist, j, -lj * nx, -lj * ny, fx, fy, ncont);
  }
  /* parallel bonds (pbond.c: force on j = -Fn n + Fs t, Fn tension positive) */
  for (int k = 0; k < s->bd.n; k++) {
    if (!s->bd.state[k])
      continue;
    int i = s->bd.i[k], j = s->bd.j[k];
    if (moff[i] == moff[i + 1] && moff[j] == moff[j + 1])
      continue;
    double dx = p->x[j] - p->x[i], dy = p->y[j] - p->y[i], d = sqrt(dx * dx + dy * dy);
    double nx = dx / d, ny = dy / d, g = d - p->r[i] - p->r[j];
    double li = p->r[i] + 0.5 * g, lj = p->r[j] + 0.5 * g;
    double fn = s->bd.fn[k], fs = s->bd.fs[k];
    double fx = -fn * nx - fs * ny, fy = -fn * ny + fs * nx;
    add_dyad(a, moff, mlist, i, li * nx, li * ny, -fx, -fy, ncont);
    add_dyad(a, moff, mlist, j, -lj * nx, -lj * ny, fx, fy, ncont);
  }
  /* wall contacts (contact.c dem_wall_forces) */
  for (int k = 0; k < s->wc.n; k++) {
    int i = s->wc.i[k];
    if (moff[i] == moff[i + 1])
      continue;
    const dem_wall *wl = &s->wall[s->wc.w[k]];
    double ex = wl->x1 - wl->x0, ey = wl->y1 - wl->y0;
    double t = ((p->x[i] - wl->x0) * ex + (p->y[i] - wl->y0) * ey) / (ex * ex + ey * ey);
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    double dx = wl->x0 + t * ex - p->x[i], dy = wl->y0 + t * ey - p->y[i];
    double d2 = dx * dx + dy * dy, ri = p->r[i];
    if (d2 >= ri * ri || d2 == 0.0)
      continue;
    double d = sqrt(d2), nx = dx / d, ny = dy / d, ov = ri - d;
    double kn = dem_wall_kn(wl), ks = kn / wl->kratio, li = ri - 0.5 * ov;
    double fn = kn * ov, fs = s->wc.fs[k];
    const dem_mix *c = &s->mix[p->mat[i] * s->nmat + p->mat[i]];
    if (c->damp_n > 0.0 || c->damp_s > 0.0) {
      double dvx = wl->vx - p->vx[i], dvy = wl->vy - p->vy[i];
      double vn = dvx * nx + dvy * ny, vt = -dvx * ny + dvy * nx - p->w[i] * li;
      int slip = fabs(fs) >= wl->friction * fn;
      fn -= 2.0 * c->damp_n * sqrt(p->m[i] * kn) * vn;
      if (!slip)
        fs -= 2.0 * c->damp_s * sqrt(p->m[i] * ks) * vt;
    }
    double fx = -(fn * nx - fs * ny), fy = -(fn * ny + fs * nx); /* on the particle */
    add_dyad(a, moff, mlist, i, li * nx, li * ny, fx, fy, ncont);
  }

  for (int k = 0; k < nc; k++) {
    dem_mcircle *o = &out[k];
    memset(o, 0, sizeof *o);
    o->x = xc[k];
    o->y = yc[k];
    o->r = rc[k];
    double V = M_PI * rc[k] * rc[k];
    o->porosity = 1.0 - inA[k] / V;
    o->nparticles = npart[k];
    o->ncontacts = ncont[k];
    double f = sumA[k] > 0.0 ? (1.0 - o->porosity) / sumA[k] : 0.0;
    /* tension-positive Cauchy stress = compression negative */
    o->sxx = f * a[k].s[0];
    o->syy = f * a[k].s[3];
    o->sxy = 0.5 * f * (a[k].s[1] + a[k].s[2]);
    dem_principal(o->sxx, o->syy, o->sxy, &o->s1, &o->s3, &o->angle);
    o->tau_max = 0.5 * (o->s3 - o->s1);
    /* least-squares velocity gradient over the member particles */
    double mx = 0, my = 0, mvx = 0, mvy = 0;
    int m = 0;
    for (int i = 0; i < n; i++) {
      double dx = p->x[i] - xc[k], dy = p->y[i] - yc[k];
      if (dx * dx + dy * dy > rc[k] * rc[k])
        continue;
      mx += p->x[i], my += p->y[i], mvx += p->vx[i], mvy += p->vy[i];
      m++;
    }
    if (m >= 3) {
      mx /= m, my /= m, mvx /= m, mvy /= m;
      double A00 = 0, A01 = 0, A11 = 0, B00 = 0, B01 = 0, B10 = 0, B11 = 0;
      for (int i = 0; i < n; i++) {
        double dx = p->x[i] - xc[k], dy = p->y[i] - yc[k];
        if (dx * dx + dy * dy > rc[k] * rc[k])
          continue;
        double X = p->x[i] - mx, Y = p->y[i] - my, U = p->vx[i] - mvx, W = p->vy[i] - mvy;
        A00 += X * X, A01 += X * Y, A11 += Y * Y;
        B00 += U * X, B01 += U * Y, B10 += W * X, B11 += W * Y;
      }
      double det = A00 * A11 - A01 * A01;
      if (det > 1e-12 * (A00 * A11 + 1e-300)) {
        /* L = B A^-1 with A symmetric */
        double i00 = A11 / det, i01 = -A01 / det, i11 = A00 / det;
        double L00 = B00 * i00 + B01 * i01, L01 = B00 * i01 + B01 * i11;
        double L10 = B10 * i00 + B11 * i01, L11 = B10 * i01 + B11 * i11;
        o->dxx = L00;
        o->dyy = L11;
        o->dxy = 0.5 * (L01 + L10);
        o->spin = 0.5 * (L10 - L01);
      }
    }
  }
  free(moff), free(a), free(ncont), free(sumA), free(inA), free(npart), free(mlist), free(pos);
  return DOLINE_OK;
}

int dem_measure_circle(dem_sim *s, double x, double y, double r, dem_mcircle *out)
{
  return dem_measure_circles(s, 1, &x, &y, &r, out);
}
