/* mode = bem: the elastic far-field solution of the case's cavity (DESIGN.md section 4).
 *
 * One layer with the cavity on the box axis: bem_benchmark_surface, the same computation as
 * bem-bench (so a case with the Table 1 values reproduces its numbers), beside the Kirsch
 * (full plane) and Mindlin / Verruijt-Booker (half plane) solutions. Several layers, or a
 * cavity off the axis: the layered ground box of bem_ground_model (multi-region BEM, one
 * region per layer, box mode only), BEM only. The profile samples x = -w, -w + dx, ..., w
 * ([output] profile_spacing, profile_half_width) and the differences dU = U(x + dx/2) -
 * U(x - dx/2) are those of bem-bench, including the clamping of the end mid-points to the
 * box edge. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "doline/bem.h"
#include "doline/bem_analytic.h"
#include "run.h"

enum { M_BEM = 0, M_KIRSCH, M_MINDLIN, NM };

struct run_bem {
  const doline_case *c;
  bem_mode mode;
  bem_loading load;
  size_t nlayers;
  int use_ground;          /* 1: bem_ground_model, 0: bem_benchmark_surface */
  bem_benchmark_params p;  /* single layer (and the cavity of any case) */
  bem_ground gd;           /* layered box */
  double xv;               /* m, cavity centre abscissa */
  double xmax, dx;         /* m */
  int analytic;            /* Kirsch and Mindlin too */
  long long seed;
  size_t n;                /* samples */
  double *x;
  double *u[NM], *du[NM];
  double uy_axis;
  bem_info info;
  double t_analytic;
};

/* FILE:LINE: [section] key: message (as the case parser words its errors). */
static int case_fail(const doline_case *c, int code, const char *sec, const char *key, const char *fmt, ...)
{
  char msg[700];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  int line = doline_case_line(c, sec, key);
  char where[32] = "";
  if (line > 0)
    snprintf(where, sizeof where, ":%d", line);
  return doline_error(code, "%s%s: [%s] %s: %s", doline_case_path(c), where, sec, key, msg);
}

static double getd(const doline_case *c, const char *sec, const char *key)
{
  double v = NAN;
  doline_case_get_double(c, sec, key, &v);
  return v;
}

static const char *gets_(const doline_case *c, const char *sec, const char *key)
{
  const char *v = "";
  doline_case_get_string(c, sec, key, &v);
  return v;
}

typedef struct layer { const char *sec; double top, bottom; } layer;

static int cmp_layer(const void *a, const void *b)
{
  const layer *x = a, *y = b;
  return (x->top > y->top) - (x->top < y->top);
}

/* Far-field constants of a material section: E, nu, bulk density, K0. */
static void material(const doline_case *c, const char *msec, bem_material *m)
{
  m->E = getd(c, msec, "bem_modulus");
  m->nu = getd(c, msec, "bem_poisson");
  m->K0 = getd(c, msec, "k0");
  if (doline_case_has(c, msec, "bulk_density"))
    m->rho = getd(c, msec, "bulk_density");
  else
    m->rho = getd(c, msec, "density") * (1.0 - getd(c, msec, "porosity"));
}

void run_bem_destroy(run_bem *b)
{
  if (!b)
    return;
  free(b->x);
  for (int m = 0; m < NM; m++) {
    free(b->u[m]);
    free(b->du[m]);
  }
  free(b);
}

