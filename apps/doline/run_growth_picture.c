/* Particle pictures of the growth rounds (paper Figs. 8-11): materials with passive marker
 * layers, displacement, maximum shear stress; broken bonds in red. Own code because
 * run_picture.c (run_model.h) did not exist when this was written. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "doline/plot.h"
#include "run_cracks.h"
#include "run_growth_int.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int cmp_int(const void *a, const void *b)
{
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

int growth_ref_find(const growth_state *st, int id, double *x0, double *y0)
{
  const int *p = st->nref ? bsearch(&id, st->ref_id, (size_t)st->nref, sizeof(int), cmp_int) : NULL;
  if (!p)
    return 0;
  *x0 = st->ref_x[p - st->ref_id];
  *y0 = st->ref_y[p - st->ref_id];
  return 1;
}

static int index_of(const int *ids, int n, int id)
{
  const int *p = bsearch(&id, ids, (size_t)n, sizeof(int), cmp_int);
  return p ? (int)(p - ids) : -1;
}

/* Per-particle stress s = (1 - n) / (pi R^2) sum_c (x_c - x_p) (x) F_c (n = 0.2, the packing's
 * porosity; compression negative as dem_measure.h) and its largest shear (s3 - s1)/2, Pa. */
static int particle_shear(dem_sim *sim, const int *ids, int n, const double *x, const double *y,
                          const double *r, double *tau)
{
  double *s = calloc((size_t)n * 3, sizeof(double));
  int cap = 4 * n + 64, nc = 0, rc;
  dem_contact_info *ci = NULL;
  for (;;) {
    free(ci);
    ci = malloc(sizeof *ci * (size_t)cap);
    if (!ci || !s) {
      free(ci), free(s);
      return doline_error(DOLINE_ENOMEM, "growth picture: cannot allocate %d contacts", cap);
    }
    rc = dem_contacts_get(sim, ci, cap, &nc);
    if (rc != DOLINE_ERANGE)
      break;
    cap *= 2;
  }
  if (rc) {
    free(ci), free(s);
    return rc;
  }
  for (int k = 0; k < nc; k++) {
    /* force on b: fn n (compression positive pushes b along +n) + fs t, t = (-ny, nx) */
    double fx = ci[k].fn * ci[k].nx - ci[k].fs * ci[k].ny, fy = ci[k].fn * ci[k].ny + ci[k].fs * ci[k].nx;
    int ia = index_of(ids, n, ci[k].id_a), ib = ci[k].id_b >= 0 ? index_of(ids, n, ci[k].id_b) : -1;
    if (ia >= 0) { /* a gets -F */
      double dx = ci[k].x - x[ia], dy = ci[k].y - y[ia];
      s[3 * ia] -= dx * fx, s[3 * ia + 1] -= dy * fy, s[3 * ia + 2] -= 0.5 * (dx * fy + dy * fx);
    }
    if (ib >= 0) {
      double dx = ci[k].x - x[ib], dy = ci[k].y - y[ib];
      s[3 * ib] += dx * fx, s[3 * ib + 1] += dy * fy, s[3 * ib + 2] += 0.5 * (dx * fy + dy * fx);
    }
  }
  free(ci);
  int nb = dem_bond_count(sim), got = 0;
  dem_bond_info *bi = malloc(sizeof *bi * (size_t)(nb + 1));
  if (!bi) {
    free(s);
    return doline_error(DOLINE_ENOMEM, "growth picture: cannot allocate %d bonds", nb);
  }
  if ((rc = dem_bonds_get(sim, bi, nb + 1, &got))) {
    free(bi), free(s);
    return rc;
  }
  for (int k = 0; k < got; k++) {
    /* bond force on b: tension positive fn pulls b towards a (-n) */
    double fx = -bi[k].fn * bi[k].nx - bi[k].fs * bi[k].ny, fy = -bi[k].fn * bi[k].ny + bi[k].fs * bi[k].nx;
    int ia = index_of(ids, n, bi[k].id_a), ib = index_of(ids, n, bi[k].id_b);
    if (ia >= 0) {
      double dx = bi[k].x - x[ia], dy = bi[k].y - y[ia];
      s[3 * ia] -= dx * fx, s[3 * ia + 1] -= dy * fy, s[3 * ia + 2] -= 0.5 * (dx * fy + dy * fx);
    }
    if (ib >= 0) {
      double dx = bi[k].x - x[ib], dy = bi[k].y - y[ib];
      s[3 * ib] += dx * fx, s[3 * ib + 1] += dy * fy, s[3 * ib + 2] += 0.5 * (dx * fy + dy * fx);
    }
  }
  free(bi);
  for (int i = 0; i < n; i++) {
    double v = 0.8 / (M_PI * r[i] * r[i]);
    double sxx = s[3 * i] * v, syy = s[3 * i + 1] * v, sxy = s[3 * i + 2] * v;
    tau[i] = sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
  }
  free(s);
  return DOLINE_OK;
}

/* The top of the colour range: the 99th percentile of the values of the particles in the
 * window, so that a few particles fallen into the cavity (metres against millimetres) do not
 * leave the rest of the picture in one colour; those above it show in the top colour. */
