/* plot/figure.c: line charts in a grid of panels (paper Figs. 5, 6, 7, 14).
 *
 * Retained mode: series are copied on add; layout and drawing happen in write_png (and in
 * plot_panel_frame, which runs the same layout on a scratch surface so tests and callers can
 * find where a data point lands). Margins are the maximum over all panels, so every frame in
 * the grid has the same size and the panels line up. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

typedef enum ser_kind { SER_DATA, SER_HLINE, SER_VLINE } ser_kind;

typedef struct series {
  ser_kind kind;
  double *x, *y; /* SER_DATA: n points */
  size_t n;
  double value; /* SER_HLINE / SER_VLINE position */
  char *label;
  plot_style style;
  unsigned rgb; /* resolved 0xRRGGBB */
} series;

typedef struct panel {
  char *title, *xlabel, *ylabel;
  int fixed[2];  /* x, y */
  double lo[2], hi[2];
  int log[2];
  int grid, zero;
  plot_legend_pos legend;
  series *ser;
  size_t nser, cap;
  int next_color;
} panel;

struct plot_figure {
  int rows, cols, w, h;
  double font; /* px, 0 = automatic */
  char *title;
  panel *p;
};

/* Geometry of one panel as drawn. */
typedef struct geom {
  double l, t, r, b; /* data area in px */
  double top;        /* top margin of the cell (the same in every panel) */
  plt_axis ax, ay;
} geom;

typedef struct fonts {
  double fs;
  plt_font tick, label, title, legend, figtitle;
  double h_tick, h_label, h_title, h_legend, h_figtitle;
  double ticklen;
} fonts;

/* ---- creation and setters ---------------------------------------------------------------- */

plot_figure *plot_figure_create(int rows, int cols, int width_px, int height_px)
{
  if (rows < 1 || rows > 16 || cols < 1 || cols > 16) {
    doline_error(DOLINE_EINVAL, "figure grid %d x %d: rows and cols must be 1..16", rows, cols);
    return NULL;
  }
  if (width_px < PLT_MIN_PX || width_px > PLT_MAX_PX || height_px < PLT_MIN_PX ||
      height_px > PLT_MAX_PX) {
    doline_error(DOLINE_EINVAL, "figure size %d x %d px: each side must be %d..%d", width_px,
                 height_px, PLT_MIN_PX, PLT_MAX_PX);
    return NULL;
  }
  plot_figure *fig = calloc(1, sizeof *fig);
  if (fig)
    fig->p = calloc((size_t)rows * cols, sizeof *fig->p);
  if (!fig || !fig->p) {
    free(fig);
    doline_error(DOLINE_ENOMEM, "plot_figure_create: out of memory");
    return NULL;
  }
  fig->rows = rows;
  fig->cols = cols;
  fig->w = width_px;
  fig->h = height_px;
  for (int i = 0; i < rows * cols; i++) {
    fig->p[i].grid = 1;
    fig->p[i].legend = PLOT_LEGEND_AUTO;
  }
  return fig;
}

void plot_figure_destroy(plot_figure *fig)
{
  if (!fig)
    return;
  for (int i = 0; i < fig->rows * fig->cols; i++) {
    panel *p = &fig->p[i];
    free(p->title);
    free(p->xlabel);
    free(p->ylabel);
    for (size_t k = 0; k < p->nser; k++) {
      free(p->ser[k].x);
      free(p->ser[k].y);
      free(p->ser[k].label);
    }
    free(p->ser);
  }
  free(fig->p);
  free(fig->title);
  free(fig);
}

static int get_panel(const plot_figure *fig, int row, int col, const char *fn, panel **out)
{
  if (!fig)
    return doline_error(DOLINE_EINVAL, "%s: figure is NULL", fn);
  if (row < 0 || row >= fig->rows || col < 0 || col >= fig->cols)
    return doline_error(DOLINE_EINVAL, "%s: panel (%d, %d) outside the %d x %d grid", fn, row,
                        col, fig->rows, fig->cols);
  *out = &fig->p[row * fig->cols + col];
  return DOLINE_OK;
}

/* Replaces *dst with a copy of s. */
int plot_figure_set_title(plot_figure *fig, const char *title)
{
  if (!fig)
    return doline_error(DOLINE_EINVAL, "plot_figure_set_title: figure is NULL");
  return plt_set_text(&fig->title, title, "plot_figure_set_title");
}

