/* Overlay of the surface profiles of several runs (profile.csv of doline run, the bem-bench
 * columns): Uy and Ux of each run's DEM and the BEM of the last one, two panels, as a PNG.
 * A program, not a test (bench/RESULTS.md "Full-DEM benchmark": the particle-size series).
 * Usage: profile_overlay OUT.png TITLE LABEL=profile.csv [LABEL=profile.csv ...]
 * [--bem COLUMN_SUFFIX] (default bem2d: ux_bem2d, uy_bem2d of the last file) [--xmax M] */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "doline/error.h"
#include "doline/plot.h"

#define MAXRUN 8
#define MAXPT 4096

typedef struct prof {
  size_t n;
  double x[MAXPT], ux[MAXPT], uy[MAXPT], bx[MAXPT], by[MAXPT];
} prof;

/* Column index of name in a CSV header line, -1 if absent. */
static int column(char *header, const char *name)
{
  int k = 0;
  for (char *tok = strtok(header, ",\r\n"); tok; tok = strtok(NULL, ",\r\n"), k++)
    if (!strcmp(tok, name))
      return k;
  return -1;
}

static int read_profile(const char *path, const char *bem, prof *p)
{
  FILE *f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "profile_overlay: cannot open %s\n", path);
    return 1;
  }
  static char line[1 << 16], copy[1 << 16];
  char bx[64], by[64];
  snprintf(bx, sizeof bx, "ux_%s", bem);
  snprintf(by, sizeof by, "uy_%s", bem);
  const char *want[5] = {"x", "ux_dem", "uy_dem", bx, by};
  int col[5];
  if (!fgets(line, sizeof line, f)) {
    fclose(f);
    fprintf(stderr, "profile_overlay: %s is empty\n", path);
    return 1;
  }
  for (int c = 0; c < 5; c++) {
    memcpy(copy, line, sizeof line);
    col[c] = column(copy, want[c]);
    if (col[c] < 0) {
      fclose(f);
      fprintf(stderr, "profile_overlay: %s has no column %s\n", path, want[c]);
      return 1;
    }
  }
  p->n = 0;
  while (p->n < MAXPT && fgets(line, sizeof line, f)) {
    double v[64];
    int k = 0;
    for (char *tok = strtok(line, ",\r\n"); tok && k < 64; tok = strtok(NULL, ",\r\n"))
      v[k++] = strtod(tok, NULL);
    double *dst[5] = {p->x, p->ux, p->uy, p->bx, p->by};
    for (int c = 0; c < 5; c++)
      dst[c][p->n] = col[c] < k ? (c ? 1e3 * v[col[c]] : v[col[c]]) : NAN; /* mm; a short row: a gap */
    p->n++;
  }
  fclose(f);
  return p->n ? 0 : 1;
}

int main(int argc, char **argv)
{
  if (argc < 4) {
    fprintf(stderr, "usage: profile_overlay OUT.png TITLE LABEL=profile.csv... [--bem SUFFIX] [--xmax M]\n");
    return 2;
  }
  const char *bem = "bem2d";
  double xmax = 100.0;
  const char *label[MAXRUN], *path[MAXRUN];
  int nr = 0;
  for (int a = 3; a < argc; a++) {
    if (!strcmp(argv[a], "--bem") && a + 1 < argc) {
      bem = argv[++a];
    } else if (!strcmp(argv[a], "--xmax") && a + 1 < argc) {
      xmax = atof(argv[++a]);
    } else {
      char *eq = strchr(argv[a], '=');
      if (!eq || nr == MAXRUN) {
        fprintf(stderr, "profile_overlay: '%s': want LABEL=profile.csv (at most %d)\n", argv[a], MAXRUN);
        return 2;
      }
      *eq = 0;
      label[nr] = argv[a];
      path[nr++] = eq + 1;
    }
  }
  static prof pr[MAXRUN];
  for (int r = 0; r < nr; r++)
    if (read_profile(path[r], bem, &pr[r]))
      return 1;
  plot_figure *fig = plot_figure_create(2, 1, 1100, 900);
  if (!fig) {
    fprintf(stderr, "profile_overlay: %s\n", doline_errmsg());
    return 1;
  }
  plot_figure_set_title(fig, argv[2]);
  plot_panel_set_labels(fig, 0, 0, "vertical surface displacement", "x (m)", "Uy (mm)");
  plot_panel_set_labels(fig, 1, 0, "horizontal surface displacement", "x (m)", "Ux (mm)");
  static const unsigned colors[MAXRUN] = {PLOT_RGB(0xd62728), PLOT_RGB(0x1f77b4), PLOT_RGB(0x2ca02c),
                                          PLOT_RGB(0x9467bd), PLOT_RGB(0xff7f0e), PLOT_RGB(0x8c564b),
                                          PLOT_RGB(0xe377c2), PLOT_RGB(0x7f7f7f)};
  for (int row = 0; row < 2; row++) {
    plot_panel_set_xrange(fig, row, 0, -xmax, xmax);
    plot_panel_set_zero_line(fig, row, 0, 1);
    plot_panel_set_legend(fig, row, 0, PLOT_LEGEND_AUTO);
    for (int r = 0; r < nr; r++) {
      plot_style st = {.line = PLOT_LINE_SOLID, .color = colors[r]};
      plot_panel_add_series(fig, row, 0, pr[r].x, row ? pr[r].ux : pr[r].uy, pr[r].n, label[r], st);
    }
    char bl[80];
    snprintf(bl, sizeof bl, "BEM (%s, %s's constants)", bem, label[nr - 1]);
    plot_style sb = {.line = PLOT_LINE_DASHED, .color = PLOT_RGB(0x000000)};
    plot_panel_add_series(fig, row, 0, pr[nr - 1].x, row ? pr[nr - 1].bx : pr[nr - 1].by, pr[nr - 1].n, bl, sb);
  }
  int rc = plot_figure_write_png(fig, argv[1]);
  if (rc)
    fprintf(stderr, "profile_overlay: %s\n", doline_errmsg());
  plot_figure_destroy(fig);
  return rc ? 1 : 0;
}
