/* dem/surface.c: the topographic profile, trackers (marker particles, the surface particle
 * line) and extensometers (paper B5.2). Positions in m; displacements from a reference. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"
#include "doline/dem_measure.h"

struct dem_tracker {
  int n;
  int *ids;        /* -1: empty slot (surface bin without particles) */
  double *x0, *y0; /* reference positions */
};

int dem_surface_profile(const dem_sim *s, double x0, double x1, int nb, double *y)
{
  if (nb < 1 || !(x1 > x0))
    return doline_error(DOLINE_EINVAL, "dem: profile [%g, %g] m with %d bins invalid", x0, x1, nb);
  const double w = (x1 - x0) / nb;
  double *xc = malloc(sizeof(double) * (size_t)nb);
  if (!xc)
    return doline_error(DOLINE_ENOMEM, "dem: profile of %d bins: out of memory", nb);
  for (int k = 0; k < nb; k++)
    xc[k] = x0 + (k + 0.5) * w;
  int rc = dem_surface_height(s, (size_t)nb, xc, y);
  free(xc);
  return rc;
}

static int cmp_x(const void *a, const void *b)
{
  double x = ((const double *)a)[0], y = ((const double *)b)[0];
  return (x > y) - (x < y);
}

int dem_surface_height(const dem_sim *s, size_t n, const double *x, double *y)
{
  if (n && (!x || !y))
    return doline_error(DOLINE_EINVAL, "dem: surface height: NULL points");
  /* the points sorted by x (x, index pairs), so each disk visits only those under it */
  double *sx = malloc(2 * (n ? n : 1) * sizeof *sx);
  if (!sx)
    return doline_error(DOLINE_ENOMEM, "dem: surface height: cannot sort %zu points", n);
  size_t m = 0; /* finite abscissae only: a NaN (an empty slot) gets NaN */
  for (size_t k = 0; k < n; k++) {
    y[k] = isfinite(x[k]) ? -INFINITY : NAN;
    if (isfinite(x[k])) {
      sx[2 * m] = x[k];
      sx[2 * m + 1] = (double)k;
      m++;
    }
  }
  n = m;
  qsort(sx, n, 2 * sizeof *sx, cmp_x);
  const dem_particles *p = &s->p;
  for (int i = 0; i < p->n; i++) {
    const double xi = p->x[i], ri = p->r[i];
    size_t lo = 0, hi = n; /* first point with x >= xi - ri */
    while (lo < hi) {
      size_t mid = (lo + hi) / 2;
      if (sx[2 * mid] < xi - ri)
        lo = mid + 1;
      else
        hi = mid;
    }
    for (size_t k = lo; k < n && sx[2 * k] <= xi + ri; k++) {
      const double dx = sx[2 * k] - xi, h = ri * ri - dx * dx;
      const size_t j = (size_t)sx[2 * k + 1];
      if (h >= 0.0 && p->y[i] + sqrt(h) > y[j])
        y[j] = p->y[i] + sqrt(h);
    }
  }
  for (size_t k = 0; k < n; k++) {
    const size_t j = (size_t)sx[2 * k + 1];
    if (y[j] == -INFINITY)
      y[j] = NAN;
  }
  free(sx);
  return DOLINE_OK;
}

static int tracker_alloc(int n, dem_tracker **out)
{
  dem_tracker *t = calloc(1, sizeof *t);
  if (!t)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate a tracker");
  t->n = n;
  t->ids = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
  t->x0 = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
  t->y0 = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
  if (!t->ids || !t->x0 || !t->y0) {
    dem_tracker_destroy(t);
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate a tracker of %d particles", n);
  }
  *out = t;
  return DOLINE_OK;
}

void dem_tracker_destroy(dem_tracker *t)
{
  if (!t)
    return;
  free(t->ids), free(t->x0), free(t->y0);
  free(t);
}

int dem_tracker_restore(int n, const int *ids, const double *x0, const double *y0, dem_tracker **out)
{
  if (n < 0 || (n > 0 && (!ids || !x0 || !y0)))
    return doline_error(DOLINE_EINVAL, "dem: tracker restore of %d particles without their data", n);
  dem_tracker *t;
  int rc = tracker_alloc(n, &t);
  if (rc)
    return rc;
  if (n > 0) {
    memcpy(t->ids, ids, sizeof(int) * (size_t)n);
    memcpy(t->x0, x0, sizeof(double) * (size_t)n);
    memcpy(t->y0, y0, sizeof(double) * (size_t)n);
  }
  *out = t;
  return DOLINE_OK;
}