int plot_figure_set_font_size(plot_figure *fig, double px)
{
  if (!fig)
    return doline_error(DOLINE_EINVAL, "plot_figure_set_font_size: figure is NULL");
  if (!(px >= 6.0 && px <= 72.0))
    return doline_error(DOLINE_ERANGE, "font size %g px must be 6..72", px);
  fig->font = px;
  return DOLINE_OK;
}

int plot_panel_set_labels(plot_figure *fig, int row, int col, const char *title,
                          const char *xlabel, const char *ylabel)
{
  panel *p = NULL;
  int st = get_panel(fig, row, col, "plot_panel_set_labels", &p);
  if (st)
    return st;
  if ((st = plt_set_text(&p->title, title, "plot_panel_set_labels")) ||
      (st = plt_set_text(&p->xlabel, xlabel, "plot_panel_set_labels")) ||
      (st = plt_set_text(&p->ylabel, ylabel, "plot_panel_set_labels")))
    return st;
  return DOLINE_OK;
}

static int set_range(plot_figure *fig, int row, int col, int axis, double lo, double hi,
                     const char *fn)
{
  panel *p = NULL;
  int st = get_panel(fig, row, col, fn, &p);
  if (st)
    return st;
  if (!isfinite(lo) || !isfinite(hi) || !(lo < hi) || !isfinite(hi - lo))
    return doline_error(DOLINE_EINVAL, "%s: range [%g, %g] must be finite with lo < hi", fn, lo,
                        hi);
  p->fixed[axis] = 1;
  p->lo[axis] = lo;
  p->hi[axis] = hi;
  return DOLINE_OK;
}

int plot_panel_set_xrange(plot_figure *fig, int row, int col, double lo, double hi)
{
  return set_range(fig, row, col, 0, lo, hi, "plot_panel_set_xrange");
}

int plot_panel_set_yrange(plot_figure *fig, int row, int col, double lo, double hi)
{
  return set_range(fig, row, col, 1, lo, hi, "plot_panel_set_yrange");
}

int plot_panel_auto_range(plot_figure *fig, int row, int col, char axis)
{
  panel *p = NULL;
  int st = get_panel(fig, row, col, "plot_panel_auto_range", &p);
  if (st)
    return st;
  if (axis != 'x' && axis != 'y')
    return doline_error(DOLINE_EINVAL, "plot_panel_auto_range: axis '%c' is not 'x' or 'y'",
                        axis);
  p->fixed[axis == 'y'] = 0;
  return DOLINE_OK;
}

int plot_panel_set_log(plot_figure *fig, int row, int col, int xlog, int ylog)
{
  panel *p = NULL;
  int st = get_panel(fig, row, col, "plot_panel_set_log", &p);
  if (st)
    return st;
  p->log[0] = xlog != 0;
  p->log[1] = ylog != 0;
  return DOLINE_OK;
}

int plot_panel_set_grid(plot_figure *fig, int row, int col, int on)
{
  panel *p = NULL;
  int st = get_panel(fig, row, col, "plot_panel_set_grid", &p);
  if (st)
    return st;
  p->grid = on != 0;
  return DOLINE_OK;
}

int plot_panel_set_zero_line(plot_figure *fig, int row, int col, int on)
{
  panel *p = NULL;
  int st = get_panel(fig, row, col, "plot_panel_set_zero_line", &p);
  if (st)
    return st;
  p->zero = on != 0;
  return DOLINE_OK;
}

int plot_panel_set_legend(plot_figure *fig, int row, int col, plot_legend_pos pos)
{
  panel *p = NULL;
  int st = get_panel(fig, row, col, "plot_panel_set_legend", &p);
  if (st)
    return st;
  if ((int)pos < PLOT_LEGEND_AUTO || pos > PLOT_LEGEND_NONE)
    return doline_error(DOLINE_EINVAL, "plot_panel_set_legend: unknown position %d", (int)pos);
  p->legend = pos;
  return DOLINE_OK;
}

