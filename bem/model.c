/* Model building: regions, boundary parts, builders for common shapes, given values. */
#define _POSIX_C_SOURCE 200809L
#include "bem_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int bem_model_create(bem_model **out)
{
  if (!out)
    return doline_error(DOLINE_EINVAL, "bem_model_create: out is NULL");
  *out = calloc(1, sizeof(bem_model));
  if (!*out)
    return doline_error(DOLINE_ENOMEM, "bem_model_create: out of memory");
  return DOLINE_OK;
}

static void part_free(bem_part *p)
{
  free(p->xy);
  free(p->cxy);
  free(p->nrm);
  free(p->val);
}

void bem_model_destroy(bem_model *m)
{
  if (!m)
    return;
  for (size_t i = 0; i < m->nparts; i++)
    part_free(&m->parts[i]);
  free(m->parts);
  free(m->regions);
  free(m);
}

int bem_model_copy(const bem_model *m, bem_model **out)
{
  bem_model *c = calloc(1, sizeof(bem_model));
  if (!c)
    return doline_error(DOLINE_ENOMEM, "bem_model_copy: out of memory");
  *c = *m;
  c->parts = calloc(m->nparts ? m->nparts : 1, sizeof(bem_part));
  c->regions = calloc(m->nregions ? m->nregions : 1, sizeof(bem_region));
  c->cparts = m->nparts;
  c->cregions = m->nregions;
  if (!c->parts || !c->regions) {
    free(c->parts);
    free(c->regions);
    free(c);
    return doline_error(DOLINE_ENOMEM, "bem_model_copy: out of memory");
  }
  memcpy(c->regions, m->regions, m->nregions * sizeof(bem_region));
  for (size_t i = 0; i < m->nparts; i++) {
    const bem_part *p = &m->parts[i];
    bem_part *q = &c->parts[i];
    *q = *p;
    q->xy = malloc(2 * p->np * sizeof(double));
    q->cxy = malloc(2 * p->np * sizeof(double));
    q->nrm = malloc(2 * p->np * sizeof(double));
    q->val = malloc(2 * p->np * sizeof(double));
    if (!q->xy || !q->cxy || !q->nrm || !q->val) {
      c->nparts = i + 1;
      bem_model_destroy(c);
      return doline_error(DOLINE_ENOMEM, "bem_model_copy: out of memory");
    }
    memcpy(q->xy, p->xy, 2 * p->np * sizeof(double));
    memcpy(q->cxy, p->cxy, 2 * p->np * sizeof(double));
    memcpy(q->nrm, p->nrm, 2 * p->np * sizeof(double));
    memcpy(q->val, p->val, 2 * p->np * sizeof(double));
  }
  *out = c;
  return DOLINE_OK;
}

int bem_model_add_region(bem_model *m, const bem_material *mat, int unbounded, int *id)
{
  if (!m || !mat)
    return doline_error(DOLINE_EINVAL, "bem_model_add_region: NULL argument");
  if (!(mat->E > 0.0) || !isfinite(mat->E))
    return doline_error(DOLINE_ERANGE, "Young's modulus %g Pa must be > 0", mat->E);
  if (!(mat->nu >= 0.0 && mat->nu < 0.5))
    return doline_error(DOLINE_ERANGE, "Poisson's ratio %g must be in [0, 0.5)", mat->nu);
  if (m->nregions == m->cregions) {
    size_t nc = m->cregions ? 2 * m->cregions : 4;
    bem_region *r = realloc(m->regions, nc * sizeof(bem_region));
    if (!r)
      return doline_error(DOLINE_ENOMEM, "bem_model_add_region: out of memory");
    m->regions = r;
    m->cregions = nc;
  }
  m->regions[m->nregions].mat = *mat;
  m->regions[m->nregions].unbounded = unbounded ? 1 : 0;
  if (id)
    *id = (int)m->nregions;
  m->nregions++;
  return DOLINE_OK;
}

size_t bem_model_total_nodes(const bem_model *m)
{
  size_t n = 0;
  for (size_t i = 0; i < m->nparts; i++)
    n += m->parts[i].np;
  return n;
}

