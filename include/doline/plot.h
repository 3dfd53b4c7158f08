/* doline/plot.h: PNG figures (libdoline-plot, drawn with cairo).
 *
 * Two kinds of picture:
 *  - plot_figure: line charts in a grid of R x C panels (paper Figs. 5, 6, 7, 14): titles, axis
 *    labels, automatic 1-2-5 ticks, optional fixed ranges and log axes, any number of series with
 *    line style / markers, a legend per panel.
 *  - plot_picture: particle snapshots (paper Figs. 8-11): disks in world coordinates (metres,
 *    y up, equal aspect) coloured by a scalar through a colour map (with a colour bar) or by a
 *    category index (materials, marker layers), with overlays (broken bonds, profiles).
 *
 * Both are retained-mode: the data are copied when added and drawn by *_write_png, so the
 * caller's arrays may be freed right after each call. Errors are doline status codes with a
 * message (doline/error.h); constructors return NULL and record a message on failure.
 *
 * Text: plain UTF-8 (Greek letters, "×", "Δ" render with the default sans-serif font) with a
 * small TeX-like markup: "x^2", "U_x", "σ_{yy}", "10^{-4}"; "\^" and "\_" print the characters.
 * Negative tick labels use a true minus sign. Pixel coordinates: origin at the top-left
 * corner of the image, x to the right, y down. */
#ifndef DOLINE_PLOT_H
#define DOLINE_PLOT_H

#include <stddef.h>

#include "doline/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Colours ------------------------------------------------------------------------------ */

/* A colour is 0xRRGGBB. In a plot_style a colour must carry the PLOT_COLOR_SET flag (use
 * PLOT_RGB(0xd62728)), so that a zero-initialised style means "next palette colour".
 * Palettes passed as arrays may use plain 0xRRGGBB values. */
#define PLOT_COLOR_SET 0x1000000u
#define PLOT_RGB(hex) (PLOT_COLOR_SET | ((unsigned)(hex) & 0xFFFFFFu))
#define PLOT_BLACK PLOT_RGB(0x000000)

/* Colour i (any i >= 0, wraps around) of the default palette of 10 distinguishable colours
 * used for series and categories, as PLOT_RGB(...). */
unsigned plot_palette_color(int i);

typedef enum plot_colormap {
  PLOT_CMAP_VIRIDIS = 0, /* perceptually uniform sequential, dark purple -> yellow */
  PLOT_CMAP_DIVERGING,   /* blue -> white (at t = 0.5) -> red, for signed quantities */
  PLOT_CMAP_GREY         /* black -> white */
} plot_colormap;

/* Colour of the colour map at t in [0, 1] (clamped; NaN gives mid grey) as r, g, b in [0, 1]. */
int plot_colormap_rgb(plot_colormap cmap, double t, double rgb[3]);

/* ---- Ticks -------------------------------------------------------------------------------- */

/* "Nice" tick positions for an axis range [lo, hi] (any order): steps of 1, 2 or 5 times a power
 * of ten chosen so that about max_ticks (>= 2) ticks fall inside the range. Writes at most cap
 * ticks, ascending, to ticks (may be NULL when cap is 0), the step to *step (may be NULL), and
 * returns the number of ticks inside the range (which may exceed cap). lo == hi gives one tick;
 * non-finite input gives 0. Tick values are rounded to the step, so 0 is exactly 0. */
size_t plot_nice_ticks(double lo, double hi, int max_ticks, double *ticks, size_t cap,
                       double *step);

/* ---- Series styles ------------------------------------------------------------------------ */

typedef enum plot_line {
  PLOT_LINE_SOLID = 0,
  PLOT_LINE_DASHED,
  PLOT_LINE_DOTTED,
  PLOT_LINE_DASHDOT,
  PLOT_LINE_NONE /* markers only (scattered data such as Mohr-Coulomb peak points) */
} plot_line;

typedef enum plot_marker {
  PLOT_MARKER_NONE = 0,
  PLOT_MARKER_CIRCLE,
  PLOT_MARKER_SQUARE,
  PLOT_MARKER_TRIANGLE,
  PLOT_MARKER_DIAMOND,
  PLOT_MARKER_CROSS,
  PLOT_MARKER_PLUS
} plot_marker;

