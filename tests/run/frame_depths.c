/* The plane elasticity tensor of a stored assembly at several depths (DESIGN.md section 8:
 * "moduli vary with depth in a DEM ... measure E at several depths before blaming either
 * code"): the frame test of run_void_elastic.c (run_void_int.h) on the "sim" of a doline run
 * checkpoint (stage assembly, e.g. RUNDIR/checkpoint.ck of `doline run
 * cases/benchmark-cavity.ini`), at each depth below the surface YSURF in NLOC places spread
 * over |x| <= XSPAN (m). Prints per depth C11, C22, C12, C66 (GPa), C11/C22, the isotropic
 * projection's plane-strain E and nu and the oedometric M = C22 the run's oedometric step
 * measures. For bench/RESULTS.md; a program, not a test.
 * usage: frame_depths CHECKPOINT YSURF XSPAN NLOC RF DEPTH... (m; RF the frame radius, 10)
 * FRAME_STRAIN in the environment sets the frame strain (default 1e-5, the run's): the secant
 * tensor at a larger strain shows how far the network is from linear at the cavity's strains. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "doline/dem.h"
#include "doline/dem_static.h"
#include "doline/io.h"
#include "run_void_int.h"

int main(int argc, char **argv)
{
  if (argc < 7) {
    fprintf(stderr, "usage: frame_depths CHECKPOINT YSURF XSPAN NLOC RF DEPTH...\n");
    return 2;
  }
  double ysurf = atof(argv[2]), span = atof(argv[3]), rf = atof(argv[5]);
  const char *se = getenv("FRAME_STRAIN");
  const double strain = se ? atof(se) : 1e-5;
  if (!(strain > 0 && strain < 0.01)) {
    fprintf(stderr, "frame_depths: FRAME_STRAIN %s must be in (0, 0.01)\n", se);
    return 2;
  }
  int nloc = atoi(argv[4]);
  if (nloc < 1 || nloc > 64 || !(rf > 0)) {
    fprintf(stderr, "frame_depths: NLOC 1-64, RF > 0\n");
    return 2;
  }
  doline_ckpt *f = NULL;
  const void *snap = NULL;
  size_t n = 0;
  dem_sim *sim = NULL;
  if (doline_ckpt_read(argv[1], &f) || doline_ckpt_section(f, "sim", &snap, &n) ||
      dem_snapshot_read_mem(&sim, snap, n, "sim")) {
    fprintf(stderr, "frame_depths: %s: %s\n", argv[1], doline_errmsg());
    doline_ckpt_destroy(f);
    return 1;
  }
  double rmax = 0;
  int np = dem_particle_count(sim);
  int *ids = malloc((size_t)np * sizeof *ids);
  if (!ids || dem_particle_ids(sim, ids)) {
    fprintf(stderr, "frame_depths: %s\n", ids ? doline_errmsg() : "out of memory");
    free(ids);
    dem_destroy(sim);
    doline_ckpt_destroy(f);
    return 1;
  }
  for (int i = 0; i < np; i++) {
    dem_particle p;
    if (!dem_particle_get(sim, ids[i], &p) && p.r > rmax)
      rmax = p.r;
  }
  free(ids);
  printf("%s: %d particles, rmax %.3f m, frames r = %g m at %d places over |x| <= %g m, strain %g\n", argv[1], np,
         rmax, rf, nloc, span, strain);
  printf("depth_m,C11_GPa,C22_GPa,C12_GPa,C21_GPa,C66_GPa,C11_over_C22,sd_C22_GPa,E_ps_GPa,nu_ps,seconds\n");
  int bad = 0;
  for (int a = 6; a < argc; a++) {
    double d = atof(argv[a]), xc[64], yc[64];
    for (int l = 0; l < nloc; l++) {
      xc[l] = nloc == 1 ? 0.0 : -span + 2.0 * span * l / (nloc - 1);
      yc[l] = ysurf - d;
    }
    run_frame_test ft;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (run_void_frame_test(sim, DEM_SOLVER_STATIC, 1e-8, 200000, nloc, xc, yc, rf, rmax, strain, &ft)) {
      fprintf(stderr, "depth %g m: %s\n", d, doline_errmsg());
      bad = 1;
      continue;
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    printf("%g,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.4f,%.4f,%.1f\n", d, ft.C11 / 1e9, ft.C22 / 1e9, ft.C12 / 1e9,
           ft.C21 / 1e9, ft.C66 / 1e9, ft.C11 / ft.C22, ft.sd_C22 / 1e9, ft.E_ps / 1e9, ft.nu_ps,
           (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec));
    fflush(stdout);
  }
  dem_destroy(sim);
  doline_ckpt_destroy(f);
  return bad;
}
