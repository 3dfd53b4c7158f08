/* plot/draw.c: line patterns, markers, segment clipping, PNG output and small utilities. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

char *plt_strdup(const char *s, int *err)
{
  if (!s || !s[0])
    return NULL;
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (!d) {
    *err = 1;
    return NULL;
  }
  memcpy(d, s, n);
  return d;
}

int plt_set_text(char **dst, const char *s, const char *fn)
{
  if (!plt_utf8_valid(s))
    return doline_error(DOLINE_EINVAL, "%s: text is not valid UTF-8", fn);
  int err = 0;
  char *d = plt_strdup(s, &err);
  if (err)
    return doline_error(DOLINE_ENOMEM, "%s: out of memory", fn);
  free(*dst);
  *dst = d;
  return DOLINE_OK;
}

void plt_apply_line(cairo_t *cr, plot_line line, double width)
{
  cairo_set_line_width(cr, width);
  /* Dash lengths scale with the width so thick dashed lines keep their rhythm. */
  double w = fmax(width, 1.0);
  switch (line) {
  case PLOT_LINE_DASHED: {
    double d[2] = {4.0 * w, 2.5 * w};
    cairo_set_dash(cr, d, 2, 0.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    break;
  }
  case PLOT_LINE_DOTTED: {
    double d[2] = {0.0, 2.0 * w};
    cairo_set_dash(cr, d, 2, 0.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    break;
  }
  case PLOT_LINE_DASHDOT: {
    /* Round caps grow each dash by w/2 at both ends, so the gaps must be wide for the dot.
     * The dot is a dash of (almost) zero length: cairo 1.16 skips an exactly zero one here. */
    double d[4] = {4.0 * w, 3.0 * w, 0.01 * w, 3.0 * w};
    cairo_set_dash(cr, d, 4, 0.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    break;
  }
  default:
    cairo_set_dash(cr, NULL, 0, 0.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    break;
  }
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
}

void plt_draw_marker(cairo_t *cr, plot_marker m, double x, double y, double size, int hollow,
                     double line_width)
{
  double r = 0.5 * size;
  cairo_new_path(cr);
  int stroke_only = hollow;
  switch (m) {
  case PLOT_MARKER_SQUARE:
    r *= 0.886; /* same area as the circle */
    cairo_rectangle(cr, x - r, y - r, 2 * r, 2 * r);
    break;
  case PLOT_MARKER_TRIANGLE: {
    double R = r * 1.2;
    cairo_move_to(cr, x, y - R);
    cairo_line_to(cr, x + 0.866 * R, y + 0.5 * R);
    cairo_line_to(cr, x - 0.866 * R, y + 0.5 * R);
    cairo_close_path(cr);
    break;
  }
  case PLOT_MARKER_DIAMOND: {
    double R = r * 1.2;
    cairo_move_to(cr, x, y - R);
    cairo_line_to(cr, x + R, y);
    cairo_line_to(cr, x, y + R);
    cairo_line_to(cr, x - R, y);
    cairo_close_path(cr);
    break;
  }
  case PLOT_MARKER_CROSS:
    cairo_move_to(cr, x - r, y - r);
    cairo_line_to(cr, x + r, y + r);
    cairo_move_to(cr, x - r, y + r);
    cairo_line_to(cr, x + r, y - r);
    stroke_only = 1;
    break;
  case PLOT_MARKER_PLUS:
    cairo_move_to(cr, x - r, y);
    cairo_line_to(cr, x + r, y);
    cairo_move_to(cr, x, y - r);
    cairo_line_to(cr, x, y + r);
    stroke_only = 1;
    break;
  default:
    cairo_arc(cr, x, y, r, 0.0, 2.0 * M_PI);
    break;
  }
  if (stroke_only) {
    cairo_save(cr);
    cairo_set_dash(cr, NULL, 0, 0.0);
    cairo_set_line_width(cr, fmax(1.2, 0.7 * line_width));
    cairo_stroke(cr);
    cairo_restore(cr);
  } else {
    cairo_fill(cr);
  }
}

/* Cohen-Sutherland outcode of (x, y) against the box. */
static int outcode(double x, double y, double x0, double y0, double x1, double y1)
{
  return (x < x0) | ((x > x1) << 1) | ((y < y0) << 2) | ((y > y1) << 3);
}

/* Cohen-Sutherland with the crossing computed from the nearer end, as y = ya + (yb - ya) *
 * ((xe - xa) / (xb - xa)): axis-parallel segments stay exact even with ends at 1e300 px, where
 * Liang-Barsky's p0 + t (p1 - p0) loses every digit to cancellation. */
int plt_clip_segment(double x0, double y0, double x1, double y1, double *ax, double *ay,
                     double *bx, double *by)
{
  double xa = *ax, ya = *ay, xb = *bx, yb = *by;
  int ca = outcode(xa, ya, x0, y0, x1, y1), cb = outcode(xb, yb, x0, y0, x1, y1);
  for (int it = 0; it < 8; it++) {
    if (!(ca | cb)) {
      *ax = xa;
      *ay = ya;
      *bx = xb;
      *by = yb;
      return 1;
    }
    if (ca & cb)
      return 0;
    int c = ca ? ca : cb;
    double x, y;
    if (c & 1) {
      x = x0;
      y = ya + (yb - ya) * ((x0 - xa) / (xb - xa));
    } else if (c & 2) {
      x = x1;
      y = ya + (yb - ya) * ((x1 - xa) / (xb - xa));
    } else if (c & 4) {
      y = y0;
      x = xa + (xb - xa) * ((y0 - ya) / (yb - ya));
    } else {
      y = y1;
      x = xa + (xb - xa) * ((y1 - ya) / (yb - ya));
    }
    if (!isfinite(x) || !isfinite(y))
      return 0;
    if (c == ca) {
      xa = x;
      ya = y;
      ca = outcode(xa, ya, x0, y0, x1, y1);
    } else {
      xb = x;
      yb = y;
      cb = outcode(xb, yb, x0, y0, x1, y1);
    }
  }
  return 0;
}

int plt_cairo_error(cairo_status_t st, const char *what)
{
  if (st == CAIRO_STATUS_NO_MEMORY)
    return doline_error(DOLINE_ENOMEM, "%s: out of memory", what);
  return doline_error(DOLINE_EUNSUP, "%s: cairo: %s", what, cairo_status_to_string(st));
}

cairo_t *plt_scratch_context(void)
{
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1);
  cairo_t *cr = cairo_create(s);
  cairo_surface_destroy(s); /* the context holds its own reference */
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    cairo_destroy(cr);
    return NULL;
  }
  return cr;
}

typedef struct png_sink {
  FILE *f;
  int err; /* errno of the first failed write */
} png_sink;

static cairo_status_t png_write(void *closure, const unsigned char *data, unsigned int len)
{
  png_sink *s = closure;
  if (fwrite(data, 1, len, s->f) != len) {
    s->err = errno ? errno : EIO;
    return CAIRO_STATUS_WRITE_ERROR;
  }
  return CAIRO_STATUS_SUCCESS;
}

int plt_write_png(cairo_surface_t *surf, const char *path)
{
  if (!path || !path[0])
    return doline_error(DOLINE_EINVAL, "PNG path is empty");
  png_sink s = {fopen(path, "wb"), 0};
  if (!s.f)
    return doline_error(DOLINE_EIO, "cannot open %s for writing: %s", path, strerror(errno));
  cairo_status_t st = cairo_surface_write_to_png_stream(surf, png_write, &s);
  int close_failed = fclose(s.f) != 0;
  if (st != CAIRO_STATUS_SUCCESS || close_failed) {
    int e = s.err ? s.err : errno;
    remove(path);
    if (st == CAIRO_STATUS_NO_MEMORY)
      return doline_error(DOLINE_ENOMEM, "writing %s: out of memory", path);
    return doline_error(DOLINE_EIO, "writing %s failed: %s", path,
                        e ? strerror(e) : cairo_status_to_string(st));
  }
  return DOLINE_OK;
}

void plt_path_polyline(cairo_t *cr, const double *x, const double *y, size_t n, plt_map_fn map,
                       const void *ctx, double x0, double y0, double x1, double y1)
{
  int pen = 0;
  double px = 0, py = 0;
  for (size_t i = 1; i < n; i++) {
    double ax, ay, bx, by;
    map(ctx, x[i - 1], y[i - 1], &ax, &ay);
    map(ctx, x[i], y[i], &bx, &by);
    if (!isfinite(ax) || !isfinite(ay) || !isfinite(bx) || !isfinite(by)) {
      pen = 0;
      continue;
    }
    double ex = bx, ey = by;
    if (!plt_clip_segment(x0, y0, x1, y1, &ax, &ay, &bx, &by)) {
      pen = 0;
      continue;
    }
    if (!(pen && ax == px && ay == py))
      cairo_move_to(cr, ax, ay);
    cairo_line_to(cr, bx, by);
    pen = bx == ex && by == ey; /* the segment reached its end: the next one continues it */
    px = bx;
    py = by;
  }
}
