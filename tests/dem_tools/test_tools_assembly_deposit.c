/* Fast generation (placement DEM_PLACE_DEPOSIT, dem/assembly_deposit.c) of a Table B1
 * assembly (R 0.24-0.40 m) in a 40 m x 24 m box:
 *  - the deposit itself (settling cap 0): no pair overlaps by more than 1e-6 (Ra + Rb) (the
 *    contacts it makes overlap by 1e-7 (Ra + Rb)), no disk crosses a wall, every disk touches
 *    the floor or at least two others or one and a side wall (it rests), porosity 0.17-0.21;
 *  - the full generation reaches the settled ratio 1e-6 and the bonded 1e-5 (A2 end state);
 *  - equilibrium under gravity: the mean vertical stress of a band of measurement circles at
 *    6, 10 and 14 m depth equals rho_bulk g d (measured bulk density, mean surface height),
 *    less the side-wall friction above, within 3 %; the walls carry the whole weight (1e-3);
 *  - the same seed gives bitwise the same assembly, another seed a different deposit;
 *  - the optional static predictor (settle_static = 1) reaches the same targets. */
#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_assembly.h"
#include "doline/dem_measure.h"

#define W 40.0
#define H 24.0

static dem_sim *make(unsigned long seed, int64_t settle_cap, int st, dem_assembly_report *rep,
                     int *rc)
{
  dem_sim *s;
  dem_material m;
  dem_material_default(&m);
  if (dem_create(&s) || dem_material_add(s, &m, NULL))
    return NULL;
  dem_assembly_params p;
  dem_assembly_params_default(&p);
  p.width = W;
  p.height = H;
  p.seed = seed;
  p.placement = DEM_PLACE_DEPOSIT;
  p.settle_steps = settle_cap;
  p.settle_static = st;
  p.nthreads = 2;
  dem_set_threads(s, 2);
  *rc = dem_assembly_generate(s, &p, rep);
  return s;
}

static double *field(dem_sim *s, dem_field f)
{
  int n = dem_particle_count(s);
  double *v = malloc(sizeof(double) * (size_t)n);
  dem_get_field(s, f, n, NULL, v);
  return v;
}