int dem_tracker_size(const dem_tracker *t) { return t->n; }
const int *dem_tracker_ids(const dem_tracker *t) { return t->ids; }

int dem_tracker_reset(dem_tracker *t, const dem_sim *s)
{
  for (int k = 0; k < t->n; k++) {
    int id = t->ids[k], i = (id >= 0 && id < s->next_id) ? s->idx[id] : -1;
    t->x0[k] = i >= 0 ? s->p.x[i] : NAN;
    t->y0[k] = i >= 0 ? s->p.y[i] : NAN;
  }
  return DOLINE_OK;
}

int dem_tracker_create(const dem_sim *s, int n, const int *ids, dem_tracker **out)
{
  if (n < 0)
    return doline_error(DOLINE_EINVAL, "dem: tracker size %d must be >= 0", n);
  for (int k = 0; k < n; k++)
    if (ids[k] < 0 || ids[k] >= s->next_id || s->idx[ids[k]] < 0)
      return doline_error(DOLINE_EINVAL, "dem: no particle with ID %d to track", ids[k]);
  dem_tracker *t;
  int rc = tracker_alloc(n, &t);
  if (rc)
    return rc;
  if (n > 0)
    memcpy(t->ids, ids, sizeof(int) * (size_t)n);
  dem_tracker_reset(t, s);
  *out = t;
  return DOLINE_OK;
}

static int nearest(const dem_sim *s, double x, double y)
{
  int best = -1;
  double bd = INFINITY;
  for (int i = 0; i < s->p.n; i++) {
    double dx = s->p.x[i] - x, dy = s->p.y[i] - y, d = dx * dx + dy * dy;
    if (d < bd || (d == bd && s->p.id[i] < s->p.id[best])) {
      bd = d;
      best = i;
    }
  }
  return best < 0 ? -1 : s->p.id[best];
}

int dem_tracker_create_near(const dem_sim *s, int n, const double *xy, dem_tracker **out)
{
  if (s->p.n == 0)
    return doline_error(DOLINE_EINVAL, "dem: no particles to pick markers from");
  int *ids = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
  if (!ids)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate %d markers", n);
  for (int k = 0; k < n; k++)
    ids[k] = nearest(s, xy[2 * k], xy[2 * k + 1]);
  int rc = dem_tracker_create(s, n, ids, out);
  free(ids);
  return rc;
}

int dem_tracker_create_surface(const dem_sim *s, double x0, double x1, int nb, dem_tracker **out)
{
  if (nb < 1 || !(x1 > x0))
    return doline_error(DOLINE_EINVAL, "dem: surface line [%g, %g] m with %d bins invalid", x0, x1,
                        nb);
  dem_tracker *t;
  int rc = tracker_alloc(nb, &t);
  if (rc)
    return rc;
  double *best = malloc(sizeof(double) * (size_t)nb);
  if (!best) {
    dem_tracker_destroy(t);
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the surface line");
  }
  const dem_particles *p = &s->p;
  int *nbond = malloc(sizeof(int) * (size_t)(p->n ? p->n : 1));
  unsigned char *kb = calloc((size_t)nb, 1); /* the bin's pick is bonded */
  if (!nbond || !kb) {
    free(best);
    free(nbond);
    free(kb);
    dem_tracker_destroy(t);
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the surface line");
  }
  dem_bond_counts_storage(s, nbond);
  const double w = (x1 - x0) / nb;
  for (int k = 0; k < nb; k++) {
    best[k] = -INFINITY;
    t->ids[k] = -1;
  }
  for (int i = 0; i < p->n; i++) {
    double f = (p->x[i] - x0) / w;
    if (f < 0.0 || f >= nb)
      continue;
    int k = (int)f;
    double top = p->y[i] + p->r[i];
    const int bonded = nbond[i] > 0;
    if (kb[k] && !bonded)
      continue;
    if ((bonded && !kb[k]) || top > best[k] || (top == best[k] && p->id[i] < t->ids[k])) {
      best[k] = top;
      t->ids[k] = p->id[i];
      kb[k] = (unsigned char)bonded;
    }
  }
  free(best);
  free(nbond);
  free(kb);
  dem_tracker_reset(t, s);
  *out = t;
  return DOLINE_OK;
}

