/* dem/static.c: static equilibrium by a sparse direct solve (issue 10; doline/dem_static.h
 * states the linearisation, the element stiffness and the singularity rules).
 * The force evaluation here mirrors dem/contact.c and dem/pbond.c at zero velocity; the
 * test test_static_stiffness checks it against the engine's own step. */
#include <cholmod.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "dem_internal.h"
#include "doline/dem_static.h"
#include "doline/io.h"
#include "static_extra.h"

enum { EL_BOND, EL_CONTACT, EL_WALL };

/* One spring element: a bond (k indexes s->bd), a contact (s->pr) or a wall contact
 * (s->wc) between system particles a and b (b = -1 for a wall). */
typedef struct st_el {
  int kind, k, a, b;
  double nx, ny, la, lb;  /* normal a -> b (particle -> wall), lever arms, m */
  double kN, kS, kR;      /* N/m, N/m, N m/rad: the force law (the engine's) */
  double kSK;             /* shear stiffness in K: kS, or 0 for a sliding contact, N/m */
  int slide;              /* 1: at the Coulomb limit when assembled */
} st_el;

struct dem_static {
  cholmod_common cc;
  int cc_on;
  cholmod_sparse *A;
  cholmod_factor *L;
  dem_sim *sim;
  int stamp;              /* sim->rebuilds at assembly */
  int np, n;
  int *ids;
  double *rhs;
  unsigned char *held;    /* per dof */
  unsigned char *noload;  /* per dof: regularised, its load removed (rule 2) */
  double scale[2];        /* median diagonal: translation, rotation */
  double kreg[2];
  double reg_frac;        /* regularisation fraction in use */
  int fvalid, f_rebuilds; /* the sim's fx, fy, mz are those of the last apply: at this */
  int64_t f_step;         /* rebuild count and engine step (restep need not recompute them) */
  st_el *el;
  int nel, el_cap;
  int64_t *bcol;          /* column block hi: row blocks brow[bcol[hi]..bcol[hi+1]-1] */
  int *brow;
  /* A row block is full (3 x 3) or, coupled only by translational entries of the extra block
   * (the hybrid's far field: ux, uy), translational (2 x 2 in the ux, uy columns, none in the
   * rotation column): bfull per block, bnf = full blocks before it in its column block, nfc =
   * full blocks of column block hi. The dense block's particles have their ux, uy ordered last
   * (defer), so their rotations stay out of its dense front. */
  unsigned char *bfull, *defer;
  int *bnf, *nfc;
  st_extra ex;            /* the extra block mapped to the system dofs of the assembly */
  dem_static_report rep;
};

void dem_static_opts_default(dem_static_opts *o)
{
  memset(o, 0, sizeof *o);
  o->reg = 1e-8;
  o->iterations = 4;
  o->ratio = 1e-9;
}

/* ---------------------------------------------------------------- engine state */

/* Rebuilds the sim's lists if needed (as the next engine step would). */
static int prepare(dem_sim *s)
{
  int rc;
  if (s->dirty && (rc = dem_rebuild(s)))
    return rc;
  if (s->bonds_dirty && (rc = dem_bond_csr(s)))
    return rc;
  return DOLINE_OK;
}

static inline double veff(const dem_particles *p, int i, int c)
{
  static const unsigned flag[3] = {DEM_FIX_X, DEM_FIX_Y, DEM_FIX_ROT};
  if (p->fix[i] & flag[c])
    return 0.0;
  return c == 0 ? p->vx[i] : (c == 1 ? p->vy[i] : p->w[i]);
}

/* Wall geometry of particle i and wall w: unit normal from the particle to the wall,
 * overlap; returns 0 when they do not overlap (as dem_wall_forces). */
static int wall_geom(const dem_sim *s, int i, int w, double *nx, double *ny, double *ov)
{
  const dem_particles *p = &s->p;
  const dem_wall *wl = &s->wall[w];
  const double ex = wl->x1 - wl->x0, ey = wl->y1 - wl->y0;
  double t = ((p->x[i] - wl->x0) * ex + (p->y[i] - wl->y0) * ey) / (ex * ex + ey * ey);
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  const double dx = wl->x0 + t * ex - p->x[i], dy = wl->y0 + t * ey - p->y[i];
  const double d2 = dx * dx + dy * dy, ri = p->r[i];
  if (d2 >= ri * ri || d2 == 0.0)
    return 0;
  const double d = sqrt(d2);
  *nx = dx / d;
  *ny = dy / d;
  *ov = ri - d;
  return 1;
}

/* Bond stiffnesses as dem/pbond.c computes them (kbn precomputed by dem_bond_csr):
 * kbn Ab, kbs Ab, kbn Ib. */
static inline void bond_k(const dem_sim *s, int k, double *knA, double *ksA, double *knI)
{
  const dem_mix *c = &s->mix[s->bd.mix[k]];
  const double ri = s->p.r[s->bd.i[k]], rj = s->p.r[s->bd.j[k]];
  const double rb = c->pb_rmul * (ri < rj ? ri : rj), ab = 2.0 * rb;
  *knA = s->bd.kbn[k] * ab;
  *ksA = *knA * c->pb_inv_kratio;
  *knI = s->bd.kbn[k] * (2.0 / 3.0) * rb * rb * rb;
}

/* Adds the pending increment of the last motion of the free dofs (v dt) to the incremental
 * forces, as the next engine step would (with the Coulomb cap), then zeroes the free
 * velocities. Velocities of fixed dofs and walls stay pending for the engine. */
static void flush(dem_sim *s)
{
  dem_particles *p = &s->p;
  const double dt = s->dt;
  for (int k = 0; k < s->pr.n; k++) {
    const int i = s->pr.i[k], j = s->pr.j[k];
    const double dx = p->x[j] - p->x[i], dy = p->y[j] - p->y[i], sum = p->r[i] + p->r[j];
    const double d2 = dx * dx + dy * dy;
    if (d2 >= sum * sum) {
      s->pr.fs[k] = 0.0;
      s->pr.fn[k] = 0.0;
      continue;
    }
    const dem_mix *c = &s->mix[s->pr.mix[k]];
    const double d = sqrt(d2), nx = dx / d, ny = dy / d, ov = sum - d;
    const double kn = s->pr.kn[k], ks = kn * c->inv_kratio;
    const double li = p->r[i] - 0.5 * ov, lj = p->r[j] - 0.5 * ov;
    const double dvx = veff(p, j, 0) - veff(p, i, 0), dvy = veff(p, j, 1) - veff(p, i, 1);
    const double vt = -dvx * ny + dvy * nx - (veff(p, i, 2) * li + veff(p, j, 2) * lj);
    double fs = s->pr.fs[k] - ks * vt * dt;
    const double fmax = c->friction * kn * ov;
    if (fabs(fs) > fmax)
      fs = copysign(fmax, fs);
    s->pr.fs[k] = fs;
    s->pr.fn[k] = kn * ov;
  }
  for (int k = 0; k < s->bd.n; k++) {
    if (!s->bd.state[k])
      continue;
    const int i = s->bd.i[k], j = s->bd.j[k];
    const double dx = p->x[j] - p->x[i], dy = p->y[j] - p->y[i];
    const double d = sqrt(dx * dx + dy * dy), nx = dx / d, ny = dy / d;
    const double g = d - p->r[i] - p->r[j], li = p->r[i] + 0.5 * g, lj = p->r[j] + 0.5 * g;
    double knA, ksA, knI;
    bond_k(s, k, &knA, &ksA, &knI);
    const double dvx = veff(p, j, 0) - veff(p, i, 0), dvy = veff(p, j, 1) - veff(p, i, 1);
    const double vn = dvx * nx + dvy * ny;
    const double vt = -dvx * ny + dvy * nx - (veff(p, i, 2) * li + veff(p, j, 2) * lj);
    s->bd.fn[k] += knA * vn * dt;
    s->bd.fs[k] -= ksA * vt * dt;
    s->bd.mb[k] -= knI * (veff(p, j, 2) - veff(p, i, 2)) * dt;
  }
  for (int k = 0; k < s->wc.n; k++) {
    const int i = s->wc.i[k];
    double nx, ny, ov;
    if (!wall_geom(s, i, s->wc.w[k], &nx, &ny, &ov)) {
      s->wc.fs[k] = s->wc.fn[k] = 0.0;
      continue;
    }
    const dem_wall *wl = &s->wall[s->wc.w[k]];
    const double kn = dem_wall_kn(wl), ks = kn / wl->kratio, li = p->r[i] - 0.5 * ov;
    const double dvx = -veff(p, i, 0), dvy = -veff(p, i, 1);
    const double vt = -dvx * ny + dvy * nx - veff(p, i, 2) * li;
    double fs = s->wc.fs[k] - ks * vt * dt;
    const double fmax = wl->friction * kn * ov;
    if (fabs(fs) > fmax)
      fs = copysign(fmax, fs);
    s->wc.fs[k] = fs;
    s->wc.fn[k] = kn * ov;
  }
  for (int i = 0; i < p->n; i++) {
    if (!(p->fix[i] & DEM_FIX_X))
      p->vx[i] = 0.0;
    if (!(p->fix[i] & DEM_FIX_Y))
      p->vy[i] = 0.0;
    if (!(p->fix[i] & DEM_FIX_ROT))
      p->w[i] = 0.0;
  }
}

/* Out-of-balance force and moment of every particle at rest (the engine's law with zero
 * velocities): f[3i + c]. Also sets the contacts' last normal forces and the wall forces.
 * Returns the solve ratio (PFC ratio-average over particles without fixity, as cycle.c). */
