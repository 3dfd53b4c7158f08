/* dem/sim.c: the simulation handle, parameters, materials, particles, walls, accessors. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dem_internal.h"

int dem_grow(void **ptr, size_t elem, int *cap, int need)
{
  if (need <= *cap)
    return DOLINE_OK;
  int nc = *cap ? *cap : 16;
  while (nc < need)
    nc = nc + nc / 2 + 16;
  void *q = realloc(*ptr, elem * (size_t)nc);
  if (!q)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate %zu bytes", elem * (size_t)nc);
  *ptr = q;
  *cap = nc;
  return DOLINE_OK;
}

/* Grows every particle array to hold need particles (geometric growth). */
int dem_particles_reserve(dem_sim *s, int need)
{
  dem_particles *p = &s->p;
  if (need <= p->cap)
    return DOLINE_OK;
  int nc = p->cap ? p->cap : 64;
  while (nc < need)
    nc = nc + nc / 2 + 64;
  double **d[] = {&p->x, &p->y, &p->th, &p->vx, &p->vy, &p->w, &p->fx, &p->fy, &p->mz, &p->fsum, &p->r,
                  &p->m, &p->inertia, &p->im, &p->iI, &p->ex, &p->ey, &p->em, &p->x0, &p->y0,
                  &p->ktr, &p->krot};
  for (size_t k = 0; k < sizeof d / sizeof d[0]; k++) {
    double *q = realloc(*d[k], sizeof(double) * (size_t)nc);
    if (!q)
      return doline_error(DOLINE_ENOMEM, "dem: cannot grow particle arrays to %d", nc);
    *d[k] = q;
  }
  int *qi = realloc(p->id, sizeof(int) * (size_t)nc);
  if (!qi)
    return doline_error(DOLINE_ENOMEM, "dem: cannot grow particle arrays to %d", nc);
  p->id = qi;
  qi = realloc(p->mat, sizeof(int) * (size_t)nc);
  if (!qi)
    return doline_error(DOLINE_ENOMEM, "dem: cannot grow particle arrays to %d", nc);
  p->mat = qi;
  unsigned char *qc = realloc(p->fix, (size_t)nc);
  if (!qc)
    return doline_error(DOLINE_ENOMEM, "dem: cannot grow particle arrays to %d", nc);
  p->fix = qc;
  p->cap = nc;
  return DOLINE_OK;
}

void dem_material_default(dem_material *m)
{
  memset(m, 0, sizeof *m);
  m->density = 2500.0;
  m->emod = 5e9;
  m->kn = 0.0;
  m->kratio = 2.5;
  m->friction = 0.5;
  m->damp_n = 0.7;
  m->damp_s = 0.0;
  m->pb_emod = 5e9;
  m->pb_kratio = 2.5;
  m->pb_ten = 1e9;
  m->pb_coh = 1e9;
  m->pb_phi = 30.0 * M_PI / 180.0;
  m->pb_mcf = 1.0;
  m->pb_rmul = 1.0;
  m->anneal = 0;
}

int dem_create(dem_sim **out)
{
  dem_sim *s = calloc(1, sizeof *s);
  if (!s)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the simulation");
  s->safety = 0.8;
  s->gs = 0.0;
  s->dt_user = 0.0;
#ifdef _OPENMP
  s->nthreads = omp_get_max_threads();
#else
  s->nthreads = 1;
#endif
  s->par_min = 4096;
  s->dirty = 1;
  s->ratio = INFINITY;
  *out = s;
  return DOLINE_OK;
}