int run_bem_prepare(const doline_case *c, run_bem **out)
{
  *out = NULL;
  run_bem *b = calloc(1, sizeof *b);
  if (!b)
    return doline_error(DOLINE_ENOMEM, "out of memory");
  b->c = c;
  const char *mode = gets_(c, "bem", "mode"), *load = gets_(c, "bem", "load");
  b->mode = !strcmp(mode, "halfplane") ? BEM_MODE_HALFPLANE : !strcmp(mode, "fullplane") ? BEM_MODE_FULLPLANE : BEM_MODE_BOX;
  b->load = !strcmp(load, "uniform") ? BEM_LOAD_UNIFORM : BEM_LOAD_GRAVITY;
  doline_case_get_int(c, "case", "seed", &b->seed);
  int rc = DOLINE_OK;

  /* The cavity: a circular zone. */
  if (strcmp(gets_(c, "void", "shape"), "circle")) {
    rc = case_fail(c, DOLINE_EUNSUP, "void", "shape",
                   "'%s': mode = bem solves a circular cavity; allowed: shape = circle (with depth, radius, x)",
                   gets_(c, "void", "shape"));
    goto fail;
  }
  double depth = getd(c, "void", "depth"), radius = getd(c, "void", "radius");
  double W = getd(c, "domain", "width"), H = getd(c, "domain", "height"), g = getd(c, "domain", "gravity");
  b->xv = getd(c, "void", "x");

  /* Layers from the top. */
  layer lay[BEM_MAX_LAYERS];
  size_t nl = doline_case_section_count(c, "layer.");
  if (nl > BEM_MAX_LAYERS) {
    rc = case_fail(c, DOLINE_EUNSUP, doline_case_section_name(c, "layer.", BEM_MAX_LAYERS), "top",
                   "%zu layers; allowed: at most %d in mode = bem", nl, BEM_MAX_LAYERS);
    goto fail;
  }
  for (size_t i = 0; i < nl; i++) {
    lay[i].sec = doline_case_section_name(c, "layer.", i);
    lay[i].top = getd(c, lay[i].sec, "top");
    lay[i].bottom = getd(c, lay[i].sec, "bottom");
  }
  qsort(lay, nl, sizeof lay[0], cmp_layer);
  b->nlayers = nl;
  bem_material mats[BEM_MAX_LAYERS];
  for (size_t i = 0; i < nl; i++) {
    char msec[160];
    snprintf(msec, sizeof msec, "material.%s", gets_(c, lay[i].sec, "material"));
    material(c, msec, &mats[i]);
  }

  /* Profile samples. */
  b->dx = getd(c, "output", "profile_spacing");
  double hw = getd(c, "output", "profile_half_width");
  b->xmax = hw > 0 ? hw : 0.5 * W;
  if (b->mode == BEM_MODE_BOX && b->xmax > 0.5 * W * (1 + 1e-12)) {
    rc = case_fail(c, DOLINE_ERANGE, "output", "profile_half_width",
                   "%g m reaches beyond the box; allowed: <= [domain] width / 2 = %g m", b->xmax, 0.5 * W);
    goto fail;
  }
  if (b->xmax / b->dx > 1e6) {
    rc = case_fail(c, DOLINE_ERANGE, "output", "profile_spacing",
                   "%g m gives more than 2e6 samples over +-%g m; allowed: spacing >= %g m", b->dx, b->xmax, b->xmax / 1e6);
    goto fail;
  }
  b->n = bem_profile_count(b->xmax, b->dx);

  long long ne = 64;
  doline_case_get_int(c, "bem", "cavity_elements", &ne);
  bem_benchmark_defaults(&b->p);
  b->p.radius = radius;
  b->p.depth = depth;
  b->p.width = W;
  b->p.height = H;
  b->p.E = mats[0].E;
  b->p.nu = mats[0].nu;
  b->p.K0 = mats[0].K0;
  b->p.rho = mats[0].rho;
  b->p.g = g;
  b->p.dh = getd(c, "bem", "fixed_depth_ratio");
  b->p.elements = (int)ne;
  /* mesh sizes: the layered box always takes element_size; the one-layer benchmark mesh keeps
   * bem-bench's own grading unless the case sets them */
  if (doline_case_has(c, "bem", "element_size"))
    b->p.h_near = getd(c, "bem", "element_size");
  if (doline_case_has(c, "bem", "far_element_size"))
    b->p.h_far = getd(c, "bem", "far_element_size");

  b->use_ground = nl > 1 || b->xv != 0.0;
  b->analytic = nl == 1;
  if (b->use_ground && b->mode != BEM_MODE_BOX) {
    if (nl > 1)
      rc = case_fail(c, DOLINE_EUNSUP, "bem", "mode", "%s with %zu layers; allowed: mode = box for layered ground (or one layer)", mode, nl);
    else
      rc = case_fail(c, DOLINE_EUNSUP, "void", "x", "%g m: an off-axis cavity needs the box; allowed: x = 0 in mode = %s", b->xv, mode);
    goto fail;
  }
  if (b->use_ground) {
    bem_ground_defaults(&b->gd);
    b->gd.width = W;
    b->gd.height = H;
    b->gd.nlayers = nl;
    for (size_t i = 0; i < nl; i++) {
      b->gd.y_bottom[i] = -lay[i].bottom;
      b->gd.mat[i] = mats[i];
    }
    b->gd.g = g;
    b->gd.loading = b->load;
    b->gd.x_ref = b->xv;
    b->gd.y_ref = -depth;
    b->gd.h = getd(c, "bem", "element_size");
    b->gd.h_far = b->p.h_far;
    b->gd.has_cavity = 1;
    b->gd.cavity_x = b->xv;
    b->gd.cavity_y = -depth;
    b->gd.cavity_r = radius;
    b->gd.cavity_elements = (size_t)ne;
    /* The cavity must lie inside one layer (one region per layer). */
    for (size_t i = 0; i < nl; i++) {
      int cut = depth - radius < lay[i].top && depth + radius > lay[i].top && i > 0;
      if (cut) {
        rc = case_fail(c, DOLINE_EUNSUP, "void", "depth",
                       "a circle of %g m at %g m depth crosses the top of [%s] at %g m; allowed: a cavity inside one layer",
                       radius, depth, lay[i].sec, lay[i].top);
        goto fail;
      }
    }
    bem_model *m = NULL;
    rc = bem_ground_model(&b->gd, &m, NULL);
    bem_model_destroy(m);
  } else {
    bem_model *m = NULL;
    int sp;
    rc = bem_benchmark_model(&b->p, b->mode, b->load, &m, &sp);
    bem_model_destroy(m);
  }
  if (rc) {
    rc = doline_error_prefix(rc == DOLINE_ENOMEM ? rc : DOLINE_EUNSUP, "%s: the BEM model: ", doline_case_path(c));
    goto fail;
  }
  *out = b;
  return DOLINE_OK;
fail:
  run_bem_destroy(b);
  return rc;
}