static void renumber(bem_model *m)
{
  size_t n = 0;
  for (size_t i = 0; i < m->nparts; i++) {
    m->parts[i].node0 = n;
    n += m->parts[i].np;
  }
}

int bem_model_add_part(bem_model *m, bem_bc bc, int closed, size_t npts, const double *xy,
                       const double *normals, int *id)
{
  if (!m || !xy)
    return doline_error(DOLINE_EINVAL, "bem_model_add_part: NULL argument");
  if (bc < BEM_BC_TRACTION || bc > BEM_BC_INTERFACE)
    return doline_error(DOLINE_EINVAL, "bem_model_add_part: unknown boundary condition %d", (int)bc);
  if (closed ? (npts < 4 || npts % 2) : (npts < 3 || npts % 2 == 0))
    return doline_error(DOLINE_EINVAL, "bem_model_add_part: %zu points do not make %s quadratic elements "
                        "(need 2 ne%s points)", npts, closed ? "closed" : "open", closed ? "" : " + 1");
  for (size_t i = 0; i < 2 * npts; i++)
    if (!isfinite(xy[i]))
      return doline_error(DOLINE_EINVAL, "bem_model_add_part: point coordinate %zu is not finite", i);
  if (m->nparts == m->cparts) {
    size_t nc = m->cparts ? 2 * m->cparts : 8;
    bem_part *p = realloc(m->parts, nc * sizeof(bem_part));
    if (!p)
      return doline_error(DOLINE_ENOMEM, "bem_model_add_part: out of memory");
    m->parts = p;
    m->cparts = nc;
  }
  bem_part *p = &m->parts[m->nparts];
  memset(p, 0, sizeof *p);
  p->bc = bc;
  p->closed = closed ? 1 : 0;
  p->np = npts;
  p->ne = closed ? npts / 2 : (npts - 1) / 2;
  p->region[0] = p->region[1] = -1;
  p->xy = malloc(2 * npts * sizeof(double));
  p->cxy = malloc(2 * npts * sizeof(double));
  p->nrm = malloc(2 * npts * sizeof(double));
  p->val = calloc(2 * npts, sizeof(double));
  if (!p->xy || !p->cxy || !p->nrm || !p->val) {
    part_free(p);
    return doline_error(DOLINE_ENOMEM, "bem_model_add_part: out of memory");
  }
  memcpy(p->xy, xy, 2 * npts * sizeof(double));
  m->nparts++;
  renumber(m);
  int pid = (int)m->nparts - 1;
  /* Collocation points and node normals. */
  for (size_t i = 0; i < npts; i++) {
    p->cxy[2 * i] = xy[2 * i];
    p->cxy[2 * i + 1] = xy[2 * i + 1];
    p->nrm[2 * i] = p->nrm[2 * i + 1] = 0.0;
  }
  for (size_t ie = 0; ie < p->ne; ie++) {
    bem_elem e;
    bem_elem_get(m, pid, ie, 1, &e);
    for (int k = 0; k < 3; k += 1) {
      double x, y, dx, dy;
      bem_elem_geom(&e, e.xi[k], &x, &y, &dx, &dy);
      double J = hypot(dx, dy);
      if (!(J > 0.0)) {
        m->nparts--;
        part_free(p);
        return doline_error(DOLINE_EINVAL, "bem_model_add_part: element %zu is degenerate", ie);
      }
      size_t ip = e.ip[k];
      p->cxy[2 * ip] = x;
      p->cxy[2 * ip + 1] = y;
      p->nrm[2 * ip] += dy / J;
      p->nrm[2 * ip + 1] += -dx / J;
    }
  }
  for (size_t i = 0; i < npts; i++) {
    int shifted = !closed && (i == 0 || i == npts - 1);
    double nx = p->nrm[2 * i], ny = p->nrm[2 * i + 1];
    if (normals && !shifted) {
      nx = normals[2 * i];
      ny = normals[2 * i + 1];
    }
    double l = hypot(nx, ny);
    if (!(l > 0.0)) {
      m->nparts--;
      part_free(p);
      return doline_error(DOLINE_EINVAL, "bem_model_add_part: no normal at point %zu (cusp?)", i);
    }
    p->nrm[2 * i] = nx / l;
    p->nrm[2 * i + 1] = ny / l;
  }
  if (id)
    *id = pid;
  return DOLINE_OK;
}

