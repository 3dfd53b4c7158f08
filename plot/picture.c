/* plot/picture.c: particle pictures (paper Figs. 8-11): disks in world coordinates coloured by
 * a scalar (with a colour bar) or a category (with an optional legend), and overlays.
 *
 * Speed and fidelity: a full-DEM snapshot has ~400 000 disks of a pixel or two. Disks below
 * 6 px radius are rasterised here into a coverage accumulator (below 0.7 px as squares of the
 * same area, above with a one-pixel antialiased edge) and composited once, which is fast and
 * keeps the packing's true area fraction; larger disks are cairo arcs, grouped by colour (256
 * levels of the colour map, or the palette entries) so that each group is one fill. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

#define CMAP_LEVELS 256
#define TINY_RADIUS_PX 0.7   /* below: area-equivalent squares */
#define SMALL_RADIUS_PX 6.0  /* below: own rasteriser with additive coverage; above: cairo arcs */
#define ACC_PIXELS (1 << 22) /* accumulator strip size (16 bytes a pixel: 64 MB) */
#define NAN_GREY 0xb0b0b0u

typedef enum layer_kind { LAYER_DISKS, LAYER_SEGMENTS, LAYER_POLYLINE } layer_kind;

typedef struct layer {
  layer_kind kind;
  size_t n;
  double *x, *y, *r; /* disks and polyline; segments keep 4n values in x */
  int *bin;          /* disks: colour index into rgb[], nbins = grey */
  unsigned *rgb;     /* disks: colour of each bin */
  int nbins;         /* disks: number of colours + 1 (grey for NaN / negative categories) */
  unsigned color;    /* segments / polyline colour 0xRRGGBB */
  double width;      /* segments: px */
  plot_style style;  /* polyline */
} layer;

struct plot_picture {
  int w, h;
  double x0, y0, x1, y1; /* world window, m */
  double font;
  char *title;
  int axes;
  char *xlabel, *ylabel;
  layer *L;
  size_t nl, cap;
  /* colour bar of the first scalar layer */
  int has_bar;
  plot_colormap cmap;
  double vmin, vmax;
  char *bar_label;
  /* legend of the first category layer with names */
  int ncat;
  char **names;
  unsigned *cat_rgb;
};

typedef struct pic_layout {
  double fs, ticklen;
  plt_font tick, label, title;
  double h_tick, h_label, h_title;
  double mx0, my0, mw, mh, scale; /* map box (px) and px per metre */
  plt_axis ax, ay;
  double bx0, by0, bw, bh; /* colour bar box */
  plt_axis ab;
  double lx0, ly0, lrow; /* legend origin and row height */
} pic_layout;

/* ---- creation ---------------------------------------------------------------------------- */

plot_picture *plot_picture_create(int width_px, int height_px, double x0, double y0, double x1,
                                  double y1)
{
  if (width_px < PLT_MIN_PX || width_px > PLT_MAX_PX || height_px < PLT_MIN_PX ||
      height_px > PLT_MAX_PX) {
    doline_error(DOLINE_EINVAL, "picture size %d x %d px: each side must be %d..%d", width_px,
                 height_px, PLT_MIN_PX, PLT_MAX_PX);
    return NULL;
  }
  if (!isfinite(x0) || !isfinite(x1) || !isfinite(y0) || !isfinite(y1) || !(x0 < x1) ||
      !(y0 < y1) || !isfinite(x1 - x0) || !isfinite(y1 - y0)) {
    doline_error(DOLINE_EINVAL, "picture window [%g, %g] x [%g, %g] m must be finite and non-empty",
                 x0, x1, y0, y1);
    return NULL;
  }
  plot_picture *pic = calloc(1, sizeof *pic);
  if (!pic) {
    doline_error(DOLINE_ENOMEM, "plot_picture_create: out of memory");
    return NULL;
  }
  pic->w = width_px;
  pic->h = height_px;
  pic->x0 = x0;
  pic->y0 = y0;
  pic->x1 = x1;
  pic->y1 = y1;
  pic->axes = 1;
  if (plt_set_text(&pic->xlabel, "x (m)", "plot_picture_create") ||
      plt_set_text(&pic->ylabel, "y (m)", "plot_picture_create")) {
    plot_picture_destroy(pic);
    return NULL;
  }
  return pic;
}

void plot_picture_destroy(plot_picture *pic)
{
  if (!pic)
    return;
  for (size_t i = 0; i < pic->nl; i++) {
    layer *l = &pic->L[i];
    free(l->x);
    free(l->y);
    free(l->r);
    free(l->bin);
    free(l->rgb);
  }
  free(pic->L);
  if (pic->names)
    for (int i = 0; i < pic->ncat; i++)
      free(pic->names[i]);
  free(pic->names);
  free(pic->cat_rgb);
  free(pic->title);
  free(pic->xlabel);
  free(pic->ylabel);
  free(pic->bar_label);
  free(pic);
}

int plot_picture_set_title(plot_picture *pic, const char *title)
{
  if (!pic)
    return doline_error(DOLINE_EINVAL, "plot_picture_set_title: picture is NULL");
  return plt_set_text(&pic->title, title, "plot_picture_set_title");
}

