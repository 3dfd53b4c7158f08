/* bem-bench outputs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "doline/plot.h"
#include "report.h"

static const char *const model_name[NMODELS] = {"BEM", "Kirsch", "Mindlin"};

int bench_write_csv(const char *path, const bench_profiles *pr)
{
  FILE *f = fopen(path, "w");
  if (!f)
    return doline_error(DOLINE_EIO, "cannot write %s", path);
  fprintf(f, "x,ux_bem,uy_bem,ux_kirsch,uy_kirsch,ux_mindlin,uy_mindlin,"
             "dux_bem,duy_bem,dux_kirsch,duy_kirsch,dux_mindlin,duy_mindlin\n");
  for (size_t i = 0; i < pr->n; i++) {
    fprintf(f, "%.10g", pr->x[i]);
    for (int m = 0; m < NMODELS; m++)
      fprintf(f, ",%.10e,%.10e", pr->u[m][2 * i], pr->u[m][2 * i + 1]);
    for (int m = 0; m < NMODELS; m++)
      fprintf(f, ",%.10e,%.10e", pr->du[m][2 * i], pr->du[m][2 * i + 1]);
    fputc('\n', f);
  }
  if (fclose(f) != 0)
    return doline_error(DOLINE_EIO, "error while writing %s", path);
  return DOLINE_OK;
}

static const char *mode_name(bem_mode m)
{
  return m == BEM_MODE_BOX ? "box" : (m == BEM_MODE_HALFPLANE ? "half plane" : "full plane");
}

int bench_write_png(const char *path, const bench_options *o, const bench_profiles *pr)
{
  plot_figure *fig = plot_figure_create(2, 2, 1200, 900);
  if (!fig)
    return doline_error(DOLINE_ENOMEM, "bem-bench: cannot allocate the figure");
  char title[256], bemlabel[96], mdl[64];
  if (o->mode == BEM_MODE_BOX)
    snprintf(title, sizeof title, "Cavity r = %g m at h = %g m, box %g m × %g m, %s loading",
             o->p.radius, o->p.depth, o->p.width, o->p.height, o->load == BEM_LOAD_GRAVITY ? "gravity" : "uniform");
  else
    snprintf(title, sizeof title, "Cavity r = %g m at h = %g m, %s, %s loading", o->p.radius, o->p.depth,
             mode_name(o->mode), o->load == BEM_LOAD_GRAVITY ? "gravity" : "uniform");
  snprintf(bemlabel, sizeof bemlabel, "BEM (%s)", mode_name(o->mode));
  snprintf(mdl, sizeof mdl, "Mindlin (d/h = %g)", o->p.dh);
  const char *labels[NMODELS] = {bemlabel, "Kirsch", mdl};
  const plot_line lines[NMODELS] = {PLOT_LINE_SOLID, PLOT_LINE_DASHED, PLOT_LINE_DOTTED};
  const unsigned colors[NMODELS] = {PLOT_RGB(0x000000), PLOT_RGB(0xd62728), PLOT_RGB(0x1f77b4)};
  const char *ptitle[4] = {"(a) Horizontal displacement", "(b) Vertical displacement",
                           "(c) Horizontal displacement difference", "(d) Vertical displacement difference"};
  const char *ylab[4] = {"U_x (mm)", "U_y (mm)", "ΔU_x (mm)", "ΔU_y (mm)"};
  double *y = malloc(pr->n * sizeof *y);
  int rc = y ? plot_figure_set_title(fig, title)
             : doline_error(DOLINE_ENOMEM, "bem-bench: cannot allocate %zu samples", pr->n);
  for (int k = 0; k < 4 && rc == DOLINE_OK; k++) {
    int row = k / 2, col = k % 2, comp = k % 2;
    rc = plot_panel_set_labels(fig, row, col, ptitle[k], "x (m)", ylab[k]);
    if (!rc)
      rc = plot_panel_set_zero_line(fig, row, col, 1);
    for (int m = 0; m < NMODELS && rc == DOLINE_OK; m++) {
      const double *src = k < 2 ? pr->u[m] : pr->du[m];
      for (size_t i = 0; i < pr->n; i++)
        y[i] = 1e3 * src[2 * i + comp];
      plot_style st = {.line = lines[m], .color = colors[m]};
      rc = plot_panel_add_series(fig, row, col, pr->x, y, pr->n, labels[m], st);
    }
  }
  if (!rc)
    rc = plot_figure_write_png(fig, path);
  free(y);
  plot_figure_destroy(fig);
  return rc;
}

/* Largest |a - b| over samples with near (|x| <= lim) or far (|x| > lim) abscissae. */
static double max_diff(const bench_profiles *pr, const double *a, const double *b, int comp,
                       double lim, int near)
{
  double d = 0;
  for (size_t i = 0; i < pr->n; i++)
    if ((fabs(pr->x[i]) <= lim) == near)
      d = fmax(d, fabs(a[2 * i + comp] - b[2 * i + comp]));
  return d;
}