int bem_model_attach(bem_model *m, int region, int part, int side)
{
  if (!m || part < 0 || (size_t)part >= m->nparts || region < 0 || (size_t)region >= m->nregions)
    return doline_error(DOLINE_EINVAL, "bem_model_attach: no region %d or part %d", region, part);
  if (side != 1 && side != -1)
    return doline_error(DOLINE_EINVAL, "bem_model_attach: side %d must be +1 or -1", side);
  bem_part *p = &m->parts[part];
  int slot = p->region[0] < 0 ? 0 : p->region[1] < 0 ? 1 : -1;
  if (slot < 0)
    return doline_error(DOLINE_EINVAL, "part %d already bounds two regions", part);
  if (slot == 1) {
    if (p->bc != BEM_BC_INTERFACE)
      return doline_error(DOLINE_EINVAL, "part %d joins two regions but is not an INTERFACE part", part);
    if (p->region[0] == region)
      return doline_error(DOLINE_EINVAL, "part %d attached twice to region %d", part, region);
    if (p->side[0] == side)
      return doline_error(DOLINE_EINVAL, "part %d: the two regions must lie on opposite sides", part);
  }
  p->region[slot] = region;
  p->side[slot] = side;
  return DOLINE_OK;
}

int bem_part_tsign(const bem_part *p, int region)
{
  if (p->region[1] < 0)
    return 1;
  return p->region[0] == region ? p->side[0] : p->side[1];
}

/* Element boundaries s_0 = 0 < ... < s_ne = 1 of a graded segment. */
static void grading(size_t ne, bem_fine fine, double grade, double *s)
{
  double half = 0.5 * (double)(ne - 1), emax = 0.0;
  double *w = s + 1; /* temporary: w_k in s[1..ne] */
  for (size_t k = 0; k < ne; k++) {
    double e = 0.0, kk = (double)k;
    switch (fine) {
    case BEM_FINE_START: e = kk; break;
    case BEM_FINE_END: e = (double)(ne - 1) - kk; break;
    case BEM_FINE_MIDDLE: e = fabs(kk - half); break;
    case BEM_FINE_ENDS: e = half - fabs(kk - half); break;
    default: e = 0.0;
    }
    w[k] = e;
    if (e > emax) emax = e;
  }
  double tot = 0.0;
  for (size_t k = 0; k < ne; k++) {
    w[k] = emax > 0.0 ? pow(grade, w[k] / emax) : 1.0;
    tot += w[k];
  }
  double acc = 0.0;
  s[0] = 0.0;
  for (size_t k = 0; k < ne; k++) {
    acc += w[k];
    s[k + 1] = acc / tot;
  }
  s[ne] = 1.0;
}

void bem_segment_grading(double L, double h0, double hmax, size_t *ne, double *grade)
{
  const double q = 1.15;
  double acc = 0.0, h = h0;
  size_t n = 0;
  while (acc < L && n < 1000) {
    acc += h;
    n++;
    if (h * q <= hmax)
      h *= q;
  }
  *ne = n < 1 ? 1 : n;
  double g = 1.0;
  for (size_t i = 1; i < n; i++)
    if (g * q * h0 <= hmax)
      g *= q;
  *grade = g;
}