int dem_tracker_surface_tops(const dem_tracker *t, const dem_sim *s, double *top0)
{
  return dem_surface_height(s, (size_t)t->n, t->x0, top0);
}

int dem_tracker_get_surface(const dem_tracker *t, const dem_sim *s, const double *top0, double *ux,
                            double *uy, int *ngone)
{
  int gone = 0, rc = dem_tracker_get(t, s, NULL, NULL, ux, uy, &gone);
  if (ngone)
    *ngone = gone;
  if (rc || gone == 0)
    return rc;
  double *h = malloc(sizeof(double) * (size_t)t->n);
  if (!h)
    return doline_error(DOLINE_ENOMEM, "dem: cannot allocate the deformed surface of %d slots", t->n);
  rc = dem_surface_height(s, (size_t)t->n, t->x0, h);
  for (int k = 0; !rc && k < t->n; k++)
    if (!isfinite(uy[k]))
      uy[k] = h[k] - top0[k]; /* NAN for an empty bin (x0 and top0 NAN) */
  free(h);
  return rc;
}

int dem_tracker_get(const dem_tracker *t, const dem_sim *s, double *x, double *y, double *ux,
                    double *uy, int *ngone)
{
  int gone = 0;
  for (int k = 0; k < t->n; k++) {
    int id = t->ids[k], i = (id >= 0 && id < s->next_id) ? s->idx[id] : -1;
    double cx = i >= 0 ? s->p.x[i] : NAN, cy = i >= 0 ? s->p.y[i] : NAN;
    if (i < 0)
      gone++;
    if (x)
      x[k] = cx;
    if (y)
      y[k] = cy;
    if (ux)
      ux[k] = cx - t->x0[k];
    if (uy)
      uy[k] = cy - t->y0[k];
  }
  if (ngone)
    *ngone = gone;
  return DOLINE_OK;
}

int dem_tracker_reference(const dem_tracker *t, double *x0, double *y0)
{
  if (x0)
    memcpy(x0, t->x0, sizeof(double) * (size_t)t->n);
  if (y0)
    memcpy(y0, t->y0, sizeof(double) * (size_t)t->n);
  return DOLINE_OK;
}

/* ---- extensometers ---- */

int dem_extensometer_init(const dem_sim *s, int a, int b, dem_extensometer *e)
{
  if (a < 0 || a >= s->next_id || s->idx[a] < 0 || b < 0 || b >= s->next_id || s->idx[b] < 0 ||
      a == b)
    return doline_error(DOLINE_EINVAL, "dem: extensometer needs two particles (IDs %d, %d)", a, b);
  int i = s->idx[a], j = s->idx[b];
  double dx = s->p.x[j] - s->p.x[i], dy = s->p.y[j] - s->p.y[i], l = hypot(dx, dy);
  if (!(l > 0.0))
    return doline_error(DOLINE_EINVAL, "dem: extensometer particles %d, %d coincide", a, b);
  e->id_a = a;
  e->id_b = b;
  e->l0 = l;
  e->ex = dx / l;
  e->ey = dy / l;
  return DOLINE_OK;
}

int dem_extensometer_near(const dem_sim *s, double x, double y, double dx, double dy,
                          dem_extensometer *e)
{
  if (s->p.n < 2)
    return doline_error(DOLINE_EINVAL, "dem: an extensometer needs two particles");
  return dem_extensometer_init(s, nearest(s, x, y), nearest(s, x + dx, y + dy), e);
}

int dem_extensometer_strain(const dem_sim *s, const dem_extensometer *e, double *strain,
                            double *length)
{
  int a = e->id_a, b = e->id_b;
  if (a < 0 || a >= s->next_id || s->idx[a] < 0 || b < 0 || b >= s->next_id || s->idx[b] < 0)
    return doline_error(DOLINE_EINVAL, "dem: extensometer particle %d or %d was deleted", a, b);
  int i = s->idx[a], j = s->idx[b];
  double dx = s->p.x[j] - s->p.x[i], dy = s->p.y[j] - s->p.y[i];
  if (strain)
    *strain = (dx * e->ex + dy * e->ey - e->l0) / e->l0;
  if (length)
    *length = (hypot(dx, dy) - e->l0) / e->l0;
  return DOLINE_OK;
}