int plot_picture_set_font_size(plot_picture *pic, double px)
{
  if (!pic)
    return doline_error(DOLINE_EINVAL, "plot_picture_set_font_size: picture is NULL");
  if (!(px >= 6.0 && px <= 72.0))
    return doline_error(DOLINE_ERANGE, "font size %g px must be 6..72", px);
  pic->font = px;
  return DOLINE_OK;
}

int plot_picture_set_axes(plot_picture *pic, int on, const char *xlabel, const char *ylabel)
{
  const char *fn = "plot_picture_set_axes";
  if (!pic)
    return doline_error(DOLINE_EINVAL, "%s: picture is NULL", fn);
  int st;
  if ((st = plt_set_text(&pic->xlabel, xlabel, fn)) || (st = plt_set_text(&pic->ylabel, ylabel, fn)))
    return st;
  pic->axes = on != 0;
  return DOLINE_OK;
}

static int push_layer(plot_picture *pic, const char *fn, layer **out)
{
  if (pic->nl == pic->cap) {
    size_t nc = pic->cap ? 2 * pic->cap : 4;
    layer *nl = realloc(pic->L, nc * sizeof *nl);
    if (!nl)
      return doline_error(DOLINE_ENOMEM, "%s: out of memory", fn);
    pic->L = nl;
    pic->cap = nc;
  }
  *out = &pic->L[pic->nl];
  memset(*out, 0, sizeof **out);
  return DOLINE_OK;
}

static void free_layer(layer *l)
{
  free(l->x);
  free(l->y);
  free(l->r);
  free(l->bin);
  free(l->rgb);
  memset(l, 0, sizeof *l);
}

static double *dup_doubles(const double *v, size_t n)
{
  double *d = malloc((n ? n : 1) * sizeof *d);
  if (d && n)
    memcpy(d, v, n * sizeof *d);
  return d;
}

/* Common part of both disk layers: copies centres and radii, allocates bins and colours. */
static int disks_layer(plot_picture *pic, const double *x, const double *y, const double *r,
                       size_t n, int ncolors, const char *fn, layer **out)
{
  if (!pic)
    return doline_error(DOLINE_EINVAL, "%s: picture is NULL", fn);
  if (n > 0 && (!x || !y || !r))
    return doline_error(DOLINE_EINVAL, "%s: x, y or r is NULL for %zu disks", fn, n);
  if (n > (size_t)INT32_MAX)
    return doline_error(DOLINE_EINVAL, "%s: %zu disks is too many", fn, n);
  layer *l = NULL;
  int st = push_layer(pic, fn, &l);
  if (st)
    return st;
  l->kind = LAYER_DISKS;
  l->n = n;
  l->nbins = ncolors + 1;
  l->x = dup_doubles(x, n);
  l->y = dup_doubles(y, n);
  l->r = dup_doubles(r, n);
  l->bin = malloc((n ? n : 1) * sizeof *l->bin);
  l->rgb = malloc((size_t)l->nbins * sizeof *l->rgb);
  if (!l->x || !l->y || !l->r || !l->bin || !l->rgb) {
    free_layer(l);
    return doline_error(DOLINE_ENOMEM, "%s: out of memory for %zu disks", fn, n);
  }
  l->rgb[ncolors] = NAN_GREY;
  *out = l;
  return DOLINE_OK;
}

int plot_picture_add_disks_scalar(plot_picture *pic, const double *x, const double *y,
                                  const double *r, size_t n, const double *value,
                                  plot_colormap cmap, double vmin, double vmax,
                                  const char *bar_label)
{
  const char *fn = "plot_picture_add_disks_scalar";
  if (n > 0 && !value)
    return doline_error(DOLINE_EINVAL, "%s: value is NULL for %zu disks", fn, n);
  if ((int)cmap < PLOT_CMAP_VIRIDIS || cmap > PLOT_CMAP_GREY)
    return doline_error(DOLINE_EINVAL, "%s: unknown colour map %d", fn, (int)cmap);
  if (!(isfinite(vmin) && isfinite(vmax) && vmin < vmax)) {
    double mn = INFINITY, mx = -INFINITY;
    for (size_t i = 0; i < n; i++)
      if (isfinite(value[i])) {
        mn = fmin(mn, value[i]);
        mx = fmax(mx, value[i]);
      }
    if (!(mn <= mx)) {
      mn = 0.0;
      mx = 1.0;
    }
    if (cmap == PLOT_CMAP_DIVERGING) {
      double m = fmax(fabs(mn), fabs(mx));
      mn = -m;
      mx = m;
    }
    if (!(mx > mn)) {
      double d = mn == 0.0 ? 1.0 : 0.1 * fabs(mn);
      mn -= d;
      mx += d;
    }
    vmin = mn;
    vmax = mx;
  }
  layer *l = NULL;
  int st = disks_layer(pic, x, y, r, n, CMAP_LEVELS, fn, &l);
  if (st)
    return st;
  for (int b = 0; b < CMAP_LEVELS; b++) {
    double c[3];
    plot_colormap_rgb(cmap, (b + 0.5) / CMAP_LEVELS, c);
    l->rgb[b] = plt_pack_rgb(c);
  }
  double span = vmax - vmin;
  for (size_t i = 0; i < n; i++) {
    double t = (value[i] - vmin) / span;
    if (isnan(t)) {
      l->bin[i] = CMAP_LEVELS;
      continue;
    }
    int b = (int)floor(fmin(fmax(t, 0.0), 1.0) * CMAP_LEVELS);
    l->bin[i] = b >= CMAP_LEVELS ? CMAP_LEVELS - 1 : b;
  }
  if (!pic->has_bar) {
    if ((st = plt_set_text(&pic->bar_label, bar_label, fn))) {
      free_layer(l);
      return st;
    }
    pic->has_bar = 1;
    pic->cmap = cmap;
    pic->vmin = vmin;
    pic->vmax = vmax;
  }
  pic->nl++;
  return DOLINE_OK;
}