static double forces(dem_sim *s, double *f)
{
  dem_particles *p = &s->p;
  const int n = p->n;
  double *fsum = calloc((size_t)(n > 0 ? n : 1), sizeof(double));
  memset(f, 0, sizeof(double) * 3 * (size_t)n);
  for (int w = 0; w < s->nwall; w++)
    s->wall_fx[w] = s->wall_fy[w] = 0.0;
  for (int k = 0; k < s->pr.n; k++) {
    const int i = s->pr.i[k], j = s->pr.j[k];
    const double dx = p->x[j] - p->x[i], dy = p->y[j] - p->y[i], sum = p->r[i] + p->r[j];
    const double d2 = dx * dx + dy * dy;
    if (d2 >= sum * sum) {
      s->pr.fn[k] = 0.0;
      continue;
    }
    const double d = sqrt(d2), nx = dx / d, ny = dy / d, ov = sum - d;
    const double fn = s->pr.kn[k] * ov, fs = s->pr.fs[k];
    const double li = p->r[i] - 0.5 * ov, lj = p->r[j] - 0.5 * ov;
    s->pr.fn[k] = fn;
    const double fx = fn * nx - fs * ny, fy = fn * ny + fs * nx; /* on j */
    f[3 * j] += fx;
    f[3 * j + 1] += fy;
    f[3 * j + 2] += -lj * fs;
    f[3 * i] -= fx;
    f[3 * i + 1] -= fy;
    f[3 * i + 2] -= li * fs;
    if (fsum) {
      double a = sqrt(fx * fx + fy * fy);
      fsum[i] += a;
      fsum[j] += a;
    }
  }
  for (int k = 0; k < s->bd.n; k++) {
    if (!s->bd.state[k])
      continue;
    const int i = s->bd.i[k], j = s->bd.j[k];
    const double dx = p->x[j] - p->x[i], dy = p->y[j] - p->y[i];
    const double d = sqrt(dx * dx + dy * dy), nx = dx / d, ny = dy / d;
    const double g = d - p->r[i] - p->r[j], li = p->r[i] + 0.5 * g, lj = p->r[j] + 0.5 * g;
    const double fn = s->bd.fn[k], fs = s->bd.fs[k], mb = s->bd.mb[k];
    const double fx = -fn * nx - fs * ny, fy = -fn * ny + fs * nx; /* on j */
    f[3 * j] += fx;
    f[3 * j + 1] += fy;
    f[3 * j + 2] += -lj * fs + mb;
    f[3 * i] -= fx;
    f[3 * i + 1] -= fy;
    f[3 * i + 2] += -li * fs - mb;
    if (fsum) {
      double a = sqrt(fx * fx + fy * fy);
      fsum[i] += a;
      fsum[j] += a;
    }
  }
  for (int k = 0; k < s->wc.n; k++) {
    const int i = s->wc.i[k];
    double nx, ny, ov;
    if (!wall_geom(s, i, s->wc.w[k], &nx, &ny, &ov)) {
      s->wc.fn[k] = 0.0;
      s->wc.ox[k] = s->wc.oy[k] = s->wc.om[k] = 0.0;
      continue;
    }
    const dem_wall *wl = &s->wall[s->wc.w[k]];
    const double fn = dem_wall_kn(wl) * ov, fs = s->wc.fs[k], li = p->r[i] - 0.5 * ov;
    s->wc.fn[k] = fn;
    const double ox = -(fn * nx - fs * ny), oy = -(fn * ny + fs * nx);
    /* as the engine's last step would leave them (dem_contacts_get reads them) */
    s->wc.ox[k] = ox;
    s->wc.oy[k] = oy;
    s->wc.om[k] = -li * fs;
    f[3 * i] += ox;
    f[3 * i + 1] += oy;
    f[3 * i + 2] += -li * fs;
    s->wall_fx[s->wc.w[k]] -= ox;
    s->wall_fy[s->wc.w[k]] -= oy;
    if (fsum)
      fsum[i] += sqrt(ox * ox + oy * oy);
  }
  double num = 0.0, den = 0.0;
  for (int i = 0; i < n; i++) {
    const double bx = p->m[i] * s->grav[0] + p->ex[i], by = p->m[i] * s->grav[1] + p->ey[i];
    f[3 * i] += bx;
    f[3 * i + 1] += by;
    f[3 * i + 2] += p->em[i];
    if (!p->fix[i]) {
      num += hypot(f[3 * i], f[3 * i + 1]);
      den += (fsum ? fsum[i] : 0.0) + hypot(bx, by);
    }
  }
  free(fsum);
  return den > 0.0 ? num / den : 0.0;
}

/* ---------------------------------------------------------------- handle */

int dem_static_create(dem_static **out)
{
  dem_static *st = calloc(1, sizeof *st);
  if (!st)
    return doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the solver");
  *out = st;
  return DOLINE_OK;
}

static void release(dem_static *st)
{
  if (st->cc_on) {
    if (st->L)
      cholmod_l_free_factor(&st->L, &st->cc);
    if (st->A)
      cholmod_l_free_sparse(&st->A, &st->cc);
    cholmod_l_finish(&st->cc);
    st->cc_on = 0;
  }
  st->L = NULL;
  st->A = NULL;
  free(st->ids);
  free(st->rhs);
  free(st->held);
  free(st->noload);
  st->noload = NULL;
  free(st->bcol);
  free(st->brow);
  free(st->bfull);
  free(st->defer);
  free(st->bnf);
  free(st->nfc);
  st->bfull = st->defer = NULL;
  st->bnf = st->nfc = NULL;
  st->ids = NULL;
  st->rhs = NULL;
  st->held = NULL;
  st->bcol = NULL;
  st->brow = NULL;
  st->nel = 0;
  st->np = st->n = 0;
  st->sim = NULL;
  st->fvalid = 0;
  st_extra_free(&st->ex);
}

void dem_static_destroy(dem_static *st)
{
  if (!st)
    return;
  release(st);
  free(st->el);
  free(st);
}

int dem_static_ndof(const dem_static *st) { return st->n; }
const int *dem_static_ids(const dem_static *st) { return st->ids; }
const double *dem_static_rhs(const dem_static *st) { return st->rhs; }
const unsigned char *dem_static_held(const dem_static *st) { return st->held; }
const dem_static_report *dem_static_get_report(const dem_static *st) { return &st->rep; }

int dem_static_matrix(const dem_static *st, int64_t *nnz, const int64_t **colptr,
                      const int64_t **rowind, const double **val)
{
  if (!st->A)
    return doline_error(DOLINE_EINVAL, "dem static: no assembled system");
  const int64_t *cp = st->A->p;
  *nnz = cp[st->n];
  *colptr = cp;
  *rowind = st->A->i;
  *val = st->A->x;
  return DOLINE_OK;
}

int dem_static_matvec(const dem_static *st, const double *x, double *y)
{
  if (!st->A)
    return doline_error(DOLINE_EINVAL, "dem static: no assembled system");
  const int64_t *cp = st->A->p, *ri = st->A->i;
  const double *v = st->A->x;
  memset(y, 0, sizeof(double) * (size_t)st->n);
  for (int c = 0; c < st->n; c++)
    for (int64_t q = cp[c]; q < cp[c + 1]; q++) {
      const int64_t r = ri[q];
      y[r] += v[q] * x[c];
      if (r != c)
        y[c] += v[q] * x[r];
    }
  return DOLINE_OK;
}

/* ---------------------------------------------------------------- assembly */

static int el_push(dem_static *st, const st_el *e)
{
  if (st->nel == st->el_cap) {
    int nc = st->el_cap ? 2 * st->el_cap : 1024;
    st_el *q = realloc(st->el, sizeof *q * (size_t)nc);
    if (!q)
      return doline_error(DOLINE_ENOMEM, "dem static: cannot grow the element list to %d", nc);
    st->el = q;
    st->el_cap = nc;
  }
  st->el[st->nel++] = *e;
  return DOLINE_OK;
}

/* A contact whose shear force is at the Coulomb limit mu Fn slides: it keeps no shear
 * stiffness in K (the tangent of a sliding contact; the coupling dFs = mu dFn, not symmetric,
 * is left out), unless stick_all. */
static int sliding(double fs, double fmax, int stick_all)
{
  return !stick_all && fabs(fs) >= (1.0 - 1e-9) * fmax;
}

