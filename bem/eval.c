/* Evaluation of the solution at points: boundary points by interpolation (displacement) and
 * by traction + tangential strain (stress); interior points by Somigliana's identity
 *   u_i(P)     = int U_ij t_j dG - int T_ij u_j dG
 *   sigma_ij(P) = int D_kij t_k dG - int S_kij u_k dG
 * (Brebbia & Dominguez 1992) with the adaptive quadrature of element.c, which subdivides
 * elements near P (so points close to the boundary stay accurate). */
#define _POSIX_C_SOURCE 200809L
#include "bem_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Winding number of point (x,y) around the boundary of region r (polygon of the points). */
static double winding(const bem_model *m, int r, double x, double y)
{
  double w = 0.0;
  for (size_t ip = 0; ip < m->nparts; ip++) {
    const bem_part *p = &m->parts[ip];
    for (int s = 0; s < 2; s++) {
      if (p->region[s] != r)
        continue;
      size_t nseg = p->closed ? p->np : p->np - 1;
      for (size_t i = 0; i < nseg; i++) {
        size_t j = (i + 1) % p->np;
        double ax = p->xy[2 * i] - x, ay = p->xy[2 * i + 1] - y;
        double bx = p->xy[2 * j] - x, by = p->xy[2 * j + 1] - y;
        w += p->side[s] * atan2(ax * by - ay * bx, ax * bx + ay * by);
      }
    }
  }
  return w / (2.0 * M_PI);
}

static int locate(const bem_model *m, double x, double y)
{
  for (size_t r = 0; r < m->nregions; r++) {
    long w = lround(winding(m, (int)r, x, y));
    if (w + m->regions[r].unbounded == 1)
      return (int)r;
  }
  return -1;
}

/* Closest boundary element of region r (or of any region when r < 0) within the tolerance:
 * returns 1 and fills e, xi. */
static int on_boundary(const bem_model *m, int r, double x, double y, bem_elem *eo, double *xio, int *ro)
{
  for (size_t ip = 0; ip < m->nparts; ip++) {
    const bem_part *p = &m->parts[ip];
    for (int s = 0; s < 2; s++) {
      if (p->region[s] < 0 || (r >= 0 && p->region[s] != r))
        continue;
      for (size_t ie = 0; ie < p->ne; ie++) {
        bem_elem e;
        bem_elem_get(m, (int)ip, ie, p->side[s], &e);
        double L = bem_elem_length(&e);
        /* cheap reject */
        double cx = e.gx[1], cy = e.gy[1];
        if (hypot(x - cx, y - cy) > 1.5 * L)
          continue;
        double xi, d = bem_elem_distance(&e, x, y, &xi);
        if (d <= 1e-6 * L) {
          *eo = e;
          *xio = xi;
          *ro = p->region[s];
          return 1;
        }
      }
    }
  }
  return 0;
}

static void boundary_disp(const bem_solution *s, const bem_elem *e, double xi, double u[2])
{
  double N[3];
  bem_elem_shape(e, xi, N);
  u[0] = u[1] = 0.0;
  for (int k = 0; k < 3; k++) {
    u[0] += N[k] * s->u[2 * e->node[k]];
    u[1] += N[k] * s->u[2 * e->node[k] + 1];
  }
}

/* Stress (tension positive) at a boundary point from the traction and the tangential
 * derivative of u; optionally the displacement gradient there (strain from Hooke's law,
 * rotation from the tangential derivative). */
