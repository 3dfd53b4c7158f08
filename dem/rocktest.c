/* dem/rocktest.c: simulated biaxial compression and direct tension tests (paper 2.4.2, Fig. 4b)
 * on a settled sample, and the small-strain stiffness of a bonded sample. The procedure is
 * described in doline/dem_rocktest.h. Walls: 0 bottom platen, 1 top platen, 2 left, 3 right. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"
#include "doline/dem_assembly.h"
#include "doline/dem_measure.h"
#include "doline/dem_rocktest.h"
#include "doline/io.h"

enum { W_BOT = 0, W_TOP = 1, W_LEFT = 2, W_RIGHT = 3 };

void dem_rocktest_params_default(dem_rocktest_params *p)
{
  memset(p, 0, sizeof *p);
  p->width = 10.0;
  p->height = 8.0;
  p->rmin = 0.24;
  p->rmax = 0.40;
  p->porosity = 0.2;
  p->gap_frac = 0.021;
  p->wall_emod = 5e9;
  p->wall_friction = 0.01;
  p->settle_gravity = 9.81;
  p->damping = 0.7;
  p->strain_rate = 0.002;
  p->strain_limit = 0.03;
  p->peak_cutoff = 0.0;
  p->post_peak_strain = 0.005;
  p->post_peak_drop = 0.2;
  p->tension_stop = 0.1;
  p->grip_frac = 0.15;
  p->circle_frac = 0.35;
  p->servo_mass = 4.0;
  p->servo_vmax = 0.05;
  p->servo_interval = 1;
  p->sample_interval = 50;
  p->confine_tol = 0.01;
  p->confine_ratio = 1e-4;
  p->unconfined_seat = -1e3;
  p->confine_steps = 200000;
  p->max_steps = 3000000;
  p->elastic_lo = 0.1;
  p->elastic_hi = 0.5;
  p->style_window = 0.005;
  p->brittle_drop = 0.2;
  p->ductile_drop = 0.05;
  p->strain_increment = 0.0;
  p->increment_ratio = 1e-3;
  p->increment_steps = 200000;
  p->increment_above = -INFINITY;
  p->density_scaling = 0;
  p->stiffness_safety = 0.5;
  p->unbreakable = 0;
  p->nthreads = 1;
}

static const char *col_names[DEM_RT_NCOL] = {
  "step", "eps_axial", "eps_lateral", "sigma_axial", "sigma_lateral", "circle_sxx", "circle_syy",
  "circle_exx", "circle_eyy", "porosity", "breaks_tension", "breaks_shear", "bonds"};
static const char *col_units[DEM_RT_NCOL] = {"1", "1", "1", "Pa", "Pa", "Pa", "Pa",
                                             "1", "1", "1", "1", "1", "1"};

const char *dem_rocktest_column_name(int c) { return c >= 0 && c < DEM_RT_NCOL ? col_names[c] : NULL; }
const char *dem_rocktest_column_unit(int c) { return c >= 0 && c < DEM_RT_NCOL ? col_units[c] : NULL; }

static int check_params(const dem_rocktest_params *p)
{
  if (!(p->width > 0 && p->height > 0 && p->rmin > 0 && p->rmax >= p->rmin))
    return doline_error(DOLINE_EINVAL, "rocktest: sample %g x %g m, radii [%g, %g] m invalid",
                        p->width, p->height, p->rmin, p->rmax);
  if (!(p->strain_rate > 0 && p->strain_limit > 0 && p->sample_interval >= 1 && p->max_steps > 0 &&
        p->wall_emod > 0))
    return doline_error(DOLINE_EINVAL, "rocktest: strain rate %g 1/s, strain limit %g, sample interval "
                        "%d steps, step cap %lld and wall modulus %g Pa must be positive",
                        p->strain_rate, p->strain_limit, p->sample_interval, (long long)p->max_steps,
                        p->wall_emod);
  if (p->servo_interval != 1 || !(p->servo_mass >= 1))
    return doline_error(DOLINE_EINVAL, "rocktest: servo interval %d must be 1 (the servo acts every "
                        "step) and servo mass factor %g at least 1", p->servo_interval, p->servo_mass);
  /* the fitting settings (dem_curve_peak, dem_fit_elastic) are checked here, before a test
   * runs, not after it when their errors would only mark the result unfitted */
  if (!(p->elastic_lo >= 0 && p->elastic_hi > p->elastic_lo && p->elastic_hi <= 1) ||
      !(p->style_window > 0) ||
      !(p->ductile_drop > 0 && p->brittle_drop > p->ductile_drop && p->brittle_drop < 1))
    return doline_error(DOLINE_ERANGE, "rocktest: elastic window [%g, %g] must satisfy 0 <= lo < hi <= 1, "
                        "post-peak window %g > 0, drops 0 < ductile %g < brittle %g < 1",
                        p->elastic_lo, p->elastic_hi, p->style_window, p->ductile_drop, p->brittle_drop);
  if (!(p->strain_increment >= 0 && p->strain_increment < 0.01) ||
      (p->strain_increment > 0 && !(p->increment_ratio > 0 && p->increment_steps > 0)))
    return doline_error(DOLINE_ERANGE, "rocktest: strain increment %g must be in [0, 0.01), and "
                        "with one the increment ratio %g and step cap %lld positive",
                        p->strain_increment, p->increment_ratio, (long long)p->increment_steps);
  if (!(p->unconfined_seat < 0 && p->unconfined_seat >= -1e5))
    return doline_error(DOLINE_ERANGE, "rocktest: the unconfined test's bonding stress %g Pa must "
                        "be in [-100 kPa, 0) (compression negative)", p->unconfined_seat);
  if (!(p->grip_frac > 0 && p->grip_frac < 0.4) || !(p->circle_frac > 0 && p->circle_frac <= 0.5))
    return doline_error(DOLINE_ERANGE, "rocktest: grip fraction %g must be in (0, 0.4), circle "
                        "fraction %g in (0, 0.5]", p->grip_frac, p->circle_frac);
  return DOLINE_OK;
}

/* ------------------------------------------------------------------ sample */

void dem_rocktest_sample_free(dem_rocktest_sample *s)
{
  if (!s)
    return;
  free(s->x);
  free(s->y);
  free(s->r);
  memset(s, 0, sizeof *s);
}

