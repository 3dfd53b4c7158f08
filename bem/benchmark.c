/* The paper's benchmark (sec. 2.2, Appendix B3, Fig. 5; DESIGN.md section 8): a circular
 * cavity of radius r centred h below the ground surface y = 0, excavated from the geostatic
 * state (gravity or uniform loading), in three settings:
 *   box        width x height, free top, roller sides, fixed bottom (the full-DEM box);
 *   half plane the same boundaries pushed out to +-S and depth S (S = halfplane_size), so the
 *              truncation is far away; displacements relative to the fixed point (0, -d h);
 *   full plane only the cavity meshed (unbounded region).
 * Element sizes: 64 equal elements on the cavity (h = 0.49 m); the ground surface graded
 * geometrically from about r/3 above the cavity to ~width/20 at the box edge; sides graded
 * towards the surface. These give DESIGN.md section 8 numbers to well under 1 % (see
 * tests/bem/test_bem_benchmark.c and bench/RESULTS.md). */
#include "bem_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void bem_benchmark_defaults(bem_benchmark_params *p)
{
  if (!p)
    return;
  memset(p, 0, sizeof *p);
  p->radius = 5.0;
  p->depth = 35.0;
  p->width = 400.0;
  p->height = 400.0;
  p->E = 5e9;
  p->nu = 0.39;
  p->K0 = 0.26;
  p->rho = 2100.0;
  p->g = 9.81;
  p->dh = 4.0;
  p->elements = 64;
  p->halfplane_size = 16000.0;
  p->reference = BEM_REF_DEFAULT;
}

static int check_params(const bem_benchmark_params *p, bem_mode mode)
{
  if (!p)
    return doline_error(DOLINE_EINVAL, "benchmark: NULL parameters");
  if (!(p->radius > 0.0))
    return doline_error(DOLINE_ERANGE, "benchmark: radius %g m must be > 0", p->radius);
  if (!(p->depth > p->radius))
    return doline_error(DOLINE_ERANGE, "benchmark: depth %g m must exceed the radius %g m", p->depth, p->radius);
  if (mode == BEM_MODE_BOX) {
    if (!(p->width > 2.0 * p->radius))
      return doline_error(DOLINE_ERANGE, "benchmark: width %g m must exceed the cavity diameter", p->width);
    if (!(p->height > p->depth + p->radius))
      return doline_error(DOLINE_ERANGE, "benchmark: height %g m must exceed depth + radius = %g m",
                          p->height, p->depth + p->radius);
  }
  if (mode == BEM_MODE_HALFPLANE && !(p->halfplane_size > 4.0 * (p->depth + p->radius)))
    return doline_error(DOLINE_ERANGE, "benchmark: half-plane size %g m must exceed 4 (depth + radius) "
                        "= %g m", p->halfplane_size, 4.0 * (p->depth + p->radius));
  if (!(p->E > 0.0) || !(p->nu >= 0.0 && p->nu < 0.5))
    return doline_error(DOLINE_ERANGE, "benchmark: E = %g Pa, nu = %g out of range", p->E, p->nu);
  if (!(p->rho >= 0.0) || !(p->g >= 0.0) || !(p->K0 >= 0.0))
    return doline_error(DOLINE_ERANGE, "benchmark: rho, g and K0 must be >= 0");
  if (p->elements < 0 || p->elements > 4096)
    return doline_error(DOLINE_ERANGE, "benchmark: %d cavity elements out of range 1..4096 (0 = 64)", p->elements);
  if (!(p->dh > 0.0))
    return doline_error(DOLINE_ERANGE, "benchmark: d/h = %g must be > 0", p->dh);
  if (!(p->h_near >= 0.0) || !(p->h_far >= 0.0))
    return doline_error(DOLINE_ERANGE, "benchmark: element sizes h_near %g m, h_far %g m must be >= 0 (0: the defaults)",
                        p->h_near, p->h_far);
  if (mode < BEM_MODE_BOX || mode > BEM_MODE_FULLPLANE)
    return doline_error(DOLINE_EINVAL, "benchmark: unknown mode %d", (int)mode);
  return DOLINE_OK;
}