int plot_picture_add_disks_category(plot_picture *pic, const double *x, const double *y,
                                    const double *r, size_t n, const int *category,
                                    const unsigned *palette, int npalette,
                                    const char *const *names, int ncat)
{
  const char *fn = "plot_picture_add_disks_category";
  if (n > 0 && !category)
    return doline_error(DOLINE_EINVAL, "%s: category is NULL for %zu disks", fn, n);
  if (palette && (npalette < 1 || npalette > 4096))
    return doline_error(DOLINE_EINVAL, "%s: palette of %d colours (1..4096)", fn, npalette);
  if (names && (ncat < 1 || ncat > 64))
    return doline_error(DOLINE_EINVAL, "%s: %d category names (1..64)", fn, ncat);
  for (int i = 0; names && i < ncat; i++)
    if (!plt_utf8_valid(names[i]))
      return doline_error(DOLINE_EINVAL, "%s: name %d is not valid UTF-8", fn, i);
  int npal = palette ? npalette : 10;
  layer *l = NULL;
  int st = disks_layer(pic, x, y, r, n, npal, fn, &l);
  if (st)
    return st;
  for (int b = 0; b < npal; b++)
    l->rgb[b] = (palette ? palette[b] : plot_palette_color(b)) & 0xFFFFFFu;
  for (size_t i = 0; i < n; i++)
    l->bin[i] = category[i] < 0 ? npal : category[i] % npal;
  if (names && !pic->names) {
    pic->names = calloc((size_t)ncat, sizeof *pic->names);
    pic->cat_rgb = malloc((size_t)ncat * sizeof *pic->cat_rgb);
    int err = !pic->names || !pic->cat_rgb;
    for (int i = 0; i < ncat && !err; i++) {
      pic->names[i] = plt_strdup(names[i] ? names[i] : "?", &err);
      pic->cat_rgb[i] = l->rgb[i % npal];
    }
    if (err) {
      if (pic->names)
        for (int i = 0; i < ncat; i++)
          free(pic->names[i]);
      free(pic->names);
      free(pic->cat_rgb);
      pic->names = NULL;
      pic->cat_rgb = NULL;
      free_layer(l);
      return doline_error(DOLINE_ENOMEM, "%s: out of memory", fn);
    }
    pic->ncat = ncat;
  }
  pic->nl++;
  return DOLINE_OK;
}

int plot_picture_add_segments(plot_picture *pic, const double *xy, size_t nseg, unsigned color,
                              double width_px)
{
  const char *fn = "plot_picture_add_segments";
  if (!pic)
    return doline_error(DOLINE_EINVAL, "%s: picture is NULL", fn);
  if (nseg > 0 && !xy)
    return doline_error(DOLINE_EINVAL, "%s: xy is NULL for %zu segments", fn, nseg);
  if (nseg > ((size_t)1 << 36) || isnan(width_px) || width_px > 100)
    return doline_error(DOLINE_EINVAL, "%s: %zu segments of width %g px out of range", fn,
                        nseg, width_px);
  layer *l = NULL;
  int st = push_layer(pic, fn, &l);
  if (st)
    return st;
  l->kind = LAYER_SEGMENTS;
  l->n = nseg;
  l->x = dup_doubles(xy, 4 * nseg);
  if (!l->x)
    return doline_error(DOLINE_ENOMEM, "%s: out of memory for %zu segments", fn, nseg);
  l->color = color & 0xFFFFFFu;
  l->width = width_px > 0 ? width_px : 1.5;
  pic->nl++;
  return DOLINE_OK;
}

int plot_picture_add_polyline(plot_picture *pic, const double *x, const double *y, size_t n,
                              plot_style style)
{
  const char *fn = "plot_picture_add_polyline";
  if (!pic)
    return doline_error(DOLINE_EINVAL, "%s: picture is NULL", fn);
  if (n > 0 && (!x || !y))
    return doline_error(DOLINE_EINVAL, "%s: x or y is NULL for %zu points", fn, n);
  if ((int)style.line < PLOT_LINE_SOLID || style.line > PLOT_LINE_NONE ||
      (int)style.marker < PLOT_MARKER_NONE || style.marker > PLOT_MARKER_PLUS ||
      isnan(style.line_width) || style.line_width > 100 || isnan(style.marker_size) ||
      style.marker_size > 200)
    return doline_error(DOLINE_EINVAL, "%s: invalid style", fn);
  layer *l = NULL;
  int st = push_layer(pic, fn, &l);
  if (st)
    return st;
  l->kind = LAYER_POLYLINE;
  l->n = n;
  l->x = dup_doubles(x, n);
  l->y = dup_doubles(y, n);
  if (!l->x || !l->y) {
    free_layer(l);
    return doline_error(DOLINE_ENOMEM, "%s: out of memory for %zu points", fn, n);
  }
  if (!(style.line_width > 0))
    style.line_width = 2.0;
  if (!(style.marker_size > 0))
    style.marker_size = 8.0;
  l->style = style;
  l->color = (style.color & PLOT_COLOR_SET) ? (style.color & 0xFFFFFFu) : 0x000000u;
  pic->nl++;
  return DOLINE_OK;
}

