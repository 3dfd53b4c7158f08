/* The load the void releases in the DEM and the BEM box that can take it or the DEM box's
 * bottom condition (run_void_int.h; issue 5 item 1, paper sec. 2.2 / Fig. 5). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "doline/error.h"
#include "run_void_int.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* All force-carrying contacts (the count is not known in advance: grow until it fits). */
static int get_contacts(dem_sim *sim, dem_contact_info **out, int *n)
{
  int cap = 4 * dem_particle_count(sim) + 64;
  for (;;) {
    dem_contact_info *c = malloc(sizeof *c * (size_t)cap);
    if (!c)
      return doline_error(DOLINE_ENOMEM, "out of memory for %d contacts", cap);
    int rc = dem_contacts_get(sim, c, cap, n);
    if (!rc) {
      *out = c;
      return DOLINE_OK;
    }
    free(c);
    if (rc != DOLINE_ERANGE)
      return rc;
    doline_error_clear();
    cap *= 2;
  }
}

/* One interaction of D on R: force (fx, fy) on R at the contact point (x, y), couple c. */
static void add_force(run_released *o, const dem_zone *z, int id, double xp, double yp, double x, double y, double fx,
                      double fy, double c, double *wr, double *wr2, double *w)
{
  double dx = x - z->cx, dy = y - z->cy, th = atan2(dy, dx), r = hypot(dx, dy), f = hypot(fx, fy);
  o->rid[o->ninter] = id;
  o->theta[o->ninter] = th;
  o->f[3 * o->ninter] = fx;
  o->f[3 * o->ninter + 1] = fy;
  o->f[3 * o->ninter + 2] = c + (x - xp) * fy - (y - yp) * fx;
  o->ninter++;
  o->Fx += fx;
  o->Fy += fy;
  o->moment += dx * fy - dy * fx;
  o->couple += c;
  *wr += f * r;
  *wr2 += f * r * r;
  *w += f;
  o->cx[0] += fx / (2 * M_PI);
  o->cy[0] += fy / (2 * M_PI);
  for (int k = 1; k <= RUN_VOID_HARMONICS; k++) {
    double ck = cos(k * th) / M_PI, sk = sin(k * th) / M_PI;
    o->cx[k] += fx * ck;
    o->sx[k] += fx * sk;
    o->cy[k] += fy * ck;
    o->sy[k] += fy * sk;
  }
}