int bem_benchmark_model(const bem_benchmark_params *p, bem_mode mode, bem_loading loading,
                        bem_model **out, int *surface_part)
{
  int rc = check_params(p, mode);
  if (rc)
    return rc;
  if (loading != BEM_LOAD_GRAVITY && loading != BEM_LOAD_UNIFORM)
    return doline_error(DOLINE_EINVAL, "benchmark: unknown loading %d", (int)loading);
  bem_model *m = NULL;
  rc = bem_model_create(&m);
  if (rc)
    return rc;
  bem_material mat = {p->E, p->nu, p->rho, p->K0};
  bem_geostatic gs;
  memset(&gs, 0, sizeof gs);
  gs.loading = loading;
  gs.g = p->g;
  gs.y_surface = 0.0;
  gs.nlayers = 1;
  gs.y_bottom[0] = -HUGE_VAL;
  gs.rho[0] = p->rho;
  gs.K0[0] = p->K0;
  gs.x_ref = 0.0;
  gs.y_ref = -p->depth;
  int reg = -1, cav = -1, surf = -1;
  size_t nc = p->elements > 0 ? (size_t)p->elements : 64;
  rc = bem_model_add_region(m, &mat, mode == BEM_MODE_FULLPLANE, &reg);
  if (!rc) rc = bem_model_set_geostatic(m, &gs);
  if (!rc) rc = bem_model_add_circle(m, BEM_BC_TRACTION, 0.0, -p->depth, p->radius, nc, -1, &cav);
  if (!rc) rc = bem_model_attach(m, reg, cav, 1);
  if (!rc) rc = bem_model_set_excavated(m, cav, 1);
  if (!rc && mode != BEM_MODE_FULLPLANE) {
    double hw = mode == BEM_MODE_BOX ? 0.5 * p->width : p->halfplane_size;
    double H = mode == BEM_MODE_BOX ? p->height : p->halfplane_size;
    /* surface: finest (r/3, but no coarser than the cavity spacing allows) above the cavity */
    double h0 = p->h_near > 0.0 ? p->h_near : fmin(p->radius / 3.0, p->depth / 10.0);
    double hmax = fmax(p->h_far > 0.0 ? p->h_far : hw / 10.0, h0);
    double hside = fmax(p->h_far > 0.0 ? p->h_far : H / 8.0, 2.0 * h0);
    size_t nh, nside, nbot;
    double gsurf, gside;
    bem_segment_grading(hw, h0, hmax, &nh, &gsurf);
    bem_segment_grading(H, 2.0 * h0, hside, &nside, &gside);
    nbot = (size_t)ceil(2.0 * hw / (p->h_far > 0.0 ? p->h_far : fmax(H / 8.0, hw / 8.0)));
    if (nbot < 8) nbot = 8;
    if (nbot > 4096) {
      bem_model_destroy(m);
      return doline_error(DOLINE_ERANGE, "benchmark: h_far = %g m puts %zu elements on the %g m bottom; allowed: at most 4096 (h_far >= %g m)",
                          p->h_far, nbot, 2.0 * hw, 2.0 * hw / 4096);
    }
    int ids[4];
    rc = bem_model_add_segment(m, BEM_BC_DISPLACEMENT, -hw, -H, hw, -H, nbot, BEM_FINE_NONE, 1.0, &ids[0]);
    if (!rc) rc = bem_model_add_segment(m, BEM_BC_ROLLER, hw, -H, hw, 0.0, nside, BEM_FINE_END, gside, &ids[1]);
    if (!rc) rc = bem_model_add_segment(m, BEM_BC_TRACTION, hw, 0.0, -hw, 0.0, 2 * nh, BEM_FINE_MIDDLE, gsurf, &ids[2]);
    if (!rc) rc = bem_model_add_segment(m, BEM_BC_ROLLER, -hw, 0.0, -hw, -H, nside, BEM_FINE_START, gside, &ids[3]);
    for (int s = 0; s < 4 && !rc; s++)
      rc = bem_model_attach(m, reg, ids[s], 1);
    surf = ids[2];
  }
  if (rc) {
    bem_model_destroy(m);
    return rc;
  }
  if (surface_part)
    *surface_part = surf;
  *out = m;
  return DOLINE_OK;
}