static int check_style(plot_style s, const char *fn)
{
  if ((int)s.line < PLOT_LINE_SOLID || s.line > PLOT_LINE_NONE)
    return doline_error(DOLINE_EINVAL, "%s: unknown line style %d", fn, (int)s.line);
  if ((int)s.marker < PLOT_MARKER_NONE || s.marker > PLOT_MARKER_PLUS)
    return doline_error(DOLINE_EINVAL, "%s: unknown marker %d", fn, (int)s.marker);
  if (isnan(s.line_width) || isnan(s.marker_size) || s.line_width > 100 || s.marker_size > 200)
    return doline_error(DOLINE_EINVAL, "%s: line width %g px / marker size %g px out of range",
                        fn, s.line_width, s.marker_size);
  return DOLINE_OK;
}

/* Appends a series slot, resolving its colour; the caller fills the data. */
static int push_series(panel *p, const char *label, plot_style style, const char *fn,
                       series **out)
{
  int st = check_style(style, fn);
  if (st)
    return st;
  if (!plt_utf8_valid(label))
    return doline_error(DOLINE_EINVAL, "%s: label is not valid UTF-8", fn);
  if (p->nser == p->cap) {
    size_t nc = p->cap ? 2 * p->cap : 8;
    series *ns = realloc(p->ser, nc * sizeof *ns);
    if (!ns)
      return doline_error(DOLINE_ENOMEM, "%s: out of memory", fn);
    p->ser = ns;
    p->cap = nc;
  }
  series *s = &p->ser[p->nser];
  memset(s, 0, sizeof *s);
  int err = 0;
  s->label = plt_strdup(label, &err);
  if (err)
    return doline_error(DOLINE_ENOMEM, "%s: out of memory", fn);
  if (style.line == PLOT_LINE_NONE && style.marker == PLOT_MARKER_NONE)
    style.marker = PLOT_MARKER_CIRCLE;
  if (!(style.line_width > 0))
    style.line_width = 2.0;
  if (!(style.marker_size > 0))
    style.marker_size = 8.0;
  s->style = style;
  s->rgb = (style.color & PLOT_COLOR_SET) ? (style.color & 0xFFFFFFu)
                                          : (plot_palette_color(p->next_color++) & 0xFFFFFFu);
  *out = s;
  return DOLINE_OK;
}

int plot_panel_add_series(plot_figure *fig, int row, int col, const double *x, const double *y,
                          size_t n, const char *label, plot_style style)
{
  const char *fn = "plot_panel_add_series";
  panel *p = NULL;
  int st = get_panel(fig, row, col, fn, &p);
  if (st)
    return st;
  if (n > 0 && (!x || !y))
    return doline_error(DOLINE_EINVAL, "%s: x or y is NULL for %zu points", fn, n);
  if (n > ((size_t)1 << 40))
    return doline_error(DOLINE_EINVAL, "%s: %zu points is too many", fn, n);
  double *cx = NULL, *cy = NULL;
  if (n > 0) {
    cx = malloc(n * sizeof *cx);
    cy = malloc(n * sizeof *cy);
    if (!cx || !cy) {
      free(cx);
      free(cy);
      return doline_error(DOLINE_ENOMEM, "%s: out of memory for %zu points", fn, n);
    }
    memcpy(cx, x, n * sizeof *cx);
    memcpy(cy, y, n * sizeof *cy);
  }
  series *s = NULL;
  if ((st = push_series(p, label, style, fn, &s))) {
    free(cx);
    free(cy);
    return st;
  }
  s->kind = SER_DATA;
  s->x = cx;
  s->y = cy;
  s->n = n;
  p->nser++;
  return DOLINE_OK;
}

static int add_refline(plot_figure *fig, int row, int col, ser_kind kind, double v,
                       const char *label, plot_style style, const char *fn)
{
  panel *p = NULL;
  int st = get_panel(fig, row, col, fn, &p);
  if (st)
    return st;
  if (!isfinite(v))
    return doline_error(DOLINE_EINVAL, "%s: position %g is not finite", fn, v);
  series *s = NULL;
  if ((st = push_series(p, label, style, fn, &s)))
    return st;
  s->kind = kind;
  s->value = v;
  p->nser++;
  return DOLINE_OK;
}

int plot_panel_add_hline(plot_figure *fig, int row, int col, double y, const char *label,
                         plot_style style)
{
  return add_refline(fig, row, col, SER_HLINE, y, label, style, "plot_panel_add_hline");
}

int plot_panel_add_vline(plot_figure *fig, int row, int col, double x, const char *label,
                         plot_style style)
{
  return add_refline(fig, row, col, SER_VLINE, x, label, style, "plot_panel_add_vline");
}

