/* Reading PNGs back for the plot tests: pixel colours as 0..255 channels. */
#ifndef DOLINE_TEST_PNG_READ_H
#define DOLINE_TEST_PNG_READ_H

#include <cairo.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

typedef struct png_image {
  cairo_surface_t *s;
  int w, h, stride;
  const unsigned char *data;
} png_image;

/* 0 on success. */
static inline int png_open(png_image *im, const char *path)
{
  im->s = cairo_image_surface_create_from_png(path);
  if (cairo_surface_status(im->s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(im->s);
    im->s = NULL;
    return 1;
  }
  cairo_surface_flush(im->s);
  im->w = cairo_image_surface_get_width(im->s);
  im->h = cairo_image_surface_get_height(im->s);
  im->stride = cairo_image_surface_get_stride(im->s);
  im->data = cairo_image_surface_get_data(im->s);
  return 0;
}

static inline void png_close(png_image *im)
{
  if (im->s)
    cairo_surface_destroy(im->s);
  im->s = NULL;
}

/* Colour 0xRRGGBB of the pixel containing image point (x, y) px; 0xFF000000 outside. */
static inline uint32_t png_pixel(const png_image *im, double x, double y)
{
  int i = (int)floor(x), j = (int)floor(y);
  if (i < 0 || j < 0 || i >= im->w || j >= im->h)
    return 0xFF000000u;
  uint32_t p = ((const uint32_t *)(const void *)(im->data + (size_t)j * im->stride))[i];
  return p & 0xFFFFFFu;
}

/* Largest channel difference between two 0xRRGGBB colours. */
static inline int rgb_dist(uint32_t a, uint32_t b)
{
  int d = 0;
  for (int k = 0; k < 24; k += 8) {
    int x = (int)((a >> k) & 255) - (int)((b >> k) & 255);
    if (abs(x) > d)
      d = abs(x);
  }
  return d;
}

/* Mean brightness (0..1, average of channels) over the pixel box [x0, x1) x [y0, y1). */
static inline double png_mean(const png_image *im, int x0, int y0, int x1, int y1)
{
  double s = 0;
  long n = 0;
  for (int j = y0; j < y1; j++)
    for (int i = x0; i < x1; i++) {
      uint32_t p = png_pixel(im, i, j);
      s += (((p >> 16) & 255) + ((p >> 8) & 255) + (p & 255)) / (3.0 * 255.0);
      n++;
    }
  return n ? s / n : NAN;
}

#endif