static void boundary_state(const bem_solution *s, const bem_elem *e, int r, double xi, double sg[3],
                           double gu[2][2])
{
  const bem_model *m = s->model;
  double N[3], dN[3], x, y, dx, dy;
  bem_elem_shape(e, xi, N);
  bem_elem_dshape(e, xi, dN);
  bem_elem_geom(e, xi, &x, &y, &dx, &dy);
  double J = hypot(dx, dy), sx = dx / J, sy = dy / J;
  double nx = e->sign * sy, ny = -e->sign * sx;
  int tsgn = bem_part_tsign(&m->parts[e->part], r);
  double t[2] = {0.0, 0.0}, du[2] = {0.0, 0.0};
  for (int k = 0; k < 3; k++) {
    size_t g = e->node[k];
    t[0] += tsgn * N[k] * s->t[2 * g];
    t[1] += tsgn * N[k] * s->t[2 * g + 1];
    du[0] += dN[k] * s->u[2 * g] / J;
    du[1] += dN[k] * s->u[2 * g + 1] / J;
  }
  double E = m->regions[r].mat.E, nu = m->regions[r].mat.nu;
  double snn = t[0] * nx + t[1] * ny, sns = t[0] * sx + t[1] * sy;
  double ess = du[0] * sx + du[1] * sy;
  /* Plane strain, eps_zz = 0: sigma_ss = E/(1-nu^2) eps_ss + nu/(1-nu) sigma_nn. */
  double sss = E / (1.0 - nu * nu) * ess + nu / (1.0 - nu) * snn;
  sg[0] = snn * nx * nx + sss * sx * sx + 2.0 * sns * nx * sx;
  sg[1] = snn * ny * ny + sss * sy * sy + 2.0 * sns * ny * sy;
  sg[2] = snn * nx * ny + sss * sx * sy + sns * (nx * sy + ny * sx);
  if (gu) {
    double c = (1.0 + nu) / E;
    double exx = c * ((1.0 - nu) * sg[0] - nu * sg[1]);
    double eyy = c * ((1.0 - nu) * sg[1] - nu * sg[0]);
    double exy = c * sg[2];
    /* du/ds = (eps + W) s with W = [[0, -w], [w, 0]] */
    double vx = du[0] - (exx * sx + exy * sy), vy = du[1] - (exy * sx + eyy * sy);
    double w = -vx * sy + vy * sx;
    gu[0][0] = exx;
    gu[0][1] = exy - w;
    gu[1][0] = exy + w;
    gu[1][1] = eyy;
  }
}

static void boundary_stress(const bem_solution *s, const bem_elem *e, int r, double xi, double sg[3])
{
  boundary_state(s, e, r, xi, sg, NULL);
}