void bench_print_summary(FILE *f, const bench_options *o, const bench_profiles *pr)
{
  double peak_uy[NMODELS], at_uy[NMODELS], peak_ux[NMODELS], at_ux[NMODELS];
  for (int m = 0; m < NMODELS; m++) {
    peak_uy[m] = peak_ux[m] = 0;
    at_uy[m] = at_ux[m] = 0;
    for (size_t i = 0; i < pr->n; i++) {
      if (-pr->u[m][2 * i + 1] > peak_uy[m]) { peak_uy[m] = -pr->u[m][2 * i + 1]; at_uy[m] = pr->x[i]; }
      if (fabs(pr->u[m][2 * i]) > peak_ux[m]) { peak_ux[m] = fabs(pr->u[m][2 * i]); at_ux[m] = pr->x[i]; }
    }
  }
  /* the sample nearest x = 0 (an even count has none at 0: its x is printed) */
  size_t i0 = 0;
  for (size_t i = 1; i < pr->n; i++)
    if (fabs(pr->x[i]) < fabs(pr->x[i0]))
      i0 = i;
  char at0[32];
  if (fabs(pr->x[i0]) < 1e-9)
    snprintf(at0, sizeof at0, "Uy(0)");
  else
    snprintf(at0, sizeof at0, "Uy(%g m)", pr->x[i0]);
  fprintf(f, "peak subsidence and peak |Ux| (mm):\n");
  for (int m = 0; m < NMODELS; m++)
    fprintf(f, "  %-8s subsidence %8.4f at x = %6.1f m   |Ux| %8.4f at x = %6.1f m   %s %8.4f\n",
            model_name[m], 1e3 * peak_uy[m], at_uy[m], 1e3 * peak_ux[m], at_ux[m], at0,
            1e3 * pr->u[m][2 * i0 + 1]);
  const double lim = 8 * o->p.radius;
  if (!(peak_uy[0] > 0) || !(peak_ux[0] > 0)) {
    /* a fixed point that lifts the whole profile leaves no subsidence to scale by */
    fprintf(f, "largest |BEM - model|: not scaled, the BEM has no peak subsidence or |Ux| "
            "(%.4g / %.4g mm)\n", 1e3 * peak_uy[0], 1e3 * peak_ux[0]);
    return;
  }
  fprintf(f, "largest |BEM - model|, %% of the BEM peak (Uy: peak subsidence, Ux: peak |Ux|):\n");
  for (int m = MODEL_KIRSCH; m < NMODELS; m++)
    for (int near = 1; near >= 0; near--)
      fprintf(f, "  %-8s %s |x| %s %3g m: Uy %7.2f %%  Ux %7.2f %%  dUy %7.2f %%  dUx %7.2f %%\n",
              model_name[m], near ? "near" : "far ", near ? "<=" : "> ", lim,
              100 * max_diff(pr, pr->u[0], pr->u[m], 1, lim, near) / peak_uy[0],
              100 * max_diff(pr, pr->u[0], pr->u[m], 0, lim, near) / peak_ux[0],
              100 * max_diff(pr, pr->du[0], pr->du[m], 1, lim, near) / peak_uy[0],
              100 * max_diff(pr, pr->du[0], pr->du[m], 0, lim, near) / peak_ux[0]);
}
