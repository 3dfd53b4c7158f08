/* doline bench: DEM throughput benchmarks (issue 4 item 9).
 *   doline bench contacts [--nx 200] [--ny 200] [--steps 2000] [--threads T]
 *     the problem of shared/bench/lammps/in.dense2d: hexagonal lattice (LAMMPS `lattice hex
 *     0.6398`) of 0.64 m disks filling x in [0.5, nx - 0.5], y in [0.5, ny]; density 2500;
 *     constant Hookean kn = 5e9 N/m, ks = 2/7 kn with shear history, friction 0.5, no damping;
 *     gravity 9.81; frictional floor at y = 0; dt = 1e-4 s; skin 0.1 m (LAMMPS `neighbor
 *     0.1 bin`); 200 warm-up steps, then the timed steps.
 *   doline bench bonded [--nx 158] [--ny 158] [--steps 2000] [--threads T]
 *     a bonded Table 1 / Table B1 assembly: a hexagonal LATTICE of touching R = 0.32 m disks
 *     (nx x ny particles, 158 x 158 = 24 964), every touching pair parallel-bonded, in a box
 *     of three walls; E* = Eb = 5 GPa, kappa = 2.5, mu 0.5, beta_n 0.7, sigma_c = c = 1000 MPa,
 *     phi 30 deg, local damping 0.7, gravity, automatic time step; 200 warm-up steps.
 * Both print the last line `particle_steps_per_s <value>` (wall clock); before it the CPU
 * time of the timed steps and particle_steps_per_cpu_s (all threads' CPU time: on a machine
 * shared with other jobs the wall clock measures the load as much as the code). bonded also
 * prints the peak resident memory per particle. */
#define _POSIX_C_SOURCE 200809L /* getrusage */
#include <math.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "doline/dem.h"
#include "doline/io.h"

const char cmd_bench_summary[] = "DEM throughput benchmarks (contacts, bonded)";

/* CPU time of the process (user + system, all threads), s: on a shared machine the CPU
 * time the run got is a second, load-independent view of its cost. */