int bem_model_add_segment(bem_model *m, bem_bc bc, double x0, double y0, double x1, double y1,
                          size_t ne, bem_fine fine, double grade, int *id)
{
  if (ne < 1)
    return doline_error(DOLINE_EINVAL, "segment needs at least 1 element");
  if (!(grade >= 1.0))
    return doline_error(DOLINE_ERANGE, "segment grade %g must be >= 1", grade);
  if (!(hypot(x1 - x0, y1 - y0) > 0.0))
    return doline_error(DOLINE_EINVAL, "segment from (%g, %g) to itself", x0, y0);
  size_t np = 2 * ne + 1;
  double *s = malloc((ne + 1) * sizeof(double));
  double *xy = malloc(2 * np * sizeof(double));
  if (!s || !xy) {
    free(s);
    free(xy);
    return doline_error(DOLINE_ENOMEM, "bem_model_add_segment: out of memory");
  }
  grading(ne, fine, grade, s);
  for (size_t k = 0; k <= ne; k++) {
    double t = s[k];
    xy[4 * k] = x0 + t * (x1 - x0);
    xy[4 * k + 1] = y0 + t * (y1 - y0);
    if (k < ne) {
      double tm = 0.5 * (s[k] + s[k + 1]);
      xy[4 * k + 2] = x0 + tm * (x1 - x0);
      xy[4 * k + 3] = y0 + tm * (y1 - y0);
    }
  }
  int rc = bem_model_add_part(m, bc, 0, np, xy, NULL, id);
  free(s);
  free(xy);
  return rc;
}

/* Arc of the ellipse (xc + a cos phi, yc + b sin phi), phi from p0 to p1, np points
 * (closed: the end point is not repeated), exact normals right of travel. */
static int add_arc(bem_model *m, bem_bc bc, double xc, double yc, double a, double b, double p0,
                   double p1, size_t ne, int closed, int *id)
{
  size_t np = closed ? 2 * ne : 2 * ne + 1;
  double *xy = malloc(2 * np * sizeof(double)), *nr = malloc(2 * np * sizeof(double));
  if (!xy || !nr) {
    free(xy);
    free(nr);
    return doline_error(DOLINE_ENOMEM, "out of memory building an arc");
  }
  double dir = p1 > p0 ? 1.0 : -1.0;
  for (size_t i = 0; i < np; i++) {
    double ph = p0 + (p1 - p0) * (double)i / (double)(2 * ne);
    xy[2 * i] = xc + a * cos(ph);
    xy[2 * i + 1] = yc + b * sin(ph);
    double tx = -a * sin(ph) * dir, ty = b * cos(ph) * dir;
    double l = hypot(tx, ty);
    nr[2 * i] = ty / l;
    nr[2 * i + 1] = -tx / l;
  }
  int rc = bem_model_add_part(m, bc, closed, np, xy, nr, id);
  free(xy);
  free(nr);
  return rc;
}

int bem_model_add_ellipse(bem_model *m, bem_bc bc, double xc, double yc, double a, double b,
                          size_t ne, int orient, int *id)
{
  if (!(a > 0.0) || !(b > 0.0))
    return doline_error(DOLINE_ERANGE, "ellipse semi-axes %g, %g m must be > 0", a, b);
  if (ne < 2)
    return doline_error(DOLINE_EINVAL, "a closed curve needs at least 2 elements");
  if (orient != 1 && orient != -1)
    return doline_error(DOLINE_EINVAL, "orient %d must be +1 or -1", orient);
  return add_arc(m, bc, xc, yc, a, b, 0.0, orient * 2.0 * M_PI, ne, 1, id);
}

int bem_model_add_circle(bem_model *m, bem_bc bc, double xc, double yc, double r, size_t ne,
                         int orient, int *id)
{
  if (!(r > 0.0))
    return doline_error(DOLINE_ERANGE, "circle radius %g m must be > 0", r);
  return bem_model_add_ellipse(m, bc, xc, yc, r, r, ne, orient, id);
}