void dem_destroy(dem_sim *s)
{
  if (!s)
    return;
  dem_particles *p = &s->p;
  void *f[] = {p->id, p->mat, p->fix, p->x, p->y, p->th, p->vx, p->vy, p->w, p->fx, p->fy,
               p->mz, p->fsum, p->r, p->m, p->inertia, p->im, p->iI, p->ex, p->ey, p->em, p->x0, p->y0,
               p->ktr, p->krot, s->idx, s->mat, s->mix, s->wall, s->wall_x0, s->wall_y0,
               s->wall_fx, s->wall_fy, s->pr.i, s->pr.j, s->pr.mix, s->pr.bonded,
               s->pr.anneal_req, s->pr.fs, s->pr.fn, s->pr.out, s->bstart, s->pr.kn, s->pr.cn, s->pr.cs, s->bd.kbn,
               s->bd.i, s->bd.j, s->bd.mix, s->bd.pair, s->bd.state, s->bd.brk, s->bd.fn,
               s->bd.fs, s->bd.mb, s->bd.out, s->wc.i, s->wc.w, s->wc.fs, s->wc.fn, s->wc.ox, s->wc.oy,
               s->wc.om, s->inc_off, s->inc, s->binc_off, s->binc, s->wc_off, s->cell_start,
               s->perm, s->iperm, s->scratch, s->hist, s->pr_start, s->blk, s->breaks};
  for (size_t k = 0; k < sizeof f / sizeof f[0]; k++)
    free(f[k]);
  free(s);
}

int dem_set_gravity(dem_sim *s, double gx, double gy)
{
  if (!isfinite(gx) || !isfinite(gy))
    return doline_error(DOLINE_EINVAL, "dem: gravity (%g, %g) m/s^2 must be finite", gx, gy);
  s->grav[0] = gx;
  s->grav[1] = gy;
  return DOLINE_OK;
}

int dem_set_damping(dem_sim *s, double alpha)
{
  if (!(alpha >= 0.0 && alpha < 1.0))
    return doline_error(DOLINE_ERANGE, "dem: local damping %g must be in [0, 1)", alpha);
  s->alpha = alpha;
  return DOLINE_OK;
}

int dem_set_timestep(dem_sim *s, double dt)
{
  if (!(dt >= 0.0) || !isfinite(dt))
    return doline_error(DOLINE_ERANGE, "dem: time step %g s must be >= 0 (0 = automatic)", dt);
  s->dt_user = dt;
  s->dirty = 1;
  return DOLINE_OK;
}

int dem_set_timestep_safety(dem_sim *s, double safety)
{
  if (!(safety > 0.0 && safety <= 1.0))
    return doline_error(DOLINE_ERANGE, "dem: time step safety %g must be in (0, 1]", safety);
  s->safety = safety;
  s->dirty = 1;
  return DOLINE_OK;
}

int dem_set_density_scaling(dem_sim *s, int on)
{
  s->density_scaling = on != 0;
  s->dirty = 1;
  return DOLINE_OK;
}

int dem_density_scaling(const dem_sim *s) { return s->density_scaling; }

int dem_set_gap(dem_sim *s, double gs)
{
  if (!(gs >= 0.0) || !isfinite(gs))
    return doline_error(DOLINE_ERANGE, "dem: surface gap %g m must be >= 0", gs);
  s->gs = gs;
  s->dirty = 1;
  return DOLINE_OK;
}

int dem_set_skin(dem_sim *s, double skin)
{
  if (!(skin > 0.0) || !isfinite(skin))
    return doline_error(DOLINE_ERANGE, "dem: neighbour skin %g m must be > 0", skin);
  s->skin = skin;
  s->skin_set = 1;
  s->dirty = 1;
  return DOLINE_OK;
}

int dem_set_threads(dem_sim *s, int nthreads)
{
  if (nthreads < 1)
    return doline_error(DOLINE_ERANGE, "dem: thread count %d must be >= 1", nthreads);
  s->nthreads = nthreads;
  return DOLINE_OK;
}

int dem_set_parallel_min(dem_sim *s, int nmin)
{
  if (nmin < 0)
    return doline_error(DOLINE_ERANGE, "dem: parallel threshold %d must be >= 0", nmin);
  s->par_min = nmin;
  return DOLINE_OK;
}

int dem_set_energy_tracking(dem_sim *s, int on)
{
  s->track_energy = on != 0;
  s->e_body = s->e_damp = s->e_wall = 0.0;
  return DOLINE_OK;
}

