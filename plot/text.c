/* plot/text.c: labels with a small TeX-like markup ("U_x", "σ_{yy}", "10^{-4}") drawn with
 * cairo's toy text API. One level of super/subscript is enough for axis labels and units. */
#include <math.h>
#include <string.h>

#include "internal.h"

#define SCRIPT_SCALE 0.70 /* script size relative to the base size */
#define SUP_RISE 0.36     /* superscript baseline shift, in base sizes */
#define SUB_DROP 0.16     /* subscript baseline drop, in base sizes */

static void select_font(cairo_t *cr, plt_font f)
{
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         f.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
}

/* Emits one run: level 0 normal, +1 superscript, -1 subscript. Returns its advance. */
static double run(cairo_t *cr, plt_font f, const char *txt, int level, int draw, double x,
                  double baseline)
{
  if (!txt[0])
    return 0.0;
  double size = level ? f.size * SCRIPT_SCALE : f.size;
  cairo_set_font_size(cr, size);
  cairo_text_extents_t te;
  cairo_text_extents(cr, txt, &te);
  if (draw) {
    double y = baseline - (level > 0 ? SUP_RISE * f.size : level < 0 ? -SUB_DROP * f.size : 0);
    cairo_move_to(cr, x, y);
    cairo_show_text(cr, txt);
  }
  return te.x_advance;
}

/* Length in bytes of the UTF-8 sequence starting with byte c (1 for invalid lead bytes). */
static size_t utf8_len(unsigned char c)
{
  if (c >= 0xF0)
    return 4;
  if (c >= 0xE0)
    return 3;
  if (c >= 0xC0)
    return 2;
  return 1;
}

/* Walks the markup; draws when draw != 0 with the box's left end of the baseline at (x, base).
 * Returns the total advance width. */
static double walk(cairo_t *cr, plt_font f, const char *s, int draw, double x, double base)
{
  char buf[256];
  size_t nb = 0;
  double x0 = x;
  select_font(cr, f);
  for (size_t i = 0; s[i];) {
    unsigned char c = (unsigned char)s[i];
    if (c == '\\' && (s[i + 1] == '^' || s[i + 1] == '_' || s[i + 1] == '\\')) {
      if (nb + 1 >= sizeof buf) {
        buf[nb] = 0;
        x += run(cr, f, buf, 0, draw, x, base);
        nb = 0;
      }
      buf[nb++] = s[i + 1];
      i += 2;
      continue;
    }
    if ((c == '^' || c == '_') && s[i + 1]) {
      buf[nb] = 0;
      x += run(cr, f, buf, 0, draw, x, base);
      nb = 0;
      int level = c == '^' ? 1 : -1;
      i++;
      char sb[128];
      size_t ns = 0;
      if (s[i] == '{') {
        i++;
        while (s[i] && s[i] != '}') {
          size_t L = utf8_len((unsigned char)s[i]);
          for (size_t k = 0; k < L && s[i]; k++, i++)
            if (ns + L < sizeof sb) /* drop whole characters only, never half of one */
              sb[ns++] = s[i];
        }
        if (s[i] == '}')
          i++;
      } else {
        size_t L = utf8_len((unsigned char)s[i]);
        for (size_t k = 0; k < L && s[i]; k++)
          sb[ns++] = s[i++];
      }
      sb[ns] = 0;
      x += run(cr, f, sb, level, draw, x, base);
      continue;
    }
    /* Keep UTF-8 sequences whole when flushing a full buffer. */
    size_t L = utf8_len(c);
    if (nb + L >= sizeof buf) {
      buf[nb] = 0;
      x += run(cr, f, buf, 0, draw, x, base);
      nb = 0;
    }
    for (size_t k = 0; k < L && s[i]; k++)
      buf[nb++] = s[i++];
  }
  buf[nb] = 0;
  x += run(cr, f, buf, 0, draw, x, base);
  return x - x0;
}

int plt_utf8_valid(const char *s)
{
  const unsigned char *p = (const unsigned char *)s;
  while (p && *p) {
    size_t L = *p < 0x80 ? 1 : (*p >> 5) == 6 ? 2 : (*p >> 4) == 14 ? 3 : (*p >> 3) == 30 ? 4 : 0;
    if (L == 0)
      return 0;
    for (size_t k = 1; k < L; k++)
      if ((p[k] & 0xC0) != 0x80)
        return 0;
    p += L;
  }
  return 1;
}

double plt_text_width(cairo_t *cr, plt_font f, const char *s)
{
  if (!s || !s[0])
    return 0.0;
  return walk(cr, f, s, 0, 0.0, 0.0);
}

double plt_text_height(cairo_t *cr, plt_font f)
{
  select_font(cr, f);
  cairo_set_font_size(cr, f.size);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  return fe.ascent + fe.descent;
}

void plt_text_draw(cairo_t *cr, plt_font f, const char *s, double x, double y, double ax,
                   double ay, double angle)
{
  if (!s || !s[0])
    return;
  select_font(cr, f);
  cairo_set_font_size(cr, f.size);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  double w = walk(cr, f, s, 0, 0.0, 0.0);
  double h = fe.ascent + fe.descent;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  if (angle != 0.0)
    cairo_rotate(cr, angle);
  walk(cr, f, s, 1, -ax * w, -ay * h + fe.ascent);
  cairo_restore(cr);
}