static double visible_quantile(const double *v, const double *x, const double *y, int n, double x0,
                               double x1, double y0, double y1)
{
  double *w = malloc(sizeof(double) * (size_t)(n + 1));
  if (!w)
    return NAN; /* automatic range */
  size_t m = 0;
  for (int i = 0; i < n; i++)
    if (x[i] >= x0 && x[i] <= x1 && y[i] >= y0 && y[i] <= y1)
      w[m++] = v[i];
  double q = plot_quantile(w, m, 0.99);
  free(w);
  return q > 0 ? q : NAN;
}

int growth_picture_write(const run_model *m, const growth_state *st, const char *colour,
                         double marker, double x0, double x1, double y0, double y1,
                         const char *path, const char *title)
{
  dem_sim *sim = m->sim;
  int n = dem_particle_count(sim), rc = DOLINE_OK;
  int *ids = malloc(sizeof(int) * (size_t)(n + 1)), *cat = malloc(sizeof(int) * (size_t)(n + 1));
  double *x = malloc(sizeof(double) * (size_t)(n + 1)), *y = malloc(sizeof(double) * (size_t)(n + 1)),
         *r = malloc(sizeof(double) * (size_t)(n + 1)), *v = malloc(sizeof(double) * (size_t)(n + 1));
  double *seg = NULL;
  plot_picture *pic = NULL;
  if (!ids || !cat || !x || !y || !r || !v) {
    rc = doline_error(DOLINE_ENOMEM, "growth picture: cannot allocate %d particles", n);
    goto out;
  }
  if ((rc = dem_particle_ids(sim, ids)) || (rc = dem_get_field(sim, DEM_X, n, NULL, x)) ||
      (rc = dem_get_field(sim, DEM_Y, n, NULL, y)) || (rc = dem_get_field(sim, DEM_RADIUS, n, NULL, r)))
    goto out;
  double W = x1 - x0, H = y1 - y0;
  int wpx = 1400, hpx = (int)fmin(4000.0, fmax(300.0, 1400.0 * H / W + 160.0));
  pic = plot_picture_create(wpx, hpx, x0, y0, x1, y1);
  if (!pic) {
    rc = DOLINE_ENOMEM;
    goto out;
  }
  if (title)
    plot_picture_set_title(pic, title);
  if (!strcmp(colour, "material")) {
    /* two shades per material alternating every `marker` m of reference depth (passive layers) */
    static const unsigned pal[] = {0x8c564b, 0xc49c94, 0x1f77b4, 0xaec7e8, 0x2ca02c, 0x98df8a,
                                   0x9467bd, 0xc5b0d5, 0xff7f0e, 0xffbb78};
    const char *names[10];
    char nbuf[10][80];
    int nmat = m->s ? m->s->nmat : 1;
    if (nmat > 5)
      nmat = 5;
    for (int k = 0; k < 2 * nmat; k++) {
      snprintf(nbuf[k], sizeof nbuf[k], "%s%s", m->s ? m->s->mat[k / 2].name : "material",
               k % 2 ? " (marker)" : "");
      names[k] = nbuf[k];
    }
    for (int i = 0; i < n; i++) {
      dem_particle p;
      double rx, ry;
      int mat = dem_particle_get(sim, ids[i], &p) == DOLINE_OK ? p.material : 0;
      if (!growth_ref_find(st, ids[i], &rx, &ry))
        ry = y[i];
      int band = (int)floor((m->y_surface - ry) / marker);
      cat[i] = mat < nmat ? 2 * mat + (band & 1) : -1;
    }
    rc = plot_picture_add_disks_category(pic, x, y, r, (size_t)n, cat, pal, 10, names, 2 * nmat);
  } else if (!strcmp(colour, "shear")) {
    if ((rc = particle_shear(sim, ids, n, x, y, r, v)))
      goto out;
    for (int i = 0; i < n; i++)
      v[i] *= 1e-6;
    rc = plot_picture_add_disks_scalar(pic, x, y, r, (size_t)n, v, PLOT_CMAP_VIRIDIS, 0,
                                       visible_quantile(v, x, y, n, x0, x1, y0, y1),
                                       "max shear stress (MPa)");
  } else {
    for (int i = 0; i < n; i++) {
      double rx, ry;
      v[i] = growth_ref_find(st, ids[i], &rx, &ry) ? hypot(x[i] - rx, y[i] - ry) : NAN;
    }
    rc = plot_picture_add_disks_scalar(pic, x, y, r, (size_t)n, v, PLOT_CMAP_VIRIDIS, 0,
                                       visible_quantile(v, x, y, n, x0, x1, y0, y1),
                                       "displacement |u| (m)");
  }
  if (rc)
    goto out;
  /* the bonds broken since the first round, as cracks (run_cracks.h); a pair with a deleted
   * particle (the removal zone, now the cavity) is not drawn */
  if (st->ncracks > 0) {
    size_t ns = 0;
    if ((rc = run_crack_segments(st->cracks, st->ncracks, ids, x, y, r, n, 0.0, &seg, &ns)) ||
        (rc = plot_picture_add_segments(pic, seg, ns, 0xd62728, 1.5)))
      goto out;
  }
  rc = plot_picture_write_png(pic, path);
out:
  plot_picture_destroy(pic);
  free(ids), free(cat), free(x), free(y), free(r), free(v), free(seg);
  return rc;
}