double dem_time(const dem_sim *s) { return s->time; }
int64_t dem_step(const dem_sim *s) { return s->step; }
int dem_neighbor_rebuilds(const dem_sim *s) { return s->rebuilds; }
double dem_solve_ratio(const dem_sim *s) { return s->ratio; }

int dem_timestep(dem_sim *s, double *dt)
{
  if (s->dirty) {
    int rc = dem_rebuild(s);
    if (rc)
      return rc;
  }
  *dt = s->dt;
  return DOLINE_OK;
}

/* ---- materials ---- */

static int check_material(const dem_material *m)
{
  if (!(m->density > 0.0))
    return doline_error(DOLINE_ERANGE, "dem: material density %g kg/m^3 must be > 0", m->density);
  if (!(m->emod > 0.0) && !(m->kn > 0.0))
    return doline_error(DOLINE_ERANGE, "dem: contact modulus %g Pa (or kn %g N/m) must be > 0",
                        m->emod, m->kn);
  if (!(m->kratio > 0.0) || !(m->pb_kratio > 0.0))
    return doline_error(DOLINE_ERANGE, "dem: stiffness ratios (%g, %g) must be > 0", m->kratio,
                        m->pb_kratio);
  if (!(m->friction >= 0.0))
    return doline_error(DOLINE_ERANGE, "dem: friction %g must be >= 0", m->friction);
  if (!(m->damp_n >= 0.0 && m->damp_n < 1.0) || !(m->damp_s >= 0.0 && m->damp_s < 1.0))
    return doline_error(DOLINE_ERANGE, "dem: dashpot ratios (%g, %g) must be in [0, 1)",
                        m->damp_n, m->damp_s);
  if (!(m->pb_emod >= 0.0) || !(m->pb_ten >= 0.0) || !(m->pb_coh >= 0.0))
    return doline_error(DOLINE_ERANGE, "dem: bond modulus %g Pa, strengths %g, %g Pa must be >= 0",
                        m->pb_emod, m->pb_ten, m->pb_coh);
  if (!(m->pb_phi >= 0.0 && m->pb_phi < M_PI / 2))
    return doline_error(DOLINE_ERANGE, "dem: bond friction angle %g rad must be in [0, pi/2)",
                        m->pb_phi);
  if (!(m->pb_mcf >= 0.0 && m->pb_mcf <= 1.0) || !(m->pb_rmul > 0.0))
    return doline_error(DOLINE_ERANGE, "dem: bond beta %g must be in [0, 1], lambda %g > 0",
                        m->pb_mcf, m->pb_rmul);
  return DOLINE_OK;
}

/* Mixed pair properties: the mean of moduli and stiffness ratios, the lower friction and
 * strengths (a pair of different materials is as weak as its weaker side). */
int dem_mix_build(dem_sim *s)
{
  int n = s->nmat;
  dem_mix *mx = realloc(s->mix, sizeof *mx * (size_t)(n * n > 0 ? n * n : 1));
  if (!mx)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the material table");
  s->mix = mx;
  for (int a = 0; a < n; a++)
    for (int b = 0; b < n; b++) {
      const dem_material *A = &s->mat[a], *B = &s->mat[b];
      dem_mix *x = &mx[a * n + b];
      x->emod = 0.5 * (A->emod + B->emod);
      x->kn = (A->kn > 0.0 && B->kn > 0.0) ? 0.5 * (A->kn + B->kn) : 0.0;
      x->inv_kratio = 1.0 / (0.5 * (A->kratio + B->kratio));
      x->friction = fmin(A->friction, B->friction);
      x->damp_n = 0.5 * (A->damp_n + B->damp_n);
      x->damp_s = 0.5 * (A->damp_s + B->damp_s);
      x->pb_emod = 0.5 * (A->pb_emod + B->pb_emod);
      x->pb_inv_kratio = 1.0 / (0.5 * (A->pb_kratio + B->pb_kratio));
      x->pb_ten = fmin(A->pb_ten, B->pb_ten);
      x->pb_coh = fmin(A->pb_coh, B->pb_coh);
      x->pb_tanphi = tan(fmin(A->pb_phi, B->pb_phi));
      x->pb_mcf = 0.5 * (A->pb_mcf + B->pb_mcf);
      x->pb_rmul = fmin(A->pb_rmul, B->pb_rmul);
      x->anneal = (a == b) && A->anneal;
    }
  return DOLINE_OK;
}