int dem_rocktest_sample_generate(const dem_material *m, const dem_rocktest_params *p,
                                 unsigned long seed, dem_rocktest_sample *out)
{
  memset(out, 0, sizeof *out);
  int rc = check_params(p);
  if (rc)
    return rc;
  double t0 = doline_clock_seconds();
  dem_sim *s = NULL;
  if ((rc = dem_create(&s)))
    return rc;
  int mat = 0;
  dem_material mm = *m;
  mm.anneal = 0; /* no bonds during generation anyway */
  if ((rc = dem_material_add(s, &mm, &mat)) ||
      (p->nthreads > 0 && (rc = dem_set_threads(s, p->nthreads))))
    goto out;
  dem_assembly_params ap;
  dem_assembly_params_default(&ap);
  ap.x0 = 0.0;
  ap.y0 = 0.0;
  ap.width = p->width;
  ap.height = p->height;
  ap.rmin = p->rmin;
  ap.rmax = p->rmax;
  ap.porosity = p->porosity;
  ap.placement = p->placement;
  ap.seed = seed;
  ap.material = mat;
  ap.wall_emod = p->wall_emod;
  ap.wall_friction = p->wall_friction;
  ap.gap = p->gap_frac * p->rmin;
  ap.gravity = p->settle_gravity;
  ap.damping = p->damping;
  ap.bond = 0;
  ap.nthreads = p->nthreads;
  dem_assembly_report rep;
  if ((rc = dem_assembly_generate(s, &ap, &rep))) {
    doline_error_prefix(rc, "rocktest: sample of seed %lu: ", seed);
    goto out;
  }
  int n = dem_particle_count(s);
  out->n = n;
  out->x = malloc(sizeof(double) * (size_t)n);
  out->y = malloc(sizeof(double) * (size_t)n);
  out->r = malloc(sizeof(double) * (size_t)n);
  if (!out->x || !out->y || !out->r) {
    rc = doline_error(DOLINE_ENOMEM, "rocktest: cannot allocate a sample of %d particles", n);
    goto out;
  }
  if ((rc = dem_get_field(s, DEM_X, n, NULL, out->x)) ||
      (rc = dem_get_field(s, DEM_Y, n, NULL, out->y)) ||
      (rc = dem_get_field(s, DEM_RADIUS, n, NULL, out->r)))
    goto out;
  out->x0 = out->y0 = INFINITY;
  out->x1 = out->y1 = -INFINITY;
  for (int i = 0; i < n; i++) {
    out->x0 = fmin(out->x0, out->x[i] - out->r[i]);
    out->x1 = fmax(out->x1, out->x[i] + out->r[i]);
    out->y0 = fmin(out->y0, out->y[i] - out->r[i]);
    out->y1 = fmax(out->y1, out->y[i] + out->r[i]);
  }
  out->porosity = rep.porosity;
  out->bulk_density = rep.bulk_density;
  out->seed = seed;
out:
  dem_destroy(s);
  if (rc)
    dem_rocktest_sample_free(out);
  else
    out->seconds = doline_clock_seconds() - t0;
  return rc;
}

/* ------------------------------------------------------------------ test state */

typedef struct rt {
  dem_sim *s;
  const dem_rocktest_params *p;
  int n;
  double kw;               /* wall contact stiffness 2 E_w, N/m */
  double xc, yc, rc;       /* measurement circle */
  double *x0, *y0;         /* reference positions by ID (circle strain) */
  int *cid;                /* IDs of the particles in the circle at the reference */
  int ncid;
  double *buf;             /* n positions */
  double vw[4];            /* outward velocities of the stress-controlled walls, m/s */
  double cw;               /* wall dashpot coefficient 2 beta_n sqrt(m_mean k_w), N s/m */
  double mtot;             /* sample mass, kg per m of thickness */
  dem_material mat;        /* the test's material (annealing switched on at bonding) */
  int brk_seen, brk_t, brk_s; /* break records counted so far, by mode (the list only grows) */
  size_t nrows, caprows;
  double *curve;
} rt;

/* Bonds within the surface gap at zero force; annealing (if the material has it) from now on. */
static int rt_bond(rt *t, int *nb)
{
  int rc = dem_bonds_install(t->s, -1.0, nb);
  if (!rc && t->mat.anneal)
    rc = dem_material_set(t->s, 0, &t->mat);
  return rc;
}

static void rt_free(rt *t)
{
  dem_destroy(t->s);
  free(t->x0);
  free(t->y0);
  free(t->cid);
  free(t->buf);
  free(t->curve);
  memset(t, 0, sizeof *t);
}

static int rt_build(rt *t, const dem_material *m, const dem_rocktest_sample *smp,
                    const dem_rocktest_params *p)
{
  memset(t, 0, sizeof *t);
  t->p = p;
  int rc = dem_create(&t->s);
  if (rc)
    return rc;
  dem_sim *s = t->s;
  dem_material mm = *m;
  if (p->unbreakable)
    mm.pb_ten = mm.pb_coh = 1e30;
  t->mat = mm;
  mm.anneal = 0; /* no re-bonding before the bonds are installed (rt_bond) */
  int mat;
  if ((rc = dem_material_add(s, &mm, &mat)) || (rc = dem_set_gravity(s, 0.0, 0.0)) ||
      (rc = dem_set_damping(s, p->damping)) || (rc = dem_set_gap(s, p->gap_frac * p->rmin)) ||
      (p->nthreads > 0 && (rc = dem_set_threads(s, p->nthreads))))
    return rc;
  for (int i = 0; i < smp->n; i++)
    if ((rc = dem_particle_add(s, smp->x[i], smp->y[i], smp->r[i], mat, NULL)))
      return rc;
  t->n = smp->n;
  const double W = smp->x1 - smp->x0, H = smp->y1 - smp->y0;
  dem_wall w;
  memset(&w, 0, sizeof w);
  w.emod = p->wall_emod;
  w.kratio = 2.5;
  w.friction = p->wall_friction;
  t->kw = 2.0 * p->wall_emod;
  {
    double mbar = 0.0;
    for (int i = 0; i < smp->n; i++)
      mbar += m->density * M_PI * smp->r[i] * smp->r[i] / smp->n;
    t->cw = 2.0 * m->damp_n * sqrt(mbar * t->kw);
    t->mtot = mbar * smp->n;
  }
  /* platens overhang the sample and the lateral walls reach past the platens, so neither
   * pair loses the sample's corners while they move */
  double seg[4][4] = {{smp->x0 - 0.5 * W, smp->y0, smp->x1 + 0.5 * W, smp->y0},
                      {smp->x0 - 0.5 * W, smp->y1, smp->x1 + 0.5 * W, smp->y1},
                      {smp->x0, smp->y0 - 0.5 * H, smp->x0, smp->y1 + 0.5 * H},
                      {smp->x1, smp->y0 - 0.5 * H, smp->x1, smp->y1 + 0.5 * H}};
  for (int k = 0; k < 4; k++) {
    w.x0 = seg[k][0], w.y0 = seg[k][1], w.x1 = seg[k][2], w.y1 = seg[k][3];
    if ((rc = dem_wall_add(s, &w, NULL)))
      return rc;
  }
  if (p->density_scaling && (rc = dem_set_density_scaling(s, 1)))
    return rc;
  t->x0 = malloc(sizeof(double) * (size_t)t->n);
  t->y0 = malloc(sizeof(double) * (size_t)t->n);
  t->cid = malloc(sizeof(int) * (size_t)t->n);
  t->buf = malloc(sizeof(double) * 2 * (size_t)t->n);
  if (!t->x0 || !t->y0 || !t->cid || !t->buf)
    return doline_error(DOLINE_ENOMEM, "rocktest: cannot allocate the test buffers");
  return DOLINE_OK;
}