static int ground_surface(const run_bem *b, const double *pts, size_t np, double *ux, double *uy, bem_info *info)
{
  bem_model *m = NULL;
  bem_solution *s = NULL;
  double *xy = malloc(2 * np * sizeof *xy), *u = malloc(2 * np * sizeof *u);
  int rc = xy && u ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "out of memory for %zu points", np);
  if (!rc)
    rc = bem_ground_model(&b->gd, &m, NULL);
  if (!rc)
    rc = bem_solve(m, &s);
  if (!rc) {
    bem_solution_info(s, info);
    for (size_t i = 0; i < np; i++) {
      xy[2 * i] = pts[i];
      xy[2 * i + 1] = 0.0;
    }
    rc = bem_solution_displacement(s, -1, np, xy, u);
  }
  for (size_t i = 0; !rc && i < np; i++) {
    ux[i] = u[2 * i];
    uy[i] = u[2 * i + 1];
  }
  bem_solution_destroy(s);
  bem_model_destroy(m);
  free(xy);
  free(u);
  return rc;
}

int run_bem_compute(run_bem *b, doline_progress *pg)
{
  size_t n = b->n, np = 2 * n + 1, ne = np + 1; /* + the point above the cavity centre */
  b->x = malloc(n * sizeof *b->x);
  double *pts = malloc(ne * sizeof *pts), *ux = malloc(ne * sizeof *ux), *uy = malloc(ne * sizeof *uy);
  int rc = b->x && pts && ux && uy ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "out of memory for %zu samples", n);
  int nm = b->analytic ? NM : 1;
  for (int m = 0; m < nm && !rc; m++) {
    b->u[m] = malloc(2 * n * sizeof(double));
    b->du[m] = malloc(2 * n * sizeof(double));
    if (!b->u[m] || !b->du[m])
      rc = doline_error(DOLINE_ENOMEM, "out of memory for %zu samples", n);
  }
  if (rc)
    goto done;
  /* n = bem_profile_count(xmax, dx), as bem_profile_points counts them */
  (void)bem_profile_points(b->xmax, b->dx, b->mode == BEM_MODE_BOX ? 0.5 * b->p.width : HUGE_VAL, pts);
  for (size_t i = 0; i < n; i++)
    b->x[i] = pts[i];
  pts[np] = b->xv;
  doline_progress_field(pg, "stage", "BEM solve");
  doline_progress_update(pg, 1);
  if (b->use_ground)
    rc = ground_surface(b, pts, ne, ux, uy, &b->info);
  else
    rc = bem_benchmark_surface(&b->p, b->mode, b->load, pts, ne, ux, uy, &b->info);
  if (rc) {
    doline_error_prefix(rc, "BEM solve: ");
    goto done;
  }
  bem_profile_split(pts, ux, uy, n, b->dx, b->u[M_BEM], b->du[M_BEM]);
  b->uy_axis = uy[np];
  doline_log_info("BEM: %zu unknowns, assembly %.3f s, solve %.3f s", b->info.nunknowns, b->info.t_assemble,
                  b->info.t_solve);
  if (!b->analytic)
    goto done;

  doline_progress_field(pg, "stage", "Kirsch, Mindlin");
  doline_progress_update(pg, 2);
  double t0 = doline_clock_seconds();
  bem_analytic_params ap;
  bem_analytic_params_from_benchmark(&b->p, &ap);
  /* Both are translation invariant along x: evaluate relative to the cavity axis. */
  for (size_t i = 0; i < np; i++)
    pts[i] -= b->xv;
  rc = bem_analytic_kirsch_surface(&ap, np, pts, ux, uy);
  if (!rc)
    bem_profile_split(pts, ux, uy, n, b->dx, b->u[M_KIRSCH], b->du[M_KIRSCH]);
  bem_analytic_mindlin *md = NULL;
  if (!rc)
    rc = bem_analytic_mindlin_create(&ap, 0, &md);
  if (!rc)
    rc = bem_analytic_mindlin_surface(md, np, pts, ux, uy);
  if (!rc)
    bem_profile_split(pts, ux, uy, n, b->dx, b->u[M_MINDLIN], b->du[M_MINDLIN]);
  bem_analytic_mindlin_destroy(md);
  if (rc)
    doline_error_prefix(rc, "analytical solutions: ");
  b->t_analytic = doline_clock_seconds() - t0;