/* ---- layout ------------------------------------------------------------------------------ */

static void pic_layout_compute(cairo_t *cr, const plot_picture *pic, pic_layout *L)
{
  memset(L, 0, sizeof *L);
  double fs = pic->font > 0 ? pic->font : fmin(20.0, fmax(10.0, 0.019 * sqrt((double)pic->w * pic->h)));
  L->fs = fs;
  L->ticklen = 0.35 * fs;
  L->tick = (plt_font){fs, 0};
  L->label = (plt_font){1.05 * fs, 0};
  L->title = (plt_font){1.2 * fs, 1};
  L->h_tick = plt_text_height(cr, L->tick);
  L->h_label = plt_text_height(cr, L->label);
  L->h_title = plt_text_height(cr, L->title);
  double ww = pic->x1 - pic->x0, wh = pic->y1 - pic->y0;

  double top = 0.5 * fs + (pic->title ? L->h_title + 0.5 * fs : 0.0);
  /* Right column: colour bar and/or category legend. */
  double legw = 0, legh = 0;
  L->lrow = 1.4 * L->h_tick;
  if (pic->names) {
    for (int i = 0; i < pic->ncat; i++)
      legw = fmax(legw, plt_text_width(cr, L->tick, pic->names[i]));
    legw += 1.0 * fs + 0.4 * fs;
    legh = pic->ncat * L->lrow;
  }
  double mw = 0.7 * pic->w, mh = 0.7 * pic->h;
  for (int it = 0; it < 3; it++) {
    double barw = 0;
    if (pic->has_bar) {
      double bh = mh - (legh > 0 ? legh + fs : 0);
      plt_axis_fit(cr, L->tick, &L->ab, pic->vmin, pic->vmax, 0, fmax(bh, 20.0), 0);
      barw = 1.1 * fs + L->ticklen + 0.25 * fs + plt_axis_label_width(cr, L->tick, &L->ab);
      if (pic->bar_label)
        barw += 0.4 * fs + L->h_label;
      if (L->ab.exp10)
        barw = fmax(barw, plt_text_width(cr, L->tick, "\xc3\x97" "10^{-00}"));
    }
    double col = fmax(barw, legw);
    double right = (col > 0 ? 1.0 * fs + col + 1.0 * fs : 0.5 * fs);
    double left = 0.5 * fs, bottom = 0.5 * fs;
    if (pic->axes) {
      plt_axis_fit(cr, L->tick, &L->ax, pic->x0, pic->x1, 0, mw, 1);
      plt_axis_fit(cr, L->tick, &L->ay, pic->y0, pic->y1, 0, mh, 0);
      left += L->ticklen + 0.3 * fs + plt_axis_label_width(cr, L->tick, &L->ay);
      if (pic->ylabel)
        left += L->h_label + 0.35 * fs;
      bottom += L->ticklen + 0.2 * fs + L->h_tick;
      if (pic->xlabel)
        bottom += 0.2 * fs + L->h_label;
      if (col == 0)
        right = fmax(right, 0.5 * plt_axis_label_width(cr, L->tick, &L->ax) + 0.3 * fs);
    }
    double aw = fmax(4.0, pic->w - left - right), ah = fmax(4.0, pic->h - top - bottom);
    L->scale = fmin(aw / ww, ah / wh);
    mw = L->scale * ww;
    mh = L->scale * wh;
    L->mx0 = round(left + 0.5 * (aw - mw));
    L->my0 = round(top + 0.5 * (ah - mh));
  }
  L->mw = mw;
  L->mh = mh;
  if (pic->axes) {
    plt_axis_fit(cr, L->tick, &L->ax, pic->x0, pic->x1, 0, mw, 1);
    plt_axis_fit(cr, L->tick, &L->ay, pic->y0, pic->y1, 0, mh, 0);
  }
  double cx = L->mx0 + mw + 1.0 * fs;
  L->lx0 = cx;
  L->ly0 = L->my0;
  L->bx0 = round(cx);
  L->by0 = round(L->my0 + (legh > 0 ? legh + fs : 0.0));
  L->bw = round(1.1 * fs);
  L->bh = round(fmax(20.0, L->my0 + mh - L->by0));
  if (pic->has_bar) {
    plt_axis_fit(cr, L->tick, &L->ab, pic->vmin, pic->vmax, 0, L->bh, 0);
    if (L->ab.exp10) { /* room for the x10^e note above the bar, clear of the legend */
      double d = round(L->h_tick + 0.3 * fs);
      L->by0 += d;
      L->bh = fmax(20.0, L->bh - d);
      plt_axis_fit(cr, L->tick, &L->ab, pic->vmin, pic->vmax, 0, L->bh, 0);
    }
  }
}

