/* Timing of assembly generation (bench/RESULTS.md, "DEM assembly"), label long.
 * Usage: bench_dem_assembly [W H [settle_cap [seed [settle_ratio]]]]; without arguments a 128 m x 64 m box
 * (about 20 000 particles of R 0.24-0.40 m, Table B1). Prints the report of every phase. */
#include <stdio.h>
#include <stdlib.h>

#include "doline/dem.h"
#include "doline/dem_assembly.h"

int main(int argc, char **argv)
{
  dem_sim *s;
  dem_material m;
  dem_material_default(&m);
  if (dem_create(&s) || dem_material_add(s, &m, NULL))
    return 1;
  dem_assembly_params p;
  dem_assembly_params_default(&p);
  p.width = argc > 2 ? atof(argv[1]) : 128.0;
  p.height = argc > 2 ? atof(argv[2]) : 64.0;
  if (argc > 3)
    p.settle_steps = atoll(argv[3]);
  if (argc > 4)
    p.seed = strtoul(argv[4], NULL, 10);
  if (argc > 5)
    p.settle_ratio = atof(argv[5]);
  dem_assembly_report r;
  int rc = dem_assembly_generate(s, &p, &r);
  printf("box %g m x %g m, seed %lu, settle ratio %g: status %d %s\n", p.width, p.height, p.seed, p.settle_ratio, rc,
         rc ? doline_errmsg() : "");
  printf("particles %d (RSA overlapping %d), porosity placed %.4f settled %.4f, bulk density "
         "%.1f kg/m^3, surface %.3f m, bonds %d\n",
         r.particles, r.rsa_overlapping, r.porosity_placed, r.porosity, r.bulk_density,
         r.y_surface, r.bonds);
  printf("place %.2f s | relax %lld steps %.2f s ratio %.3g | settle %lld steps %.2f s ratio %.3g "
         "%s | bonded %lld steps %.2f s ratio %.3g %s | total %.2f s\n",
         r.place.seconds, (long long)r.relax.steps, r.relax.seconds, r.relax.ratio,
         (long long)r.settle.steps, r.settle.seconds, r.settle.ratio,
         r.settle.converged ? "converged" : "NOT converged", (long long)r.bonded.steps,
         r.bonded.seconds, r.bonded.ratio, r.bonded.converged ? "converged" : "NOT converged",
         r.seconds);
  dem_destroy(s);
  return rc ? 1 : 0;
}
