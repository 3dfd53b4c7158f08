/* plot/color.c: the default palette and the colour maps. */
#include <math.h>
#include <stdlib.h>

#include "internal.h"

/* Ten colours that stay distinguishable on white and for most colour-vision deficiencies
 * when paired with line styles (the "category10" set). */
static const unsigned palette[10] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                     0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};

unsigned plot_palette_color(int i)
{
  if (i < 0)
    i = -i;
  return PLOT_RGB(palette[i % 10]);
}

void plt_unpack_rgb(unsigned rgb, double out[3])
{
  out[0] = ((rgb >> 16) & 0xFF) / 255.0;
  out[1] = ((rgb >> 8) & 0xFF) / 255.0;
  out[2] = (rgb & 0xFF) / 255.0;
}

static unsigned to_byte(double v)
{
  if (!(v > 0.0))
    return 0;
  if (v >= 1.0)
    return 255;
  return (unsigned)lround(v * 255.0);
}

unsigned plt_pack_rgb(const double rgb[3])
{
  return (to_byte(rgb[0]) << 16) | (to_byte(rgb[1]) << 8) | to_byte(rgb[2]);
}

void plt_set_rgb(cairo_t *cr, unsigned rgb)
{
  double c[3];
  plt_unpack_rgb(rgb, c);
  cairo_set_source_rgb(cr, c[0], c[1], c[2]);
}

typedef struct anchor {
  double t;
  unsigned rgb;
} anchor;

/* Viridis (van der Walt and Smith, matplotlib's default map) sampled at i/9 and at 0.5,
 * linear in sRGB between the samples (close enough for pictures, not for colorimetry). */
static const anchor viridis[] = {
    {0.0, 0x440154},       {1.0 / 9, 0x482878}, {2.0 / 9, 0x3e4989}, {3.0 / 9, 0x31688e},
    {4.0 / 9, 0x26828e},   {0.5, 0x21918c},     {5.0 / 9, 0x1f9e89}, {6.0 / 9, 0x35b779},
    {7.0 / 9, 0x6ece58},   {8.0 / 9, 0xb5de2b}, {1.0, 0xfde725}};

/* ColorBrewer RdBu (reversed) with a pure white centre, so that zero reads as "nothing". */
static const anchor diverging[] = {
    {0.0, 0x2166ac},   {0.125, 0x4393c3}, {0.25, 0x92c5de}, {0.375, 0xd1e5f0}, {0.5, 0xffffff},
    {0.625, 0xfddbc7}, {0.75, 0xf4a582},  {0.875, 0xd6604d}, {1.0, 0xb2182b}};

static const anchor grey[] = {{0.0, 0x000000}, {1.0, 0xffffff}};

int plot_colormap_rgb(plot_colormap cmap, double t, double rgb[3])
{
  const anchor *a;
  size_t n;
  if (!rgb)
    return doline_error(DOLINE_EINVAL, "plot_colormap_rgb: rgb is NULL");
  switch (cmap) {
  case PLOT_CMAP_VIRIDIS:
    a = viridis;
    n = sizeof viridis / sizeof viridis[0];
    break;
  case PLOT_CMAP_DIVERGING:
    a = diverging;
    n = sizeof diverging / sizeof diverging[0];
    break;
  case PLOT_CMAP_GREY:
    a = grey;
    n = sizeof grey / sizeof grey[0];
    break;
  default:
    rgb[0] = rgb[1] = rgb[2] = 0.5;
    return doline_error(DOLINE_EINVAL, "unknown colour map %d", (int)cmap);
  }
  if (isnan(t)) {
    rgb[0] = rgb[1] = rgb[2] = 0.5;
    return DOLINE_OK;
  }
  if (t < 0.0)
    t = 0.0;
  if (t > 1.0)
    t = 1.0;
  size_t k = 1;
  while (k < n - 1 && t > a[k].t)
    k++;
  double c0[3], c1[3];
  plt_unpack_rgb(a[k - 1].rgb, c0);
  plt_unpack_rgb(a[k].rgb, c1);
  double s = (t - a[k - 1].t) / (a[k].t - a[k - 1].t);
  for (int i = 0; i < 3; i++)
    rgb[i] = c0[i] + s * (c1[i] - c0[i]);
  return DOLINE_OK;
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

double plot_quantile(const double *v, size_t n, double q)
{
  if (!v || !(q >= 0 && q <= 1))
    return NAN;
  double *w = malloc(sizeof(double) * (n ? n : 1));
  if (!w)
    return NAN;
  size_t m = 0;
  for (size_t i = 0; i < n; i++)
    if (isfinite(v[i]))
      w[m++] = v[i];
  double out = NAN;
  if (m > 0) {
    qsort(w, m, sizeof *w, cmp_double);
    double t = q * (double)(m - 1);
    size_t k = (size_t)t;
    out = k + 1 < m ? w[k] + (t - (double)k) * (w[k + 1] - w[k]) : w[m - 1];
  }
  free(w);
  return out;
}