/* ---- layout ------------------------------------------------------------------------------ */

static int usable(double v, int log) { return isfinite(v) && (!log || v > 0.0); }

/* Automatic or fixed range of one axis. With the other axis fixed, only points inside it count,
 * so zooming on x rescales y to what is visible. */
static void panel_range(const panel *p, int axis, double *lo, double *hi)
{
  if (p->fixed[axis]) {
    *lo = p->lo[axis];
    *hi = p->hi[axis];
    if (p->log[axis] && !(*lo > 0.0)) { /* a log axis needs a positive range */
      *lo = *hi > 0.0 ? *hi * 1e-3 : 1.0;
      *hi = *hi > 0.0 ? *hi : 10.0;
    }
    return;
  }
  int lg = p->log[axis], other = 1 - axis;
  double mn = INFINITY, mx = -INFINITY;
  int markers = 0;
  for (size_t k = 0; k < p->nser; k++) {
    const series *s = &p->ser[k];
    if (s->kind != SER_DATA)
      continue;
    if (s->style.marker != PLOT_MARKER_NONE)
      markers = 1;
    const double *v = axis ? s->y : s->x, *w = axis ? s->x : s->y;
    for (size_t i = 0; i < s->n; i++) {
      if (!usable(v[i], lg) || !usable(w[i], p->log[other]))
        continue;
      if (p->fixed[other] && (w[i] < p->lo[other] || w[i] > p->hi[other]))
        continue;
      mn = fmin(mn, v[i]);
      mx = fmax(mx, v[i]);
    }
  }
  if (!(mn <= mx)) {
    *lo = lg ? 1.0 : 0.0;
    *hi = lg ? 10.0 : 1.0;
    return;
  }
  /* Lines span the x range exactly; y and scattered markers get a margin. */
  double pad = (axis == 1 || markers) ? 0.05 : 0.0;
  if (lg) {
    double a = log10(mn), b = log10(mx);
    if (b - a < 1e-9) {
      a -= 0.5;
      b += 0.5;
    }
    double d = pad * (b - a);
    *lo = pow(10.0, a - d);
    *hi = pow(10.0, b + d);
    return;
  }
  if (mx - mn <= 1e-12 * fmax(fabs(mn), fabs(mx))) {
    double d = mn == 0.0 ? 1.0 : 0.1 * fabs(mn);
    mn -= d;
    mx += d;
  } else {
    double d = pad * (mx - mn);
    mn -= d;
    mx += d;
  }
  if (!isfinite(mn) || !isfinite(mx)) { /* data near DBL_MAX */
    mn = -1e300;
    mx = 1e300;
  }
  *lo = mn;
  *hi = mx;
}

static void make_fonts(cairo_t *cr, const plot_figure *fig, fonts *f)
{
  double cw = (double)fig->w / fig->cols, ch = (double)fig->h / fig->rows;
  double fs = fig->font > 0 ? fig->font : 0.03 * sqrt(cw * ch);
  if (fig->font <= 0)
    fs = fmin(20.0, fmax(10.0, fs));
  f->fs = fs;
  f->tick = (plt_font){fs, 0};
  f->label = (plt_font){1.05 * fs, 0};
  f->title = (plt_font){1.15 * fs, 1};
  f->legend = (plt_font){0.9 * fs, 0};
  f->figtitle = (plt_font){1.35 * fs, 1};
  f->h_tick = plt_text_height(cr, f->tick);
  f->h_label = plt_text_height(cr, f->label);
  f->h_title = plt_text_height(cr, f->title);
  f->h_legend = plt_text_height(cr, f->legend);
  f->h_figtitle = plt_text_height(cr, f->figtitle);
  f->ticklen = 0.35 * fs;
}

static double grid_top(const plot_figure *fig, const fonts *f)
{
  return fig->title ? 0.5 * f->fs + f->h_figtitle + 0.2 * f->fs : 0.0;
}