/* How a series is drawn. A zero-initialised style is a solid line of default width in the next
 * palette colour; PLOT_LINE_NONE with PLOT_MARKER_NONE draws circles. */
typedef struct plot_style {
  plot_line line;       /* line pattern */
  plot_marker marker;   /* marker at every finite point, or none */
  unsigned color;       /* PLOT_RGB(0xRRGGBB), or 0 for the next palette colour */
  double line_width;    /* px; <= 0 gives 2 px */
  double marker_size;   /* px (diameter); <= 0 gives 8 px */
  int marker_hollow;    /* nonzero: marker outline only */
} plot_style;

/* ---- Line charts -------------------------------------------------------------------------- */

typedef struct plot_figure plot_figure;

typedef enum plot_legend_pos {
  PLOT_LEGEND_AUTO = 0, /* the inside corner that hides the fewest data points */
  PLOT_LEGEND_TOP_RIGHT,
  PLOT_LEGEND_TOP_LEFT,
  PLOT_LEGEND_BOTTOM_RIGHT,
  PLOT_LEGEND_BOTTOM_LEFT,
  PLOT_LEGEND_NONE
} plot_legend_pos;

/* A figure of rows x cols panels (1..16 each) on an image of width_px x height_px pixels
 * (16..16384). NULL on error (message in doline_errmsg()). */
plot_figure *plot_figure_create(int rows, int cols, int width_px, int height_px);
void plot_figure_destroy(plot_figure *fig);

/* Title above all panels (NULL or "" for none). */
int plot_figure_set_title(plot_figure *fig, const char *title);

/* Base font size in px (6..72); the default scales with the panel size. Titles are larger. */
int plot_figure_set_font_size(plot_figure *fig, double px);

/* Panel (row, col), row 0 at the top. Any string may be NULL (none). */
int plot_panel_set_labels(plot_figure *fig, int row, int col, const char *title,
                          const char *xlabel, const char *ylabel);

/* Fixed axis ranges (lo < hi, finite). Without a call the range follows the finite data with a
 * small margin. plot_panel_auto_range() returns an axis to automatic (axis 'x' or 'y'). */
int plot_panel_set_xrange(plot_figure *fig, int row, int col, double lo, double hi);
int plot_panel_set_yrange(plot_figure *fig, int row, int col, double lo, double hi);
int plot_panel_auto_range(plot_figure *fig, int row, int col, char axis);

/* Logarithmic axes (nonzero = log10 scale). Points <= 0 on a log axis are treated as gaps. */
int plot_panel_set_log(plot_figure *fig, int row, int col, int xlog, int ylog);

/* Grid lines at the ticks (default on) and a darker line at y = 0 and x = 0 when inside the
 * range (default off). */
int plot_panel_set_grid(plot_figure *fig, int row, int col, int on);
int plot_panel_set_zero_line(plot_figure *fig, int row, int col, int on);

/* Legend placement (default PLOT_LEGEND_AUTO; drawn only when some series has a label). */
int plot_panel_set_legend(plot_figure *fig, int row, int col, plot_legend_pos pos);

/* A series of n points (x[i], y[i]), copied. Non-finite points break the line (gaps) and get
 * no marker. label NULL or "": not in the legend. */
int plot_panel_add_series(plot_figure *fig, int row, int col, const double *x, const double *y,
                          size_t n, const char *label, plot_style style);

/* A horizontal (y = value) or vertical (x = value) reference line across the whole panel,
 * e.g. the strain cut-off of paper Fig. 6a. Does not affect automatic ranges. */
int plot_panel_add_hline(plot_figure *fig, int row, int col, double y, const char *label,
                         plot_style style);
int plot_panel_add_vline(plot_figure *fig, int row, int col, double x, const char *label,
                         plot_style style);

/* Where panel (row, col) is drawn, as write_png would draw it now: frame_px = {left, top,
 * right, bottom} of the data area in image pixels, range = {xlo, xhi, ylo, yhi} of its axes
 * (after automatic ranging; log axes report data values). Either pointer may be NULL. */