/* Wall geometry: current sample width (lateral walls) and height (platens), m. */
static void rt_box(const rt *t, double *W, double *H)
{
  const dem_wall *w = t->s->wall;
  *W = w[W_RIGHT].x0 - w[W_LEFT].x0;
  *H = w[W_TOP].y0 - w[W_BOT].y0;
}

/* Compressive force magnitude on each wall (positive = pushed outwards by the sample), N. */
static void rt_wall_forces(const rt *t, double F[4])
{
  const dem_sim *s = t->s;
  F[W_BOT] = -s->wall_fy[W_BOT];
  F[W_TOP] = s->wall_fy[W_TOP];
  F[W_LEFT] = -s->wall_fx[W_LEFT];
  F[W_RIGHT] = s->wall_fx[W_RIGHT];
}

/* Stresses from the walls, compression negative: axial (platens over the width) and
 * lateral (lateral walls over the height), Pa. */
static void rt_wall_stress(const rt *t, double *sa, double *sl)
{
  double F[4], W, H;
  rt_wall_forces(t, F);
  rt_box(t, &W, &H);
  *sa = -0.5 * (F[W_BOT] + F[W_TOP]) / W;
  *sl = -0.5 * (F[W_LEFT] + F[W_RIGHT]) / H;
}

/* Stress-controlled walls ("servo"): each wall in mask is a rigid body of mass M pushed by the
 * sample (F) against the target force F* = -p L, integrated with the same leapfrog and local
 * damping as the particles: v += (dF - alpha |dF| sign(v)) / M dt. A pure integral control: at
 * a steady wall velocity the net force, hence the stress error, vanishes. M is set so that the
 * wall is stable with the time step against all its possible contacts (stiff walls, k_w = 2
 * E_w, and their dashpots): M = f N (k_w dt^2 + c_w dt), N = L / (2 rmin). */
static void rt_servo(rt *t, unsigned mask, double p)
{
  dem_sim *s = t->s;
  double F[4], W, H;
  rt_wall_forces(t, F);
  rt_box(t, &W, &H);
  double dt = s->dt;
  if (!(dt > 0.0) && dem_timestep(s, &dt))
    return;
  for (int k = 0; k < 4; k++) {
    if (!(mask & (1u << k)))
      continue;
    const double L = (k == W_BOT || k == W_TOP) ? W : H;
    const double nmax = L / (2.0 * t->p->rmin);
    const double M = t->p->servo_mass * nmax * (t->kw * dt * dt + t->cw * dt);
    const double dF = F[k] - (-p * L); /* p < 0: a compressive target force */
    double v = t->vw[k];
    v += (dF - t->p->damping * fabs(dF) * ((v > 0) - (v < 0))) / M * dt;
    if (p == 0.0 && F[k] <= 0.0 && v > 0.0)
      v = 0.0; /* unloaded, a zero-target wall stops instead of drifting away */
    if (v > t->p->servo_vmax)
      v = t->p->servo_vmax;
    if (v < -t->p->servo_vmax)
      v = -t->p->servo_vmax;
    t->vw[k] = v; /* outward */
    double vx = 0.0, vy = 0.0;
    switch (k) {
    case W_BOT: vy = -v; break;
    case W_TOP: vy = v; break;
    case W_LEFT: vx = -v; break;
    default: vx = v; break;
    }
    dem_wall_set_velocity(s, k, vx, vy);
  }
}

/* A stress-controlled phase cycles in chunks, each one dem_cycle call with the per-step work
 * in the step hook: only the chunk's last step then computes the solve ratio (one call per
 * step paid it every step, ~15 % of a step of these 200-particle samples). The order of the
 * work is that of one call per step: servo, step, wall stresses summed; rt_cycle_servo runs
 * the servo of the chunk's first step, the hook those of the others, the caller may read the
 * state after the last step before the next chunk's servo moves the walls. */
typedef struct rt_chunk {
  rt *t;
  unsigned mask;      /* stress-controlled walls */
  double p;           /* their target stress, Pa */
  int64_t last;       /* s->step after the chunk's last step: no servo after it */
  double acc_a, acc_l; /* sums of the wall stresses after each step, Pa */
  int nacc;
} rt_chunk;

static void rt_chunk_step(dem_sim *s, void *ctx)
{
  rt_chunk *c = ctx;
  double sa, sl;
  rt_wall_stress(c->t, &sa, &sl);
  c->acc_a += sa;
  c->acc_l += sl;
  c->nacc++;
  if (s->step != c->last)
    rt_servo(c->t, c->mask, c->p);
}

static int rt_cycle_servo(rt *t, rt_chunk *c, int64_t nsteps)
{
  rt_servo(t, c->mask, c->p);
  c->last = t->s->step + nsteps;
  dem_set_step_hook(t->s, rt_chunk_step, c);
  int rc = dem_cycle(t->s, nsteps);
  dem_set_step_hook(t->s, NULL, NULL);
  return rc;
}