/* Lays out every panel: uniform margins, frames rounded to whole pixels, fitted ticks. */
static void layout(cairo_t *cr, const plot_figure *fig, const fonts *f, geom *g)
{
  int np = fig->rows * fig->cols;
  double top0 = grid_top(fig, f);
  double cw = (double)fig->w / fig->cols, ch = (fig->h - top0) / fig->rows;
  double fs = f->fs;
  double fw = 0.75 * cw, fh = 0.75 * ch; /* first guess of the frame size */
  double L = 0, R = 0, T = 0, B = 0;
  for (int it = 0; it < 3; it++) {
    L = R = T = B = 0.0;
    for (int i = 0; i < np; i++) {
      const panel *p = &fig->p[i];
      double xlo, xhi, ylo, yhi;
      panel_range(p, 0, &xlo, &xhi);
      panel_range(p, 1, &ylo, &yhi);
      plt_axis_fit(cr, f->tick, &g[i].ax, xlo, xhi, p->log[0], fw, 1);
      plt_axis_fit(cr, f->tick, &g[i].ay, ylo, yhi, p->log[1], fh, 0);
      double top = 0.6 * fs;
      if (p->title)
        top += f->h_title + 0.3 * fs;
      if (g[i].ay.exp10)
        top += f->h_tick + 0.1 * fs;
      double bottom = f->ticklen + 0.2 * fs + f->h_tick + 0.5 * fs;
      if (p->xlabel || g[i].ax.exp10)
        bottom += 0.2 * fs + f->h_label;
      double left = 0.5 * fs + f->ticklen + 0.3 * fs + plt_axis_label_width(cr, f->tick, &g[i].ay);
      if (p->ylabel)
        left += f->h_label + 0.35 * fs;
      double right = fmax(1.0 * fs, 0.5 * plt_axis_label_width(cr, f->tick, &g[i].ax) + 0.4 * fs);
      L = fmax(L, left);
      R = fmax(R, right);
      T = fmax(T, top);
      B = fmax(B, bottom);
    }
    fw = fmax(8.0, cw - L - R);
    fh = fmax(8.0, ch - T - B);
  }
  for (int i = 0; i < np; i++) {
    int row = i / fig->cols, col = i % fig->cols;
    double x0 = col * cw, y0 = top0 + row * ch;
    g[i].l = round(x0 + L);
    g[i].t = round(y0 + T);
    g[i].top = T;
    g[i].r = g[i].l + fmax(8.0, round(cw - L - R)); /* same whole-pixel size everywhere */
    g[i].b = g[i].t + fmax(8.0, round(ch - T - B));
    const panel *p = &fig->p[i];
    double xlo, xhi, ylo, yhi;
    panel_range(p, 0, &xlo, &xhi);
    panel_range(p, 1, &ylo, &yhi);
    plt_axis_fit(cr, f->tick, &g[i].ax, xlo, xhi, p->log[0], g[i].r - g[i].l, 1);
    plt_axis_fit(cr, f->tick, &g[i].ay, ylo, yhi, p->log[1], g[i].b - g[i].t, 0);
  }
}

static double map_x(const geom *g, double x) { return g->l + plt_axis_frac(&g->ax, x) * (g->r - g->l); }
static double map_y(const geom *g, double y) { return g->b - plt_axis_frac(&g->ay, y) * (g->b - g->t); }

/* Runs the layout on a scratch context; g must hold rows*cols geoms. */
static int compute_layout(cairo_t *cr, const plot_figure *fig, fonts *f, geom *g)
{
  make_fonts(cr, fig, f);
  layout(cr, fig, f, g);
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
    return plt_cairo_error(cairo_status(cr), "figure layout");
  return DOLINE_OK;
}

int plot_panel_frame(const plot_figure *fig, int row, int col, double frame_px[4],
                     double range[4])
{
  panel *p = NULL;
  int st = get_panel(fig, row, col, "plot_panel_frame", &p);
  if (st)
    return st;
  int np = fig->rows * fig->cols;
  geom *g = calloc((size_t)np, sizeof *g);
  cairo_t *cr = plt_scratch_context();
  if (!g || !cr) {
    free(g);
    if (cr)
      cairo_destroy(cr);
    return doline_error(DOLINE_ENOMEM, "plot_panel_frame: out of memory");
  }
  fonts f;
  st = compute_layout(cr, fig, &f, g);
  if (!st) {
    const geom *q = &g[row * fig->cols + col];
    if (frame_px) {
      frame_px[0] = q->l;
      frame_px[1] = q->t;
      frame_px[2] = q->r;
      frame_px[3] = q->b;
    }
    if (range) {
      range[0] = q->ax.lo;
      range[1] = q->ax.hi;
      range[2] = q->ay.lo;
      range[3] = q->ay.hi;
    }
  }
  cairo_destroy(cr);
  free(g);
  return st;
}