static int collect_elements(dem_static *st, dem_sim *s, int stick_all)
{
  const dem_particles *p = &s->p;
  int rc;
  st->nel = 0;
  st->rep.nbonds = st->rep.ncontacts = st->rep.nwall = st->rep.nsliding = 0;
  for (int k = 0; k < s->bd.n; k++) {
    if (!s->bd.state[k])
      continue;
    const int i = s->bd.i[k], j = s->bd.j[k];
    const double dx = p->x[j] - p->x[i], dy = p->y[j] - p->y[i], d = sqrt(dx * dx + dy * dy);
    const double g = d - p->r[i] - p->r[j];
    double knA, ksA, knI;
    bond_k(s, k, &knA, &ksA, &knI);
    st_el e = {EL_BOND, k, i, j, dx / d, dy / d, p->r[i] + 0.5 * g, p->r[j] + 0.5 * g,
               knA, ksA, knI, ksA, 0};
    if ((rc = el_push(st, &e)))
      return rc;
    st->rep.nbonds++;
  }
  for (int k = 0; k < s->pr.n; k++) {
    const int i = s->pr.i[k], j = s->pr.j[k];
    const double dx = p->x[j] - p->x[i], dy = p->y[j] - p->y[i], sum = p->r[i] + p->r[j];
    const double d2 = dx * dx + dy * dy;
    if (d2 >= sum * sum)
      continue;
    const dem_mix *c = &s->mix[s->pr.mix[k]];
    const double d = sqrt(d2), ov = sum - d, kn = s->pr.kn[k];
    const int sl = sliding(s->pr.fs[k], c->friction * kn * ov, stick_all);
    st_el e = {EL_CONTACT, k, i, j, dx / d, dy / d, p->r[i] - 0.5 * ov, p->r[j] - 0.5 * ov,
               kn, kn * c->inv_kratio, 0.0, sl ? 0.0 : kn * c->inv_kratio, sl};
    st->rep.nsliding += sl;
    if ((rc = el_push(st, &e)))
      return rc;
    st->rep.ncontacts++;
  }
  for (int k = 0; k < s->wc.n; k++) {
    const int i = s->wc.i[k];
    double nx, ny, ov;
    if (!wall_geom(s, i, s->wc.w[k], &nx, &ny, &ov))
      continue;
    const dem_wall *wl = &s->wall[s->wc.w[k]];
    const double kn = dem_wall_kn(wl);
    const int sl = sliding(s->wc.fs[k], wl->friction * kn * ov, stick_all);
    st_el e = {EL_WALL, k, i, -1, nx, ny, p->r[i] - 0.5 * ov, 0.0, kn, kn / wl->kratio, 0.0,
               sl ? 0.0 : kn / wl->kratio, sl};
    st->rep.nsliding += sl;
    if ((rc = el_push(st, &e)))
      return rc;
    st->rep.nwall++;
  }
  return DOLINE_OK;
}

/* The B rows of an element (DESIGN.md section 3; header comment): 6 entries (a then b),
 * or 3 for a wall. */
static void el_b(const st_el *e, double bn[6], double bs[6], double br[6])
{
  const double nx = e->nx, ny = e->ny, tx = -ny, ty = nx;
  if (e->kind == EL_WALL) {
    bn[0] = nx, bn[1] = ny, bn[2] = 0.0;
    bs[0] = -tx, bs[1] = -ty, bs[2] = -e->la;
    br[0] = br[1] = br[2] = 0.0;
    return;
  }
  bn[0] = -nx, bn[1] = -ny, bn[2] = 0.0, bn[3] = nx, bn[4] = ny, bn[5] = 0.0;
  bs[0] = -tx, bs[1] = -ty, bs[2] = -e->la, bs[3] = tx, bs[4] = ty, bs[5] = -e->lb;
  br[0] = br[1] = 0.0, br[2] = -1.0, br[3] = br[4] = 0.0, br[5] = 1.0;
}

static int find_root(int *uf, int i)
{
  while (uf[i] != i) {
    uf[i] = uf[uf[i]];
    i = uf[i];
  }
  return i;
}