static double wx(const pic_layout *L, const plot_picture *pic, double x)
{
  return L->mx0 + (x - pic->x0) * L->scale;
}

static double wy(const pic_layout *L, const plot_picture *pic, double y)
{
  return L->my0 + (pic->y1 - y) * L->scale;
}

int plot_picture_map(const plot_picture *pic, double x, double y, double *px, double *py)
{
  if (!pic)
    return doline_error(DOLINE_EINVAL, "plot_picture_map: picture is NULL");
  cairo_t *cr = plt_scratch_context();
  if (!cr)
    return doline_error(DOLINE_ENOMEM, "plot_picture_map: out of memory");
  pic_layout L;
  pic_layout_compute(cr, pic, &L);
  cairo_destroy(cr);
  if (px)
    *px = wx(&L, pic, x);
  if (py)
    *py = wy(&L, pic, y);
  return DOLINE_OK;
}

/* ---- drawing ----------------------------------------------------------------------------- */

/* Coverage accumulator over a strip of pixel rows [iy0, iy0 + nh) x [ix0, ix0 + nw): 4 floats
 * a pixel (coverage, and r, g, b weighted by coverage). Coverage adds up, which is right for
 * the (nearly) disjoint disks of a packing: blending each disk "over" the previous ones would
 * let the background leak through where neighbours meet (two disks covering half a pixel each
 * would leave 25 % background instead of none), the seams that make dense assemblies look
 * washed out. */
typedef struct accum {
  float *a;
  int ix0, iy0, nw, nh;
  double bx0, by0, bx1, by1; /* clip box in px (the map box within the strip) */
} accum;

static void acc_add(accum *A, int i, int j, double cov, const double rgb[3])
{
  float *q = A->a + 4 * ((size_t)(j - A->iy0) * (size_t)A->nw + (size_t)(i - A->ix0));
  q[0] += (float)cov;
  q[1] += (float)(cov * rgb[0]);
  q[2] += (float)(cov * rgb[1]);
  q[3] += (float)(cov * rgb[2]);
}

/* A disk below TINY_RADIUS_PX as a square of the same area, box-filtered onto the pixels. */
static void splat_square(accum *A, double cx, double cy, double r, const double rgb[3])
{
  double h = 0.5 * sqrt(M_PI) * r;
  double xa = fmax(cx - h, A->bx0), xb = fmin(cx + h, A->bx1);
  double ya = fmax(cy - h, A->by0), yb = fmin(cy + h, A->by1);
  if (!(xa < xb && ya < yb))
    return;
  for (int j = (int)floor(ya); j < yb; j++) {
    double oy = fmin(yb, j + 1.0) - fmax(ya, (double)j);
    for (int i = (int)floor(xa); i < xb && oy > 0; i++) {
      double a = (fmin(xb, i + 1.0) - fmax(xa, (double)i)) * oy;
      if (a > 0)
        acc_add(A, i, j, a, rgb);
    }
  }
}

/* A small disk with a one-pixel linear edge ramp, coverage = clamp(re + 1/2 - d, 0, 1) at the
 * pixel centres. The ramp adds pi/12 px^2 to the area, so the radius is reduced to
 * re = sqrt(r^2 - 1/12) to keep the area pi r^2. Pixels count when their centre is inside the
 * clip box. */
static void raster_disk(accum *A, double cx, double cy, double r, const double rgb[3])
{
  double re = sqrt(r * r - 1.0 / 12.0), ext = re + 0.5;
  int i0 = (int)floor(fmax(cx - ext, A->bx0)), i1 = (int)ceil(fmin(cx + ext, A->bx1));
  int j0 = (int)floor(fmax(cy - ext, A->by0)), j1 = (int)ceil(fmin(cy + ext, A->by1));
  for (int j = j0; j < j1; j++) {
    double yc = j + 0.5;
    if (yc < A->by0 || yc >= A->by1)
      continue;
    double dy = yc - cy;
    for (int i = i0; i < i1; i++) {
      double xc = i + 0.5;
      if (xc < A->bx0 || xc >= A->bx1)
        continue;
      double dx = xc - cx, cov = ext - sqrt(dx * dx + dy * dy);
      if (cov <= 0)
        continue;
      acc_add(A, i, j, cov > 1.0 ? 1.0 : cov, rgb);
    }
  }
}

/* Composites the accumulated coverage over the image: where disks cover less than the whole
 * pixel the old colour shows through the rest; where they overlap, their mean colour. */
static void composite(unsigned char *data, int stride, const accum *A)
{
  for (int j = 0; j < A->nh; j++) {
    uint32_t *row = (uint32_t *)(void *)(data + (size_t)(j + A->iy0) * (size_t)stride);
    for (int i = 0; i < A->nw; i++) {
      const float *q = A->a + 4 * ((size_t)j * A->nw + i);
      double S = q[0];
      if (S <= 0)
        continue;
      uint32_t p = row[i + A->ix0];
      double old[3] = {((p >> 16) & 255) / 255.0, ((p >> 8) & 255) / 255.0, (p & 255) / 255.0};
      unsigned c[3];
      for (int k = 0; k < 3; k++) {
        double v = S <= 1.0 ? q[k + 1] + (1.0 - S) * old[k] : q[k + 1] / S;
        c[k] = (unsigned)lround(255.0 * fmin(1.0, fmax(0.0, v)));
      }
      row[i + A->ix0] = 0xFF000000u | (c[0] << 16) | (c[1] << 8) | c[2];
    }
  }
}