static void rt_stop_walls(rt *t)
{
  for (int k = 0; k < 4; k++) {
    dem_wall_set_velocity(t->s, k, 0.0, 0.0);
    t->vw[k] = 0.0;
  }
}

/* One confinement stage to p by servo on all four walls: done when both wall stresses are
 * within tol |p| + 1 kPa of p and the solve ratio is below confine_ratio. */
static int rt_confine_stage(rt *t, double p, int64_t *steps, int *ok)
{
  const dem_rocktest_params *pp = t->p;
  const double tol = pp->confine_tol * fabs(p) + 1e3;
  int64_t done = 0;
  *ok = 0;
  rt_chunk ch = {t, 0xFu, p, 0, 0.0, 0.0, 0};
  while (done < pp->confine_steps) {
    int64_t ns = 100 - done % 100;
    if (ns > pp->confine_steps - done)
      ns = pp->confine_steps - done;
    int rc = rt_cycle_servo(t, &ch, ns);
    if (rc)
      return rc;
    done += ns;
    if (done % 100 == 0) {
      double sa, sl;
      rt_wall_stress(t, &sa, &sl);
      if (fabs(sa - p) <= tol && fabs(sl - p) <= tol && dem_solve_ratio(t->s) <= pp->confine_ratio) {
        *ok = 1;
        break;
      }
    }
  }
  rt_stop_walls(t);
  *steps = done;
  return DOLINE_OK;
}

/* The mean stress the sample's weight left in it when it settled, -rho_b g H / 2, Pa. */
static double rt_weight_stress(const rt *t)
{
  double W, H;
  rt_box(t, &W, &H);
  return -0.5 * t->mtot * t->p->settle_gravity / W;
}

/* Confinement to p. The gravity-settled sample, with gravity now off, holds the overlaps of
 * its weight. Released at once towards a low stress it springs apart: at p = 0 (walls at zero
 * force, or fixed) the contacts open and it flies as a granular gas (mud seed 1: 1.6 kJ per m of
 * kinetic energy, no contact left after 3000 cycles, 0.006 m/s rms after 200 000; local damping
 * does not act in free flight), and bonds would join flying particles. So a target less
 * compressive than the mean stress the weight left, p_w = -rho_b g H / 2, is reached in halving
 * stages from p_w, each to equilibrium with the walls in contact; a stronger confinement is
 * applied at once (p <= p_w: the sample is pushed together, it does not spring apart). The
 * stages run from `from` (p_w, or the stress the sample is at) down to within 2 x of p or 2 kPa. */
static int rt_confine(rt *t, double from, double p, int64_t *steps, int *ok)
{
  int64_t done = 0, st;
  int rc, okk;
  *ok = 1;
  for (double pk = from; pk < 2.0 * fmin(p, -1e3); pk *= 0.5) {
    if ((rc = rt_confine_stage(t, pk, &st, &okk)))
      return rc;
    done += st;
    *ok = *ok && okk;
  }
  if ((rc = rt_confine_stage(t, p, &st, &okk)))
    return rc;
  *steps = done + st;
  *ok = *ok && okk;
  return DOLINE_OK;
}

/* Reference positions (by ID) and the particles of the measurement circle. */
static int rt_reference(rt *t)
{
  int rc;
  if ((rc = dem_get_field(t->s, DEM_X, t->n, NULL, t->x0)) ||
      (rc = dem_get_field(t->s, DEM_Y, t->n, NULL, t->y0)))
    return rc;
  t->ncid = 0;
  for (int i = 0; i < t->n; i++)
    if (hypot(t->x0[i] - t->xc, t->y0[i] - t->yc) < t->rc)
      t->cid[t->ncid++] = i;
  return DOLINE_OK;
}

/* Circle strain: the displacement gradient B minimising sum |u - u_mean - B (X - X_mean)|^2
 * over the reference particles of the circle (the integral of the paper's B5.2 strain rate
 * for small strains); exx = B_xx, eyy = B_yy. */
static int rt_circle_strain(rt *t, double *exx, double *eyy)
{
  double *x = t->buf, *y = t->buf + t->n;
  int rc;
  if ((rc = dem_get_field(t->s, DEM_X, t->n, NULL, x)) || (rc = dem_get_field(t->s, DEM_Y, t->n, NULL, y)))
    return rc;
  double mX = 0, mY = 0, mu = 0, mv = 0;
  const int m = t->ncid;
  if (m < 3) {
    *exx = *eyy = NAN;
    return DOLINE_OK;
  }
  for (int k = 0; k < m; k++) {
    int i = t->cid[k];
    mX += t->x0[i] / m, mY += t->y0[i] / m;
    mu += (x[i] - t->x0[i]) / m, mv += (y[i] - t->y0[i]) / m;
  }
  double axx = 0, axy = 0, ayy = 0, bux = 0, buy = 0, bvx = 0, bvy = 0;
  for (int k = 0; k < m; k++) {
    int i = t->cid[k];
    double X = t->x0[i] - mX, Y = t->y0[i] - mY;
    double u = x[i] - t->x0[i] - mu, v = y[i] - t->y0[i] - mv;
    axx += X * X, axy += X * Y, ayy += Y * Y;
    bux += u * X, buy += u * Y, bvx += v * X, bvy += v * Y;
  }
  double det = axx * ayy - axy * axy;
  if (!(fabs(det) > 0)) {
    *exx = *eyy = NAN;
    return DOLINE_OK;
  }
  /* B = [bu; bv] A^-1, A = [[axx, axy], [axy, ayy]] */
  *exx = (bux * ayy - buy * axy) / det;
  *eyy = (-bvx * axy + bvy * axx) / det;
  return DOLINE_OK;
}

/* Tension and shear breaks so far: only the records added since the last call are read (the
 * mud's annealing makes ~10^4 of them per test; recounting all at every row was O(rows x breaks)). */
static void count_breaks(rt *t)
{
  int nn = 0;
  const dem_break *b = dem_breaks_since(t->s, t->brk_seen, &nn);
  for (int k = 0; k < nn; k++) {
    t->brk_t += b[k].mode == DEM_BREAK_TENSION;
    t->brk_s += b[k].mode == DEM_BREAK_SHEAR;
  }
  t->brk_seen = dem_breaks_count(t->s);
}