static int cmp_int(const void *a, const void *b)
{
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

static int cmp_dbl(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Position of entry (r, c), r <= c, in the upper CSC, or -1 where the pattern has none (a
 * rotation of a translational block). A column of component comp < 2 holds 3 rows per full
 * and 2 per translational block before it, a rotation column 3 per full block. */
static int64_t entry(const dem_static *st, int r, int c)
{
  const int64_t *cp = st->A->p;
  const int hi = c / 3, lo = r / 3, comp = c % 3;
  const int64_t b0 = st->bcol[hi], nb = st->bcol[hi + 1] - b0;
  if (lo == hi) {
    const int64_t nf = st->nfc[hi];
    return cp[c] + (comp < 2 ? 3 * nf + 2 * (nb - nf) : 3 * nf) + (r - 3 * hi);
  }
  int64_t a = 0, z = nb - 1;
  while (a <= z) {
    int64_t m = (a + z) / 2;
    int v = st->brow[b0 + m];
    if (v == lo) {
      const int64_t nf = st->bnf[b0 + m];
      if (st->bfull[b0 + m])
        return cp[c] + (comp < 2 ? 3 * nf + 2 * (m - nf) : 3 * nf) + (r - 3 * lo);
      if (comp == 2 || r % 3 == 2)
        return -1;
      return cp[c] + 3 * nf + 2 * (m - nf) + (r - 3 * lo);
    }
    if (v < lo)
      a = m + 1;
    else
      z = m - 1;
  }
  return -1;
}

static void note_id(int *arr, int *count, int id)
{
  if (*count < DEM_STATIC_MAX_IDS)
    arr[*count] = id;
  (*count)++;
}

static void id_list(char *buf, size_t cap, const int *ids, int n)
{
  size_t k = 0;
  buf[0] = '\0';
  for (int q = 0; q < n && q < DEM_STATIC_MAX_IDS && k + 16 < cap; q++)
    k += (size_t)snprintf(buf + k, cap - k, "%s%d", q ? " " : "", ids[q]);
  if (n > DEM_STATIC_MAX_IDS && k + 5 < cap)
    snprintf(buf + k, cap - k, " ...");
}

/* Makes dof r an identity row and column (times the median diagonal of its kind). */
static void hold_particle(dem_static *st, int i)
{
  for (int c = 0; c < 3; c++)
    st->held[3 * i + c] = 1;
}

static void impose_held(dem_static *st)
{
  const int64_t *cp = st->A->p, *ri = st->A->i;
  double *v = st->A->x;
  for (int c = 0; c < st->n; c++)
    for (int64_t q = cp[c]; q < cp[c + 1]; q++) {
      const int64_t r = ri[q];
      if (r == c) {
        if (st->held[c])
          v[q] = st->scale[c % 3 == 2];
      } else if (st->held[r] || st->held[c]) {
        v[q] = 0.0;
      }
    }
  for (int d = 0; d < st->n; d++)
    if (st->held[d])
      st->rhs[d] = 0.0;
}

/* acc (may be NULL): displacement accumulated by earlier static steps of one solve, by
 * global dof; the extra block's force -E acc joins the right-hand side (the engine does not
 * know the extra block). */
static int assemble_impl(dem_static *st, dem_sim *s, const dem_static_opts *opts,
                         const double *acc)
{
  dem_static_opts dflt;
  if (!opts) {
    dem_static_opts_default(&dflt);
    opts = &dflt;
  }
  if (!(opts->reg >= 0.0))
    return doline_error(DOLINE_EINVAL, "dem static: regularisation %g must be >= 0", opts->reg);
  const double t0 = doline_clock_seconds();
  release(st);
  memset(&st->rep, 0, sizeof st->rep);
  int rc = prepare(s);
  if (rc)
    return rc;
  const dem_particles *p = &s->p;
  const int np = p->n, n = 3 * np;
  if (np == 0)
    return doline_error(DOLINE_EINVAL, "dem static: the assembly has no particles");
  flush(s);
  st->sim = s;
  st->stamp = s->rebuilds;
  st->np = np;
  st->n = n;
  st->ids = malloc(sizeof(int) * (size_t)np);
  st->rhs = malloc(sizeof(double) * (size_t)n);
  st->held = calloc((size_t)n, 1);
  st->noload = calloc((size_t)n, 1);
  int *uf = malloc(sizeof(int) * (size_t)np);
  int *cnt = calloc((size_t)np + 1, sizeof(int));
  unsigned char *ground = calloc((size_t)np, 1), *preg = calloc((size_t)np, 1);
  int *nbond = calloc((size_t)np, sizeof(int)), *ncont = calloc((size_t)np, sizeof(int));
  if (!st->ids || !st->rhs || !st->held || !st->noload || !uf || !cnt || !ground || !preg || !nbond || !ncont) {
    rc = doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the system of %d dofs", n);
    goto done;
  }
  memcpy(st->ids, p->id, sizeof(int) * (size_t)np);
  if ((rc = collect_elements(st, s, opts->stick_all)))
    goto done;
  st->rep.ratio_before = forces(s, st->rhs);

  /* extra block: checked, mapped to the system dofs; its force on the accumulated
   * displacement joins the right-hand side; a diagonal entry is support */
  if ((rc = st_extra_map(&st->ex, opts, s)))
    goto done;
  const st_extra *ex = &st->ex;
  const int64_t nex = st_extra_count(ex);
  for (int64_t q = 0; q < nex; q++) {
    int64_t r, c, g;
    const double v = st_extra_get(ex, q, &r, &c, &g);
    if (v == 0.0)
      continue;
    if (acc)
      st->rhs[r] -= v * acc[g];
    if (r == c)
      ground[r / 3] = 1;
  }

  /* rule 1: connected components over bonds and contacts, supported or floating */
  for (int i = 0; i < np; i++) {
    uf[i] = i;
    if (p->fix[i])
      ground[i] = 1;
  }
  for (int q = 0; q < st->nel; q++) {
    const st_el *e = &st->el[q];
    if (e->kind == EL_WALL) {
      ground[e->a] = 1;
      ncont[e->a]++;
      continue;
    }
    if (e->kind == EL_BOND) {
      nbond[e->a]++;
      nbond[e->b]++;
    } else {
      ncont[e->a]++;
      ncont[e->b]++;
    }
    int ra = find_root(uf, e->a), rb = find_root(uf, e->b);
    if (ra != rb)
      uf[ra > rb ? ra : rb] = ra < rb ? ra : rb;
  }
  for (int64_t q = 0; q < nex; q++) {
    int64_t r, c, g;
    if (st_extra_get(ex, q, &r, &c, &g) == 0.0 || r / 3 == c / 3)
      continue;
    int ra = find_root(uf, (int)(r / 3)), rb = find_root(uf, (int)(c / 3));
    if (ra != rb)
      uf[ra > rb ? ra : rb] = ra < rb ? ra : rb;
  }
  for (int i = 0; i < np; i++)
    if (ground[i])
      ground[find_root(uf, i)] = 1;
  for (int i = 0; i < np; i++) {
    static const unsigned flag[3] = {DEM_FIX_X, DEM_FIX_Y, DEM_FIX_ROT};
    if (opts->raw)
      continue;
    for (int c = 0; c < 3; c++)
      if (p->fix[i] & flag[c])
        st->held[3 * i + c] = 1;
    if (!ground[find_root(uf, i)]) {
      hold_particle(st, i);
      note_id(st->rep.floating_ids, &st->rep.nfloating, p->id[i]);
    } else if (p->fix[i] != DEM_FIX_ALL && nbond[i] == 0 && ncont[i] < 2) {
      preg[i] = 1;
    }
  }

  /* block pattern of the upper triangle: for column block hi, the row blocks lo < hi */
  for (int q = 0; q < st->nel; q++) {
    const st_el *e = &st->el[q];
    if (e->kind != EL_WALL)
      cnt[(e->a > e->b ? e->a : e->b) + 1]++;
  }
  /* the extra block's blocks from its upper entries (the block is symmetric) */
  for (int64_t q = 0; q < nex; q++) {
    int64_t r, c, g;
    if (st_extra_get(ex, q, &r, &c, &g) != 0.0 && r / 3 < c / 3)
      cnt[c / 3 + 1]++;
  }
  st->bcol = malloc(sizeof(int64_t) * ((size_t)np + 1));
  if (!st->bcol) {
    rc = doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the pattern");
    goto done;
  }
  st->bcol[0] = 0;
  for (int i = 0; i < np; i++)
    st->bcol[i + 1] = st->bcol[i] + cnt[i + 1];
  st->brow = malloc(sizeof(int) * (size_t)(st->bcol[np] > 0 ? st->bcol[np] : 1));
  if (!st->brow) {
    rc = doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the pattern");
    goto done;
  }
  /* brow holds 2 lo + full until the blocks are merged */
  memset(cnt, 0, sizeof(int) * ((size_t)np + 1));
  for (int q = 0; q < st->nel; q++) {
    const st_el *e = &st->el[q];
    if (e->kind == EL_WALL)
      continue;
    int lo = e->a < e->b ? e->a : e->b, hi = e->a < e->b ? e->b : e->a;
    st->brow[st->bcol[hi] + cnt[hi]++] = 2 * lo + 1;
  }
  for (int64_t q = 0; q < nex; q++) {
    int64_t r, c, g;
    if (st_extra_get(ex, q, &r, &c, &g) != 0.0 && r / 3 < c / 3)
      st->brow[st->bcol[c / 3] + cnt[c / 3]++] = 2 * (int)(r / 3) + (r % 3 == 2 || c % 3 == 2);
  }
  st->bfull = malloc((size_t)(st->bcol[np] > 0 ? st->bcol[np] : 1));
  st->bnf = malloc(sizeof(int) * (size_t)(st->bcol[np] > 0 ? st->bcol[np] : 1));
  st->nfc = malloc(sizeof(int) * (size_t)np);
  st->defer = calloc((size_t)np, 1);
  if (!st->bfull || !st->bnf || !st->nfc || !st->defer) {
    rc = doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the pattern");
    goto done;
  }
  int64_t nnz = 0;
  { /* sort and merge each column block's rows (full if any entry is), compacting in place */
    int64_t w = 0;
    for (int hi = 0; hi < np; hi++) {
      int64_t b0 = st->bcol[hi], b1 = st->bcol[hi + 1];
      qsort(st->brow + b0, (size_t)(b1 - b0), sizeof(int), cmp_int);
      st->bcol[hi] = w;
      int nf = 0;
      for (int64_t q = b0; q < b1; q++) {
        const int lo = st->brow[q] >> 1, full = st->brow[q] & 1;
        if (q > b0 && lo == st->brow[w - 1]) {
          st->bfull[w - 1] |= (unsigned char)full;
          continue;
        }
        st->brow[w] = lo;
        st->bfull[w++] = (unsigned char)full;
      }
      for (int64_t q = st->bcol[hi]; q < w; q++) {
        st->bnf[q] = nf;
        nf += st->bfull[q];
      }
      st->nfc[hi] = nf;
      const int64_t nt = (w - st->bcol[hi]) - nf;
      nnz += 9 * (int64_t)nf + 4 * nt + 6;
    }
    st->bcol[np] = w;
  }
  for (int64_t a = 0; a < ex->m; a++)
    if (ex->dd[a] % 3 < 2)
      st->defer[ex->dd[a] / 3] = 1;

  cholmod_l_start(&st->cc);
  st->cc_on = 1;
  st->cc.print = 0;
  st->cc.supernodal = CHOLMOD_SUPERNODAL;
  st->A = cholmod_l_allocate_sparse((size_t)n, (size_t)n, (size_t)nnz, 1, 1, 1, CHOLMOD_REAL,
                                    &st->cc);
  if (!st->A) {
    rc = doline_error(DOLINE_ENOMEM, "dem static: CHOLMOD cannot allocate %lld entries",
                      (long long)nnz);
    goto done;
  }
  {
    int64_t *cp = st->A->p, *ri = st->A->i;
    double *v = st->A->x;
    int64_t q = 0;
    for (int hi = 0; hi < np; hi++)
      for (int c = 0; c < 3; c++) {
        cp[3 * hi + c] = q;
        for (int64_t b = st->bcol[hi]; b < st->bcol[hi + 1]; b++)
          for (int r = 0; r < (st->bfull[b] ? 3 : c < 2 ? 2 : 0); r++)
            ri[q++] = 3 * (int64_t)st->brow[b] + r;
        for (int r = 0; r <= c; r++)
          ri[q++] = 3 * (int64_t)hi + r;
      }
    cp[n] = q;
    memset(v, 0, sizeof(double) * (size_t)q);
  }
  st->rep.nnz = nnz;

  /* element scatter: upper entries only (the element matrix is symmetric) */
  {
    double *v = st->A->x;
    for (int q = 0; q < st->nel; q++) {
      const st_el *e = &st->el[q];
      double bn[6], bs[6], br[6];
      el_b(e, bn, bs, br);
      const int m = e->kind == EL_WALL ? 3 : 6;
      int d[6];
      for (int c = 0; c < 3; c++) {
        d[c] = 3 * e->a + c;
        if (m == 6)
          d[3 + c] = 3 * e->b + c;
      }
      for (int a = 0; a < m; a++)
        for (int b = 0; b < m; b++) {
          if (d[a] > d[b])
            continue;
          const double k = e->kN * bn[a] * bn[b] + e->kSK * bs[a] * bs[b] + e->kR * br[a] * br[b];
          if (k != 0.0)
            v[entry(st, d[a], d[b])] += k;
        }
    }
    for (int64_t q = 0; q < nex; q++) {
      int64_t r, c, g;
      const double e = st_extra_get(ex, q, &r, &c, &g);
      if (e != 0.0 && r <= c)
        v[entry(st, (int)r, (int)c)] += e;
    }
  }

  /* median diagonal stiffness (translation, rotation) of the free dofs: the scale of the
   * held rows and of the regularisation springs */
  {
    double *dg = malloc(sizeof(double) * (size_t)n);
    if (!dg) {
      rc = doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the diagonal");
      goto done;
    }
    for (int kind = 0; kind < 2; kind++) {
      int m = 0;
      for (int d = 0; d < n; d++) {
        if (st->held[d] || (d % 3 == 2) != kind)
          continue;
        double x = ((double *)st->A->x)[entry(st, d, d)];
        if (x > 0.0)
          dg[m++] = x;
      }
      if (m) {
        qsort(dg, (size_t)m, sizeof(double), cmp_dbl);
        st->scale[kind] = dg[m / 2];
      } else {
        st->scale[kind] = 1.0;
      }
      st->reg_frac = opts->reg > 0.0 ? opts->reg : 1e-8;
      st->kreg[kind] = st->reg_frac * st->scale[kind];
    }
    free(dg);
  }

  /* rule 2: regularisation springs on under-constrained particles */
  {
    double *v = st->A->x;
    for (int i = 0; i < np && !opts->raw; i++)
      for (int c = 0; c < 3 && !preg[i]; c++) {
        int d = 3 * i + c;
        if (!st->held[d] && !(v[entry(st, d, d)] > 0.0))
          preg[i] = 1;
      }
    for (int i = 0; i < np; i++) {
      if (!preg[i])
        continue;
      note_id(st->rep.regularised_ids, &st->rep.nregularised, p->id[i]);
      for (int c = 0; c < 3; c++) {
        int d = 3 * i + c;
        if (st->held[d])
          continue;
        v[entry(st, d, d)] += st->kreg[c == 2];
        st->rhs[d] = 0.0;
        st->noload[d] = 1;
      }
    }
  }
  impose_held(st);
  st->rep.nparticles = np;
  st->rep.ndof = n;
  st->rep.kreg = st->kreg[0];
  for (int d = 0; d < n; d++)
    st->rep.nheld_dof += st->held[d];
  {
    double f2 = 0.0;
    for (int d = 0; d < n; d++)
      f2 += st->rhs[d] * st->rhs[d];
    st->rep.fnorm = sqrt(f2);
  }
  if (st->rep.nfloating || st->rep.nregularised) {
    char b1[256], b2[256];
    id_list(b1, sizeof b1, st->rep.floating_ids, st->rep.nfloating);
    id_list(b2, sizeof b2, st->rep.regularised_ids, st->rep.nregularised);
    doline_log_warn("dem static: %d particles in unsupported (floating) clusters held, du = 0 "
                    "(IDs %s); %d under-constrained particles (no bond, < 2 contacts) given "
                    "regularisation springs %.3g N/m, %.3g N m/rad to ground and no load (IDs %s)",
                    st->rep.nfloating, st->rep.nfloating ? b1 : "-", st->rep.nregularised,
                    st->kreg[0], st->kreg[1], st->rep.nregularised ? b2 : "-");
  }
  rc = DOLINE_OK;
done:
  free(uf);
  free(cnt);
  free(ground);
  free(preg);
  free(nbond);
  free(ncont);
  st->rep.t_assemble = doline_clock_seconds() - t0;
  if (rc)
    release(st);
  return rc;
}

int dem_static_assemble(dem_static *st, dem_sim *s, const dem_static_opts *opts)
{
  return assemble_impl(st, s, opts, NULL);
}

/* ---------------------------------------------------------------- factorise, solve */

/* Smallest pivot of the factor relative to its diagonal entry of K: returns the count of
 * columns whose pivot is below tol times their diagonal entry and flags their particles. */
static int small_pivots(dem_static *st, double tol, unsigned char *flag)
{
  const cholmod_factor *L = st->L;
  const int64_t *perm = L->Perm;
  const double *ax = st->A->x;
  const double *lx = L->x;
  int cnt = 0;
  if (L->is_super) {
    const int64_t *super = L->super, *pi = L->pi, *px = L->px;
    for (size_t k = 0; k < L->nsuper; k++) {
      const int64_t k1 = super[k], k2 = super[k + 1], nsrow = pi[k + 1] - pi[k];
      for (int64_t j = k1; j < k2; j++) {
        const double l = lx[px[k] + (j - k1) * nsrow + (j - k1)];
        const int64_t d = perm ? perm[j] : j;
        const double a = ax[entry(st, (int)d, (int)d)];
        if (!st->held[d] && !(l * l > tol * a)) {
          flag[d / 3] = 1;
          cnt++;
        }
      }
    }
  } else {
    const int64_t *lp = L->p;
    for (int64_t j = 0; j < (int64_t)L->n; j++) {
      const double l = lx[lp[j]], piv = L->is_ll ? l * l : l;
      const int64_t d = perm ? perm[j] : j;
      const double a = ax[entry(st, (int)d, (int)d)];
      if (!st->held[d] && !(piv > tol * a)) {
        flag[d / 3] = 1;
        cnt++;
      }
    }
  }
  return cnt;
}

int dem_static_factorize(dem_static *st)
{
  if (!st->A)
    return doline_error(DOLINE_EINVAL, "dem static: factorize before assemble");
  double t0 = doline_clock_seconds();
  if (!st->L) {
    /* fill-reducing ordering on the particle graph (9 times fewer entries than the dof
     * graph), each particle's 3 dofs kept together: METIS nested dissection by default
     * (2-D lattices: fewer factor entries than AMD), AMD as the fallback. The ux, uy of the
     * dense extra block's particles go last (a clique: the last front anyway), and the
     * translational blocks among them are left out of the graph: the clique in it would
     * spoil the dissection of the rest (the 58 k hybrid: a factor 1.45 x larger) */
    const int np = st->np;
    int64_t *bperm = malloc(sizeof(int64_t) * (size_t)np);
    int64_t *perm = malloc(sizeof(int64_t) * (size_t)st->n);
    cholmod_sparse *B = bperm && perm ? cholmod_l_allocate_sparse((size_t)np, (size_t)np,
        (size_t)(st->bcol[np] + np), 1, 1, 1, CHOLMOD_PATTERN, &st->cc) : NULL;
    int have = 0;
    if (B) {
      int64_t *bp = B->p, *bi = B->i, q = 0;
      for (int hi = 0; hi < np; hi++) {
        bp[hi] = q;
        for (int64_t b = st->bcol[hi]; b < st->bcol[hi + 1]; b++)
          if (st->bfull[b] || !st->defer[hi] || !st->defer[st->brow[b]])
            bi[q++] = st->brow[b];
        bi[q++] = hi;
      }
      bp[np] = q;
      have = np > 64 && cholmod_l_metis(B, NULL, 0, 1, bperm, &st->cc) && st->cc.status == CHOLMOD_OK;
      if (!have)
        have = cholmod_l_amd(B, NULL, 0, bperm, &st->cc) && st->cc.status == CHOLMOD_OK;
      cholmod_l_free_sparse(&B, &st->cc);
    }
    if (have) {
      int64_t q = 0;
      for (int k = 0; k < np; k++)
        for (int c = 0; c < 3; c++)
          if (c == 2 || !st->defer[bperm[k]])
            perm[q++] = 3 * bperm[k] + c;
      for (int k = 0; k < np; k++)
        for (int c = 0; c < 2; c++)
          if (st->defer[bperm[k]])
            perm[q++] = 3 * bperm[k] + c;
      st->cc.nmethods = 1;
      st->cc.method[0].ordering = CHOLMOD_GIVEN;
      st->L = cholmod_l_analyze_p(st->A, perm, NULL, 0, &st->cc);
    } else {
      st->cc.nmethods = 0;
      st->L = cholmod_l_analyze(st->A, &st->cc);
    }
    free(bperm);
    free(perm);
    if (!st->L || st->cc.status < CHOLMOD_OK)
      return doline_error(st->cc.status == CHOLMOD_OUT_OF_MEMORY ? DOLINE_ENOMEM : DOLINE_ESINGULAR,
                          "dem static: CHOLMOD analysis failed (status %d) for %d dofs",
                          st->cc.status, st->n);
  }
  st->rep.t_analyze = doline_clock_seconds() - t0;
  t0 = doline_clock_seconds();
  /* rule 3: a failed factorisation, or a pivot below piv_tol of its diagonal entry (an
   * exact mechanism leaves a pivot of round-off size, ~1e-16 of the diagonal; regularised
   * modes have ~reg = 1e-8), holds the particle and the numeric factorisation is redone */
  const double piv_tol = 1e-3 * st->reg_frac;
  unsigned char *flag = calloc((size_t)st->np, 1);
  if (!flag)
    return doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the pivot flags");
  int rc = DOLINE_OK;
  for (int tries = 0;; tries++) {
    int ok = cholmod_l_factorize(st->A, st->L, &st->cc);
    if (!ok || st->cc.status < CHOLMOD_OK) {
      rc = doline_error(st->cc.status == CHOLMOD_OUT_OF_MEMORY ? DOLINE_ENOMEM : DOLINE_ESINGULAR,
                        "dem static: CHOLMOD factorisation failed (status %d)", st->cc.status);
      break;
    }
    int bad = 0;
    if (st->cc.status == CHOLMOD_NOT_POSDEF) {
      const int64_t col = (int64_t)st->L->minor;
      const int64_t dof = st->L->Perm ? ((const int64_t *)st->L->Perm)[col] : col;
      if (col < st->n && !st->held[dof]) {
        flag[dof / 3] = 1;
        bad = 1;
      } else {
        bad = -1;
      }
    } else {
      bad = small_pivots(st, piv_tol, flag);
    }
    if (bad == 0)
      break;
    if (bad < 0 || tries >= 64) {
      rc = doline_error(DOLINE_ESINGULAR,
                        "dem static: stiffness matrix not positive definite after holding %d "
                        "mechanism particles (%d tries): a mechanism the rules did not resolve",
                        st->rep.nmechanism, tries);
      break;
    }
    for (int i = 0; i < st->np; i++)
      if (flag[i]) {
        flag[i] = 0;
        hold_particle(st, i);
        note_id(st->rep.mechanism_ids, &st->rep.nmechanism, st->ids[i]);
      }
    st->rep.nheld_dof = 0;
    for (int d = 0; d < st->n; d++)
      st->rep.nheld_dof += st->held[d];
    impose_held(st);
  }
  free(flag);
  if (rc)
    return rc;
  if (st->rep.nmechanism) {
    char b[256];
    id_list(b, sizeof b, st->rep.mechanism_ids, st->rep.nmechanism);
    doline_log_warn("dem static: stiffness not positive definite; %d mechanism particles held, "
                    "du = 0 (IDs %s)", st->rep.nmechanism, b);
  }
  st->rep.nnz_factor = st->L->is_super ? (int64_t)st->L->xsize : (int64_t)st->L->nzmax;
  st->rep.t_factorize = doline_clock_seconds() - t0;
  return DOLINE_OK;
}

int dem_static_solve_rhs(dem_static *st, const double *rhs, double *du)
{
  if (!st->L)
    return doline_error(DOLINE_EINVAL, "dem static: solve before factorize");
  double t0 = doline_clock_seconds();
  const double *f = rhs ? rhs : st->rhs;
  cholmod_dense *B = cholmod_l_allocate_dense((size_t)st->n, 1, (size_t)st->n, CHOLMOD_REAL, &st->cc);
  if (!B)
    return doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the right-hand side");
  double *bx = B->x;
  for (int d = 0; d < st->n; d++)
    bx[d] = st->held[d] ? 0.0 : f[d];
  cholmod_dense *X = cholmod_l_solve(CHOLMOD_A, st->L, B, &st->cc);
  cholmod_l_free_dense(&B, &st->cc);
  if (!X)
    return doline_error(DOLINE_ESINGULAR, "dem static: CHOLMOD solve failed (status %d)",
                        st->cc.status);
  memcpy(du, X->x, sizeof(double) * (size_t)st->n);
  cholmod_l_free_dense(&X, &st->cc);
  for (int d = 0; d < st->n; d++)
    if (!isfinite(du[d]))
      return doline_error(DOLINE_ENUMERIC, "dem static: solution not finite at dof %d (ID %d)", d,
                          st->ids[d / 3]);
  st->rep.t_solve = doline_clock_seconds() - t0;
  if (!rhs) { /* residual of the linear solve */
    double *y = malloc(sizeof(double) * (size_t)st->n);
    if (y) {
      dem_static_matvec(st, du, y);
      double r2 = 0.0, f2 = 0.0;
      for (int d = 0; d < st->n; d++) {
        double b = st->held[d] ? 0.0 : f[d];
        r2 += (y[d] - b) * (y[d] - b);
        f2 += b * b;
      }
      st->rep.residual = f2 > 0.0 ? sqrt(r2 / f2) : sqrt(r2);
      free(y);
    }
  }
  return DOLINE_OK;
}

/* ---------------------------------------------------------------- apply */

/* Applies du (in the sim's current particle order, as st->el) with held flags held[]. */
static int apply_impl(dem_static *st, dem_sim *s, const double *du, const unsigned char *held)
{
  double t0 = doline_clock_seconds();
  dem_particles *p = &s->p;
  for (int q = 0; q < st->nel; q++) {
    const st_el *e = &st->el[q];
    double bn[6], bs[6], br[6];
    el_b(e, bn, bs, br);
    double un = 0.0, us = 0.0, ur = 0.0;
    const int m = e->kind == EL_WALL ? 3 : 6;
    for (int a = 0; a < m; a++) {
      const int d = a < 3 ? 3 * e->a + a : 3 * e->b + (a - 3);
      un += bn[a] * du[d];
      us += bs[a] * du[d];
      ur += br[a] * du[d];
    }
    if (e->kind == EL_BOND) {
      s->bd.fn[e->k] += e->kN * un;
      s->bd.fs[e->k] -= e->kS * us;
      s->bd.mb[e->k] -= e->kR * ur;
    } else if (e->kind == EL_CONTACT) {
      s->pr.fs[e->k] -= e->kS * us;
    } else {
      s->wc.fs[e->k] -= e->kS * us;
    }
  }
  double dmax = 0.0, rmax = 0.0;
  for (int i = 0; i < st->np; i++) {
    const double *u = du + 3 * i;
    const unsigned char *h = held + 3 * i;
    if (!h[0])
      p->x[i] += u[0];
    if (!h[1])
      p->y[i] += u[1];
    if (!h[2])
      p->th[i] += u[2];
    dmax = fmax(dmax, hypot(h[0] ? 0.0 : u[0], h[1] ? 0.0 : u[1]));
    rmax = fmax(rmax, h[2] ? 0.0 : fabs(u[2]));
  }
  st->rep.du_max = dmax;
  st->rep.rot_max = rmax;
  /* the engine's caps at the new geometry: Coulomb limit, separation, bond strengths */
  st->rep.nslip = st->rep.nopened = st->rep.noverstressed = st->rep.nslip_changed = 0;
  for (int q = 0; q < st->nel; q++) {
    const st_el *e = &st->el[q];
    if (e->kind == EL_CONTACT) {
      const int k = e->k, i = s->pr.i[k], j = s->pr.j[k];
      const double d = hypot(p->x[j] - p->x[i], p->y[j] - p->y[i]), ov = p->r[i] + p->r[j] - d;
      if (ov <= 0.0) {
        s->pr.fs[k] = 0.0;
        st->rep.nopened++;
        continue;
      }
      const double fmax = s->mix[s->pr.mix[k]].friction * e->kN * ov;
      if (fabs(s->pr.fs[k]) >= fmax)
        s->pr.fs[k] = copysign(fmax, s->pr.fs[k]);
      const int sl = sliding(s->pr.fs[k], fmax, 0);
      st->rep.nslip += sl;
      st->rep.nslip_changed += sl != e->slide;
    } else if (e->kind == EL_WALL) {
      double nx, ny, ov;
      const int k = e->k;
      if (!wall_geom(s, s->wc.i[k], s->wc.w[k], &nx, &ny, &ov)) {
        s->wc.fs[k] = 0.0;
        st->rep.nopened++;
        continue;
      }
      const double fmax = s->wall[s->wc.w[k]].friction * e->kN * ov;
      if (fabs(s->wc.fs[k]) >= fmax)
        s->wc.fs[k] = copysign(fmax, s->wc.fs[k]);
      const int sl = sliding(s->wc.fs[k], fmax, 0);
      st->rep.nslip += sl;
      st->rep.nslip_changed += sl != e->slide;
    } else {
      const int k = e->k;
      const dem_mix *c = &s->mix[s->bd.mix[k]];
      const dem_bgeom g = dem_bond_geom(c, p->r[s->bd.i[k]], p->r[s->bd.j[k]]);
      double sg[3];
      dem_bond_stress(c, &g, s->bd.fn[k], s->bd.fs[k], s->bd.mb[k], sg);
      if (sg[0] >= c->pb_ten || sg[1] >= sg[2])
        st->rep.noverstressed++;
    }
  }
  /* contacts that were not active and now overlap start with zero shear force (as in the
   * engine); the lists are rebuilt by the engine's own rule (a particle moved more than
   * skin/2 since the last rebuild, cycle.c: the listed pairs include every pair that can
   * touch before that), then the new out-of-balance forces */
  {
    const double lim2 = 0.25 * s->skin * s->skin;
    for (int i = 0; i < p->n && !s->dirty; i++) {
      const double ddx = p->x[i] - p->x0[i], ddy = p->y[i] - p->y0[i];
      if (!(ddx * ddx + ddy * ddy <= lim2))
        s->dirty = 1;
    }
  }
  int rc = s->dirty ? dem_rebuild(s) : DOLINE_OK;
  if (rc)
    return rc;
  double *f = malloc(sizeof(double) * 3 * (size_t)p->n);
  if (!f)
    return doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the force check");
  s->ratio = forces(s, f);
  int nact = 0;
  for (int k = 0; k < s->pr.n; k++)
    nact += s->pr.fn[k] > 0.0;
  for (int k = 0; k < s->wc.n; k++)
    nact += s->wc.fn[k] > 0.0;
  st->rep.nclosed = nact - (st->rep.ncontacts + st->rep.nwall - st->rep.nopened);
  if (st->rep.nclosed < 0)
    st->rep.nclosed = 0;
  for (int i = 0; i < p->n; i++) {
    p->fx[i] = f[3 * i];
    p->fy[i] = f[3 * i + 1];
    p->mz[i] = f[3 * i + 2];
  }
  free(f);
  st->rep.ratio_after = s->ratio;
  st->stamp = -1; /* the system is spent */
  st->fvalid = 1;
  st->f_rebuilds = s->rebuilds;
  st->f_step = s->step;
  st->rep.t_apply = doline_clock_seconds() - t0;
  return DOLINE_OK;
}

int dem_static_apply(dem_static *st, dem_sim *s, const double *du)
{
  if (!st->A || st->sim != s || s->rebuilds != st->stamp || s->p.n != st->np || s->dirty)
    return doline_error(DOLINE_EINVAL, "dem static: the sim changed since the system was "
                        "assembled (assemble again)");
  return apply_impl(st, s, du, st->held);
}

/* A further static step with the factor of the first (modified Newton: K changes by the
 * strain, ~1e-5, between steps, less than the initial-stress terms K leaves out anyway):
 * the new out-of-balance force in the first step's dof order (particles by ID), a solve,
 * the elements collected at the current state, du applied. */
/* Anderson acceleration of the reused-factor steps (Walker & Ni 2011, "type II"): the
 * fixed-point map x -> x + g(x), g = K0^-1 r(x) the modified-Newton step with the first
 * factor K0, is mixed over the last m steps: step = g - (dX + dG) gamma, gamma minimising
 * |g - dG gamma| in a norm that weighs rotations by the mean radius squared (so that every
 * dof counts in metres). K0 differs from the tangent of the final state by the contacts that
 * opened, closed or changed between sticking and sliding (a few hundred springs of a million
 * around the cavity); the plain iteration converges on those modes only slowly (or not, where
 * K0 is softer than the tangent: sliding contacts that stick again), and the mixing is the
 * secant (multisecant Broyden) correction for them. The history lives in the system order
 * of the first assembly. */
typedef struct st_aa {
  int m, n, cnt, head;    /* depth, length, columns held, next column */
  double *dx, *dg;        /* m columns of n: the steps taken, the changes of g */
  double *gprev, *xlast;  /* g of the last step, the last step applied */
  double *w;              /* norm weight per dof */
  int have;               /* gprev, xlast set */
} st_aa;

static void aa_free(st_aa *a)
{
  if (!a)
    return;
  free(a->dx), free(a->dg), free(a->gprev), free(a->xlast), free(a->w);
  memset(a, 0, sizeof *a);
}

static int aa_init(st_aa *a, int m, const dem_static *st, const dem_sim *s)
{
  memset(a, 0, sizeof *a);
  a->m = m;
  a->n = st->n;
  const size_t n = (size_t)st->n;
  a->dx = malloc(sizeof(double) * n * (size_t)m);
  a->dg = malloc(sizeof(double) * n * (size_t)m);
  a->gprev = malloc(sizeof(double) * n);
  a->xlast = malloc(sizeof(double) * n);
  a->w = malloc(sizeof(double) * n);
  if (!a->dx || !a->dg || !a->gprev || !a->xlast || !a->w) {
    aa_free(a);
    return doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the Anderson history (%d x %d)", m,
                        st->n);
  }
  double rm = 0.0;
  for (int i = 0; i < s->p.n; i++)
    rm += s->p.r[i];
  rm = s->p.n > 0 ? rm / s->p.n : 1.0;
  for (int d = 0; d < st->n; d++)
    a->w[d] = d % 3 == 2 ? rm * rm : 1.0;
  return DOLINE_OK;
}

/* The step was applied as-is (a full step, or the first after a reset): it starts the
 * history. */
static void aa_start(st_aa *a, const double *g)
{
  memcpy(a->gprev, g, sizeof(double) * (size_t)a->n);
  memcpy(a->xlast, g, sizeof(double) * (size_t)a->n);
  a->cnt = a->head = 0;
  a->have = 1;
}

/* g (in) -> the step to apply (out). */
static void aa_mix(st_aa *a, double *g)
{
  const int n = a->n;
  if (!a->have) {
    aa_start(a, g);
    return;
  }
  double *cx = a->dx + (size_t)a->head * n, *cg = a->dg + (size_t)a->head * n;
  for (int d = 0; d < n; d++) {
    cx[d] = a->xlast[d];
    cg[d] = g[d] - a->gprev[d];
  }
  a->head = (a->head + 1) % a->m;
  if (a->cnt < a->m)
    a->cnt++;
  memcpy(a->gprev, g, sizeof(double) * (size_t)n);
  /* normal equations of the least-squares problem, oldest columns dropped while the Gram
   * matrix is near singular (its Cholesky pivot below 1e-10 of the diagonal) */
  enum { MMAX = 16 };
  int col[MMAX], m = a->cnt;
  for (int q = 0; q < m; q++) /* newest first */
    col[q] = ((a->head - 1 - q) % a->m + a->m) % a->m;
  double G[MMAX][MMAX], b[MMAX], gam[MMAX];
  for (int i = 0; i < m; i++) {
    const double *gi = a->dg + (size_t)col[i] * n;
    for (int j = 0; j <= i; j++) {
      const double *gj = a->dg + (size_t)col[j] * n;
      double t = 0.0;
      for (int d = 0; d < n; d++)
        t += a->w[d] * gi[d] * gj[d];
      G[i][j] = G[j][i] = t;
    }
    double t = 0.0;
    for (int d = 0; d < n; d++)
      t += a->w[d] * gi[d] * g[d];
    b[i] = t;
  }
  double L[MMAX][MMAX];
  int ok = 0;
  while (m > 0 && !ok) {
    ok = 1;
    for (int i = 0; i < m && ok; i++)
      for (int j = 0; j <= i; j++) {
        double t = G[i][j];
        for (int k = 0; k < j; k++)
          t -= L[i][k] * L[j][k];
        if (i == j) {
          if (!(t > 1e-10 * G[i][i])) {
            ok = 0;
            break;
          }
          L[i][i] = sqrt(t);
        } else {
          L[i][j] = t / L[j][j];
        }
      }
    if (!ok)
      m--; /* the oldest column goes */
  }
  a->cnt = m;
  for (int i = 0; i < m; i++) {
    double t = b[i];
    for (int k = 0; k < i; k++)
      t -= L[i][k] * gam[k];
    gam[i] = t / L[i][i];
  }
  for (int i = m - 1; i >= 0; i--) {
    double t = gam[i];
    for (int k = i + 1; k < m; k++)
      t -= L[k][i] * gam[k];
    gam[i] = t / L[i][i];
  }
  for (int q = 0; q < m; q++) {
    const double *cxq = a->dx + (size_t)col[q] * n, *cgq = a->dg + (size_t)col[q] * n;
    for (int d = 0; d < n; d++)
      g[d] -= gam[q] * (cxq[d] + cgq[d]);
  }
  memcpy(a->xlast, g, sizeof(double) * (size_t)n);
}

static int restep(dem_static *st, dem_sim *s, const dem_static_opts *opts, double *acc, st_aa *aa)
{
  double t0 = doline_clock_seconds();
  int rc = prepare(s);
  if (rc)
    return rc;
  if (s->p.n != st->np)
    return doline_error(DOLINE_EINVAL, "dem static: particles changed between static steps");
  /* nothing moved since the last apply (which zeroed the velocities and computed the forces) */
  const int fresh = st->fvalid && s->rebuilds == st->f_rebuilds && s->step == st->f_step && !s->dirty;
  if (!fresh)
    flush(s);
  const int n = st->n, np = st->np;
  int *cur = malloc(sizeof(int) * (size_t)np);
  double *f = malloc(sizeof(double) * (size_t)n), *b = malloc(sizeof(double) * (size_t)n);
  double *du = malloc(sizeof(double) * (size_t)n), *duc = malloc(sizeof(double) * (size_t)n);
  unsigned char *hc = malloc((size_t)n);
  if (!cur || !f || !b || !du || !duc || !hc) {
    rc = doline_error(DOLINE_ENOMEM, "dem static: cannot allocate a static step");
    goto out;
  }
  for (int k = 0; k < np; k++) {
    int id = st->ids[k];
    cur[k] = id < s->next_id ? s->idx[id] : -1;
    if (cur[k] < 0) {
      rc = doline_error(DOLINE_EINVAL, "dem static: particle %d vanished between static steps", id);
      goto out;
    }
  }
  if (fresh) {
    for (int i = 0; i < np; i++) {
      f[3 * i] = s->p.fx[i];
      f[3 * i + 1] = s->p.fy[i];
      f[3 * i + 2] = s->p.mz[i];
    }
  } else {
    forces(s, f);
  }
  for (int k = 0; k < np; k++)
    for (int c = 0; c < 3; c++) {
      const int d = 3 * k + c;
      b[d] = (st->held[d] || st->noload[d]) ? 0.0 : f[3 * cur[k] + c];
      hc[3 * cur[k] + c] = st->held[d];
    }
  if (acc) {
    /* -E acc: the block was mapped to the system (the first step's order) at the assembly */
    const int64_t nex = st_extra_count(&st->ex);
    for (int64_t q = 0; q < nex; q++) {
      int64_t r, c, g;
      const double v = st_extra_get(&st->ex, q, &r, &c, &g);
      if (v != 0.0 && !st->held[r] && !st->noload[r])
        b[r] -= v * acc[g];
    }
  }
  double ta = doline_clock_seconds() - t0;
  if ((rc = dem_static_solve_rhs(st, b, du)))
    goto out;
  t0 = doline_clock_seconds();
  if (aa)
    aa_mix(aa, du);
  for (int k = 0; k < np; k++)
    for (int c = 0; c < 3; c++) {
      duc[3 * cur[k] + c] = du[3 * k + c];
      if (acc)
        acc[3 * (int64_t)st->ids[k] + c] += du[3 * k + c];
    }
  if ((rc = collect_elements(st, s, opts->stick_all)))
    goto out;
  st->rep.t_assemble = ta + (doline_clock_seconds() - t0);
  rc = apply_impl(st, s, duc, hc);
out:
  free(cur);
  free(f);
  free(b);
  free(du);
  free(duc);
  free(hc);
  return rc;
}

/* ---------------------------------------------------------------- drivers */

/* A static step with a new factorisation (assembly at the current state). */
static int full_step(dem_static *st, dem_sim *s, const dem_static_opts *opts, double *acc, st_aa *aa)
{
  int rc;
  if ((rc = assemble_impl(st, s, opts, acc)) || (rc = dem_static_factorize(st)))
    return rc;
  double *du = malloc(sizeof(double) * (size_t)st->n);
  if (!du)
    return doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the solution");
  if (!(rc = dem_static_solve_rhs(st, NULL, du))) {
    if (aa && !(rc = aa_init(aa, aa->m, st, s)))
      aa_start(aa, du);
    if (acc)
      for (int k = 0; k < st->np; k++)
        for (int c = 0; c < 3; c++)
          acc[3 * (int64_t)st->ids[k] + c] += du[3 * k + c];
    if (!rc)
      rc = dem_static_apply(st, s, du);
  }
  free(du);
  return rc;
}

int dem_static_solve(dem_sim *s, const dem_static_opts *opts, dem_static_report *rep)
{
  dem_static_opts dflt;
  dem_static_opts_default(&dflt);
  if (!opts)
    opts = &dflt;
  const int iters = opts->iterations > 0 ? opts->iterations : dflt.iterations;
  const double target = opts->ratio > 0.0 ? opts->ratio : 1e-9;
  if (opts->reuse < 0 || opts->reuse > 1 || opts->accel < 0 || opts->accel > 16 || opts->relax_steps < 0)
    return doline_error(DOLINE_EINVAL, "dem static: reuse %d (0, 1), accel %d (0-16), relax_steps %d (>= 0)",
                        opts->reuse, opts->accel, opts->relax_steps);
  dem_static *st;
  int rc = dem_static_create(&st);
  if (rc)
    return rc;
  double *acc = NULL;
  st_aa aa, *pa = NULL;
  memset(&aa, 0, sizeof aa);
  dem_static_report tot;
  memset(&tot, 0, sizeof tot);
  if ((opts->nextra > 0 || opts->ndense > 0) && iters > 1) {
    acc = calloc(3 * (size_t)(s->next_id > 0 ? s->next_id : 1), sizeof(double));
    if (!acc) {
      rc = doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the accumulated displacement");
      goto out;
    }
  }
  if (opts->reuse && opts->accel > 0 && iters > 1) {
    aa.m = opts->accel;
    pa = &aa;
  }
  if ((rc = full_step(st, s, opts, acc, pa)))
    goto out;
  tot = st->rep;
  tot.ratio_first = st->rep.ratio_after;
  tot.ratio_steps[0] = st->rep.ratio_after;
  tot.iterations = 1;
  tot.nfactor = 1;
  if (opts->step_hook)
    opts->step_hook(s, 1, &st->rep, opts->step_hook_ctx);
  /* further steps reuse the factor while that reduces the ratio 10-fold per step (the
   * stiffness changes with the geometry, ~ rotation); otherwise they re-factorise; with
   * opts->reuse every further step reuses the first factor */
  int reuse = opts->reuse || (st->rep.nclosed == 0 && st->rep.nopened == 0 && st->rep.nslip_changed == 0);
  /* contacts that opened or changed between sticking and sliding make the re-linearised
   * steps chatter (and accumulate slip no dynamic path would): those are left to the
   * dynamics, unless persist or reuse (the residual is always the engine's out-of-balance
   * force: the Coulomb cap and the separation are applied in every step) */
  while (!rc && tot.iterations < iters && st->rep.ratio_after > target) {
    if (!opts->persist && !opts->reuse && (st->rep.nopened > 0 || st->rep.nslip_changed > 0)) {
      tot.stopped = 1;
      break;
    }
    if (opts->relax_steps > 0) {
      /* a short dynamic relaxation between the static steps: the contacts that changed
       * find their state locally, the static step then takes the long-wave remainder */
      double r = 0.0;
      const int64_t s0 = dem_step(s);
      rc = dem_cycle_to_equilibrium(s, target, opts->relax_steps, &r);
      if (rc == DOLINE_ENOCONV) {
        doline_error_clear();
        rc = DOLINE_OK;
      }
      if (rc)
        break;
      tot.dyn_steps += dem_step(s) - s0;
      st->rep.ratio_after = r;
      if (pa)
        pa->have = 0; /* the dynamic motion is no step of the map: restart the history */
      if (r <= target) {
        tot.ratio_after = r;
        break;
      }
    }
    const double before = st->rep.ratio_after;
    if (reuse) {
      rc = restep(st, s, opts, acc, pa);
    } else {
      rc = full_step(st, s, opts, acc, NULL);
      tot.t_analyze += st->rep.t_analyze;
      tot.t_factorize += st->rep.t_factorize;
      tot.nfactor++;
    }
    const dem_static_report *r = &st->rep;
    /* a reused step costs a solve, ~5 % of a factorisation; a changed contact set changes K */
    if (!opts->reuse)
      reuse = r->ratio_after <= 0.1 * before && r->nclosed == 0 && r->nopened == 0 && r->nslip_changed == 0;
    else if (pa && r->ratio_after > 3.0 * before)
      pa->have = 0; /* the mixed step went wrong: plain steps from here, a new history */
    tot.t_assemble += r->t_assemble;
    tot.t_solve += r->t_solve;
    tot.t_apply += r->t_apply;
    tot.du_max += r->du_max; /* bounds: sums of the steps' maxima */
    tot.rot_max += r->rot_max;
    tot.ratio_after = r->ratio_after;
    tot.nbonds = r->nbonds, tot.ncontacts = r->ncontacts, tot.nwall = r->nwall;
    tot.nslip = r->nslip, tot.nopened = r->nopened, tot.noverstressed = r->noverstressed;
    tot.nclosed = r->nclosed;
    tot.nsliding = r->nsliding, tot.nslip_changed = r->nslip_changed;
    if (tot.iterations < 8)
      tot.ratio_steps[tot.iterations] = r->ratio_after;
    tot.iterations++;
    if (!rc && opts->step_hook)
      opts->step_hook(s, tot.iterations, r, opts->step_hook_ctx);
  }
out:
  if (rep)
    *rep = tot;
  free(acc);
  aa_free(&aa);
  dem_static_destroy(st);
  return rc;
}

int dem_static_equilibrate(dem_sim *s, const dem_static_opts *opts, double ratio_target,
                           int64_t max_steps, dem_static_report *rep)
{
  dem_static_report r;
  memset(&r, 0, sizeof r);
  int rc = dem_static_solve(s, opts, &r);
  if (rc) {
    if (rep)
      *rep = r;
    return rc;
  }
  const int64_t s0 = dem_step(s);
  double ratio = r.ratio_after;
  if (!(ratio <= ratio_target))
    rc = dem_cycle_to_equilibrium(s, ratio_target, max_steps, &ratio);
  r.dyn_steps += dem_step(s) - s0; /* with the static solve's interludes (relax_steps) */
  r.dyn_ratio = ratio;
  if (rep)
    *rep = r;
  return rc;
}

int dem_solver_parse(const char *word, dem_solver *solver)
{
  static const char *names[3] = {"dynamic", "static", "static+dynamic"};
  for (int k = 0; word && k < 3; k++)
    if (!strcasecmp(word, names[k])) {
      *solver = (dem_solver)k;
      return DOLINE_OK;
    }
  return doline_error(DOLINE_EINVAL, "solver '%s' unknown: use dynamic, static or static+dynamic",
                      word ? word : "(null)");
}

const char *dem_solver_name(dem_solver solver)
{
  switch (solver) {
  case DEM_SOLVER_DYNAMIC: return "dynamic";
  case DEM_SOLVER_STATIC: return "static";
  case DEM_SOLVER_STATIC_DYNAMIC: return "static+dynamic";
  }
  return "?";
}

int dem_equilibrate(dem_sim *s, dem_solver solver, const dem_static_opts *opts,
                    double ratio_target, int64_t max_steps, dem_static_report *rep)
{
  if (!(ratio_target > 0.0) || max_steps < 0)
    return doline_error(DOLINE_EINVAL, "dem: ratio target %g must be > 0, step cap %lld >= 0",
                        ratio_target, (long long)max_steps);
  dem_static_report r;
  memset(&r, 0, sizeof r);
  int rc;
  if (solver == DEM_SOLVER_STATIC_DYNAMIC) {
    rc = dem_static_equilibrate(s, opts, ratio_target, max_steps, &r);
  } else if (solver == DEM_SOLVER_STATIC) {
    /* the static steps alone to the case's ratio (dem_static.h): one factorisation, the
     * further steps with it, Anderson mixed */
    dem_static_opts o;
    if (opts)
      o = *opts;
    else
      dem_static_opts_default(&o);
    if (!o.reuse && !o.persist) {
      o.reuse = 1;
      o.accel = o.accel > 0 ? o.accel : DEM_STATIC_ACCEL;
      o.iterations = o.iterations > DEM_STATIC_ITERATIONS ? o.iterations : DEM_STATIC_ITERATIONS;
      o.ratio = ratio_target;
    }
    rc = dem_static_solve(s, &o, &r);
    r.dyn_ratio = r.ratio_after;
    if (!rc && !(r.ratio_after <= ratio_target))
      rc = doline_error(DOLINE_ENOCONV, "dem static: solve ratio %.3g above %.3g after %d static "
                        "steps", r.ratio_after, ratio_target, r.iterations);
  } else if (solver == DEM_SOLVER_DYNAMIC) {
    const int64_t s0 = dem_step(s);
    double ratio = 0.0;
    rc = dem_cycle_to_equilibrium(s, ratio_target, max_steps, &ratio);
    r.dyn_steps = dem_step(s) - s0;
    r.dyn_ratio = ratio;
  } else {
    rc = doline_error(DOLINE_EINVAL, "dem: solver %d unknown", (int)solver);
  }
  if (rep)
    *rep = r;
  return rc;
}

int dem_static_excavate(dem_sim *s, int n, const int *ids, const dem_static_opts *opts,
                        dem_static_report *rep)
{
  int rc = prepare(s);
  if (rc)
    return rc;
  flush(s);
  const int np = s->p.n, nid = s->next_id;
  double *f = malloc(sizeof(double) * 3 * (size_t)(np > 0 ? np : 1));
  double *fb = calloc(2 * (size_t)(nid > 0 ? nid : 1), sizeof(double));
  if (!f || !fb) {
    free(f);
    free(fb);
    return doline_error(DOLINE_ENOMEM, "dem static: cannot allocate the excavation load");
  }
  forces(s, f);
  for (int i = 0; i < np; i++) {
    fb[2 * s->p.id[i]] = f[3 * i];
    fb[2 * s->p.id[i] + 1] = f[3 * i + 1];
  }
  if ((rc = dem_particles_delete(s, n, ids)) || (rc = prepare(s)))
    goto out;
  double lx = 0.0, ly = 0.0;
  forces(s, f); /* f has room: particles were only removed */
  for (int i = 0; i < s->p.n; i++) {
    lx += f[3 * i] - fb[2 * s->p.id[i]];
    ly += f[3 * i + 1] - fb[2 * s->p.id[i] + 1];
  }
  dem_static_report r;
  memset(&r, 0, sizeof r);
  rc = dem_static_solve(s, opts, &r);
  r.load_fx = lx;
  r.load_fy = ly;
  if (rep)
    *rep = r;
out:
  free(f);
  free(fb);
  return rc;
}