/* Disks below SMALL_RADIUS_PX go through the accumulator, in strips of rows so that its memory
 * stays bounded (ACC_PIXELS) even for the largest images. */
static int draw_small_disks(cairo_surface_t *surf, const plot_picture *pic, const pic_layout *L,
                            const layer *l)
{
  double bx0 = fmax(L->mx0, 0.0), by0 = fmax(L->my0, 0.0);
  double bx1 = fmin(L->mx0 + L->mw, (double)pic->w), by1 = fmin(L->my0 + L->mh, (double)pic->h);
  int ix0 = (int)floor(bx0), iy0 = (int)floor(by0);
  int nw = (int)ceil(bx1) - ix0, nh = (int)ceil(by1) - iy0;
  if (nw <= 0 || nh <= 0)
    return DOLINE_OK;
  int strip = (int)fmin((double)nh, fmax(1.0, (double)ACC_PIXELS / nw));
  float *acc = malloc(4 * (size_t)nw * (size_t)strip * sizeof *acc);
  if (!acc)
    return doline_error(DOLINE_ENOMEM, "drawing %zu disks: out of memory", l->n);
  cairo_surface_flush(surf);
  unsigned char *data = cairo_image_surface_get_data(surf);
  int stride = cairo_image_surface_get_stride(surf);
  if (!data) {
    free(acc);
    return doline_error(DOLINE_EUNSUP, "drawing disks: no pixel access to the image");
  }
  for (int s0 = iy0; s0 < iy0 + nh; s0 += strip) {
    int sh = (int)fmin((double)strip, (double)(iy0 + nh - s0));
    accum A = {acc, ix0, s0, nw, sh, bx0, fmax(by0, (double)s0), bx1, fmin(by1, (double)(s0 + sh))};
    memset(acc, 0, 4 * (size_t)nw * (size_t)sh * sizeof *acc);
    for (size_t i = 0; i < l->n; i++) {
      double r = l->r[i] * L->scale, px = wx(L, pic, l->x[i]), py = wy(L, pic, l->y[i]);
      if (!(r > 0 && r < SMALL_RADIUS_PX) || !isfinite(px) || !isfinite(py) ||
          px + r + 1 < A.bx0 || px - r - 1 > A.bx1 || py + r + 1 < A.by0 || py - r - 1 > A.by1)
        continue;
      double c[3];
      plt_unpack_rgb(l->rgb[l->bin[i]], c);
      if (r < TINY_RADIUS_PX)
        splat_square(&A, px, py, r, c);
      else
        raster_disk(&A, px, py, r, c);
    }
    composite(data, stride, &A);
  }
  free(acc);
  cairo_surface_mark_dirty(surf);
  return DOLINE_OK;
}

/* Disks from SMALL_RADIUS_PX up as cairo arcs, grouped by colour: one fill per colour. */
static int draw_large_disks(cairo_t *cr, const plot_picture *pic, const pic_layout *L,
                            const layer *l)
{
  size_t n = l->n;
  int nb = l->nbins;
  double bx0 = L->mx0, by0 = L->my0, bx1 = L->mx0 + L->mw, by1 = L->my0 + L->mh;
  size_t *start = calloc((size_t)nb + 1, sizeof *start);
  size_t *fill = malloc(((size_t)nb + 1) * sizeof *fill);
  uint32_t *order = malloc((n ? n : 1) * sizeof *order);
  int st = DOLINE_OK;
  if (!start || !fill || !order) {
    st = doline_error(DOLINE_ENOMEM, "drawing %zu disks: out of memory", n);
    goto out;
  }
  /* Counting sort of the visible large disks by colour bin. */
  for (int pass = 0; pass < 2; pass++) {
    for (size_t i = 0; i < n; i++) {
      double r = l->r[i] * L->scale, px = wx(L, pic, l->x[i]), py = wy(L, pic, l->y[i]);
      if (!(r >= SMALL_RADIUS_PX) || !isfinite(r) || !isfinite(px) || !isfinite(py) ||
          px + r < bx0 || px - r > bx1 || py + r < by0 || py - r > by1)
        continue;
      if (pass == 0)
        start[l->bin[i] + 1]++;
      else
        order[fill[l->bin[i]]++] = (uint32_t)i;
    }
    if (pass == 0) {
      for (int b = 0; b < nb; b++)
        start[b + 1] += start[b];
      memcpy(fill, start, ((size_t)nb + 1) * sizeof *fill);
    }
  }
  if (start[nb] == 0)
    goto out;
  cairo_save(cr);
  cairo_rectangle(cr, bx0, by0, L->mw, L->mh);
  cairo_clip(cr);
  for (int b = 0; b < nb; b++) {
    if (start[b + 1] == start[b])
      continue;
    cairo_new_path(cr);
    for (size_t k = start[b]; k < start[b + 1]; k++) {
      size_t i = order[k];
      cairo_new_sub_path(cr);
      cairo_arc(cr, wx(L, pic, l->x[i]), wy(L, pic, l->y[i]), l->r[i] * L->scale, 0.0, 2.0 * M_PI);
    }
    plt_set_rgb(cr, l->rgb[b]);
    cairo_fill(cr);
  }
  cairo_restore(cr);
out:
  free(start);
  free(fill);
  free(order);
  return st;
}