done:
  free(pts);
  free(ux);
  free(uy);
  return rc;
}

void run_bem_results(const run_bem *b, run_results *r)
{
  run_results_init(r);
  r->depth = b->p.depth;
  r->radius = b->p.radius;
  r->seed = b->seed;
  r->uy_axis = b->uy_axis;
  const double *u = b->u[M_BEM];
  if (!u)
    return;
  for (size_t i = 0; i < b->n; i++) {
    if (-u[2 * i + 1] > r->peak_subsidence) {
      r->peak_subsidence = -u[2 * i + 1];
      r->x_peak_subsidence = b->x[i];
    }
    r->peak_uplift = fmax(r->peak_uplift, u[2 * i + 1]);
    r->peak_ux = fmax(r->peak_ux, fabs(u[2 * i]));
  }
}

static const char *mode_word(bem_mode m)
{
  return m == BEM_MODE_BOX ? "box" : m == BEM_MODE_HALFPLANE ? "half plane" : "full plane";
}

void run_bem_describe(const run_bem *b, char *buf, size_t size)
{
  if (b->mode == BEM_MODE_BOX)
    snprintf(buf, size, "BEM %s %g m x %g m, %zu layer%s, %s loading, cavity r = %g m at (%g, -%g) m, %d elements; profile %zu samples every %g m",
             mode_word(b->mode), b->p.width, b->p.height, b->nlayers, b->nlayers > 1 ? "s" : "",
             b->load == BEM_LOAD_GRAVITY ? "gravity" : "uniform", b->p.radius, b->xv, b->p.depth, b->p.elements,
             b->n, b->dx);
  else
    snprintf(buf, size, "BEM %s, %s loading, cavity r = %g m at (%g, -%g) m, %d elements; profile %zu samples every %g m",
             mode_word(b->mode), b->load == BEM_LOAD_GRAVITY ? "gravity" : "uniform", b->p.radius, b->xv, b->p.depth,
             b->p.elements, b->n, b->dx);
}

static const char *const col_names[13] = {"x", "ux_bem", "uy_bem", "ux_kirsch", "uy_kirsch", "ux_mindlin",
                                          "uy_mindlin", "dux_bem", "duy_bem", "dux_kirsch", "duy_kirsch",
                                          "dux_mindlin", "duy_mindlin"};