/* ---- drawing ----------------------------------------------------------------------------- */

static void map_series(const void *ctx, double x, double y, double *px, double *py)
{
  const geom *g = ctx;
  *px = map_x(g, x);
  *py = map_y(g, y);
}

/* Strokes the polyline of a series (gaps at non-finite points, clipped in double precision). */
static void stroke_series(cairo_t *cr, const geom *g, const series *s)
{
  cairo_new_path(cr);
  plt_path_polyline(cr, s->x, s->y, s->n, map_series, g, g->l - 4, g->t - 4, g->r + 4, g->b + 4);
  cairo_stroke(cr);
}

static void draw_markers(cairo_t *cr, const geom *g, const series *s)
{
  double m = s->style.marker_size;
  for (size_t i = 0; i < s->n; i++) {
    double x = map_x(g, s->x[i]), y = map_y(g, s->y[i]);
    if (!isfinite(x) || !isfinite(y) || x < g->l - m || x > g->r + m || y < g->t - m ||
        y > g->b + m)
      continue;
    plt_draw_marker(cr, s->style.marker, x, y, m, s->style.marker_hollow, s->style.line_width);
  }
}

static void draw_series(cairo_t *cr, const geom *g, const series *s)
{
  plt_set_rgb(cr, s->rgb);
  plt_apply_line(cr, s->style.line, s->style.line_width);
  if (s->kind == SER_HLINE || s->kind == SER_VLINE) {
    double v = s->kind == SER_HLINE ? map_y(g, s->value) : map_x(g, s->value);
    if (!isfinite(v))
      return;
    cairo_new_path(cr);
    if (s->kind == SER_HLINE) {
      cairo_move_to(cr, g->l, v);
      cairo_line_to(cr, g->r, v);
    } else {
      cairo_move_to(cr, v, g->t);
      cairo_line_to(cr, v, g->b);
    }
    cairo_stroke(cr);
    return;
  }
  if (s->style.line != PLOT_LINE_NONE)
    stroke_series(cr, g, s);
  if (s->style.marker != PLOT_MARKER_NONE)
    draw_markers(cr, g, s);
}

/* Number of data samples of panel p inside box (x0, y0, x1, y1) px: the legend goes where it
 * hides the least. Lines are sampled every few pixels so sparse polylines count too. */
static double covered(const geom *g, const panel *p, double x0, double y0, double x1, double y1)
{
  double cnt = 0;
  for (size_t k = 0; k < p->nser; k++) {
    const series *s = &p->ser[k];
    if (s->kind == SER_HLINE || s->kind == SER_VLINE) {
      double v = s->kind == SER_HLINE ? map_y(g, s->value) : map_x(g, s->value);
      if ((s->kind == SER_HLINE && v >= y0 && v <= y1) || (s->kind == SER_VLINE && v >= x0 && v <= x1))
        cnt += 20;
      continue;
    }
    for (size_t i = 0; i < s->n; i++) {
      double ax = map_x(g, s->x[i]), ay = map_y(g, s->y[i]);
      if (!isfinite(ax) || !isfinite(ay))
        continue;
      if (ax >= x0 && ax <= x1 && ay >= y0 && ay <= y1)
        cnt += 1;
      if (s->style.line == PLOT_LINE_NONE || i + 1 >= s->n)
        continue;
      double bx = map_x(g, s->x[i + 1]), by = map_y(g, s->y[i + 1]);
      if (!isfinite(bx) || !isfinite(by))
        continue;
      if (!plt_clip_segment(x0, y0, x1, y1, &ax, &ay, &bx, &by))
        continue;
      cnt += hypot(bx - ax, by - ay) / 4.0;
    }
  }
  return cnt;
}