int dem_material_add(dem_sim *s, const dem_material *m, int *index)
{
  int rc = check_material(m);
  if (rc)
    return rc;
  if ((rc = dem_grow((void **)&s->mat, sizeof *s->mat, &s->mat_cap, s->nmat + 1)))
    return rc;
  const int old = s->nmat;
  s->mat[s->nmat++] = *m;
  if ((rc = dem_mix_build(s))) {
    s->nmat = old; /* the failed realloc kept the old table */
    return rc;
  }
  /* Pairs and bonds index the table as mat_i * nmat + mat_j: renumber the existing ones for
   * the new nmat (bonds keep their index for good, pairs until the next rebuild). */
  for (int k = 0; old > 0 && k < s->pr.n; k++)
    s->pr.mix[k] = s->pr.mix[k] / old * s->nmat + s->pr.mix[k] % old;
  for (int k = 0; old > 0 && k < s->bd.n; k++)
    s->bd.mix[k] = s->bd.mix[k] / old * s->nmat + s->bd.mix[k] % old;
  if (index)
    *index = s->nmat - 1;
  return DOLINE_OK;
}

int dem_material_set(dem_sim *s, int index, const dem_material *m)
{
  if (index < 0 || index >= s->nmat)
    return doline_error(DOLINE_EINVAL, "dem: no material %d (have %d)", index, s->nmat);
  int rc = check_material(m);
  if (rc)
    return rc;
  s->mat[index] = *m;
  if ((rc = dem_mix_build(s)))
    return rc;
  for (int i = 0; i < s->p.n; i++)
    if (s->p.mat[i] == index)
      dem_update_mass(s, i);
  s->dirty = 1;
  return DOLINE_OK;
}

int dem_material_get(const dem_sim *s, int index, dem_material *m)
{
  if (index < 0 || index >= s->nmat)
    return doline_error(DOLINE_EINVAL, "dem: no material %d (have %d)", index, s->nmat);
  *m = s->mat[index];
  return DOLINE_OK;
}

/* ---- particles ---- */

void dem_update_mass(dem_sim *s, int i)
{
  dem_particles *p = &s->p;
  double r = p->r[i];
  p->m[i] = s->mat[p->mat[i]].density * M_PI * r * r; /* t = 1 m */
  p->inertia[i] = 0.5 * p->m[i] * r * r;
  p->im[i] = 1.0 / p->m[i];
  p->iI[i] = 1.0 / p->inertia[i];
}

static int lookup(const dem_sim *s, int id, int *i)
{
  if (id < 0 || id >= s->next_id || s->idx[id] < 0)
    return doline_error(DOLINE_EINVAL, "dem: no particle with ID %d", id);
  *i = s->idx[id];
  return DOLINE_OK;
}

