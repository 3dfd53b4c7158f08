/* A settled, bonded column under gravity (issue 4 item 6): the vertical stress of measurement
 * circles at several depths equals the weight of the material above within 3 %, and K0 =
 * sigma_xx / sigma_yy is reported. Two references: the exact weight above the circle centre
 * (every disk cut by the horizontal line, by its segment area), and rho_bulk g depth with the
 * measured bulk density and the mean surface height. The circle average of a field linear in
 * depth is its value at the centre, so both compare with the centre depth. */
#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_assembly.h"
#include "doline/dem_measure.h"

/* Area of the part of a disk (centre height yc, radius r) above the line y = yl. */
static double seg_above(double yc, double r, double yl)
{
  double h = yl - yc; /* line height above the centre */
  if (h >= r)
    return 0.0;
  if (h <= -r)
    return M_PI * r * r;
  double a = r * r * acos(h / r) - h * sqrt(r * r - h * h); /* segment above the line */
  return a;
}

int main(void)
{
  dem_sim *s;
  dem_material m;
  dem_material_default(&m);
  if (dem_create(&s) || dem_material_add(s, &m, NULL))
    return 1;
  dem_assembly_params p;
  dem_assembly_params_default(&p);
  p.width = 10.0;
  p.height = 20.0;
  p.rmin = 0.1;
  p.rmax = 0.166;
  p.gap = 0.021 * p.rmin;
  p.seed = 7;
  /* settling to 1e-4 and the bonded assembly to 1e-6: unbonded granular settling creeps
   * (rearrangement bursts) for 1e5-1e6 steps between 1e-4 and 1e-6, the bonded assembly does
   * not; the stresses are read in the bonded equilibrium */
  p.settle_ratio = 1e-4;
  p.bonded_ratio = 1e-6;
  dem_assembly_report rep;
  int rc = dem_assembly_generate(s, &p, &rep);
  if (rc)
    fprintf(stderr, "generate: %s\n", doline_errmsg());
  CHECK(rc == DOLINE_OK);
  printf("column %g x %g m: %d particles (%d overlapping at placement), placed porosity %.4f, "
         "settled porosity %.4f, bulk density %.1f kg/m^3, surface %.3f m, top %.3f m, %d bonds\n",
         p.width, p.height, rep.particles, rep.rsa_overlapping, rep.porosity_placed, rep.porosity,
         rep.bulk_density, rep.y_surface, rep.y_top, rep.bonds);
  printf("phases: relax %lld steps %.2f s (ratio %.2g, %s), settle %lld steps %.2f s (ratio %.2g, "
         "%s), bonded %lld steps %.2f s (ratio %.2g, %s); total %.2f s\n",
         (long long)rep.relax.steps, rep.relax.seconds, rep.relax.ratio,
         rep.relax.converged ? "converged" : "cap", (long long)rep.settle.steps,
         rep.settle.seconds, rep.settle.ratio, rep.settle.converged ? "converged" : "cap",
         (long long)rep.bonded.steps, rep.bonded.seconds, rep.bonded.ratio,
         rep.bonded.converged ? "converged" : "cap", rep.seconds);
  CHECK(rep.settle.converged && rep.bonded.converged);
  CHECK(rep.porosity > 0.1 && rep.porosity < 0.2);

  int n = dem_particle_count(s);
  int *ids = malloc(sizeof(int) * (size_t)n);
  double *y = malloc(sizeof(double) * (size_t)n), *r = malloc(sizeof(double) * (size_t)n),
         *mass = malloc(sizeof(double) * (size_t)n);
  dem_particle_ids(s, ids);
  dem_get_field(s, DEM_Y, n, NULL, y);
  dem_get_field(s, DEM_RADIUS, n, NULL, r);
  dem_get_field(s, DEM_MASS, n, NULL, mass);

  /* Single circles of a few hundred particles scatter by +-15 % (force chains), and the
   * stress is not uniform across the width near the walls; the weight balance holds for the
   * whole width. So at each depth a grid of circles r = 1 m covers the band x in [0, W],
   * y in yc -+ 3 m (centres every 0.5 m; the circle average of a field linear in y is its
   * value at yc). The reference is the equilibrium of the material above the line y = yc: its
   * weight (every disk cut by its segment area) minus the vertical friction the side walls
   * carry above yc (from the wall contacts; about 1 %), and rho_bulk g depth. */
  int nci = 0, cap = 4096;
  dem_contact_info *ci = malloc(sizeof *ci * (size_t)cap);
  while (dem_contacts_get(s, ci, cap, &nci) == DOLINE_ERANGE) {
    cap *= 2;
    ci = realloc(ci, sizeof *ci * (size_t)cap);
  }
  const double depths[] = {4.0, 7.0, 10.0, 13.0, 16.0};
  double worst = 0.0, worst_b = 0.0, k0sum = 0.0;
  for (int k = 0; k < 5; k++) {
    double yc = rep.y_surface - depths[k], sxx = 0, syy = 0, por = 0;
    double xs[17 * 13], ys[17 * 13], rs[17 * 13];
    dem_mcircle mc[17 * 13];
    int nc = 0;
    for (int ix = 0; ix < 17; ix++)
      for (int iy = 0; iy < 13; iy++, nc++)
        xs[nc] = 1.0 + 0.5 * ix, ys[nc] = yc - 3.0 + 0.5 * iy, rs[nc] = 1.0;
    CHECK(dem_measure_circles(s, nc, xs, ys, rs, mc) == DOLINE_OK);
    int neg = 0;
    for (int c = 0; c < nc; c++) {
      sxx += mc[c].sxx / nc, syy += mc[c].syy / nc, por += mc[c].porosity / nc;
      neg += mc[c].syy < 0.0;
    }
    CHECK(neg == nc); /* compression negative everywhere */
    double w = 0.0; /* weight per unit width above yc, Pa */
    for (int i = 0; i < n; i++)
      w += 9.81 * mass[i] * seg_above(y[i], r[i], yc) / (M_PI * r[i] * r[i]);
    double shear = 0.0; /* upward force of the side walls on the particles above yc */
    for (int c = 0; c < nci; c++)
      if ((ci[c].id_b == -1 - rep.walls[0] || ci[c].id_b == -1 - rep.walls[1]) && ci[c].y > yc) {
        double fy = ci[c].fn * ci[c].ny + ci[c].fs * ci[c].nx; /* on the wall */
        shear -= fy;
      }
    double weq = (w - shear) / p.width;
    w /= p.width;
    /* rho_bulk g d with the same wall friction taken off */
    double wb = rep.bulk_density * 9.81 * depths[k] - (w - weq);
    double e = fabs(-syy - weq) / weq, eb = fabs(-syy - wb) / wb;
    worst = fmax(worst, e);
    worst_b = fmax(worst_b, eb);
    k0sum += sxx / syy;
    printf("depth %5.2f m: syy %.4g Pa; weight above %.4g Pa, less wall friction %.4g Pa (err "
           "%.2f %%); rho_bulk g d less wall friction %.4g Pa (err %.2f %%); sxx %.4g Pa, K0 %.3f, porosity %.4f\n",
           depths[k], syy, -w, -weq, 100 * e, -wb, 100 * eb, sxx, sxx / syy, por);
    CHECK_REL(-syy, weq, 0.03);
    CHECK_REL(-syy, wb, 0.03);
  }
  free(ci);
  printf("worst error vs weight above %.2f %%, vs rho_bulk g d %.2f %%; mean K0 %.3f\n",
         100 * worst, 100 * worst_b, k0sum / 5);
  double wl[2], wr[2], wb_[2], wt = 0.0;
  dem_wall_force(s, rep.walls[0], &wl[0], &wl[1]);
  dem_wall_force(s, rep.walls[1], &wr[0], &wr[1]);
  dem_wall_force(s, rep.walls[2], &wb_[0], &wb_[1]);
  for (int i = 0; i < n; i++)
    wt += 9.81 * mass[i];
  printf("weight %.6g N/m, bottom wall %.6g, side-wall shear %.4g N/m (%.2f %%); mean lateral "
         "wall stress %.4g Pa\n", wt, -wb_[1], -(wl[1] + wr[1]), -100 * (wl[1] + wr[1]) / wt,
         0.5 * (wr[0] - wl[0]) / (rep.y_surface - p.y0));
  CHECK_REL(-(wb_[1] + wl[1] + wr[1]), wt, 1e-3); /* global vertical balance */
  free(ids), free(y), free(r), free(mass);
  dem_destroy(s);
  return check_report("test_tools_column");
}
