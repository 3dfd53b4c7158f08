/* plot/internal.h: helpers shared by the line charts (figure.c) and the particle pictures
 * (picture.c). Private to libdoline-plot; may use cairo. */
#ifndef DOLINE_PLOT_INTERNAL_H
#define DOLINE_PLOT_INTERNAL_H

#include <cairo.h>
#include <stddef.h>

#include "doline/plot.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Largest image side (cairo's limit is 32767; larger is never a sensible figure). */
#define PLT_MAX_PX 16384
#define PLT_MIN_PX 16

/* ---- colour (color.c) ---- */
void plt_set_rgb(cairo_t *cr, unsigned rgb);
void plt_unpack_rgb(unsigned rgb, double out[3]);
unsigned plt_pack_rgb(const double rgb[3]);

/* ---- strings ---- */
/* Copy of s, or NULL when s is NULL or empty. *err set to 1 on allocation failure. */
char *plt_strdup(const char *s, int *err);
/* Nonzero when s (may be NULL) is well-formed UTF-8; cairo refuses to draw anything else. */
int plt_utf8_valid(const char *s);
/* Replaces *dst (freed) by a copy of s (NULL when s is NULL or empty); s must be UTF-8. On an
 * error *dst is kept; fn names the API function in the message. */
int plt_set_text(char **dst, const char *s, const char *fn);

/* ---- text with ^{sup} and _{sub} markup (text.c) ---- */
typedef struct plt_font {
  double size; /* px */
  int bold;
} plt_font;

/* Width of the rendered string, and the height of its box (font ascent + descent). */
double plt_text_width(cairo_t *cr, plt_font f, const char *s);
double plt_text_height(cairo_t *cr, plt_font f);
/* Draws s with its box anchored at (x, y): ax = 0 left, 0.5 centre, 1 right; ay = 0 top,
 * 0.5 middle, 1 bottom; the box is rotated about the anchor by angle (rad, cairo's sense:
 * positive turns clockwise on screen, so -pi/2 reads bottom to top). */
void plt_text_draw(cairo_t *cr, plt_font f, const char *s, double x, double y, double ax,
                   double ay, double angle);

/* ---- axes (axis.c) ---- */
#define PLT_MAX_TICKS 32
#define PLT_MAX_MINOR 160
typedef struct plt_axis {
  double lo, hi;      /* range in data units */
  int log;            /* log10 scale */
  int nticks;
  double ticks[PLT_MAX_TICKS]; /* data values of major ticks */
  char labels[PLT_MAX_TICKS][64];
  int nminor;
  double minor[PLT_MAX_MINOR]; /* minor ticks (log axes) */
  int exp10;          /* labels are value / 10^exp10 when nonzero: show "×10^{exp10}" */
} plt_axis;

/* Builds ticks and labels for about max_ticks ticks. */
void plt_axis_build(plt_axis *a, double lo, double hi, int log, int max_ticks);
/* Fraction along the axis (0 at lo, 1 at hi); NaN for points not representable (<= 0 on log). */
double plt_axis_frac(const plt_axis *a, double v);
/* Widest label in px. */
double plt_axis_label_width(cairo_t *cr, plt_font f, const plt_axis *a);
/* Builds an axis whose labels fit along length_px: horizontal axes need label widths plus a
 * gap between ticks, vertical ones the label height. */
void plt_axis_fit(cairo_t *cr, plt_font f, plt_axis *a, double lo, double hi, int log,
                  double length_px, int horizontal);
/* "×10^{e}" */
void plt_axis_exp_text(const plt_axis *a, char *buf, size_t n);

/* ---- drawing ---- */
/* Sets line width, dash pattern and colour for a style (colour rgb already resolved). */
void plt_apply_line(cairo_t *cr, plot_line line, double width);
/* A marker of diameter size at (x, y) in colour (current source). */
void plt_draw_marker(cairo_t *cr, plot_marker m, double x, double y, double size, int hollow,
                     double line_width);
/* Clips segment a-b to [x0,x1]x[y0,y1] in place; returns 0 when nothing is inside. */
int plt_clip_segment(double x0, double y0, double x1, double y1, double *ax, double *ay,
                     double *bx, double *by);

/* Maps a data point (x, y) to pixels (*px, *py); ctx is the caller's geometry. */
typedef void (*plt_map_fn)(const void *ctx, double x, double y, double *px, double *py);
/* Adds to the current path the polyline through the n points (x[i], y[i]) mapped by map,
 * broken at non-finite or unmappable points, each segment clipped to [x0,x1]x[y0,y1] in double
 * precision first (cairo's fixed-point coordinates overflow far outside the image). The caller
 * strokes. */
void plt_path_polyline(cairo_t *cr, const double *x, const double *y, size_t n, plt_map_fn map,
                       const void *ctx, double x0, double y0, double x1, double y1);

/* ---- output (png.c) ---- */
/* Writes surface to path; DOLINE_EIO with the reason on failure. */
int plt_write_png(cairo_surface_t *s, const char *path);
/* A cairo context on a 1x1 scratch surface for text measurement; NULL when out of memory. */
cairo_t *plt_scratch_context(void);
/* Maps cairo status to a doline error. */
int plt_cairo_error(cairo_status_t st, const char *what);

#endif