int run_void_released(dem_sim *sim, const dem_zone *z, run_released *o)
{
  memset(o, 0, sizeof *o);
  int n = dem_particle_count(sim), nb = dem_bond_count(sim), nc = 0, got = 0;
  int *ids = malloc(sizeof(int) * (size_t)(n + 1));
  double *x = malloc(sizeof(double) * (size_t)(n + 1)), *y = malloc(sizeof(double) * (size_t)(n + 1));
  double *ms = malloc(sizeof(double) * (size_t)(n + 1)), *rs = malloc(sizeof(double) * (size_t)(n + 1));
  dem_bond_info *b = malloc(sizeof *b * (size_t)(nb + 1));
  dem_contact_info *c = NULL;
  signed char *side = NULL; /* by ID: 1 in D, 0 in R, 2 in R and touching D */
  double *pxid = NULL, *pyid = NULL; /* positions by ID */
  int rc = ids && x && y && ms && rs && b ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "out of memory");
  if (!rc)
    rc = dem_particle_ids(sim, ids);
  if (!rc)
    rc = dem_get_field(sim, DEM_X, n, ids, x);
  if (!rc)
    rc = dem_get_field(sim, DEM_Y, n, ids, y);
  if (!rc)
    rc = dem_get_field(sim, DEM_MASS, n, ids, ms);
  if (!rc)
    rc = dem_get_field(sim, DEM_RADIUS, n, ids, rs);
  int maxid = n > 0 ? ids[n - 1] : 0;
  if (!rc && (!(side = calloc((size_t)maxid + 1, 1)) || !(pxid = calloc((size_t)maxid + 1, sizeof(double))) ||
              !(pyid = calloc((size_t)maxid + 1, sizeof(double)))))
    rc = doline_error(DOLINE_ENOMEM, "out of memory");
  for (int i = 0; !rc && i < n; i++) {
    pxid[ids[i]] = x[i];
    pyid[ids[i]] = y[i];
  }
  for (int i = 0; !rc && i < n; i++)
    if (dem_zone_contains(z, x[i], y[i])) {
      side[ids[i]] = 1;
      o->ndeleted++;
      o->mass += ms[i];
      o->area += M_PI * rs[i] * rs[i];
    }
  if (!rc)
    rc = dem_bonds_get(sim, b, nb + 1, &got);
  if (!rc)
    rc = get_contacts(sim, &c, &nc);
  if (!rc) {
    o->rid = malloc(sizeof(int) * (size_t)(nc + got + 1));
    o->theta = malloc(sizeof(double) * (size_t)(nc + got + 1));
    o->f = malloc(3 * sizeof(double) * (size_t)(nc + got + 1));
    if (!o->rid || !o->theta || !o->f)
      rc = doline_error(DOLINE_ENOMEM, "out of memory");
  }
  double wr = 0, wr2 = 0, w = 0;
  /* contacts: force on b = fn n + fs t, t = (-ny, nx), at the contact point */
  for (int k = 0; !rc && k < nc; k++) {
    if (c[k].id_b < 0)
      continue; /* walls: never in the zone */
    int da = side[c[k].id_a] == 1, db = side[c[k].id_b] == 1;
    if (da == db)
      continue;
    double fx = c[k].fn * c[k].nx - c[k].fs * c[k].ny, fy = c[k].fn * c[k].ny + c[k].fs * c[k].nx;
    double sg = da ? 1.0 : -1.0; /* D = a: the force on b (in R); D = b: the force on a */
    int r_ = da ? c[k].id_b : c[k].id_a;
    side[r_] = 2;
    add_force(o, z, r_, pxid[r_], pyid[r_], c[k].x, c[k].y, sg * fx, sg * fy, 0.0, &wr, &wr2, &w);
  }
  /* bonds: force on b = -fn n + fs t (fn tension positive), couple on b = moment, on a -moment */
  for (int k = 0; !rc && k < got; k++) {
    int da = side[b[k].id_a] == 1, db = side[b[k].id_b] == 1;
    if (da == db)
      continue;
    double fx = -b[k].fn * b[k].nx - b[k].fs * b[k].ny, fy = -b[k].fn * b[k].ny + b[k].fs * b[k].nx;
    double sg = da ? 1.0 : -1.0;
    int r_ = da ? b[k].id_b : b[k].id_a;
    side[r_] = 2;
    add_force(o, z, r_, pxid[r_], pyid[r_], b[k].x, b[k].y, sg * fx, sg * fy, sg * b[k].moment, &wr, &wr2, &w);
  }
  if (!rc) {
    double sr = 0;
    for (int i = 0; i < n; i++)
      if (side[ids[i]] == 2) {
        o->nwall++;
        sr += hypot(x[i] - z->cx, y[i] - z->cy);
      }
    o->r_centre = o->nwall ? sr / o->nwall : NAN;
    o->r_load = w > 0 ? wr / w : NAN;
    o->r_load_sd = w > 0 ? sqrt(fmax(0.0, wr2 / w - o->r_load * o->r_load)) : NAN;
    /* f(theta) = -r sigma e_r for a uniform stress sigma of D: the first harmonic */
    double r = o->r_load;
    o->sxx = -o->cx[1] / r;
    o->syy = -o->sy[1] / r;
    o->sxy = -0.5 * (o->sx[1] + o->cy[1]) / r;
    if (o->ninter == 0)
      rc = doline_error(DOLINE_ERANGE, "the void zone's particles touch no other particle");
  }
  free(ids), free(x), free(y), free(ms), free(rs), free(b), free(c), free(side), free(pxid), free(pyid);
  if (rc)
    run_released_free(o);
  return rc;
}

void run_released_free(run_released *rl)
{
  free(rl->rid);
  free(rl->theta);
  free(rl->f);
  rl->f = NULL;
  rl->rid = NULL;
  rl->theta = NULL;
}