int dem_particle_add(dem_sim *s, double x, double y, double r, int material, int *id)
{
  if (!isfinite(x) || !isfinite(y))
    return doline_error(DOLINE_EINVAL, "dem: particle position (%g, %g) m must be finite", x, y);
  if (!(r > 0.0) || !isfinite(r))
    return doline_error(DOLINE_EINVAL, "dem: radius %g m must be > 0", r);
  if (material < 0 || material >= s->nmat)
    return doline_error(DOLINE_EINVAL, "dem: no material %d (have %d)", material, s->nmat);
  if (s->next_id == INT32_MAX)
    return doline_error(DOLINE_ERANGE, "dem: particle IDs exhausted");
  int rc = dem_particles_reserve(s, s->p.n + 1);
  if (rc)
    return rc;
  if ((rc = dem_grow((void **)&s->idx, sizeof(int), &s->idx_cap, s->next_id + 1)))
    return rc;
  dem_particles *p = &s->p;
  int i = p->n++;
  p->id[i] = s->next_id;
  s->idx[s->next_id] = i;
  p->mat[i] = material;
  p->fix[i] = 0;
  p->x[i] = x;
  p->y[i] = y;
  p->r[i] = r;
  p->th[i] = p->vx[i] = p->vy[i] = p->w[i] = 0.0;
  p->fx[i] = p->fy[i] = p->mz[i] = 0.0;
  p->ex[i] = p->ey[i] = p->em[i] = 0.0;
  p->x0[i] = x;
  p->y0[i] = y;
  p->ktr[i] = p->krot[i] = 0.0;
  dem_update_mass(s, i);
  if (id)
    *id = s->next_id;
  s->next_id++;
  s->dirty = 1;
  return DOLINE_OK;
}

int dem_particle_count(const dem_sim *s) { return s->p.n; }

int dem_particle_ids(const dem_sim *s, int *ids)
{
  int k = 0;
  for (int id = 0; id < s->next_id; id++)
    if (s->idx[id] >= 0)
      ids[k++] = id;
  return DOLINE_OK;
}

int dem_particle_get(const dem_sim *s, int id, dem_particle *q)
{
  int i = 0, rc = lookup(s, id, &i);
  if (rc)
    return rc;
  const dem_particles *p = &s->p;
  q->id = id;
  q->material = p->mat[i];
  q->x = p->x[i];
  q->y = p->y[i];
  q->theta = p->th[i];
  q->vx = p->vx[i];
  q->vy = p->vy[i];
  q->omega = p->w[i];
  q->fx = p->fx[i];
  q->fy = p->fy[i];
  q->moment = p->mz[i];
  q->r = p->r[i];
  q->mass = p->m[i];
  q->inertia = p->inertia[i];
  q->fix = p->fix[i];
  return DOLINE_OK;
}

int dem_particle_set_position(dem_sim *s, int id, double x, double y, double theta)
{
  int i = 0, rc = lookup(s, id, &i);
  if (rc)
    return rc;
  if (!isfinite(x) || !isfinite(y) || !isfinite(theta))
    return doline_error(DOLINE_EINVAL, "dem: position (%g, %g, %g) must be finite", x, y, theta);
  s->p.x[i] = x;
  s->p.y[i] = y;
  s->p.th[i] = theta;
  s->dirty = 1;
  return DOLINE_OK;
}

int dem_particle_set_velocity(dem_sim *s, int id, double vx, double vy, double omega)
{
  int i = 0, rc = lookup(s, id, &i);
  if (rc)
    return rc;
  if (!isfinite(vx) || !isfinite(vy) || !isfinite(omega))
    return doline_error(DOLINE_EINVAL, "dem: particle %d: velocity (%g, %g) m/s, %g rad/s not finite", id, vx, vy,
                        omega);
  s->p.vx[i] = vx;
  s->p.vy[i] = vy;
  s->p.w[i] = omega;
  return DOLINE_OK;
}

int dem_particle_set_radius(dem_sim *s, int id, double r)
{
  int i = 0, rc = lookup(s, id, &i);
  if (rc)
    return rc;
  if (!(r > 0.0) || !isfinite(r))
    return doline_error(DOLINE_EINVAL, "dem: radius %g m must be > 0", r);
  s->p.r[i] = r;
  dem_update_mass(s, i);
  s->dirty = 1;
  return DOLINE_OK;
}

int dem_particle_fix(dem_sim *s, int id, unsigned fix)
{
  int i = 0, rc = lookup(s, id, &i);
  if (rc)
    return rc;
  if (fix & ~(unsigned)DEM_FIX_ALL)
    return doline_error(DOLINE_EINVAL, "dem: fix flags 0x%x unknown", fix);
  s->p.fix[i] = (unsigned char)fix;
  return DOLINE_OK;
}