int plot_panel_frame(const plot_figure *fig, int row, int col, double frame_px[4],
                     double range[4]);

/* Draws the figure and writes it as an RGB PNG. DOLINE_EIO when the file cannot be written. */
int plot_figure_write_png(const plot_figure *fig, const char *path);

/* ---- Particle pictures -------------------------------------------------------------------- */

typedef struct plot_picture plot_picture;

/* A picture of width_px x height_px (16..16384) showing the world window [x0, x1] x [y0, y1]
 * (m, x0 < x1, y0 < y1), mapped with equal aspect (y up) and centred in the space left by the
 * title, axes and colour bar. NULL on error. */
plot_picture *plot_picture_create(int width_px, int height_px, double x0, double y0, double x1,
                                  double y1);
void plot_picture_destroy(plot_picture *pic);

int plot_picture_set_title(plot_picture *pic, const char *title);
int plot_picture_set_font_size(plot_picture *pic, double px);

/* Axes with ticks in world units around the window (default on, labels "x (m)" and "y (m)");
 * on = 0 draws only a thin frame. Labels may be NULL (none). */
int plot_picture_set_axes(plot_picture *pic, int on, const char *xlabel, const char *ylabel);

/* n disks, centres (x[i], y[i]) and radii r[i] (m), coloured by value[i] through cmap over
 * [vmin, vmax]. vmin >= vmax (or either not finite) means automatic: the finite data range, or
 * for PLOT_CMAP_DIVERGING the range [-m, m] with m = max |value| so that zero is white.
 * Non-finite values are drawn grey. The first scalar layer gets a colour bar labelled bar_label
 * (NULL: bar without label). Disks with a non-finite centre or radius, or r <= 0, are skipped.
 * Colours are quantised to 256 levels. Drawing keeps the packing's area fraction: disks below
 * 0.7 px radius become area-weighted pixels, disks below 6 px are rasterised with additive
 * coverage (no background seams between neighbours), larger ones are antialiased arcs;
 * 400 000 disks on a 1400 px image take about half a second. */
/* The q-quantile (0 <= q <= 1, linear between order statistics) of the finite values among
 * v[0..n-1]; NAN when there are none (or out of memory). For a colour range that one runaway
 * value does not flatten: vmax = plot_quantile(v, n, 0.99). */
double plot_quantile(const double *v, size_t n, double q);

int plot_picture_add_disks_scalar(plot_picture *pic, const double *x, const double *y,
                                  const double *r, size_t n, const double *value,
                                  plot_colormap cmap, double vmin, double vmax,
                                  const char *bar_label);

/* n disks coloured by category[i] through palette[category % npalette] (0xRRGGBB values;
 * palette NULL: the default palette, npalette ignored). Negative categories are drawn grey.
 * names (NULL: no legend) holds ncat (1..64) names of categories 0..ncat-1, shown in a legend
 * with colour swatches right of the map (the first layer with names gives the legend). */
int plot_picture_add_disks_category(plot_picture *pic, const double *x, const double *y,
                                    const double *r, size_t n, const int *category,
                                    const unsigned *palette, int npalette,
                                    const char *const *names, int ncat);

/* nseg line segments (m), segment i from (xy[4i], xy[4i+1]) to (xy[4i+2], xy[4i+3]), e.g.
 * broken bonds; color 0xRRGGBB (or PLOT_RGB), width in px (<= 0 gives 1.5 px). */
int plot_picture_add_segments(plot_picture *pic, const double *xy, size_t nseg, unsigned color,
                              double width_px);

/* A polyline through (x[i], y[i]) (m), e.g. a surface profile or cavity outline; non-finite
 * points break it. Style as for series, except that a colour of 0 means black. */
int plot_picture_add_polyline(plot_picture *pic, const double *x, const double *y, size_t n,
                              plot_style style);

/* Image pixel of world point (x, y) m, as write_png would draw it now (the layout depends on
 * the title, axes and colour bar, so ask after adding everything). */
int plot_picture_map(const plot_picture *pic, double x, double y, double *px, double *py);

int plot_picture_write_png(const plot_picture *pic, const char *path);

#ifdef __cplusplus
}
#endif
#endif