static int interior(const bem_solution *s, int r, double x, double y, int want_stress, double out[3])
{
  const bem_model *m = s->model;
  bem_elem *el;
  size_t ne;
  int rc = bem_region_elements(m, r, &el, &ne);
  if (rc)
    return rc;
  bem_kelvin k;
  bem_kelvin_init(&k, m->regions[r].mat.E, m->regions[r].mat.nu);
  bem_quad q;
  if ((rc = bem_quad_init(&q))) {
    free(el);
    return rc;
  }
  out[0] = out[1] = out[2] = 0.0;
  /* Near the boundary (closer than two element lengths) the stress identity loses accuracy
   * (its kernel is O(1/r^2)); subtract the linear field of the closest boundary point, whose
   * own identity is exact (sigma~ for a bounded region, 0 outside a hole of an unbounded one),
   * so the integrand stays bounded (the Taylor-expansion subtraction for near-boundary stresses). */
  int near = 0;
  bem_subtract sub;
  if (want_stress) {
    double best = HUGE_VAL, bxi = 0.0;
    size_t bi = 0;
    for (size_t ie = 0; ie < ne; ie++) {
      double xi, d = bem_elem_distance(&el[ie], x, y, &xi);
      double rel = d / bem_elem_length(&el[ie]);
      if (rel < best) {
        best = rel;
        bi = ie;
        bxi = xi;
      }
    }
    if (ne && best < 2.0) {
      near = 1;
      double ub[2], gx, gy, dx, dy;
      boundary_state(s, &el[bi], r, bxi, sub.s, sub.gu);
      boundary_disp(s, &el[bi], bxi, ub);
      bem_elem_geom(&el[bi], bxi, &gx, &gy, &dx, &dy);
      sub.xb = gx;
      sub.yb = gy;
      sub.ub[0] = ub[0];
      sub.ub[1] = ub[1];
    }
  }
  for (size_t ie = 0; ie < ne; ie++) {
    const bem_elem *e = &el[ie];
    int tsgn = bem_part_tsign(&m->parts[e->part], r);
    if (!want_stress) {
      double G[2][6], H[2][6];
      bem_elem_integrate(&k, &q, e, x, y, -1, G, H);
      for (int kk = 0; kk < 3; kk++)
        for (int j = 0; j < 2; j++) {
          double tv = tsgn * s->t[2 * e->node[kk] + j], uv = s->u[2 * e->node[kk] + j];
          for (int i = 0; i < 2; i++)
            out[i] += G[i][2 * kk + j] * tv - H[i][2 * kk + j] * uv;
        }
    } else if (!near) {
      double D[3][6], S[3][6];
      bem_elem_integrate_stress(&k, &q, e, x, y, D, S);
      for (int kk = 0; kk < 3; kk++)
        for (int j = 0; j < 2; j++) {
          double tv = tsgn * s->t[2 * e->node[kk] + j], uv = s->u[2 * e->node[kk] + j];
          for (int c = 0; c < 3; c++)
            out[c] += D[c][2 * kk + j] * tv - S[c][2 * kk + j] * uv;
        }
    } else {
      for (int kk = 0; kk < 3; kk++)
        for (int j = 0; j < 2; j++) {
          sub.te[kk][j] = tsgn * s->t[2 * e->node[kk] + j];
          sub.ue[kk][j] = s->u[2 * e->node[kk] + j];
        }
      bem_elem_integrate_stress_sub(&k, &q, e, x, y, &sub, out);
    }
  }
  if (want_stress && near && !m->regions[r].unbounded)
    for (int c = 0; c < 3; c++)
      out[c] += sub.s[c];
  free(el);
  return DOLINE_OK;
}

static int eval(const bem_solution *s, int region, size_t n, const double *xy, int stress,
                int total, double *out)
{
  if (!s || (!xy && n) || (!out && n))
    return doline_error(DOLINE_EINVAL, "bem_solution evaluation: NULL argument");
  const bem_model *m = s->model;
  if (region >= (int)m->nregions)
    return doline_error(DOLINE_EINVAL, "no region %d", region);
  for (size_t i = 0; i < n; i++) {
    double x = xy[2 * i], y = xy[2 * i + 1], v[3] = {0.0, 0.0, 0.0};
    bem_elem e;
    double xi;
    int r;
    if (on_boundary(m, region, x, y, &e, &xi, &r)) {
      if (!s->valid[e.node[1]])
        return doline_error(DOLINE_EINVAL, "point (%g, %g) m lies on a boundary without solution", x, y);
      if (stress)
        boundary_stress(s, &e, r, xi, v);
      else
        boundary_disp(s, &e, xi, v);
    } else {
      r = region >= 0 ? region : locate(m, x, y);
      if (r < 0)
        return doline_error(DOLINE_EINVAL, "point (%g, %g) m lies in no region", x, y);
      int rc = interior(s, r, x, y, stress, v);
      if (rc)
        return rc;
    }
    if (stress) {
      if (total && m->has_gs) {
        double g[3];
        bem_geostatic_stress(&m->gs, x, y, g);
        for (int c = 0; c < 3; c++)
          v[c] += g[c];
      }
      memcpy(out + 3 * i, v, 3 * sizeof(double));
    } else {
      out[2 * i] = v[0];
      out[2 * i + 1] = v[1];
    }
  }
  return DOLINE_OK;
}

int bem_solution_displacement(const bem_solution *s, int region, size_t n, const double *xy, double *u)
{
  return eval(s, region, n, xy, 0, 0, u);
}

int bem_solution_stress(const bem_solution *s, int region, size_t n, const double *xy, int total,
                        double *sig)
{
  return eval(s, region, n, xy, 1, total, sig);
}