int bem_model_add_half_ellipse(bem_model *m, bem_bc bc, double xc, double yflat, double a,
                               double b, int up, size_t ne_arc, size_t ne_flat, int orient,
                               int ids[2])
{
  if (!(a > 0.0) || !(b > 0.0))
    return doline_error(DOLINE_ERANGE, "half-ellipse half-width %g m and height %g m must be > 0", a, b);
  if ((up != 1 && up != -1) || (orient != 1 && orient != -1))
    return doline_error(DOLINE_EINVAL, "half-ellipse: up and orient must be +1 or -1");
  if (ne_arc < 1 || ne_flat < 1)
    return doline_error(DOLINE_EINVAL, "half-ellipse needs at least one element per side");
  /* Counter-clockwise loop: up = +1 arc phi 0 -> pi then flat left -> right; up = -1 the
   * arc is (xc + a cos, yflat - b sin) = phi' = -phi, run from -pi to 0, then flat right -> left. */
  int rc, ia, iflat;
  double bb = b;
  if (up == 1) {
    if (orient == 1) {
      rc = add_arc(m, bc, xc, yflat, a, bb, 0.0, M_PI, ne_arc, 0, &ia);
      if (!rc) rc = bem_model_add_segment(m, bc, xc - a, yflat, xc + a, yflat, ne_flat, BEM_FINE_NONE, 1.0, &iflat);
    } else {
      rc = add_arc(m, bc, xc, yflat, a, bb, M_PI, 0.0, ne_arc, 0, &ia);
      if (!rc) rc = bem_model_add_segment(m, bc, xc + a, yflat, xc - a, yflat, ne_flat, BEM_FINE_NONE, 1.0, &iflat);
    }
  } else {
    if (orient == 1) {
      rc = add_arc(m, bc, xc, yflat, a, bb, -M_PI, 0.0, ne_arc, 0, &ia);
      if (!rc) rc = bem_model_add_segment(m, bc, xc + a, yflat, xc - a, yflat, ne_flat, BEM_FINE_NONE, 1.0, &iflat);
    } else {
      rc = add_arc(m, bc, xc, yflat, a, bb, 0.0, -M_PI, ne_arc, 0, &ia);
      if (!rc) rc = bem_model_add_segment(m, bc, xc - a, yflat, xc + a, yflat, ne_flat, BEM_FINE_NONE, 1.0, &iflat);
    }
  }
  if (rc)
    return rc;
  if (ids) {
    ids[0] = ia;
    ids[1] = iflat;
  }
  return DOLINE_OK;
}

int bem_model_add_polyline(bem_model *m, bem_bc bc, size_t npts, const double *xy, int closed,
                           double h, int *ids)
{
  if (!xy || npts < 2)
    return doline_error(DOLINE_EINVAL, "polyline needs at least 2 vertices");
  if (!(h > 0.0))
    return doline_error(DOLINE_ERANGE, "polyline element size %g m must be > 0", h);
  size_t ns = closed ? npts : npts - 1;
  for (size_t i = 0; i < ns; i++) {
    size_t j = (i + 1) % npts;
    double L = hypot(xy[2 * j] - xy[2 * i], xy[2 * j + 1] - xy[2 * i + 1]);
    size_t ne = (size_t)ceil(L / h - 1e-9);
    if (ne < 1) ne = 1;
    int id;
    int rc = bem_model_add_segment(m, bc, xy[2 * i], xy[2 * i + 1], xy[2 * j], xy[2 * j + 1], ne,
                                   BEM_FINE_NONE, 1.0, &id);
    if (rc)
      return rc;
    if (ids)
      ids[i] = id;
  }
  return DOLINE_OK;
}

int bem_model_add_box(bem_model *m, int region, double x0, double y0, double x1, double y1,
                      const bem_bc bc[4], const size_t ne[4], int ids[4])
{
  if (!(x1 > x0) || !(y1 > y0))
    return doline_error(DOLINE_EINVAL, "box [%g, %g] x [%g, %g] m is empty", x0, x1, y0, y1);
  const double c[5][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}};
  for (int s = 0; s < 4; s++) {
    int id;
    int rc = bem_model_add_segment(m, bc[s], c[s][0], c[s][1], c[s + 1][0], c[s + 1][1], ne[s],
                                   BEM_FINE_NONE, 1.0, &id);
    if (!rc)
      rc = bem_model_attach(m, region, id, 1);
    if (rc)
      return rc;
    if (ids)
      ids[s] = id;
  }
  return DOLINE_OK;
}

static int check_part(const bem_model *m, int part)
{
  if (!m || part < 0 || (size_t)part >= m->nparts)
    return doline_error(DOLINE_EINVAL, "no part %d", part);
  return DOLINE_OK;
}

int bem_model_set_values(bem_model *m, int part, const double *v)
{
  int rc = check_part(m, part);
  if (rc)
    return rc;
  bem_part *p = &m->parts[part];
  memcpy(p->val, v, 2 * p->np * sizeof(double));
  return DOLINE_OK;
}