static double cpu(void)
{
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
         (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

static void usage(FILE *f)
{
  fprintf(f, "usage: doline bench contacts [--nx 200] [--ny 200] [--steps 2000] [--threads T]\n"
             "       doline bench bonded [--nx 158] [--ny 158] [--steps 2000] [--threads T]\n");
}

static int fail(dem_sim *s, const char *what)
{
  fprintf(stderr, "doline bench: %s: %s\n", what, doline_errmsg());
  dem_destroy(s);
  return 1;
}

static int contacts(int nx, int ny, long steps, int threads)
{
  dem_sim *s;
  if (dem_create(&s))
    return fail(NULL, "create");
  if (threads > 0)
    dem_set_threads(s, threads);
  dem_material m;
  dem_material_default(&m);
  m.kn = 5e9;
  m.kratio = 3.5; /* kt = 2/7 kn */
  m.friction = 0.5;
  m.damp_n = m.damp_s = 0.0;
  int mat;
  if (dem_material_add(s, &m, &mat))
    return fail(s, "material");
  /* LAMMPS `lattice hex a`: basis (0, 0), (1/2, 1/2) in a cell a x sqrt(3) a */
  const double a = 0.6398, b = sqrt(3.0) * a, r = 0.32;
  const double xlo = 0.5, xhi = nx - 0.5, ylo = 0.5, yhi = ny;
  for (int j = 0; j * b <= yhi + b; j++)
    for (int q = 0; q < 2; q++)
      for (int i = 0; i * a <= xhi + a; i++) {
        double x = (i + 0.5 * q) * a, y = (j + 0.5 * q) * b;
        if (x >= xlo && x <= xhi && y >= ylo && y <= yhi && dem_particle_add(s, x, y, r, mat, NULL))
          return fail(s, "particle");
      }
  dem_wall floor = {-1.0, 0.0, nx + 1.0, 0.0, 0.0, 0.0, 0.0, 5e9, 3.5, 0.5};
  if (dem_wall_add(s, &floor, NULL))
    return fail(s, "wall");
  dem_set_gravity(s, 0.0, -9.81);
  dem_set_damping(s, 0.0);
  dem_set_timestep(s, 1e-4);
  dem_set_skin(s, 0.1);
  int n = dem_particle_count(s);
  printf("bench contacts: %d particles, nx %d ny %d, %ld steps, threads %d\n", n, nx, ny, steps,
         threads);
  if (dem_cycle(s, 200))
    return fail(s, "warm-up");
  int rb0 = dem_neighbor_rebuilds(s);
  double t0 = doline_clock_seconds(), c0 = cpu();
  if (dem_cycle(s, steps))
    return fail(s, "cycle");
  double t = doline_clock_seconds() - t0, c = cpu() - c0;
  printf("time %.3f s, cpu %.3f s, neighbour rebuilds %d\n", t, c, dem_neighbor_rebuilds(s) - rb0);
  printf("particle_steps_per_cpu_s %.0f\n", (double)n * (double)steps / c);
  printf("particle_steps_per_s %.0f\n", (double)n * (double)steps / t);
  dem_destroy(s);
  return 0;
}

static int bonded(int nx, int ny, long steps, int threads)
{
  dem_sim *s;
  if (dem_create(&s))
    return fail(NULL, "create");
  if (threads > 0)
    dem_set_threads(s, threads);
  dem_material m;
  dem_material_default(&m); /* Table 1 / B1 benchmark material */
  int mat;
  if (dem_material_add(s, &m, &mat))
    return fail(s, "material");
  const double r = 0.32, a = 2.0 * r, h = sqrt(3.0) * r;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++)
      if (dem_particle_add(s, r + a * i + r * (j & 1), r + h * j, r, mat, NULL))
        return fail(s, "particle");
  double W = a * nx + r, H = h * ny + 2 * r;
  dem_wall w = {0.0, 0.0, W, 0.0, 0.0, 0.0, 5e9, 0.0, 2.5, 0.5};
  dem_wall_add(s, &w, NULL);
  w = (dem_wall){0.0, 0.0, 0.0, H, 0.0, 0.0, 5e9, 0.0, 2.5, 0.5};
  dem_wall_add(s, &w, NULL);
  w = (dem_wall){W, 0.0, W, H, 0.0, 0.0, 5e9, 0.0, 2.5, 0.5};
  dem_wall_add(s, &w, NULL);
  dem_set_gravity(s, 0.0, -9.81);
  dem_set_damping(s, 0.7);
  dem_set_gap(s, 2.1e-2 * 0.24); /* Table B1 surface gap */
  int nb = 0;
  if (dem_bonds_install(s, -1.0, &nb))
    return fail(s, "bonds");
  double dt;
  dem_timestep(s, &dt);
  int n = dem_particle_count(s);
  printf("bench bonded: %d particles (hexagonal lattice, R 0.32 m), %d bonds, dt %.3e s, "
         "%ld steps, threads %d\n", n, nb, dt, steps, threads);
  if (dem_cycle(s, 200))
    return fail(s, "warm-up");
  int rb0 = dem_neighbor_rebuilds(s);
  double t0 = doline_clock_seconds(), c0 = cpu();
  if (dem_cycle(s, steps))
    return fail(s, "cycle");
  double t = doline_clock_seconds() - t0, c = cpu() - c0;
  printf("cpu %.3f s, particle_steps_per_cpu_s %.0f\n", c, (double)n * (double)steps / c);
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  printf("time %.3f s, neighbour rebuilds %d, solve ratio %.3e, bonds %d\n", t,
         dem_neighbor_rebuilds(s) - rb0, dem_solve_ratio(s), dem_bond_count(s));
  printf("peak_rss_bytes %ld\npeak_rss_bytes_per_particle %.0f\n", ru.ru_maxrss * 1024L,
         ru.ru_maxrss * 1024.0 / n);
  printf("particle_steps_per_s %.0f\n", (double)n * (double)steps / t);
  dem_destroy(s);
  return 0;
}

int cmd_bench(int argc, char **argv)
{
  if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  int is_contacts = !strcmp(argv[1], "contacts");
  if (!is_contacts && strcmp(argv[1], "bonded")) {
    fprintf(stderr, "doline bench: unknown benchmark '%s'\n", argv[1]);
    usage(stderr);
    return 2;
  }
  int nx = is_contacts ? 200 : 158, ny = nx, threads = 0;
  long steps = 2000;
  for (int k = 2; k < argc; k++) {
    if (k + 1 >= argc) {
      fprintf(stderr, "doline bench: option %s needs a value\n", argv[k]);
      return 2;
    }
    char *end;
    errno = 0;
    long v = strtol(argv[k + 1], &end, 10);
    /* the grid sizes and threads are ints: 4294967297 was taken as 1 */
    const long top = strcmp(argv[k], "--steps") ? 100000 : LONG_MAX;
    if (end == argv[k + 1] || *end || v <= 0 || errno == ERANGE || v > top) {
      fprintf(stderr, "doline bench: %s wants an integer 1..%ld, got '%s'\n", argv[k], top, argv[k + 1]);
      return 2;
    }
    if (!strcmp(argv[k], "--nx"))
      nx = (int)v;
    else if (!strcmp(argv[k], "--ny"))
      ny = (int)v;
    else if (!strcmp(argv[k], "--steps"))
      steps = v;
    else if (!strcmp(argv[k], "--threads"))
      threads = (int)v;
    else {
      fprintf(stderr, "doline bench: unknown option %s\n", argv[k]);
      usage(stderr);
      return 2;
    }
    k++;
  }
  return is_contacts ? contacts(nx, ny, steps, threads) : bonded(nx, ny, steps, threads);
}