static int draw_disks(cairo_t *cr, cairo_surface_t *surf, const plot_picture *pic,
                      const pic_layout *L, const layer *l)
{
  int st = draw_large_disks(cr, pic, L, l);
  if (!st)
    st = draw_small_disks(surf, pic, L, l);
  return st;
}

static void draw_segments(cairo_t *cr, const plot_picture *pic, const pic_layout *L,
                          const layer *l)
{
  double bx0 = L->mx0 - 2, by0 = L->my0 - 2, bx1 = L->mx0 + L->mw + 2, by1 = L->my0 + L->mh + 2;
  cairo_save(cr);
  cairo_rectangle(cr, L->mx0, L->my0, L->mw, L->mh);
  cairo_clip(cr);
  cairo_new_path(cr);
  for (size_t i = 0; i < l->n; i++) {
    const double *s = l->x + 4 * i;
    double ax = wx(L, pic, s[0]), ay = wy(L, pic, s[1]), bx = wx(L, pic, s[2]),
           by = wy(L, pic, s[3]);
    if (!isfinite(ax) || !isfinite(ay) || !isfinite(bx) || !isfinite(by))
      continue;
    if (!plt_clip_segment(bx0, by0, bx1, by1, &ax, &ay, &bx, &by))
      continue;
    cairo_move_to(cr, ax, ay);
    cairo_line_to(cr, bx, by);
  }
  plt_set_rgb(cr, l->color);
  cairo_set_line_width(cr, l->width);
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_stroke(cr);
  cairo_restore(cr);
}

typedef struct pic_map {
  const pic_layout *L;
  const plot_picture *pic;
} pic_map;

static void map_picture(const void *ctx, double x, double y, double *px, double *py)
{
  const pic_map *m = ctx;
  *px = wx(m->L, m->pic, x);
  *py = wy(m->L, m->pic, y);
}

static void draw_polyline(cairo_t *cr, const plot_picture *pic, const pic_layout *L,
                          const layer *l)
{
  double bx0 = L->mx0 - 4, by0 = L->my0 - 4, bx1 = L->mx0 + L->mw + 4, by1 = L->my0 + L->mh + 4;
  cairo_save(cr);
  cairo_rectangle(cr, L->mx0, L->my0, L->mw, L->mh);
  cairo_clip(cr);
  plt_set_rgb(cr, l->color);
  plt_apply_line(cr, l->style.line, l->style.line_width);
  if (l->style.line != PLOT_LINE_NONE) {
    cairo_new_path(cr);
    const pic_map pm = {L, pic};
    plt_path_polyline(cr, l->x, l->y, l->n, map_picture, &pm, bx0, by0, bx1, by1);
    cairo_stroke(cr);
  }
  if (l->style.marker != PLOT_MARKER_NONE || l->style.line == PLOT_LINE_NONE) {
    plot_marker m = l->style.marker != PLOT_MARKER_NONE ? l->style.marker : PLOT_MARKER_CIRCLE;
    for (size_t i = 0; i < l->n; i++) {
      double x = wx(L, pic, l->x[i]), y = wy(L, pic, l->y[i]);
      if (x >= bx0 && x <= bx1 && y >= by0 && y <= by1)
        plt_draw_marker(cr, m, x, y, l->style.marker_size, l->style.marker_hollow,
                        l->style.line_width);
    }
  }
  cairo_restore(cr);
}

static void draw_frame_and_axes(cairo_t *cr, const plot_picture *pic, const pic_layout *L)
{
  double fs = L->fs, l = L->mx0, t = L->my0, r = L->mx0 + L->mw, b = L->my0 + L->mh;
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_set_line_width(cr, 1.0);
  if (pic->axes)
    cairo_set_source_rgb(cr, 0, 0, 0);
  else
    cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
  cairo_rectangle(cr, round(l) - 0.5, round(t) - 0.5, round(r) - round(l) + 1.0,
                  round(b) - round(t) + 1.0);
  cairo_stroke(cr);
  if (!pic->axes)
    return;
  double tl = L->ticklen;
  for (int i = 0; i < L->ax.nticks; i++) {
    double x = floor(wx(L, pic, L->ax.ticks[i])) + 0.5;
    cairo_move_to(cr, x, round(b) + 0.5);
    cairo_line_to(cr, x, round(b) + 0.5 + tl);
  }
  for (int i = 0; i < L->ay.nticks; i++) {
    double y = floor(wy(L, pic, L->ay.ticks[i])) + 0.5;
    cairo_move_to(cr, round(l) - 0.5, y);
    cairo_line_to(cr, round(l) - 0.5 - tl, y);
  }
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  for (int i = 0; i < L->ax.nticks; i++)
    plt_text_draw(cr, L->tick, L->ax.labels[i], wx(L, pic, L->ax.ticks[i]), b + tl + 0.2 * fs,
                  0.5, 0.0, 0.0);
  for (int i = 0; i < L->ay.nticks; i++)
    plt_text_draw(cr, L->tick, L->ay.labels[i], l - tl - 0.3 * fs, wy(L, pic, L->ay.ticks[i]),
                  1.0, 0.5, 0.0);
  cairo_set_source_rgb(cr, 0, 0, 0);
  if (pic->xlabel)
    plt_text_draw(cr, L->label, pic->xlabel, 0.5 * (l + r),
                  b + tl + 0.2 * fs + L->h_tick + 0.2 * fs, 0.5, 0.0, 0.0);
  if (pic->ylabel) {
    double yw = plt_axis_label_width(cr, L->tick, &L->ay);
    plt_text_draw(cr, L->label, pic->ylabel, l - tl - 0.3 * fs - yw - 0.35 * fs, 0.5 * (t + b),
                  0.5, 1.0, -M_PI / 2);
  }
}