int run_void_bem_box(const bem_benchmark_params *p, int bottom_roller, const run_released *rl, double r_cav,
                     const double *x, size_t n, double *ux, double *uy, bem_info *info)
{
  double r = rl ? r_cav : p->radius;
  if (!(r > 0 && r < p->depth) || !(p->height > p->depth + r) || !(p->width > 2 * r))
    return doline_error(DOLINE_ERANGE, "BEM box: cavity radius %g m at %g m in a %g m x %g m box", r, p->depth,
                        p->width, p->height);
  bem_model *m = NULL;
  int rc = bem_model_create(&m);
  if (rc)
    return rc;
  bem_material mat = {p->E, p->nu, p->rho, p->K0};
  bem_geostatic gs;
  memset(&gs, 0, sizeof gs);
  gs.loading = BEM_LOAD_GRAVITY;
  gs.g = p->g;
  gs.y_surface = 0.0;
  gs.nlayers = 1;
  gs.y_bottom[0] = -HUGE_VAL;
  gs.rho[0] = p->rho;
  gs.K0[0] = p->K0;
  int reg = -1, cav = -1, ids[4];
  size_t nc = p->elements > 0 ? (size_t)p->elements : 64;
  rc = bem_model_add_region(m, &mat, 0, &reg);
  if (!rc)
    rc = bem_model_set_geostatic(m, &gs);
  if (!rc)
    rc = bem_model_add_circle(m, BEM_BC_TRACTION, 0.0, -p->depth, r, nc, -1, &cav);
  if (!rc)
    rc = bem_model_attach(m, reg, cav, 1);
  if (!rc && !rl)
    rc = bem_model_set_excavated(m, cav, 1);
  if (!rc && rl) {
    /* the perturbation: D's forces on R removed, -f(theta) / r per unit length of the wall */
    size_t nn = bem_model_part_nodes(m, cav);
    double *v = malloc(2 * nn * sizeof *v);
    rc = v ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "out of memory");
    for (size_t i = 0; !rc && i < nn; i++) {
      double xy[2], nr[2];
      rc = bem_model_node(m, cav, i, xy, nr);
      double th = atan2(xy[1] + p->depth, xy[0]), fx = rl->cx[0], fy = rl->cy[0];
      for (int k = 1; k <= RUN_VOID_HARMONICS; k++) {
        double ck = cos(k * th), sk = sin(k * th);
        fx += rl->cx[k] * ck + rl->sx[k] * sk;
        fy += rl->cy[k] * ck + rl->sy[k] * sk;
      }
      v[2 * i] = -fx / r;
      v[2 * i + 1] = -fy / r;
    }
    if (!rc)
      rc = bem_model_set_values(m, cav, v);
    free(v);
  }
  if (!rc) {
    /* bem_benchmark_model's box mesh; bottom fixed or roller */
    double hw = 0.5 * p->width, H = p->height;
    double h0 = fmin(p->radius / 3.0, p->depth / 10.0), hmax = fmax(hw / 10.0, h0);
    size_t nh, nside, nbot;
    double gsurf, gside;
    bem_segment_grading(hw, h0, hmax, &nh, &gsurf);
    bem_segment_grading(H, 2.0 * h0, fmax(H / 8.0, 2.0 * h0), &nside, &gside);
    nbot = (size_t)ceil(2.0 * hw / fmax(H / 8.0, hw / 8.0));
    if (nbot < 8)
      nbot = 8;
    rc = bem_model_add_segment(m, bottom_roller ? BEM_BC_ROLLER : BEM_BC_DISPLACEMENT, -hw, -H, hw, -H, nbot,
                               BEM_FINE_NONE, 1.0, &ids[0]);
    if (!rc)
      rc = bem_model_add_segment(m, BEM_BC_ROLLER, hw, -H, hw, 0.0, nside, BEM_FINE_END, gside, &ids[1]);
    if (!rc)
      rc = bem_model_add_segment(m, BEM_BC_TRACTION, hw, 0.0, -hw, 0.0, 2 * nh, BEM_FINE_MIDDLE, gsurf, &ids[2]);
    if (!rc)
      rc = bem_model_add_segment(m, BEM_BC_ROLLER, -hw, 0.0, -hw, -H, nside, BEM_FINE_START, gside, &ids[3]);
    for (int s = 0; s < 4 && !rc; s++)
      rc = bem_model_attach(m, reg, ids[s], 1);
  }
  bem_solution *sol = NULL;
  if (!rc)
    rc = bem_solve(m, &sol);
  double *xy = malloc((2 * n + 2) * sizeof *xy), *u = malloc((2 * n + 2) * sizeof *u);
  if (!rc && (!xy || !u))
    rc = doline_error(DOLINE_ENOMEM, "out of memory for %zu surface points", n);
  for (size_t i = 0; !rc && i < n; i++) {
    if (!(fabs(x[i]) <= 0.5 * p->width))
      rc = doline_error(DOLINE_ERANGE, "surface point x = %g m outside the box", x[i]);
    xy[2 * i] = x[i];
    xy[2 * i + 1] = 0.0;
  }
  if (!rc)
    rc = bem_solution_displacement(sol, reg, n, xy, u);
  for (size_t i = 0; !rc && i < n; i++) {
    ux[i] = u[2 * i];
    uy[i] = u[2 * i + 1];
  }
  if (!rc && info)
    bem_solution_info(sol, info);
  free(xy);
  free(u);
  bem_solution_destroy(sol);
  bem_model_destroy(m);
  return rc;
}
