/* Particle pictures of a DEM-based run (run_model.h, "particle pictures"): the disks of the DEM
 * box coloured by displacement since a reference state, bond shear stress or material, with the
 * bonds broken since the reference marked (the paper's Figs. 8-11 show the same three). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "doline/plot.h"
#include "run_cracks.h"
#include "run_model.h"

struct run_picture_ref {
  int max_id;       /* ids 0 .. max_id - 1 */
  double *xy;       /* 2 per id; NaN where no particle had that id */
  int nbreaks;      /* dem_breaks_count at the reference */
};

int run_picture_ref_create(const run_model *m, run_picture_ref **out)
{
  *out = NULL;
  int np = dem_particle_count(m->sim);
  int *ids = malloc((size_t)(np ? np : 1) * sizeof *ids);
  double *x = malloc((size_t)(np ? np : 1) * sizeof *x), *y = malloc((size_t)(np ? np : 1) * sizeof *y);
  run_picture_ref *r = calloc(1, sizeof *r);
  int rc = (!ids || !x || !y || !r) ? doline_error(DOLINE_ENOMEM, "picture: no memory for %d particles", np) : DOLINE_OK;
  if (!rc && ((rc = dem_particle_ids(m->sim, ids)) || (rc = dem_get_field(m->sim, DEM_X, np, NULL, x)) ||
              (rc = dem_get_field(m->sim, DEM_Y, np, NULL, y))))
    rc = doline_error_prefix(rc, "picture: ");
  if (!rc) {
    for (int i = 0; i < np; i++)
      r->max_id = ids[i] + 1 > r->max_id ? ids[i] + 1 : r->max_id;
    r->xy = malloc(2 * (size_t)(r->max_id ? r->max_id : 1) * sizeof *r->xy);
    if (!r->xy)
      rc = doline_error(DOLINE_ENOMEM, "picture: no memory for %d particle ids", r->max_id);
  }
  if (!rc) {
    for (int i = 0; i < 2 * r->max_id; i++)
      r->xy[i] = NAN;
    for (int i = 0; i < np; i++) {
      r->xy[2 * ids[i]] = x[i];
      r->xy[2 * ids[i] + 1] = y[i];
    }
    r->nbreaks = dem_breaks_count(m->sim);
  }
  free(ids);
  free(x);
  free(y);
  if (rc) {
    run_picture_ref_destroy(r);
    return rc;
  }
  *out = r;
  return DOLINE_OK;
}

void run_picture_ref_destroy(run_picture_ref *ref)
{
  if (!ref)
    return;
  free(ref->xy);
  free(ref);
}

/* Largest bond shear stress per particle (index by position in ids), Pa. */
static int bond_shear(const run_model *m, const int *idx_of_id, int max_id, double *tau)
{
  int nb = dem_bond_count(m->sim), n = 0;
  dem_bond_info *b = malloc((size_t)(nb ? nb : 1) * sizeof *b);
  if (!b)
    return doline_error(DOLINE_ENOMEM, "picture: no memory for %d bonds", nb);
  int rc = dem_bonds_get(m->sim, b, nb, &n);
  for (int k = 0; k < n && !rc; k++) {
    int ia = b[k].id_a < max_id ? idx_of_id[b[k].id_a] : -1, ib = b[k].id_b < max_id ? idx_of_id[b[k].id_b] : -1;
    if (ia >= 0)
      tau[ia] = fmax(tau[ia], b[k].tau);
    if (ib >= 0)
      tau[ib] = fmax(tau[ib], b[k].tau);
  }
  free(b);
  return rc;
}