static void draw_colorbar(cairo_t *cr, const plot_picture *pic, const pic_layout *L)
{
  double x = L->bx0, y = L->by0, w = L->bw, h = L->bh, fs = L->fs;
  for (int j = 0; j < (int)h; j++) {
    double c[3];
    plot_colormap_rgb(pic->cmap, 1.0 - (j + 0.5) / h, c);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_rectangle(cr, x, y + j, w, 1.0);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, x - 0.5, y - 0.5, w + 1.0, h + 1.0);
  cairo_stroke(cr);
  const plt_axis *a = &L->ab;
  double tl = L->ticklen;
  for (int i = 0; i < a->nticks; i++) {
    double ty = floor(y + h - plt_axis_frac(a, a->ticks[i]) * h) + 0.5;
    cairo_move_to(cr, x + w + 0.5, ty);
    cairo_line_to(cr, x + w + 0.5 + tl, ty);
  }
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  for (int i = 0; i < a->nticks; i++)
    plt_text_draw(cr, L->tick, a->labels[i], x + w + tl + 0.25 * fs,
                  y + h - plt_axis_frac(a, a->ticks[i]) * h, 0.0, 0.5, 0.0);
  if (a->exp10) {
    char buf[64];
    plt_axis_exp_text(a, buf, sizeof buf);
    plt_text_draw(cr, L->tick, buf, x, y - 0.3 * fs, 0.0, 1.0, 0.0);
  }
  if (pic->bar_label) {
    double lw = plt_axis_label_width(cr, L->tick, a);
    cairo_set_source_rgb(cr, 0, 0, 0);
    plt_text_draw(cr, L->label, pic->bar_label, x + w + tl + 0.25 * fs + lw + 0.4 * fs,
                  y + 0.5 * h, 0.5, 0.0, -M_PI / 2);
  }
}

static void draw_legend(cairo_t *cr, const plot_picture *pic, const pic_layout *L)
{
  double fs = L->fs, s = 0.9 * fs;
  for (int i = 0; i < pic->ncat; i++) {
    double yc = L->ly0 + (i + 0.5) * L->lrow;
    double x = round(L->lx0) + 0.5, y = round(yc - 0.5 * s) + 0.5;
    plt_set_rgb(cr, pic->cat_rgb[i]);
    cairo_rectangle(cr, x, y, round(s), round(s));
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    plt_text_draw(cr, L->tick, pic->names[i], L->lx0 + s + 0.4 * fs, yc, 0.0, 0.5, 0.0);
  }
}

int plot_picture_write_png(const plot_picture *pic, const char *path)
{
  if (!pic)
    return doline_error(DOLINE_EINVAL, "plot_picture_write_png: picture is NULL");
  if (!path || !path[0])
    return doline_error(DOLINE_EINVAL, "plot_picture_write_png: path is empty");
  cairo_surface_t *surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, pic->w, pic->h);
  cairo_t *cr = cairo_create(surf);
  int st = DOLINE_OK;
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    st = plt_cairo_error(cairo_status(cr), "plot_picture_write_png");
    goto done;
  }
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  pic_layout L;
  pic_layout_compute(cr, pic, &L);
  for (size_t i = 0; i < pic->nl && !st; i++) {
    const layer *l = &pic->L[i];
    if (l->kind == LAYER_DISKS)
      st = draw_disks(cr, surf, pic, &L, l);
    else if (l->kind == LAYER_SEGMENTS)
      draw_segments(cr, pic, &L, l);
    else
      draw_polyline(cr, pic, &L, l);
  }
  if (st)
    goto done;
  draw_frame_and_axes(cr, pic, &L);
  if (pic->has_bar)
    draw_colorbar(cr, pic, &L);
  if (pic->names)
    draw_legend(cr, pic, &L);
  if (pic->title) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    /* Just above the map, so that slack from the equal-aspect fit does not separate them. */
    plt_text_draw(cr, L.title, pic->title, L.mx0 + 0.5 * L.mw, L.my0 - 0.5 * L.fs, 0.5, 1.0, 0.0);
  }
  cairo_surface_flush(surf);
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    st = plt_cairo_error(cairo_status(cr), "plot_picture_write_png");
    goto done;
  }
  st = plt_write_png(surf, path);
done:
  cairo_destroy(cr);
  cairo_surface_destroy(surf);
  return st;
}