static void draw_legend(cairo_t *cr, const fonts *f, const geom *g, const panel *p)
{
  if (p->legend == PLOT_LEGEND_NONE)
    return;
  int n = 0;
  double tw = 0;
  for (size_t k = 0; k < p->nser; k++)
    if (p->ser[k].label) {
      n++;
      tw = fmax(tw, plt_text_width(cr, f->legend, p->ser[k].label));
    }
  if (n == 0)
    return;
  double fs = f->fs, pad = 0.45 * fs, sample = 2.2 * fs, rowh = 1.25 * f->h_legend;
  double bw = pad + sample + 0.45 * fs + tw + pad, bh = 2 * pad + n * rowh - 0.25 * f->h_legend;
  double inset = 0.5 * fs;
  double cand[4][2] = {{g->r - inset - bw, g->t + inset},
                       {g->l + inset, g->t + inset},
                       {g->r - inset - bw, g->b - inset - bh},
                       {g->l + inset, g->b - inset - bh}};
  int pick = 0;
  if (p->legend == PLOT_LEGEND_AUTO) {
    double best = INFINITY;
    for (int c = 0; c < 4; c++) {
      double v = covered(g, p, cand[c][0], cand[c][1], cand[c][0] + bw, cand[c][1] + bh);
      if (v < best - 0.5) {
        best = v;
        pick = c;
      }
    }
  } else {
    pick = (int)p->legend - (int)PLOT_LEGEND_TOP_RIGHT;
  }
  double x = round(cand[pick][0]) + 0.5, y = round(cand[pick][1]) + 0.5;
  cairo_save(cr);
  cairo_rectangle(cr, x, y, round(bw), round(bh));
  cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_stroke(cr);
  double yy = y + pad + 0.5 * f->h_legend;
  for (size_t k = 0; k < p->nser; k++) {
    const series *s = &p->ser[k];
    if (!s->label)
      continue;
    plt_set_rgb(cr, s->rgb);
    if (s->style.line != PLOT_LINE_NONE) {
      plt_apply_line(cr, s->style.line, s->style.line_width);
      cairo_new_path(cr);
      cairo_move_to(cr, x + pad, yy);
      cairo_line_to(cr, x + pad + sample, yy);
      cairo_stroke(cr);
    }
    if (s->kind == SER_DATA && s->style.marker != PLOT_MARKER_NONE)
      plt_draw_marker(cr, s->style.marker, x + pad + 0.5 * sample, yy, s->style.marker_size,
                      s->style.marker_hollow, s->style.line_width);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    plt_text_draw(cr, f->legend, s->label, x + pad + sample + 0.45 * fs, yy, 0.0, 0.5, 0.0);
    yy += rowh;
  }
  cairo_restore(cr);
}

