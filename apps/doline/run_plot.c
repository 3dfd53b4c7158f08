/* The Fig. 5 picture of a run: Ux, Uy, dUx, dUy of the surface against x, one curve per model
 * (the layout of bem-bench's picture, drawn with libdoline-plot). */
#include <stdlib.h>

#include "doline/plot.h"
#include "run.h"

int run_plot_profiles(const char *path, const char *title, size_t n, const double *x, int nmodels,
                      const double *const *u, const double *const *du, const char *const *labels)
{
  plot_figure *fig = plot_figure_create(2, 2, 1200, 900);
  if (!fig)
    return DOLINE_ENOMEM;
  static const plot_line lines[5] = {PLOT_LINE_SOLID, PLOT_LINE_DASHED, PLOT_LINE_DOTTED, PLOT_LINE_DASHED,
                                     PLOT_LINE_DOTTED};
  static const unsigned colors[5] = {PLOT_RGB(0x000000), PLOT_RGB(0xd62728), PLOT_RGB(0x1f77b4),
                                     PLOT_RGB(0x2ca02c), PLOT_RGB(0x9467bd)};
  static const char *const ptitle[4] = {"(a) Horizontal displacement", "(b) Vertical displacement",
                                        "(c) Horizontal displacement difference",
                                        "(d) Vertical displacement difference"};
  static const char *const ylab[4] = {"U_x (mm)", "U_y (mm)", "ΔU_x (mm)", "ΔU_y (mm)"};
  double *y = malloc((n ? n : 1) * sizeof *y);
  int rc = y ? plot_figure_set_title(fig, title) : doline_error(DOLINE_ENOMEM, "out of memory");
  for (int k = 0; k < 4 && !rc; k++) {
    int row = k / 2, col = k % 2, comp = k % 2;
    rc = plot_panel_set_labels(fig, row, col, ptitle[k], "x (m)", ylab[k]);
    if (!rc)
      rc = plot_panel_set_zero_line(fig, row, col, 1);
    for (int m = 0; m < nmodels && m < 5 && !rc; m++) {
      const double *src = k < 2 ? u[m] : du[m];
      for (size_t i = 0; i < n; i++)
        y[i] = 1e3 * src[2 * i + comp];
      plot_style st = {.line = lines[m], .color = colors[m]};
      rc = plot_panel_add_series(fig, row, col, x, y, n, labels[m], st);
    }
  }
  if (!rc)
    rc = plot_figure_write_png(fig, path);
  free(y);
  plot_figure_destroy(fig);
  return rc;
}