int bem_model_set_uniform(bem_model *m, int part, double vx, double vy)
{
  int rc = check_part(m, part);
  if (rc)
    return rc;
  bem_part *p = &m->parts[part];
  for (size_t i = 0; i < p->np; i++) {
    p->val[2 * i] = vx;
    p->val[2 * i + 1] = vy;
  }
  return DOLINE_OK;
}

int bem_model_set_excavated(bem_model *m, int part, int on)
{
  int rc = check_part(m, part);
  if (rc)
    return rc;
  if (m->parts[part].bc != BEM_BC_TRACTION && on)
    return doline_error(DOLINE_EINVAL, "part %d: only a TRACTION part can be excavated", part);
  m->parts[part].excavated = on ? 1 : 0;
  return DOLINE_OK;
}

int bem_model_set_geostatic(bem_model *m, const bem_geostatic *gs)
{
  if (!m || !gs)
    return doline_error(DOLINE_EINVAL, "bem_model_set_geostatic: NULL argument");
  if (gs->nlayers < 1 || gs->nlayers > BEM_MAX_LAYERS)
    return doline_error(DOLINE_ERANGE, "geostatic: %zu layers, need 1..%d", gs->nlayers, BEM_MAX_LAYERS);
  if (!(gs->g >= 0.0))
    return doline_error(DOLINE_ERANGE, "geostatic: g = %g m/s^2 must be >= 0", gs->g);
  double top = gs->y_surface;
  for (size_t k = 0; k < gs->nlayers; k++) {
    if (!(gs->y_bottom[k] < top))
      return doline_error(DOLINE_EINVAL, "geostatic: layer %zu bottom %g m is not below its top %g m", k,
                          gs->y_bottom[k], top);
    if (!(gs->rho[k] >= 0.0))
      return doline_error(DOLINE_ERANGE, "geostatic: layer %zu density %g kg/m^3 must be >= 0", k, gs->rho[k]);
    top = gs->y_bottom[k];
  }
  m->gs = *gs;
  m->has_gs = 1;
  return DOLINE_OK;
}

size_t bem_model_nparts(const bem_model *m) { return m ? m->nparts : 0; }
size_t bem_model_nregions(const bem_model *m) { return m ? m->nregions : 0; }
size_t bem_model_part_nodes(const bem_model *m, int part)
{
  return (m && part >= 0 && (size_t)part < m->nparts) ? m->parts[part].np : 0;
}
size_t bem_model_part_elements(const bem_model *m, int part)
{
  return (m && part >= 0 && (size_t)part < m->nparts) ? m->parts[part].ne : 0;
}

int bem_model_node(const bem_model *m, int part, size_t i, double xy[2], double n[2])
{
  int rc = check_part(m, part);
  if (rc)
    return rc;
  const bem_part *p = &m->parts[part];
  if (i >= p->np)
    return doline_error(DOLINE_EINVAL, "part %d has no node %zu", part, i);
  if (xy) {
    xy[0] = p->cxy[2 * i];
    xy[1] = p->cxy[2 * i + 1];
  }
  if (n) {
    n[0] = p->nrm[2 * i];
    n[1] = p->nrm[2 * i + 1];
  }
  return DOLINE_OK;
}

int bem_region_elements(const bem_model *m, int region, bem_elem **out, size_t *n)
{
  size_t cnt = 0;
  for (size_t i = 0; i < m->nparts; i++)
    for (int s = 0; s < 2; s++)
      if (m->parts[i].region[s] == region)
        cnt += m->parts[i].ne;
  bem_elem *e = malloc((cnt ? cnt : 1) * sizeof(bem_elem));
  if (!e)
    return doline_error(DOLINE_ENOMEM, "out of memory listing elements");
  size_t k = 0;
  for (size_t i = 0; i < m->nparts; i++)
    for (int s = 0; s < 2; s++)
      if (m->parts[i].region[s] == region)
        for (size_t ie = 0; ie < m->parts[i].ne; ie++)
          bem_elem_get(m, (int)i, ie, m->parts[i].side[s], &e[k++]);
  *out = e;
  *n = cnt;
  return DOLINE_OK;
}
