/* Calls one function of each installed doline library and prints the results. */
#include <stdio.h>

#include <doline/bem.h>
#include <doline/bem_analytic.h>
#include <doline/coupling.h>
#include <doline/dem.h>
#include <doline/io.h>
#include <doline/plot.h>

int main(void)
{
  /* io */
  printf("doline %s\n", doline_version());

  /* bem: Kirsch surface subsidence above the paper's benchmark cavity (-0.218 mm). */
  bem_analytic_params ap;
  bem_analytic_params_default(&ap);
  double x0 = 0.0, ux, uy;
  if (bem_analytic_kirsch_surface(&ap, 1, &x0, &ux, &uy) != DOLINE_OK)
    return 1;
  printf("bem: Kirsch Uy(0) = %.4f mm\n", 1e3 * uy);

  /* dem: two touching disks settle under gravity on nothing: a free fall of one step. */
  dem_sim *sim = NULL;
  dem_material mat;
  dem_material_default(&mat);
  int m, a;
  if (dem_create(&sim) || dem_material_add(sim, &mat, &m) || dem_particle_add(sim, 0, 0, 0.3, m, &a) ||
      dem_set_gravity(sim, 0, -9.81) || dem_cycle(sim, 10)) {
    fprintf(stderr, "consumer: %s\n", doline_errmsg());
    dem_destroy(sim);
    return 1;
  }
  dem_particle p;
  dem_particle_get(sim, a, &p);
  printf("dem: %d particle, vy after 10 steps %s 0\n", dem_particle_count(sim), p.vy < 0 ? "<" : ">=");
  dem_destroy(sim);

  /* plot: nice ticks of [-0.07, 0.23] are 0.05 apart. */
  double step;
  size_t nt = plot_nice_ticks(-0.07, 0.23, 7, NULL, 0, &step);
  printf("plot: %zu ticks, step %.2f\n", nt, step);

  /* coupling: De/Di of a V-shaped trough 2 m deep; 5 % crossings at |x| = 9.5 m. */
  double x[21], y[21];
  for (int i = 0; i < 21; i++) {
    x[i] = -20.0 + 2.0 * i;
    y[i] = x[i] < -10 || x[i] > 10 ? 0.0 : -2.0 * (1.0 - (x[i] < 0 ? -x[i] : x[i]) / 10.0);
  }
  cpl_depression d;
  if (cpl_depression_measure(x, y, 21, 0.05, &d) != DOLINE_OK) {
    fprintf(stderr, "consumer: %s\n", doline_errmsg());
    return 1;
  }
  printf("coupling: De %.3f m, Di %.3f m\n", d.De, d.Di);
  return d.De == 2.0 && d.Di > 18.99 && d.Di < 19.01 && p.vy < 0 && step > 0.0499 && step < 0.0501 ? 0 : 1;
}