/* Appends a curve row. */
static int rt_record(rt *t, int64_t step, double ea, double el, double sa, double sl)
{
  if (t->nrows == t->caprows) {
    size_t nc = t->caprows ? 2 * t->caprows : 1024;
    double *c = realloc(t->curve, sizeof(double) * DEM_RT_NCOL * nc);
    if (!c)
      return doline_error(DOLINE_ENOMEM, "rocktest: cannot grow the curve to %zu rows", nc);
    t->curve = c;
    t->caprows = nc;
  }
  dem_mcircle mc;
  int rc = dem_measure_circle(t->s, t->xc, t->yc, t->rc, &mc);
  if (rc)
    return rc;
  double exx, eyy;
  if ((rc = rt_circle_strain(t, &exx, &eyy)))
    return rc;
  double *row = t->curve + DEM_RT_NCOL * t->nrows++;
  row[DEM_RT_STEP] = (double)step;
  row[DEM_RT_EA] = ea;
  row[DEM_RT_EL] = el;
  row[DEM_RT_SA] = sa;
  row[DEM_RT_SL] = sl;
  row[DEM_RT_CSXX] = mc.sxx;
  row[DEM_RT_CSYY] = mc.syy;
  row[DEM_RT_CEXX] = exx;
  row[DEM_RT_CEYY] = eyy;
  row[DEM_RT_POROSITY] = mc.porosity;
  count_breaks(t);
  row[DEM_RT_BREAKS_T] = t->brk_t;
  row[DEM_RT_BREAKS_S] = t->brk_s;
  row[DEM_RT_BONDS] = dem_bond_count(t->s);
  return DOLINE_OK;
}

/* The biaxial peak search and stop rules, shared by the continuous and the quasi-static
 * loading: the peak deviator is sought up to cutoff; the test stops at the strain limit or,
 * from stop_from on, past a post-peak drop. The post-peak stop only past the peak cut-off: the
 * peak is sought up to it (paper Fig. 6a, mud 2 %), and the annealing mud, after a first drop,
 * hardens again to a higher peak before the cut-off (seed 1, p = 0: stopped at 0.96 % with
 * -0.027 MPa, the peak is -0.033 MPa at 2.0 %); stopping at the first drop took that as the
 * peak and called the curve brittle. */
typedef struct rt_peak {
  double cutoff, stop_from; /* axial strains (-) */
  double qpk, epk;          /* the peak deviator so far (Pa) and its axial strain */
} rt_peak;

/* The strain up to which a peak is sought: the case's cut-off, else the whole test. */
static double rt_peak_cutoff(const dem_rocktest_params *p)
{
  return p->peak_cutoff > 0 ? p->peak_cutoff : p->strain_limit;
}

static rt_peak rt_peak_init(const dem_rocktest_params *p)
{
  rt_peak pk = {rt_peak_cutoff(p), p->peak_cutoff > 0 ? p->peak_cutoff : 0.0, 0.0, 0.0};
  return pk;
}

/* Records the row at the current box (wall stresses sa, sl) and applies the rules: *stop 1 when
 * the test is over. */
static int rt_biaxial_row(rt *t, int64_t step, double H0, double W0, double sa, double sl, rt_peak *pk, int *stop)
{
  const dem_rocktest_params *p = t->p;
  double W, H;
  rt_box(t, &W, &H);
  const double ea = (H - H0) / H0, el = (W - W0) / W0;
  *stop = 0;
  int rc = rt_record(t, step, ea, el, sa, sl);
  if (rc)
    return rc;
  const double q = sl - sa;
  if (fabs(ea) <= pk->cutoff && q > pk->qpk) {
    pk->qpk = q;
    pk->epk = fabs(ea);
  }
  *stop = fabs(ea) >= p->strain_limit || (fabs(ea) >= pk->stop_from && fabs(ea) - pk->epk >= p->post_peak_strain &&
                                          q <= (1.0 - p->post_peak_drop) * pk->qpk);
  return DOLINE_OK;
}

/* Quasi-static biaxial loading (strain_increment > 0; see dem_rocktest_params): per increment
 * the platens move by the increment at strain_rate, stop, and the sample relaxes with the
 * lateral servo on until the solve ratio and the lateral stress are at equilibrium; the row is
 * the equilibrium state. Relaxation is checked every RT_RELAX_CHUNK cycles (the solve ratio is
 * computed at the last step of each chunk), the row's wall stresses are the chunk's averages.
 * The stop rules are those of the continuous loading. */
enum { RT_RELAX_CHUNK = 20 };

static int rt_biaxial_increments(rt *t, double pressure, double H0, double W0,
                                 dem_rocktest_result *out, int64_t *step_out)
{
  const dem_rocktest_params *p = t->p;
  dem_sim *s = t->s;
  const double tol = p->confine_tol * fabs(pressure) + 1e3;
  rt_peak pk = rt_peak_init(p);
  double sa0, sl0;
  int64_t step = 0;
  rt_wall_stress(t, &sa0, &sl0);
  int rc = rt_record(t, 0, 0.0, 0.0, sa0, sl0);
  rt_chunk ch = {t, (1u << W_LEFT) | (1u << W_RIGHT), pressure, 0, 0.0, 0.0, 0};
  while (!rc && step < p->max_steps) {
    /* increment k ends at the strain k h: the step count from the current time step (it grows
     * when the lateral walls lose their contacts at p = 0) at about strain_rate, the platen
     * velocity so that the move ends on the target (no drift of the increments) */
    double W, H, dt;
    rt_box(t, &W, &H);
    if ((rc = dem_timestep(s, &dt)))
      break;
    const double de = fmax((out->increments + 1) * p->strain_increment - (H0 - H) / H0,
                           0.1 * p->strain_increment);
    int64_t nmove = (int64_t)llround(de / (p->strain_rate * dt));
    if (nmove < 1)
      nmove = 1;
    const double vp = 0.5 * de * H0 / ((double)nmove * dt);
    dem_wall_set_velocity(s, W_BOT, 0.0, vp);
    dem_wall_set_velocity(s, W_TOP, 0.0, -vp);
    if ((rc = rt_cycle_servo(t, &ch, nmove)))
      break;
    step += nmove;
    dem_wall_set_velocity(s, W_BOT, 0.0, 0.0);
    dem_wall_set_velocity(s, W_TOP, 0.0, 0.0);
    int64_t rel = 0;
    double sa = 0.0, sl = 0.0;
    for (;;) {
      ch.acc_a = ch.acc_l = 0.0;
      ch.nacc = 0;
      if ((rc = rt_cycle_servo(t, &ch, RT_RELAX_CHUNK)))
        break;
      rel += RT_RELAX_CHUNK;
      sa = ch.acc_a / ch.nacc;
      sl = ch.acc_l / ch.nacc;
      if (dem_solve_ratio(s) <= p->increment_ratio && fabs(sl - pressure) <= tol)
        break;
      if (rel >= p->increment_steps) {
        out->increments_capped++;
        break;
      }
    }
    if (rc)
      break;
    step += rel;
    out->relax_steps += rel;
    out->increments++;
    int stop = 0;
    if ((rc = rt_biaxial_row(t, step, H0, W0, sa, sl, &pk, &stop)) || stop)
      break;
  }
  *step_out = step;
  return rc;
}