int dem_particle_apply(dem_sim *s, int id, double fx, double fy, double moment)
{
  int i = 0, rc = lookup(s, id, &i);
  if (rc)
    return rc;
  if (!isfinite(fx) || !isfinite(fy) || !isfinite(moment))
    return doline_error(DOLINE_EINVAL, "dem: particle %d: applied force (%g, %g) N, %g N m not finite", id, fx, fy,
                        moment);
  s->p.ex[i] = fx;
  s->p.ey[i] = fy;
  s->p.em[i] = moment;
  if (fx != 0.0 || fy != 0.0 || moment != 0.0)
    s->any_applied = 1;
  return DOLINE_OK;
}

static double *field_ptr(const dem_sim *s, dem_field f)
{
  const dem_particles *p = &s->p;
  switch (f) {
  case DEM_X: return p->x;
  case DEM_Y: return p->y;
  case DEM_THETA: return p->th;
  case DEM_VX: return p->vx;
  case DEM_VY: return p->vy;
  case DEM_OMEGA: return p->w;
  case DEM_FX: return p->fx;
  case DEM_FY: return p->fy;
  case DEM_MOMENT: return p->mz;
  case DEM_RADIUS: return p->r;
  case DEM_MASS: return p->m;
  }
  return NULL;
}

int dem_get_field(const dem_sim *s, dem_field f, int n, const int *ids, double *out)
{
  const double *a = field_ptr(s, f);
  if (!a)
    return doline_error(DOLINE_EINVAL, "dem: unknown field %d", (int)f);
  if (!ids) {
    if (n != s->p.n)
      return doline_error(DOLINE_EINVAL, "dem: %d values asked for %d particles", n, s->p.n);
    int k = 0;
    for (int id = 0; id < s->next_id; id++)
      if (s->idx[id] >= 0)
        out[k++] = a[s->idx[id]];
    return DOLINE_OK;
  }
  for (int k = 0; k < n; k++) {
    int i = 0, rc = lookup(s, ids[k], &i);
    if (rc)
      return rc;
    out[k] = a[i];
  }
  return DOLINE_OK;
}

static int set_one(dem_sim *s, dem_field f, double *a, int i, double v)
{
  if (!isfinite(v))
    return doline_error(DOLINE_EINVAL, "dem: value %g is not finite", v);
  if (f == DEM_RADIUS && !(v > 0.0))
    return doline_error(DOLINE_EINVAL, "dem: radius %g m must be > 0", v);
  a[i] = v;
  if (f == DEM_RADIUS)
    dem_update_mass(s, i);
  return DOLINE_OK;
}

int dem_set_field(dem_sim *s, dem_field f, int n, const int *ids, const double *in)
{
  if (f == DEM_MASS || f == DEM_FX || f == DEM_FY || f == DEM_MOMENT)
    return doline_error(DOLINE_EINVAL, "dem: field %d is read-only (use set_radius/apply)", (int)f);
  double *a = field_ptr(s, f);
  if (!a)
    return doline_error(DOLINE_EINVAL, "dem: unknown field %d", (int)f);
  if (!ids && n != s->p.n)
    return doline_error(DOLINE_EINVAL, "dem: %d values given for %d particles", n, s->p.n);
  /* every ID and value checked before the first is written: an error changes nothing */
  for (int k = 0; k < n; k++) {
    int i = 0, rc = ids ? lookup(s, ids[k], &i) : DOLINE_OK;
    if (!rc && !isfinite(in[k]))
      rc = doline_error(DOLINE_EINVAL, "dem: value %d (%g) is not finite", k, in[k]);
    if (!rc && f == DEM_RADIUS && !(in[k] > 0.0))
      rc = doline_error(DOLINE_EINVAL, "dem: radius %d (%g m) must be > 0", k, in[k]);
    if (rc)
      return rc;
  }
  if (f == DEM_X || f == DEM_Y || f == DEM_RADIUS)
    s->dirty = 1;
  if (ids) {
    for (int k = 0; k < n; k++) {
      int i = 0, rc = lookup(s, ids[k], &i);
      if (rc || (rc = set_one(s, f, a, i, in[k])))
        return rc;
    }
    return DOLINE_OK;
  }
  int k = 0;
  for (int id = 0; id < s->next_id; id++) {
    if (s->idx[id] < 0)
      continue;
    int rc = set_one(s, f, a, s->idx[id], in[k++]);
    if (rc)
      return rc;
  }
  return DOLINE_OK;
}

