/* dem/voids.c: zones, void creation by deletion (M1; M2-M4 on the engine's own cycling through
 * voids_driver.c) (paper B1), and the subrosion growth round (paper B5.1, eq. B9). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"
#include "doline/dem_assembly.h"
#include "doline/dem_voids.h"
#include "doline/io.h"

int dem_zone_check(const dem_zone *z)
{
  if (!z)
    return doline_error(DOLINE_EINVAL, "dem: no zone");
  if (!isfinite(z->cx) || !isfinite(z->cy))
    return doline_error(DOLINE_EINVAL, "dem: zone centre (%g, %g) m must be finite", z->cx, z->cy);
  switch (z->kind) {
  case DEM_ZONE_CIRCLE:
    if (!(z->a > 0.0) || !isfinite(z->a))
      return doline_error(DOLINE_EINVAL, "dem: circle zone radius %g m must be > 0", z->a);
    return DOLINE_OK;
  case DEM_ZONE_ELLIPSE:
  case DEM_ZONE_HALF_ELLIPSE:
    if (!(z->a > 0.0) || !(z->b > 0.0) || !isfinite(z->a + z->b + z->angle))
      return doline_error(DOLINE_EINVAL, "dem: ellipse zone semi-axes %g, %g m must be > 0", z->a,
                          z->b);
    return DOLINE_OK;
  case DEM_ZONE_POLYGON:
    if (z->nvert < 3 || !z->xy)
      return doline_error(DOLINE_EINVAL, "dem: polygon zone needs >= 3 vertices (got %d)",
                          z->nvert);
    return DOLINE_OK;
  }
  return doline_error(DOLINE_EINVAL, "dem: unknown zone kind %d", (int)z->kind);
}

int dem_zone_contains(const dem_zone *z, double x, double y)
{
  double dx = x - z->cx, dy = y - z->cy;
  switch (z->kind) {
  case DEM_ZONE_CIRCLE:
    return dx * dx + dy * dy <= z->a * z->a;
  case DEM_ZONE_ELLIPSE: {
    double c = cos(z->angle), s = sin(z->angle), u = c * dx + s * dy, v = -s * dx + c * dy;
    return (u * u) / (z->a * z->a) + (v * v) / (z->b * z->b) <= 1.0;
  }
  case DEM_ZONE_HALF_ELLIPSE:
    if (z->up ? dy < 0.0 : dy > 0.0)
      return 0;
    return (dx * dx) / (z->a * z->a) + (dy * dy) / (z->b * z->b) <= 1.0;
  case DEM_ZONE_POLYGON: {
    int in = 0;
    for (int i = 0, j = z->nvert - 1; i < z->nvert; j = i++) {
      double xi = z->xy[2 * i], yi = z->xy[2 * i + 1], xj = z->xy[2 * j], yj = z->xy[2 * j + 1];
      if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi)
        in = !in;
    }
    return in;
  }
  }
  return 0;
}

int dem_zone_contains_scaled(const dem_zone *z, double s, double x, double y)
{
  if (!(s > 0.0))
    return 0;
  return dem_zone_contains(z, z->cx + (x - z->cx) / s, z->cy + (y - z->cy) / s);
}

int dem_zone_particles(const dem_sim *s, const dem_zone *z, int *ids, int cap, int *n, double *area)
{
  int rc = dem_zone_check(z);
  if (rc)
    return rc;
  int c = 0;
  double a = 0.0;
  for (int i = 0; i < s->p.n; i++)
    if (dem_zone_contains(z, s->p.x[i], s->p.y[i])) {
      if (ids) {
        if (c >= cap)
          return doline_error(DOLINE_ERANGE, "dem: zone particles do not fit in %d entries", cap);
        ids[c] = s->p.id[i];
      }
      c++;
      a += M_PI * s->p.r[i] * s->p.r[i];
    }
  *n = c;
  if (area)
    *area = a;
  return DOLINE_OK;
}

void dem_void_params_default(dem_void_params *p)
{
  p->increments = 15;
  p->reductions = 50;
  p->factor = 0.95;
  p->ratio = 1e-5;
  p->max_steps = 200000;
  p->delete_reduced = 0;
}

int dem_void_delete(dem_sim *s, const dem_zone *z, dem_void_report *rep)
{
  dem_void_report local;
  if (!rep)
    rep = &local;
  memset(rep, 0, sizeof *rep);
  rep->converged = 1;
  double t0 = doline_clock_seconds();
  int rc = dem_zone_check(z);
  if (rc)
    return rc;
  int *ids = malloc(sizeof(int) * (size_t)(s->p.n + 1));
  if (!ids)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the deletion list");
  int n = 0;
  if (!(rc = dem_zone_particles(s, z, ids, s->p.n + 1, &n, &rep->area)))
    rc = dem_particles_delete(s, n, ids);
  free(ids);
  rep->removed = rc ? 0 : n;
  rep->seconds = doline_clock_seconds() - t0;
  return rc;
}

/* M2-M4 on the plain engine: dem_void_install (voids_driver.c) with dem_cycle_to_equilibrium as
 * its equilibrium, so the engine-cycled and the callback-driven installations are one code. */
static int engine_equilibrate(void *ctx, double ratio, int64_t max_steps, double *ratio_out, int64_t *steps)
{
  dem_sim *s = ctx;
  int64_t s0 = dem_step(s);
  int rc = dem_cycle_to_equilibrium(s, ratio, max_steps, ratio_out);
  *steps = dem_step(s) - s0;
  return rc;
}

int dem_void_delete_incremental(dem_sim *s, const dem_zone *z, const dem_void_params *p,
                                dem_void_report *rep)
{
  const dem_void_driver d = {engine_equilibrate, NULL, NULL, s};
  return dem_void_install(s, z, DEM_VOID_M2, p, &d, rep);
}