void dem_rocktest_result_free(dem_rocktest_result *r)
{
  if (!r)
    return;
  free(r->curve);
  r->curve = NULL;
  r->nrows = 0;
}

/* Column c of the curve rows [0, n) into out. */
static void column(const double *curve, size_t n, int c, double *out)
{
  for (size_t i = 0; i < n; i++)
    out[i] = curve[DEM_RT_NCOL * i + c];
}

/* Peak, post-peak style and elastic moduli of a finished curve. */
static int rt_analyse(const dem_rocktest_params *p, dem_rocktest_result *r)
{
  const size_t n = r->nrows;
  if (n < 4)
    return doline_error(DOLINE_ERANGE, "rocktest: only %zu curve samples", n);
  double *buf = malloc(sizeof(double) * 6 * n);
  if (!buf)
    return doline_error(DOLINE_ENOMEM, "rocktest: no memory for the analysis");
  double *ea = buf, *el = buf + n, *sa = buf + 2 * n, *e = buf + 3 * n, *q = buf + 4 * n,
         *sl = buf + 5 * n;
  column(r->curve, n, DEM_RT_EA, ea);
  column(r->curve, n, DEM_RT_EL, el);
  column(r->curve, n, DEM_RT_SA, sa);
  column(r->curve, n, DEM_RT_SL, sl);
  const int tension = r->kind == DEM_TEST_TENSION;
  for (size_t i = 0; i < n; i++) {
    e[i] = fabs(ea[i]);
    /* deviator magnitude: compression sigma_l - sigma_a (axial the most compressive);
     * tension the tensile stress itself */
    q[i] = tension ? sa[i] : sl[i] - sa[i];
  }
  const double cutoff = rt_peak_cutoff(p);
  size_t nc = 0;
  while (nc < n && e[nc] <= cutoff)
    nc++;
  if (nc < 3)
    nc = n < 3 ? n : 3;
  size_t ip = 0;
  for (size_t i = 1; i < nc; i++)
    if (q[i] > q[ip])
      ip = i;
  r->peak_at_cutoff = ip == nc - 1 && nc < n;
  r->eps_peak = ea[ip];
  if (tension) {
    r->sigma1 = 0.0;
    r->sigma3 = q[ip];
  } else {
    r->sigma1 = sa[ip];
    r->sigma3 = sl[ip];
  }
  /* post-peak character over the whole curve */
  int rc = dem_curve_peak(e, q, n, p->style_window, p->brittle_drop, p->ductile_drop, &r->peak);
  r->style_ok = rc == DOLINE_OK;
  if (rc) {
    doline_error_clear();
    memset(&r->peak, 0, sizeof r->peak);
    r->peak.q_peak = q[ip];
    r->peak.e_peak = e[ip];
    r->peak.i_peak = ip;
    r->peak.style = DEM_DUCTILE; /* still hardening at the end of the test */
  }
  /* servo: lateral stress against p up to the peak (biaxial) */
  if (!tension) {
    double e2 = 0.0, emax = 0.0;
    for (size_t i = 0; i <= ip; i++) {
      double d = sl[i] - r->pressure;
      e2 += d * d;
      emax = fmax(emax, fabs(d));
    }
    r->servo_err_max = emax;
    r->servo_err_rms = sqrt(e2 / (double)(ip + 1));
  }
  /* breaks up to the peak */
  r->breaks_t_peak = (int)r->curve[DEM_RT_NCOL * ip + DEM_RT_BREAKS_T];
  r->breaks_s_peak = (int)r->curve[DEM_RT_NCOL * ip + DEM_RT_BREAKS_S];
  r->breaks_t = (int)r->curve[DEM_RT_NCOL * (n - 1) + DEM_RT_BREAKS_T];
  r->breaks_s = (int)r->curve[DEM_RT_NCOL * (n - 1) + DEM_RT_BREAKS_S];
  /* elastic part, up to the (cut-off) peak: platen stress and wall strains */
  rc = dem_fit_elastic(ea, el, sa, ip + 1, p->elastic_lo, p->elastic_hi, &r->elastic);
  r->elastic_ok = rc == DOLINE_OK; /* tension: stress and strain both positive, E > 0 too */
  if (rc)
    doline_error_clear();
  column(r->curve, n, DEM_RT_CEYY, ea);
  column(r->curve, n, DEM_RT_CEXX, el);
  column(r->curve, n, DEM_RT_CSYY, sa);
  rc = dem_fit_elastic(ea, el, sa, ip + 1, p->elastic_lo, p->elastic_hi, &r->elastic_circle);
  r->elastic_circle_ok = rc == DOLINE_OK;
  if (rc)
    doline_error_clear();
  free(buf);
  return DOLINE_OK;
}