int main(void)
{
  /* 1. the deposit */
  dem_assembly_report r0;
  int rc;
  dem_sim *s = make(3, 0, 0, &r0, &rc);
  CHECK(s && rc == DOLINE_ENOCONV && r0.settle.steps == 0);
  int n = dem_particle_count(s);
  double *x = field(s, DEM_X), *y = field(s, DEM_Y), *r = field(s, DEM_RADIUS);
  int *touch = calloc((size_t)n, sizeof(int)), bad_ov = 0, out = 0, unsupported = 0;
  double worst = 0.0;
  for (int i = 0; i < n; i++) {
    /* wall contacts overlap by 1e-7 R */
    if (x[i] - r[i] < -1e-6 * r[i] || x[i] + r[i] > W + 1e-6 * r[i] || y[i] - r[i] < -1e-6 * r[i])
      out++;
    for (int j = i + 1; j < n; j++) {
      double dx = x[j] - x[i], dy = y[j] - y[i], rs = r[i] + r[j];
      if (fabs(dx) >= rs || fabs(dy) >= rs)
        continue;
      double ov = rs - hypot(dx, dy);
      if (ov > -1e-9 * rs)
        touch[i]++, touch[j]++;
      worst = fmax(worst, ov / rs);
      bad_ov += ov > 1e-6 * rs;
    }
  }
  for (int i = 0; i < n; i++) {
    int floor = y[i] - r[i] < 1e-6, wall = x[i] - r[i] < 1e-6 || x[i] + r[i] > W - 1e-6;
    if (!floor && touch[i] < 2 && !(wall && touch[i] >= 1))
      unsupported++;
  }
  printf("deposit: %d particles (%d stuck), porosity below the mean surface %.4f, largest overlap "
         "%.3g (Ra + Rb), %d overlapping more than 1e-6, %d across a wall, %d not resting, %.3f s\n",
         n, r0.rsa_overlapping, r0.porosity_placed, worst, bad_ov, out, unsupported,
         r0.place.seconds);
  CHECK(n > 2000 && r0.rsa_overlapping == 0);
  CHECK(bad_ov == 0 && out == 0 && unsupported == 0);
  CHECK(worst > 0.5e-7 && worst < 2e-7);
  CHECK(r0.porosity_placed > 0.17 && r0.porosity_placed < 0.21);
  free(x), free(y), free(r), free(touch);
  dem_destroy(s);

  /* 2. full generation, twice with one seed, once with another */
  dem_assembly_report ra, rb, rc_;
  int rca, rcb, rcc;
  dem_sim *a = make(3, 2000000, 0, &ra, &rca), *b = make(3, 2000000, 0, &rb, &rcb),
          *c = make(4, 0, 0, &rc_, &rcc); /* another seed: its deposit differs */
  CHECK(a && b && c && rca == DOLINE_OK && rcb == DOLINE_OK && rcc == DOLINE_ENOCONV);
  printf("generated: porosity %.4f, bulk density %.1f kg/m^3, surface %.3f m, %d bonds; settle "
         "%lld steps ratio %.3g, bonded %lld steps ratio %.3g, %.2f s\n",
         ra.porosity, ra.bulk_density, ra.y_surface, ra.bonds, (long long)ra.settle.steps,
         ra.settle.ratio, (long long)ra.bonded.steps, ra.bonded.ratio, ra.seconds);
  CHECK(ra.settle.converged && ra.settle.ratio <= 1e-6);
  CHECK(ra.bonded.converged && ra.bonded.ratio <= 1e-5);
  CHECK(ra.porosity > 0.17 && ra.porosity < 0.21);
  CHECK(ra.bonds > n);
  n = dem_particle_count(a);
  double *xa = field(a, DEM_X), *xb = field(b, DEM_X), *ya = field(a, DEM_Y),
         *yb = field(b, DEM_Y), *xc = field(c, DEM_X);
  CHECK(dem_particle_count(b) == n && dem_bond_count(a) == dem_bond_count(b));
  CHECK(memcmp(xa, xb, sizeof(double) * (size_t)n) == 0);
  CHECK(memcmp(ya, yb, sizeof(double) * (size_t)n) == 0);
  CHECK(ra.settle.steps == rb.settle.steps && ra.bonded.steps == rb.bonded.steps);
  CHECK(dem_particle_count(c) != n || memcmp(xa, xc, sizeof(double) * (size_t)n) != 0);
  free(xa), free(xb), free(yb), free(xc);

  /* 3. equilibrium under gravity */
  int nci = 0, cap = 8192;
  dem_contact_info *ci = malloc(sizeof *ci * (size_t)cap);
  while (dem_contacts_get(a, ci, cap, &nci) == DOLINE_ERANGE) {
    cap *= 2;
    ci = realloc(ci, sizeof *ci * (size_t)cap);
  }
  double *mass = field(a, DEM_MASS), wt = 0.0;
  for (int i = 0; i < n; i++)
    wt += 9.81 * mass[i];
  const double depths[3] = {6.0, 10.0, 14.0};
  double k0sum = 0.0;
  for (int k = 0; k < 3; k++) {
    const double yl = ra.y_surface - depths[k];
    /* circles r = 2 m every 1 m across the width (2 m from the walls), 5 rows -2..2 m */
    enum { NX = 37, NY = 5 };
    double xs[NX * NY], ys[NX * NY], rs[NX * NY];
    dem_mcircle mc[NX * NY];
    int nc = 0;
    for (int ix = 0; ix < NX; ix++)
      for (int iy = 0; iy < NY; iy++, nc++)
        xs[nc] = 2.0 + ix, ys[nc] = yl - 2.0 + iy, rs[nc] = 2.0;
    CHECK(dem_measure_circles(a, nc, xs, ys, rs, mc) == DOLINE_OK);
    double sxx = 0.0, syy = 0.0;
    for (int q = 0; q < nc; q++)
      sxx += mc[q].sxx / nc, syy += mc[q].syy / nc;
    double shear = 0.0; /* upward side-wall friction on the particles above yl */
    for (int q = 0; q < nci; q++)
      if ((ci[q].id_b == -1 - ra.walls[0] || ci[q].id_b == -1 - ra.walls[1]) && ci[q].y > yl)
        shear -= ci[q].fn * ci[q].ny + ci[q].fs * ci[q].nx;
    const double ov = ra.bulk_density * 9.81 * depths[k], want = ov - shear / W;
    printf("depth %4.1f m: syy %.5g Pa, rho_bulk g d %.5g Pa less wall friction %.4g Pa: %.5g "
           "(err %.2f %%); sxx %.5g Pa, K0 %.3f\n",
           depths[k], syy, -ov, shear / W, -want, 100.0 * (-syy - want) / want, sxx, sxx / syy);
    CHECK_REL(-syy, want, 0.03);
    k0sum += sxx / syy;
  }
  printf("mean K0 %.3f\n", k0sum / 3.0);
  CHECK(k0sum / 3.0 > 0.1 && k0sum / 3.0 < 1.0);
  double fl[2], fr[2], fb[2];
  dem_wall_force(a, ra.walls[0], &fl[0], &fl[1]);
  dem_wall_force(a, ra.walls[1], &fr[0], &fr[1]);
  dem_wall_force(a, ra.walls[2], &fb[0], &fb[1]);
  printf("weight %.6g N/m, walls carry %.6g N/m\n", wt, -(fb[1] + fl[1] + fr[1]));
  CHECK_REL(-(fb[1] + fl[1] + fr[1]), wt, 1e-3);
  free(ci), free(mass), free(ya);
  dem_destroy(a), dem_destroy(b), dem_destroy(c);

  /* 4. the static predictor before settling reaches the same targets; bad options */
  dem_assembly_report rs;
  int rcs;
  dem_sim *d = make(3, 2000000, 1, &rs, &rcs);
  printf("static predictor: %lld static steps, ratio after %.3g, %.2f s; settle %lld steps, "
         "bonded %lld steps\n", (long long)rs.predict.steps, rs.predict.ratio, rs.predict.seconds,
         (long long)rs.settle.steps, (long long)rs.bonded.steps);
  CHECK(d && rcs == DOLINE_OK && rs.predict.steps >= 1);
  CHECK(rs.settle.converged && rs.bonded.converged);
  dem_destroy(d);
  d = make(3, 0, 2, &rs, &rcs);
  CHECK(rcs == DOLINE_EINVAL);
  dem_destroy(d);
  return check_report("test_tools_assembly_deposit");
}
