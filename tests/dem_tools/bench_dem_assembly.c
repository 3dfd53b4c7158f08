/* Timing of assembly generation (bench/RESULTS.md, "DEM assembly" and "DEM assembly: fast
 * generation"), label long.
 * Usage: bench_dem_assembly [W H [settle_cap [seed [settle_ratio]]]] [--deposit] [--static]
 * without arguments a 128 m x 64 m box (about 20 000 particles of R 0.24-0.40 m, Table B1).
 * --deposit: placement DEM_PLACE_DEPOSIT; --static: settle_static = 1.
 * Prints the report of every phase (wall and process CPU time), and the bulk figures of the
 * bonded assembly: porosity, bulk density, and at mid-depth the mean stress of a band of
 * measurement circles (r = 2 m, centres every 2 m across the width 4 m from the walls, three
 * rows 2 m apart) against the overburden rho_bulk g d, and K0 = sxx / syy. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "doline/dem.h"
#include "doline/dem_assembly.h"
#include "doline/dem_measure.h"

static double cpu(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
  dem_sim *s;
  dem_material m;
  dem_material_default(&m);
  if (dem_create(&s) || dem_material_add(s, &m, NULL))
    return 1;
  dem_assembly_params p;
  dem_assembly_params_default(&p);
  double pos[5];
  int npos = 0;
  for (int a = 1; a < argc; a++) {
    if (!strcmp(argv[a], "--deposit"))
      p.placement = DEM_PLACE_DEPOSIT;
    else if (!strcmp(argv[a], "--static"))
      p.settle_static = 1;
    else if (npos < 5)
      pos[npos++] = atof(argv[a]);
  }
  p.width = npos >= 2 ? pos[0] : 128.0;
  p.height = npos >= 2 ? pos[1] : 64.0;
  if (npos > 2)
    p.settle_steps = (int64_t)pos[2];
  if (npos > 3)
    p.seed = (unsigned long)pos[3];
  if (npos > 4)
    p.settle_ratio = pos[4];
  dem_assembly_report r;
  double c0 = cpu();
  int rc = dem_assembly_generate(s, &p, &r);
  double c1 = cpu();
  printf("box %g m x %g m, seed %lu, placement %s%s, settle ratio %g: status %d %s\n", p.width,
         p.height, p.seed, p.placement == DEM_PLACE_DEPOSIT ? "deposit" : "expand",
         p.settle_static ? " + static" : "", p.settle_ratio, rc, rc ? doline_errmsg() : "");
  printf("particles %d (placement overlapping/stuck %d), porosity placed %.4f settled %.4f, bulk "
         "density %.1f kg/m^3, surface %.3f m, bonds %d\n",
         r.particles, r.rsa_overlapping, r.porosity_placed, r.porosity, r.bulk_density,
         r.y_surface, r.bonds);
  printf("place %.2f s | relax %lld steps %.2f s ratio %.3g | predict %lld static steps %.2f s "
         "ratio %.3g | settle %lld steps %.2f s ratio %.3g %s | bonded %lld steps %.2f s ratio "
         "%.3g %s | total %.2f s wall, %.2f s CPU\n",
         r.place.seconds, (long long)r.relax.steps, r.relax.seconds, r.relax.ratio,
         (long long)r.predict.steps, r.predict.seconds, r.predict.ratio,
         (long long)r.settle.steps, r.settle.seconds, r.settle.ratio,
         r.settle.converged ? "converged" : "NOT converged", (long long)r.bonded.steps,
         r.bonded.seconds, r.bonded.ratio, r.bonded.converged ? "converged" : "NOT converged",
         r.seconds, c1 - c0);
  if (rc == DOLINE_OK) {
    const double depth = 0.5 * (r.y_surface - p.y0);
    int nc = 0, cap = 3 * (int)(p.width / 2.0 + 1);
    double *xs = malloc(sizeof(double) * cap), *ys = malloc(sizeof(double) * cap),
           *rs = malloc(sizeof(double) * cap);
    dem_mcircle *mc = malloc(sizeof(dem_mcircle) * cap);
    for (int row = -1; row <= 1; row++)
      for (double xc = p.x0 + 4.0; xc <= p.x0 + p.width - 4.0 && nc < cap; xc += 2.0, nc++)
        xs[nc] = xc, ys[nc] = r.y_surface - depth + 2.0 * row, rs[nc] = 2.0;
    dem_measure_circles(s, nc, xs, ys, rs, mc);
    double sxx = 0, syy = 0, por = 0, k0min = INFINITY, k0max = -INFINITY;
    for (int c = 0; c < nc; c++) {
      sxx += mc[c].sxx / nc, syy += mc[c].syy / nc, por += mc[c].porosity / nc;
      double k = mc[c].sxx / mc[c].syy;
      k0min = fmin(k0min, k), k0max = fmax(k0max, k);
    }
    double ov = r.bulk_density * 9.81 * depth;
    printf("mid-depth %.2f m, %d circles r 2 m: syy %.5g Pa vs rho_bulk g d %.5g Pa (%.2f %%), "
           "sxx %.5g Pa, K0 %.3f (circles %.3f..%.3f), circle porosity %.4f\n",
           depth, nc, syy, -ov, 100.0 * (-syy - ov) / ov, sxx, sxx / syy, k0min, k0max, por);
    free(xs), free(ys), free(rs), free(mc);
  }
  dem_destroy(s);
  return rc ? 1 : 0;
}