int dem_rocktest_run(const dem_material *m, const dem_rocktest_sample *smp,
                     const dem_rocktest_params *p, dem_rocktest_kind kind, double pressure,
                     dem_rocktest_result *out)
{
  memset(out, 0, sizeof *out);
  int rc = check_params(p);
  if (rc)
    return rc;
  if (kind != DEM_TEST_BIAXIAL && kind != DEM_TEST_TENSION)
    return doline_error(DOLINE_EINVAL, "rocktest: unknown test kind %d", (int)kind);
  if (!(pressure <= 0.0))
    return doline_error(DOLINE_ERANGE, "rocktest: confining stress %g Pa must be <= 0 "
                        "(compression negative)", pressure);
  if (kind == DEM_TEST_TENSION)
    pressure = 0.0;
  const double t_start = doline_clock_seconds();
  rt t;
  if ((rc = rt_build(&t, m, smp, p)))
    goto out;
  dem_sim *s = t.s;
  out->kind = kind;
  out->pressure = pressure;
  t.xc = 0.5 * (smp->x0 + smp->x1);
  t.yc = 0.5 * (smp->y0 + smp->y1);
  t.rc = p->circle_frac * fmin(smp->x1 - smp->x0, smp->y1 - smp->y0);

  /* 1. confinement before bonding (paper 5.3); optionally bonding under a seating stress
   * (PFC's material genesis) and unloading to p afterwards */
  double pbond = p->seat_pressure < pressure ? p->seat_pressure : pressure;
  if (pbond == 0.0)
    pbond = p->unconfined_seat; /* at zero force the contacts are not closed: see rt_confine */
  if ((rc = rt_confine(&t, rt_weight_stress(&t), pbond, &out->confine_steps, &out->confined)))
    goto out;
  /* 2. bonds at zero force */
  {
    dem_energy e;
    if ((rc = dem_energies(s, &e)))
      goto out;
    out->kinetic0 = e.kinetic;
  }
  if ((rc = rt_bond(&t, &out->bonds0)))
    goto out;
  if (pbond < pressure) {
    int64_t st2;
    int ok2;
    if ((rc = rt_confine(&t, pbond, pressure, &st2, &ok2)))
      goto out;
    out->confine_steps += st2;
    out->confined = out->confined && ok2;
  }
  if ((rc = dem_timestep(s, &out->dt)))
    goto out;
  double W0, H0;
  rt_box(&t, &W0, &H0);
  out->width0 = W0;
  out->height0 = H0;
  if ((rc = rt_reference(&t)))
    goto out;
  {
    dem_mcircle mc;
    if ((rc = dem_measure_circle(s, t.xc, t.yc, t.rc, &mc)))
      goto out;
    out->porosity0 = mc.porosity;
  }
  int64_t step = 0;

  if (kind == DEM_TEST_BIAXIAL && p->strain_increment > 0 && pressure >= p->increment_above) {
    if ((rc = rt_biaxial_increments(&t, pressure, H0, W0, out, &step)))
      goto out;
  } else if (kind == DEM_TEST_BIAXIAL) {
    rt_peak pk = rt_peak_init(p);
    const double vp = 0.5 * p->strain_rate * H0;
    double sa0, sl0;
    rt_wall_stress(&t, &sa0, &sl0);
    if ((rc = rt_record(&t, 0, 0.0, 0.0, sa0, sl0)))
      goto out;
    /* the wall stresses of a row are averages over its sample interval: the stiff wall
     * contacts (k_w = 2 E_w) rattle at a period of some steps, the sample does not */
    rt_chunk ch = {&t, (1u << W_LEFT) | (1u << W_RIGHT), pressure, 0, 0.0, 0.0, 0};
    dem_wall_set_velocity(s, W_BOT, 0.0, vp);
    dem_wall_set_velocity(s, W_TOP, 0.0, -vp);
    while (step < p->max_steps) {
      int64_t ns = p->sample_interval - step % p->sample_interval;
      if (ns > p->max_steps - step)
        ns = p->max_steps - step;
      if ((rc = rt_cycle_servo(&t, &ch, ns)))
        goto out;
      step += ns;
      if (step % p->sample_interval)
        continue;
      const double sa = ch.acc_a / ch.nacc, sl = ch.acc_l / ch.nacc;
      ch.acc_a = ch.acc_l = 0.0;
      ch.nacc = 0;
      int stop = 0;
      if ((rc = rt_biaxial_row(&t, step, H0, W0, sa, sl, &pk, &stop)))
        goto out;
      if (stop)
        break;
    }
  } else {
    /* direct tension: walls away, grips of particles at the top and bottom bands */
    const double cutoff = rt_peak_cutoff(p);
    double qpk = 0.0, epk = 0.0;
    for (int k = 0; k < 4; k++) {
      dem_wall *w = &s->wall[k];
      w->x0 += 1e6, w->x1 += 1e6;
    }
    s->dirty = 1;
    const double g = p->grip_frac * H0, yb = smp->y0 + g, yt = smp->y1 - g;
    const double L0 = yt - yb, v = 0.5 * p->strain_rate * L0;
    int *top = malloc(sizeof(int) * (size_t)t.n), *bot = malloc(sizeof(int) * (size_t)t.n);
    if (!top || !bot) {
      free(top), free(bot);
      rc = doline_error(DOLINE_ENOMEM, "rocktest: no memory for the grips");
      goto out;
    }
    int ntop = 0, nbot = 0;
    for (int i = 0; i < t.n; i++) {
      if (t.y0[i] >= yt) {
        top[ntop++] = i;
        dem_particle_set_velocity(s, i, 0.0, v, 0.0);
        dem_particle_fix(s, i, DEM_FIX_ALL);
      } else if (t.y0[i] <= yb) {
        bot[nbot++] = i;
        dem_particle_set_velocity(s, i, 0.0, -v, 0.0);
        dem_particle_fix(s, i, DEM_FIX_ALL);
      }
    }
    double *fy = malloc(sizeof(double) * (size_t)(ntop + nbot + 1));
    if (!fy) {
      free(top), free(bot);
      rc = doline_error(DOLINE_ENOMEM, "rocktest: no memory for the grips");
      goto out;
    }
    const double W = smp->x1 - smp->x0, time0 = dem_time(s);
    if ((rc = rt_record(&t, 0, 0.0, 0.0, 0.0, 0.0)))
      goto tension_out;
    while (step < p->max_steps) {
      /* grip force averaged over 5 reads in the sample interval (see the biaxial loop) */
      const int chunk = p->sample_interval >= 5 ? p->sample_interval / 5 : 1;
      double ft = 0.0, fb = 0.0;
      int nread = 0;
      for (int64_t done = 0; done < p->sample_interval; done += chunk) {
        /* the last read's chunk is cut to the interval, so that step counts what ran */
        if ((rc = dem_cycle(s, chunk < p->sample_interval - done ? chunk : p->sample_interval - done)))
          goto tension_out;
        /* the loading step: without the walls the automatic step is larger than confined */
        if (step == 0 && done == 0 && (rc = dem_timestep(s, &out->dt)))
          goto tension_out;
        if ((rc = dem_get_field(s, DEM_FY, ntop, top, fy)) ||
            (rc = dem_get_field(s, DEM_FY, nbot, bot, fy + ntop)))
          goto tension_out;
        for (int k = 0; k < ntop; k++)
          ft += fy[k];
        for (int k = 0; k < nbot; k++)
          fb += fy[ntop + k];
        nread++;
      }
      step += p->sample_interval;
      ft /= nread;
      fb /= nread;
      const double sa = 0.5 * (fb - ft) / W;
      const double ea = 2.0 * v * (dem_time(s) - time0) / L0;
      if ((rc = rt_record(&t, step, ea, NAN, sa, 0.0)))
        goto tension_out;
      double *row = t.curve + DEM_RT_NCOL * (t.nrows - 1);
      row[DEM_RT_EL] = row[DEM_RT_CEXX]; /* lateral strain: no walls, the circle's */
      if (ea <= cutoff && sa > qpk) {
        qpk = sa;
        epk = ea;
      }
      if (ea >= p->strain_limit)
        break;
      if (qpk > 0 && sa < p->tension_stop * qpk && ea > epk)
        break;
    }
  tension_out:
    free(top), free(bot), free(fy);
    if (rc)
      goto out;
  }
  out->steps = step;
  out->nrows = t.nrows;
  out->curve = t.curve;
  t.curve = NULL;
  rc = rt_analyse(p, out);
out:
  rt_free(&t);
  out->seconds = doline_clock_seconds() - t_start;
  if (rc) {
    doline_error_prefix(rc, "rocktest (%s, p = %g MPa): ",
                        kind == DEM_TEST_TENSION ? "tension" : "biaxial", pressure / 1e6);
    dem_rocktest_result_free(out);
  }
  return rc;
}