static void draw_panel(cairo_t *cr, const fonts *f, const geom *g, const panel *p)
{
  double fs = f->fs;
  double l = g->l, t = g->t, r = g->r, b = g->b;
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_set_line_width(cr, 1.0);
  /* Grid at the major ticks, pixel-aligned so it stays one crisp pixel wide. */
  if (p->grid) {
    cairo_set_source_rgb(cr, 0.89, 0.89, 0.89);
    for (int i = 0; i < g->ax.nticks; i++) {
      double x = floor(map_x(g, g->ax.ticks[i])) + 0.5;
      cairo_move_to(cr, x, t);
      cairo_line_to(cr, x, b);
    }
    for (int i = 0; i < g->ay.nticks; i++) {
      double y = floor(map_y(g, g->ay.ticks[i])) + 0.5;
      cairo_move_to(cr, l, y);
      cairo_line_to(cr, r, y);
    }
    cairo_stroke(cr);
  }
  if (p->zero) {
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
    if (!g->ay.log && g->ay.lo < 0 && g->ay.hi > 0) {
      double y = floor(map_y(g, 0.0)) + 0.5;
      cairo_move_to(cr, l, y);
      cairo_line_to(cr, r, y);
    }
    if (!g->ax.log && g->ax.lo < 0 && g->ax.hi > 0) {
      double x = floor(map_x(g, 0.0)) + 0.5;
      cairo_move_to(cr, x, t);
      cairo_line_to(cr, x, b);
    }
    cairo_stroke(cr);
  }
  /* Data, clipped to the frame. */
  cairo_save(cr);
  cairo_rectangle(cr, l, t, r - l, b - t);
  cairo_clip(cr);
  for (size_t k = 0; k < p->nser; k++)
    draw_series(cr, g, &p->ser[k]);
  cairo_restore(cr);
  /* Frame and ticks. */
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_rectangle(cr, l - 0.5, t - 0.5, r - l + 1.0, b - t + 1.0);
  cairo_stroke(cr);
  double tl = f->ticklen;
  for (int i = 0; i < g->ax.nticks; i++) {
    double x = floor(map_x(g, g->ax.ticks[i])) + 0.5;
    cairo_move_to(cr, x, b + 0.5);
    cairo_line_to(cr, x, b + 0.5 + tl);
  }
  for (int i = 0; i < g->ay.nticks; i++) {
    double y = floor(map_y(g, g->ay.ticks[i])) + 0.5;
    cairo_move_to(cr, l - 0.5, y);
    cairo_line_to(cr, l - 0.5 - tl, y);
  }
  for (int i = 0; i < g->ax.nminor; i++) {
    double x = floor(map_x(g, g->ax.minor[i])) + 0.5;
    cairo_move_to(cr, x, b + 0.5);
    cairo_line_to(cr, x, b + 0.5 + 0.55 * tl);
  }
  for (int i = 0; i < g->ay.nminor; i++) {
    double y = floor(map_y(g, g->ay.minor[i])) + 0.5;
    cairo_move_to(cr, l - 0.5, y);
    cairo_line_to(cr, l - 0.5 - 0.55 * tl, y);
  }
  cairo_stroke(cr);
  /* Tick labels. */
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  double ylab_w = plt_axis_label_width(cr, f->tick, &g->ay);
  for (int i = 0; i < g->ax.nticks; i++)
    plt_text_draw(cr, f->tick, g->ax.labels[i], map_x(g, g->ax.ticks[i]), b + tl + 0.2 * fs, 0.5,
                  0.0, 0.0);
  for (int i = 0; i < g->ay.nticks; i++)
    plt_text_draw(cr, f->tick, g->ay.labels[i], l - tl - 0.3 * fs, map_y(g, g->ay.ticks[i]), 1.0,
                  0.5, 0.0);
  char ebuf[64];
  double ybelow = b + tl + 0.2 * fs + f->h_tick + 0.2 * fs;
  if (g->ax.exp10) {
    plt_axis_exp_text(&g->ax, ebuf, sizeof ebuf);
    plt_text_draw(cr, f->tick, ebuf, r, ybelow, 1.0, 0.0, 0.0);
  }
  if (g->ay.exp10) {
    plt_axis_exp_text(&g->ay, ebuf, sizeof ebuf);
    plt_text_draw(cr, f->tick, ebuf, l, t - 0.15 * fs, 0.0, 1.0, 0.0);
  }
  /* Axis labels and title. */
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  if (p->xlabel)
    plt_text_draw(cr, f->label, p->xlabel, 0.5 * (l + r), ybelow, 0.5, 0.0, 0.0);
  if (p->ylabel)
    plt_text_draw(cr, f->label, p->ylabel, l - tl - 0.3 * fs - ylab_w - 0.35 * fs, 0.5 * (t + b),
                  0.5, 1.0, -M_PI / 2);
  /* Titles at the same height in every panel, whether or not a x10^e note sits below. */
  if (p->title)
    plt_text_draw(cr, f->title, p->title, 0.5 * (l + r), t - g->top + 0.6 * fs, 0.5, 0.0, 0.0);
  draw_legend(cr, f, g, p);
}

int plot_figure_write_png(const plot_figure *fig, const char *path)
{
  if (!fig)
    return doline_error(DOLINE_EINVAL, "plot_figure_write_png: figure is NULL");
  if (!path || !path[0])
    return doline_error(DOLINE_EINVAL, "plot_figure_write_png: path is empty");
  int np = fig->rows * fig->cols;
  geom *g = calloc((size_t)np, sizeof *g);
  if (!g)
    return doline_error(DOLINE_ENOMEM, "plot_figure_write_png: out of memory");
  cairo_surface_t *surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, fig->w, fig->h);
  cairo_t *cr = cairo_create(surf);
  int st = DOLINE_OK;
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    st = plt_cairo_error(cairo_status(cr), "plot_figure_write_png");
    goto done;
  }
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  fonts f;
  if ((st = compute_layout(cr, fig, &f, g)))
    goto done;
  for (int i = 0; i < np; i++)
    draw_panel(cr, &f, &g[i], &fig->p[i]);
  if (fig->title) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    plt_text_draw(cr, f.figtitle, fig->title, 0.5 * fig->w, 0.5 * f.fs, 0.5, 0.0, 0.0);
  }
  cairo_surface_flush(surf);
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    st = plt_cairo_error(cairo_status(cr), "plot_figure_write_png");
    goto done;
  }
  st = plt_write_png(surf, path);
done:
  cairo_destroy(cr);
  cairo_surface_destroy(surf);
  free(g);
  return st;
}