/* ---- walls ---- */

int dem_wall_add(dem_sim *s, const dem_wall *w, int *index)
{
  double len = hypot(w->x1 - w->x0, w->y1 - w->y0);
  if (!(len > 0.0) || !isfinite(len))
    return doline_error(DOLINE_EINVAL, "dem: wall length %g m must be > 0", len);
  if (!(w->emod > 0.0) && !(w->kn > 0.0))
    return doline_error(DOLINE_ERANGE, "dem: wall modulus %g Pa (or kn %g N/m) must be > 0",
                        w->emod, w->kn);
  if (!(w->kratio > 0.0) || !(w->friction >= 0.0))
    return doline_error(DOLINE_ERANGE, "dem: wall stiffness ratio %g > 0, friction %g >= 0",
                        w->kratio, w->friction);
  if (!isfinite(w->vx) || !isfinite(w->vy))
    return doline_error(DOLINE_EINVAL, "dem: wall velocity (%g, %g) m/s not finite", w->vx, w->vy);
  int cap = s->wall_cap, rc = dem_grow((void **)&s->wall, sizeof *s->wall, &cap, s->nwall + 1);
  if (rc)
    return rc;
  double **arr[] = {&s->wall_x0, &s->wall_y0, &s->wall_fx, &s->wall_fy};
  for (int k = 0; k < 4; k++) {
    double *q = realloc(*arr[k], sizeof(double) * (size_t)cap);
    if (!q)
      return doline_error(DOLINE_ENOMEM, "dem: cannot grow walls");
    *arr[k] = q;
  }
  s->wall_cap = cap;
  s->wall[s->nwall] = *w;
  s->wall_x0[s->nwall] = w->x0;
  s->wall_y0[s->nwall] = w->y0;
  s->wall_fx[s->nwall] = s->wall_fy[s->nwall] = 0.0;
  if (index)
    *index = s->nwall;
  s->nwall++;
  s->dirty = 1;
  return DOLINE_OK;
}

int dem_wall_get(const dem_sim *s, int index, dem_wall *w)
{
  if (index < 0 || index >= s->nwall)
    return doline_error(DOLINE_EINVAL, "dem: no wall %d", index);
  *w = s->wall[index];
  return DOLINE_OK;
}

int dem_wall_set_velocity(dem_sim *s, int index, double vx, double vy)
{
  if (index < 0 || index >= s->nwall)
    return doline_error(DOLINE_EINVAL, "dem: no wall %d", index);
  if (!isfinite(vx) || !isfinite(vy))
    return doline_error(DOLINE_EINVAL, "dem: wall %d: velocity (%g, %g) m/s not finite", index, vx, vy);
  s->wall[index].vx = vx;
  s->wall[index].vy = vy;
  return DOLINE_OK;
}

int dem_wall_set_friction(dem_sim *s, int index, double mu)
{
  if (index < 0 || index >= s->nwall)
    return doline_error(DOLINE_EINVAL, "dem: no wall %d", index);
  if (!(mu >= 0.0))
    return doline_error(DOLINE_ERANGE, "dem: wall friction %g must be >= 0", mu);
  s->wall[index].friction = mu;
  return DOLINE_OK;
}

int dem_wall_force(const dem_sim *s, int index, double *fx, double *fy)
{
  if (index < 0 || index >= s->nwall)
    return doline_error(DOLINE_EINVAL, "dem: no wall %d", index);
  *fx = s->wall_fx[index];
  *fy = s->wall_fy[index];
  return DOLINE_OK;
}