/* Column k of the table (in the order of the names used) at sample i. */
static double column_value(const run_bem *b, int k, size_t i)
{
  if (k == 0)
    return b->x[i];
  int nm = b->analytic ? NM : 1;
  k--;
  if (k < 2 * nm)
    return b->u[k / 2][2 * i + k % 2];
  k -= 2 * nm;
  return b->du[k / 2][2 * i + k % 2];
}

int run_bem_write(const run_bem *b, doline_h5 *h5, const char *dir)
{
  int nm = b->analytic ? NM : 1, ncol = 1 + 4 * nm;
  const char *names[13], *units[13];
  /* Single layer: bem-bench's 13 columns; otherwise x and the four BEM columns. */
  int idx[13] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  if (!b->analytic) {
    int sel[5] = {0, 1, 2, 7, 8};
    memcpy(idx, sel, sizeof sel);
  }
  for (int k = 0; k < ncol; k++) {
    names[k] = col_names[idx[k]];
    units[k] = "m";
  }
  int rc = doline_h5_table_create(h5, "/profile", (size_t)ncol, names, units);
  if (!rc)
    rc = doline_h5_set_attr(h5, "/profile", "description",
                            "excavation-induced ground-surface displacement: u at x, du = U(x + dx/2) - U(x - dx/2); "
                            "x to the right, y up; bem: this run's BEM, kirsch: full plane, mindlin: Verruijt-Booker half plane "
                            "relative to the fixed point (0, -fixed_depth_ratio x depth)");
  double row[13];
  for (size_t i = 0; i < b->n && !rc; i++) {
    for (int k = 0; k < ncol; k++)
      row[k] = column_value(b, k, i);
    rc = doline_h5_table_append(h5, "/profile", row);
  }
  run_results res;
  run_bem_results(b, &res);
  double rrow[RUN_NRESULTS];
  run_results_to_row(&res, rrow);
  if (!rc)
    rc = doline_h5_table_create(h5, "/results", RUN_NRESULTS, run_result_names, run_result_units);
  if (!rc)
    rc = doline_h5_table_append(h5, "/results", rrow);
  char info[64];
  snprintf(info, sizeof info, "%zu", b->info.nunknowns);
  if (!rc)
    rc = doline_h5_set_attr(h5, "/results", "bem_unknowns", info);
  if (rc)
    return rc;

  /* CSV, written atomically (a reader never sees half a table). */
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, RUN_CSV);
  doline_atomic *a = NULL;
  rc = doline_atomic_begin(path, &a, NULL);
  if (rc)
    return rc;
  FILE *f = doline_atomic_stream(a);
  for (int k = 0; k < ncol; k++)
    fprintf(f, "%s%s", k ? "," : "", names[k]);
  fputc('\n', f);
  for (size_t i = 0; i < b->n; i++) {
    fprintf(f, "%.10g", b->x[i]);
    for (int k = 1; k < ncol; k++)
      fprintf(f, ",%.10e", column_value(b, k, i));
    fputc('\n', f);
  }
  if (ferror(f)) {
    doline_atomic_abort(a);
    return doline_error(DOLINE_EIO, "%s: write error", path);
  }
  rc = doline_atomic_commit(a);
  if (rc)
    return rc;

  snprintf(path, sizeof path, "%s/%s", dir, RUN_PNG);
  char title[512], bemlabel[64], mdl[64];
  const char *name = "";
  doline_case_get_string(b->c, "case", "name", &name);
  snprintf(title, sizeof title, "%s: cavity r = %g m at h = %g m, BEM %s%s, %s loading", name, b->p.radius,
           b->p.depth, mode_word(b->mode), b->nlayers > 1 ? " (layered)" : "",
           b->load == BEM_LOAD_GRAVITY ? "gravity" : "uniform");
  snprintf(bemlabel, sizeof bemlabel, "BEM (%s)", mode_word(b->mode));
  snprintf(mdl, sizeof mdl, "Mindlin (d/h = %g)", b->p.dh);
  const char *labels[NM] = {bemlabel, "Kirsch", mdl};
  const double *u[NM] = {b->u[0], b->u[1], b->u[2]}, *du[NM] = {b->du[0], b->du[1], b->du[2]};
  return run_plot_profiles(path, title, b->n, b->x, nm, u, du, labels);
}