int dem_bonds_remove_of(dem_sim *s, int nids, const int *ids, int *nremoved)
{
  /* Through the engine internals: a bond with state 0 is what a break leaves, skipped by the
   * force loop and removed at the next rebuild (dem_internal.h INVARIANTS). No break event is
   * recorded: this is a deliberate removal, not damage. */
  unsigned char *mark = calloc((size_t)s->p.n + 1, 1);
  if (!mark)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the bond-removal flags");
  for (int k = 0; k < nids; k++) {
    int id = ids[k];
    if (id < 0 || id >= s->next_id || s->idx[id] < 0) {
      free(mark);
      return doline_error(DOLINE_EINVAL, "dem: no particle with ID %d", id);
    }
    mark[s->idx[id]] = 1;
  }
  int c = 0;
  for (int b = 0; b < s->bd.n; b++) {
    if (!s->bd.state[b] || !(mark[s->bd.i[b]] || mark[s->bd.j[b]]))
      continue;
    s->bd.state[b] = 0;
    if (s->bd.pair[b] >= 0 && s->bd.pair[b] < s->pr.n)
      s->pr.bonded[s->bd.pair[b]] = 0;
    c++;
  }
  free(mark);
  if (c) {
    s->dirty = 1;
    s->bonds_dirty = 1;
  }
  if (nremoved)
    *nremoved = c;
  return DOLINE_OK;
}

int dem_void_reduce(dem_sim *s, const dem_zone *z, const dem_void_params *p, dem_void_report *rep)
{
  const dem_void_driver d = {engine_equilibrate, NULL, NULL, s};
  return dem_void_install(s, z, p && p->increments > 1 ? DEM_VOID_M4 : DEM_VOID_M3, p, &d, rep);
}

/* ---- subrosion growth ---- */

double dem_growth_factor(dem_growth_law law, int i)
{
  switch (law) {
  case DEM_GROWTH_CONSTANT: return 1.0;
  case DEM_GROWTH_DOUBLE: return pow(2.0, i - 1);
  case DEM_GROWTH_EXP: return exp((double)(i - 1));
  }
  return NAN;
}

/* Area of the particles whose centre lies in the half ellipse of semi-minor axis a. */
static double half_area(const double *x, const double *y, const double *r, int n, double xc,
                        double yf, double e, int up, double a)
{
  double b2 = a * a + e * e, a2 = a * a, s = 0.0;
  for (int k = 0; k < n; k++) {
    double dx = x[k] - xc, dy = y[k] - yf;
    if (up ? dy < 0.0 : dy > 0.0)
      continue;
    if (dx * dx / a2 + dy * dy / b2 <= 1.0)
      s += M_PI * r[k] * r[k];
  }
  return s;
}

int dem_subrosion_step(dem_sim *s, double xc, double yf, double e, int up, double target,
                       dem_subrosion_result *res)
{
  if (!(e >= 0.0) || !(target > 0.0) || !isfinite(xc + yf + e + target))
    return doline_error(DOLINE_EINVAL, "dem: subrosion eccentricity %g m >= 0, target %g m^2 > 0",
                        e, target);
  memset(res, 0, sizeof *res);
  res->target = target;
  const dem_particles *p = &s->p;
  /* candidates: the half plane on the dome side */
  int n = 0;
  double *x = malloc(sizeof(double) * (size_t)(p->n + 1)), *y = malloc(sizeof(double) * (size_t)(p->n + 1)),
         *r = malloc(sizeof(double) * (size_t)(p->n + 1));
  int *id = malloc(sizeof(int) * (size_t)(p->n + 1));
  if (!x || !y || !r || !id) {
    free(x), free(y), free(r), free(id);
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the growth candidates");
  }
  double total = 0.0, far = 0.0;
  for (int i = 0; i < p->n; i++) {
    double dy = p->y[i] - yf;
    if (up ? dy < 0.0 : dy > 0.0)
      continue;
    x[n] = p->x[i], y[n] = p->y[i], r[n] = p->r[i], id[n] = p->id[i];
    total += M_PI * r[n] * r[n];
    far = fmax(far, hypot(x[n] - xc, dy));
    n++;
  }
  int rc = DOLINE_OK;
  if (total < target) {
    rc = doline_error(DOLINE_ERANGE, "dem: only %g m^2 of particles on the dome side, %g m^2 asked",
                      total, target);
    goto out;
  }
  /* bracket: a_hi holds the whole candidate set (b >= a >= far distance) */
  double lo = 0.0, hi = 1e-3;
  while (half_area(x, y, r, n, xc, yf, e, up, hi) < target)
    hi *= 2.0;
  (void)far;
  /* bisection to the smallest a with area >= target (area is a step function of a) */
  for (int it = 0; it < 200 && hi - lo > 1e-12 * (1.0 + hi); it++) {
    double mid = 0.5 * (lo + hi);
    if (half_area(x, y, r, n, xc, yf, e, up, mid) >= target)
      hi = mid;
    else
      lo = mid;
  }
  res->a = hi;
  res->b = sqrt(hi * hi + e * e);
  {
    double a2 = hi * hi, b2 = res->b * res->b;
    int m = 0;
    for (int k = 0; k < n; k++) {
      double dx = x[k] - xc, dy = y[k] - yf;
      if (dx * dx / a2 + dy * dy / b2 <= 1.0) {
        id[m++] = id[k];
        res->area += M_PI * r[k] * r[k];
      }
    }
    res->removed = m;
    rc = dem_particles_delete(s, m, id);
  }
out:
  free(x), free(y), free(r), free(id);
  return rc;
}