int run_picture_write(const run_model *m, const run_picture_ref *ref, const char *path, const char *title)
{
  const run_setup *s = m->s;
  const char *colour = s->picture_colour ? s->picture_colour : "displacement";
  int by_disp = !strcmp(colour, "displacement") && ref, by_shear = !strcmp(colour, "shear");
  int np = dem_particle_count(m->sim), rc = DOLINE_OK;
  size_t n = (size_t)(np ? np : 1);
  int *ids = malloc(n * sizeof *ids), *cat = malloc(n * sizeof *cat), *idx_of_id = NULL;
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *r = malloc(n * sizeof *r);
  double *v = calloc(n, sizeof *v), *seg = NULL;
  plot_picture *pic = NULL;
  if (!ids || !cat || !x || !y || !r || !v) {
    rc = doline_error(DOLINE_ENOMEM, "picture: no memory for %d particles", np);
    goto done;
  }
  if ((rc = dem_particle_ids(m->sim, ids)) || (rc = dem_get_field(m->sim, DEM_X, np, NULL, x)) ||
      (rc = dem_get_field(m->sim, DEM_Y, np, NULL, y)) || (rc = dem_get_field(m->sim, DEM_RADIUS, np, NULL, r)))
    goto done;
  int max_id = 0;
  for (int i = 0; i < np; i++)
    max_id = ids[i] + 1 > max_id ? ids[i] + 1 : max_id;
  idx_of_id = malloc((size_t)(max_id ? max_id : 1) * sizeof *idx_of_id);
  if (!idx_of_id) {
    rc = doline_error(DOLINE_ENOMEM, "picture: no memory for %d ids", max_id);
    goto done;
  }
  for (int i = 0; i < max_id; i++)
    idx_of_id[i] = -1;
  for (int i = 0; i < np; i++) {
    idx_of_id[ids[i]] = i;
    dem_particle p;
    if ((rc = dem_particle_get(m->sim, ids[i], &p)))
      goto done;
    cat[i] = p.material;
    if (by_disp) {
      int in = ids[i] < ref->max_id && isfinite(ref->xy[2 * ids[i]]);
      v[i] = in ? 1e3 * hypot(x[i] - ref->xy[2 * ids[i]], y[i] - ref->xy[2 * ids[i] + 1]) : NAN;
    }
  }
  if (by_shear) {
    if ((rc = bond_shear(m, idx_of_id, max_id, v)))
      goto done;
    for (int i = 0; i < np; i++)
      v[i] *= 1e-6;
  }
  /* the DEM box with a margin of 2 % (the settled surface lies below its top) */
  const dem_assembly_params *ap = &s->ap;
  double mx = 0.02 * ap->width, my = 0.02 * ap->height;
  double X0 = ap->x0 - mx, X1 = ap->x0 + ap->width + mx, Y0 = ap->y0 - my, Y1 = ap->y0 + ap->height + my;
  int wpx = 1600, hpx = (int)fmin(4000.0, fmax(400.0, wpx * (Y1 - Y0) / (X1 - X0) + 160.0));
  pic = plot_picture_create(wpx, hpx, X0, Y0, X1, Y1);
  if (!pic) {
    rc = doline_error(DOLINE_ENOMEM, "picture: cannot create a %d x %d px picture", wpx, hpx);
    goto done;
  }
  if (title && (rc = plot_picture_set_title(pic, title)))
    goto done;
  if (by_disp || by_shear) {
    /* the 99th percentile as the top: a few loose particles do not flatten the colours */
    double top = plot_quantile(v, (size_t)np, 0.99);
    rc = plot_picture_add_disks_scalar(pic, x, y, r, (size_t)np, v, PLOT_CMAP_VIRIDIS, 0, top > 0 ? top : NAN,
                                       by_disp ? "displacement since the reference (mm)"
                                               : "largest bond shear stress (MPa)");
  } else {
    const char *names[RUN_MAX_MATERIALS];
    int nm = s->nmat > 0 ? s->nmat : 1;
    for (int k = 0; k < nm; k++)
      names[k] = s->nmat > 0 ? s->mat[k].name : "material";
    rc = plot_picture_add_disks_category(pic, x, y, r, (size_t)np, cat, NULL, 0, names, nm);
  }
  if (rc)
    goto done;
  /* bonds broken since the reference, as cracks (run_cracks.h) */
  int b0 = ref ? ref->nbreaks : 0, nb = 0;
  const dem_break *br = dem_breaks_since(m->sim, b0, &nb);
  if (nb > 0) {
    size_t ns = 0;
    double c = 0.15 * (s->nmat > 0 ? s->mat[0].rmax : 0.4);
    if ((rc = run_crack_segments(br, nb, ids, x, y, r, np, c, &seg, &ns)))
      goto done;
    if ((rc = plot_picture_add_segments(pic, seg, ns, 0xd62728, 2.0)))
      goto done;
  }
  rc = plot_picture_write_png(pic, path);
done:
  plot_picture_destroy(pic);
  free(ids);
  free(cat);
  free(idx_of_id);
  free(x);
  free(y);
  free(r);
  free(v);
  free(seg);
  return rc;
}
