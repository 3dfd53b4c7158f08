/* Assembly generation: the same seed gives bitwise the same assembly twice (positions, radii,
 * bonds), a different seed a different one; layers assign materials by depth and a particle
 * outside every layer is an error; bad parameters are errors; a step cap reports
 * DOLINE_ENOCONV instead of hanging. A small box (about 120 particles) keeps it fast. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_assembly.h"

typedef struct snap {
  int n, nb;
  double *x, *y, *r;
  int *mat;
} snap;

static int run(unsigned long seed, const dem_layer *lay, int nlay, snap *out, dem_assembly_report *rep)
{
  dem_sim *s;
  dem_material m;
  dem_material_default(&m);
  if (dem_create(&s) || dem_material_add(s, &m, NULL))
    return -1;
  m.density = 2000.0;
  dem_material_add(s, &m, NULL);
  dem_set_threads(s, 2);
  dem_assembly_params p;
  dem_assembly_params_default(&p);
  p.width = 8.0;
  p.height = 6.0;
  p.seed = seed;
  p.layers = lay;
  p.nlayers = nlay;
  /* loose targets: bitwise identity does not need a deep equilibrium, and the test stays
   * fast under the sanitizers */
  p.settle_ratio = 1e-3;
  p.bonded_ratio = 1e-4;
  p.nthreads = 2;
  int rc = dem_assembly_generate(s, &p, rep);
  if (rc) {
    fprintf(stderr, "generate: %s\n", doline_errmsg());
    dem_destroy(s);
    return rc;
  }
  int n = dem_particle_count(s);
  out->n = n;
  out->nb = dem_bond_count(s);
  out->x = malloc(sizeof(double) * n);
  out->y = malloc(sizeof(double) * n);
  out->r = malloc(sizeof(double) * n);
  out->mat = malloc(sizeof(int) * n);
  dem_get_field(s, DEM_X, n, NULL, out->x);
  dem_get_field(s, DEM_Y, n, NULL, out->y);
  dem_get_field(s, DEM_RADIUS, n, NULL, out->r);
  int *ids = malloc(sizeof(int) * n);
  dem_particle_ids(s, ids);
  for (int k = 0; k < n; k++) {
    dem_particle q;
    dem_particle_get(s, ids[k], &q);
    out->mat[k] = q.material;
  }
  free(ids);
  dem_destroy(s);
  return 0;
}

static void snap_free(snap *a) { free(a->x), free(a->y), free(a->r), free(a->mat); }

int main(void)
{
  dem_layer lay[2] = {{-INFINITY, 2.5, 0}, {2.5, INFINITY, 1}};
  snap a, b, c;
  dem_assembly_report ra, rb, rc_;
  CHECK(run(11, lay, 2, &a, &ra) == 0);
  CHECK(run(11, lay, 2, &b, &rb) == 0);
  CHECK(run(12, lay, 2, &c, &rc_) == 0);
  printf("seed 11: %d particles, %d bonds, porosity %.4f, settle %lld steps, bonded %lld steps\n",
         a.n, a.nb, ra.porosity, (long long)ra.settle.steps, (long long)ra.bonded.steps);
  CHECK(a.n == b.n && a.nb == b.nb && a.n > 100);
  CHECK(memcmp(a.x, b.x, sizeof(double) * a.n) == 0);
  CHECK(memcmp(a.y, b.y, sizeof(double) * a.n) == 0);
  CHECK(memcmp(a.r, b.r, sizeof(double) * a.n) == 0);
  CHECK(ra.settle.steps == rb.settle.steps && ra.bonded.steps == rb.bonded.steps);
  int same = c.n == a.n && memcmp(a.x, c.x, sizeof(double) * a.n) == 0;
  CHECK(!same);
  CHECK(ra.settle.converged && ra.bonded.converged);
  /* layers: depth below the top of the assembly (y_top) */
  int wrong = 0, n0 = 0, n1 = 0;
  for (int k = 0; k < a.n; k++) {
    int want = (ra.y_top - a.y[k]) < 2.5 ? 0 : 1;
    wrong += a.mat[k] != want;
    n0 += a.mat[k] == 0, n1 += a.mat[k] == 1;
  }
  printf("layers: %d in the top layer, %d below, %d misassigned\n", n0, n1, wrong);
  CHECK(wrong == 0 && n0 > 10 && n1 > 10);
  snap_free(&a), snap_free(&b), snap_free(&c);

  /* a gap between layers: the particles there are an error */
  dem_layer gap[2] = {{-INFINITY, 2.0, 0}, {3.0, INFINITY, 1}};
  snap d;
  dem_assembly_report rd;
  CHECK(run(11, gap, 2, &d, &rd) == DOLINE_EINVAL);

  /* bad parameters, a sim with particles, and a step cap */
  dem_sim *s;
  dem_material m;
  dem_material_default(&m);
  dem_create(&s);
  dem_assembly_params p;
  dem_assembly_params_default(&p);
  dem_assembly_report r;
  CHECK(dem_assembly_generate(s, &p, &r) == DOLINE_EINVAL); /* no material */
  dem_material_add(s, &m, NULL);
  p.width = 8.0, p.height = 6.0;
  p.rmin = -1.0;
  CHECK(dem_assembly_generate(s, &p, &r) == DOLINE_EINVAL);
  p.rmin = 0.24;
  p.porosity = 0.05;
  CHECK(dem_assembly_generate(s, &p, &r) == DOLINE_ERANGE);
  p.porosity = 0.2;
  p.settle_steps = 50;
  int rc = dem_assembly_generate(s, &p, &r);
  CHECK(rc == DOLINE_ENOCONV);
  CHECK(!r.settle.converged && r.settle.steps == 50);
  printf("step cap: status %d (%s)\n", rc, doline_errmsg());
  CHECK(dem_assembly_generate(s, &p, &r) == DOLINE_EINVAL); /* particles present */
  dem_destroy(s);
  return check_report("test_tools_assembly_seed");
}
