/* test_assembly_anneal: the generation of an annealing (mud) assembly settles unbonded and
 * bonds it afterwards (paper A2 steps 3-4; annealing re-forms FAILED bonds, B5.1 step 2).
 * Before the fix, annealing was on while the mud settled: every touching pair was bonded as it
 * touched, the bonds broke and re-formed (30 m x 20 m box: 30 567 breaks during settling) and
 * dem_bonds_install then reported only the few gap pairs still unbonded (179 of 1467 particles).
 * Here, on the rock-test box (10 m x 8 m, ~200 particles, Table 3 mud):
 *  - the settling is that of the same material without annealing, bit for bit (same steps,
 *    porosity, positions);
 *  - the bonds are installed at most contacts: >= 1.2 per particle (coordination >= 2.4; the
 *    touching pairs of a settled 2-D frictional packing number ~1.5 per particle) and at every
 *    particle-particle contact that carries force;
 *  - no bond breaks before the bonded cycling, and few in it (the bonds start at zero force
 *    in a static packing): breaks <= 2 % of the bonds, intact bonds >= 95 % of those installed;
 *  - the caller's material (annealing on) is as given on return. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_assembly.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static void mud(dem_material *m, int anneal)
{
  dem_material_default(m);
  m->density = 2715.0;
  m->emod = 0.1e9;
  m->kratio = 2.5;
  m->friction = 0.5;
  m->damp_n = 0.7;
  m->damp_s = 0.0;
  m->pb_emod = 0.1e9;
  m->pb_kratio = 2.5;
  m->pb_ten = 0.1e6;
  m->pb_coh = 0.02e6;
  m->pb_phi = 2.4 * M_PI / 180.0;
  m->anneal = anneal;
}

static int generate(int anneal, dem_sim **out, dem_assembly_report *rep, double **xy)
{
  dem_sim *s = NULL;
  dem_material m;
  mud(&m, anneal);
  int mat, rc;
  if ((rc = dem_create(&s)) || (rc = dem_set_threads(s, 1)) || (rc = dem_material_add(s, &m, &mat)))
    return rc;
  dem_assembly_params ap;
  dem_assembly_params_default(&ap);
  ap.width = 10.0;
  ap.height = 8.0;
  ap.seed = 3;
  ap.material = mat;
  ap.nthreads = 1;
  if ((rc = dem_assembly_generate(s, &ap, rep))) {
    fprintf(stderr, "generate: %s\n", doline_errmsg());
    return rc;
  }
  int n = dem_particle_count(s);
  *xy = malloc(sizeof(double) * 2 * (size_t)n);
  if ((rc = dem_get_field(s, DEM_X, n, NULL, *xy)) || (rc = dem_get_field(s, DEM_Y, n, NULL, *xy + n)))
    return rc;
  *out = s;
  return DOLINE_OK;
}

int main(void)
{
  dem_sim *sa = NULL, *s0 = NULL;
  dem_assembly_report ra, r0;
  double *xa = NULL, *x0 = NULL;
  CHECK(generate(1, &sa, &ra, &xa) == DOLINE_OK);
  CHECK(generate(0, &s0, &r0, &x0) == DOLINE_OK);
  if (!sa || !s0)
    return check_report("test_assembly_anneal");
  const int n = ra.particles;
  printf("mud (annealing): %d particles, settle %lld steps, porosity %.4f, %d bonds installed, %d intact, "
         "%d breaks; without annealing: settle %lld steps, %d bonds\n",
         n, (long long)ra.settle.steps, ra.porosity, ra.bonds, ra.bonds_intact, dem_breaks_count(sa),
         (long long)r0.settle.steps, r0.bonds);
  /* unbonded settling: identical to the non-annealing twin */
  CHECK(ra.particles == r0.particles);
  CHECK(ra.settle.steps == r0.settle.steps);
  CHECK(ra.porosity == r0.porosity);
  CHECK(ra.bonds == r0.bonds);
  int same = ra.particles == r0.particles;
  for (int i = 0; same && i < 2 * n; i++)
    same = xa[i] == x0[i];
  CHECK(same);
  /* bonded at most contacts */
  CHECK(ra.bonds >= 1.2 * n);
  int cap = 8 * n + 64, nc = 0, pp = 0, pp_bonded = 0;
  dem_contact_info *ci = malloc(sizeof *ci * (size_t)cap);
  CHECK(dem_contacts_get(sa, ci, cap, &nc) == DOLINE_OK);
  for (int k = 0; k < nc; k++)
    if (ci[k].id_b >= 0 && ci[k].fn > 0.0) {
      pp++;
      pp_bonded += ci[k].bonded;
    }
  printf("particle contacts carrying force: %d, bonded %d\n", pp, pp_bonded);
  CHECK(pp > n);
  CHECK(pp_bonded == pp);
  /* zero-force bonds in a static packing hardly break */
  CHECK(dem_breaks_count(sa) <= 0.02 * ra.bonds);
  CHECK(ra.bonds_intact >= 0.95 * ra.bonds);
  CHECK(ra.bonds_intact == dem_bond_count(sa));
  /* the material as given */
  dem_material m;
  CHECK(dem_material_get(sa, 0, &m) == DOLINE_OK && m.anneal == 1 && m.friction == 0.5);
  free(ci);
  free(xa);
  free(x0);
  dem_destroy(sa);
  dem_destroy(s0);
  return check_report("test_assembly_anneal");
}