/* ------------------------------------------------------------------ stiffness */

/* Moves wall k outward by disp over nsteps steps, stops it, cycles to equilibrium. */
static int move_wall(rt *t, int k, double disp, int64_t nsteps)
{
  double v = disp / (nsteps * t->s->dt);
  double vx = 0, vy = 0;
  switch (k) {
  case W_BOT: vy = -v; break;
  case W_TOP: vy = v; break;
  case W_LEFT: vx = -v; break;
  default: vx = v; break;
  }
  dem_wall_set_velocity(t->s, k, vx, vy);
  int rc = dem_cycle(t->s, nsteps);
  rt_stop_walls(t);
  if (rc)
    return rc;
  rc = dem_cycle_to_equilibrium(t->s, 1e-7, 400000, NULL);
  if (rc == DOLINE_ENOCONV) {
    doline_error_clear();
    rc = DOLINE_OK; /* the stress increment is read anyway; the caller judges */
  }
  return rc;
}

int dem_rocktest_stiffness(const dem_material *m, const dem_rocktest_sample *smp,
                           const dem_rocktest_params *p, double pressure, double strain,
                           dem_stiffness *out)
{
  memset(out, 0, sizeof *out);
  int rc = check_params(p);
  if (rc)
    return rc;
  if (!(strain < 0 && strain > -1e-2))
    return doline_error(DOLINE_ERANGE, "rocktest: stiffness strain %g must be in (-1e-2, 0)", strain);
  if (!(p->stiffness_safety > 0 && p->stiffness_safety <= 1))
    return doline_error(DOLINE_ERANGE, "rocktest: stiffness time step safety %g must be in (0, 1]",
                        p->stiffness_safety);
  double C[2][2];
  out->converged = 1;
  out->ratio = 0.0;
  for (int dir = 0; dir < 2; dir++) { /* 0: strain xx (lateral walls), 1: strain yy (platens) */
    rt t;
    if ((rc = rt_build(&t, m, smp, p)) || (rc = dem_set_timestep_safety(t.s, p->stiffness_safety))) {
      rt_free(&t);
      return rc;
    }
    int64_t st;
    int ok = 0;
    double ratio = NAN;
    if ((rc = rt_confine(&t, rt_weight_stress(&t), pressure, &st, &ok)) || (rc = rt_bond(&t, NULL)) ||
        (rc = dem_cycle_to_equilibrium(t.s, 1e-7, 400000, &ratio))) {
      if (rc == DOLINE_ENOCONV) { /* reported in out->converged and out->ratio */
        doline_error_clear();
        rc = DOLINE_OK;
        ok = 0;
      } else {
        rt_free(&t);
        return rc;
      }
    }
    out->converged = out->converged && ok;
    out->ratio = fmax(out->ratio, ratio);
    double dt;
    if ((rc = dem_timestep(t.s, &dt))) {
      rt_free(&t);
      return rc;
    }
    double W0, H0, sa0, sl0;
    rt_box(&t, &W0, &H0);
    rt_wall_stress(&t, &sa0, &sl0);
    /* half the strain at each wall of the pair: a symmetric strain */
    const int k0 = dir ? W_BOT : W_LEFT, k1 = dir ? W_TOP : W_RIGHT;
    const double L = dir ? H0 : W0, d = 0.5 * strain * L;
    if ((rc = move_wall(&t, k0, d, 2000)) || (rc = move_wall(&t, k1, d, 2000))) {
      rt_free(&t);
      return rc;
    }
    double W1, H1, sa1, sl1;
    rt_box(&t, &W1, &H1);
    rt_wall_stress(&t, &sa1, &sl1);
    const double e = dir ? (H1 - H0) / H0 : (W1 - W0) / W0;
    /* stress (tension positive in the stiffness) = -(compression-negative stress change) ... the
     * sign cancels: sigma = C eps holds for compression-negative stress and extension-positive
     * strain alike */
    C[0][dir] = (sl1 - sl0) / e; /* d sigma_xx / d eps */
    C[1][dir] = (sa1 - sa0) / e; /* d sigma_yy / d eps */
    rt_free(&t);
  }
  out->c11 = C[0][0];
  out->c21 = C[1][0];
  out->c12 = C[0][1];
  out->c22 = C[1][1];
  /* uniaxial stress in y with sigma_xx fixed: eps_xx = -C12/C11 eps_yy */
  out->el.nu2d = out->c12 / out->c11;
  out->el.E2d = out->c22 - out->c12 * out->c21 / out->c11;
  out->el.nu_ps = out->el.nu2d / (1.0 + out->el.nu2d);
  out->el.E_ps = out->el.E2d * (1.0 - out->el.nu_ps * out->el.nu_ps);
  out->el.n_used = 0;
  return DOLINE_OK;
}