int bem_benchmark_surface(const bem_benchmark_params *p, bem_mode mode, bem_loading loading,
                          const double *x, size_t n, double *ux, double *uy, bem_info *info)
{
  if (!x || !ux || !uy)
    return doline_error(DOLINE_EINVAL, "bem_benchmark_surface: NULL argument");
  double t0 = doline_clock_seconds();
  bem_model *m = NULL;
  int surf = -1;
  int rc = bem_benchmark_model(p, mode, loading, &m, &surf);
  if (rc)
    return rc;
  double hw = mode == BEM_MODE_BOX ? 0.5 * p->width : mode == BEM_MODE_HALFPLANE ? p->halfplane_size : HUGE_VAL;
  for (size_t i = 0; i < n; i++)
    if (!(fabs(x[i]) <= hw)) {
      bem_model_destroy(m);
      return doline_error(DOLINE_ERANGE, "surface point x = %g m outside the model (|x| <= %g m)", x[i], hw);
    }
  /* the reference, checked before the solve */
  bem_reference ref = p->reference;
  if (ref == BEM_REF_DEFAULT)
    ref = (mode == BEM_MODE_BOX || (mode == BEM_MODE_FULLPLANE && loading == BEM_LOAD_UNIFORM))
              ? BEM_REF_ABSOLUTE : BEM_REF_FIXED_POINT;
  const double d = p->dh * p->depth;
  if (ref == BEM_REF_FIXED_POINT) {
    if (mode == BEM_MODE_BOX && !(d < p->height))
      rc = doline_error(DOLINE_ERANGE, "fixed point depth %g m is outside the %g m box", d, p->height);
    else if (mode == BEM_MODE_HALFPLANE && !(d < p->halfplane_size))
      rc = doline_error(DOLINE_ERANGE, "fixed point depth %g m is below the half plane's truncation at %g m",
                        d, p->halfplane_size);
    else if (!(fabs(d - p->depth) > p->radius))
      rc = doline_error(DOLINE_ERANGE, "fixed point depth %g m (d/h %g) lies inside the cavity", d, p->dh);
    if (rc) {
      bem_model_destroy(m);
      return rc;
    }
  }
  bem_solution *sol = NULL;
  rc = bem_solve(m, &sol);
  double *xy = malloc((2 * n + 2) * sizeof(double)), *u = malloc((2 * n + 2) * sizeof(double));
  if (!rc && (!xy || !u))
    rc = doline_error(DOLINE_ENOMEM, "out of memory for %zu surface points", n);
  if (!rc) {
    for (size_t i = 0; i < n; i++) {
      xy[2 * i] = x[i];
      xy[2 * i + 1] = 0.0;
    }
    rc = bem_solution_displacement(sol, 0, n, xy, u);
  }
  double u0[2] = {0.0, 0.0};
  if (!rc && ref == BEM_REF_FIXED_POINT) {
    double pt[2] = {0.0, -d};
    rc = bem_solution_displacement(sol, 0, 1, pt, u0);
  }
  if (!rc)
    for (size_t i = 0; i < n; i++) {
      ux[i] = u[2 * i] - u0[0];
      uy[i] = u[2 * i + 1] - u0[1];
    }
  if (!rc && info) {
    bem_solution_info(sol, info);
    info->t_solve = doline_clock_seconds() - t0 - info->t_assemble; /* solve + evaluation */
  }
  free(xy);
  free(u);
  bem_solution_destroy(sol);
  bem_model_destroy(m);
  return rc;
}

int bem_benchmark_surface_diff(const bem_benchmark_params *p, bem_mode mode, bem_loading loading,
                               const double *x, size_t n, double dx, double *dux, double *duy)
{
  if (!x || !dux || !duy)
    return doline_error(DOLINE_EINVAL, "bem_benchmark_surface_diff: NULL argument");
  if (!(dx > 0.0))
    return doline_error(DOLINE_ERANGE, "surface difference step %g m must be > 0", dx);
  if (n == 0)
    return DOLINE_OK;
  /* samples x - dx/2, x + dx/2 interleaved; one solve for all of them */
  double *xs = calloc(6 * n + 3, sizeof(double));
  if (!xs)
    return doline_error(DOLINE_ENOMEM, "out of memory for %zu surface points", n);
  double *ux = xs + 2 * n + 1, *uy = ux + 2 * n + 1;
  for (size_t i = 0; i < n; i++) {
    xs[2 * i] = x[i] - 0.5 * dx;
    xs[2 * i + 1] = x[i] + 0.5 * dx;
  }
  int rc = bem_benchmark_surface(p, mode, loading, xs, 2 * n, ux, uy, NULL);
  if (!rc)
    for (size_t i = 0; i < n; i++) {
      dux[i] = ux[2 * i + 1] - ux[2 * i];
      duy[i] = uy[2 * i + 1] - uy[2 * i];
    }
  free(xs);
  return rc;
}
