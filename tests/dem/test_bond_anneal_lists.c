/* test_bond_anneal_lists: the bond lists kept up step by step while a mud anneals (re-bonds its
 * failed bonds, paper B5.1 step 2) are those of the full rebuild, bit for bit. Two twins of an
 * annealing mud box (10 m x 8 m, Table 3 mud, bonds installed) lose a 2 m disk of particles
 * under gravity: the roof falls, bonds break and re-form every few steps. One twin merges the
 * appended bonds into its sorted lists (dem_bond_csr_appended), the other redoes them in full
 * after every annealing (dem_bond_csr: counting sort, stiffness, pair relink). After every
 * step their bond arrays, first-particle ranges, j-side incidence, pair flags and particle
 * positions must be identical; the steps where bonds were appended without a neighbour
 * rebuild (the merge path) must be many, or the test has tested nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../dem/dem_internal.h"
#include "check.h"
#include "doline/dem_assembly.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define SAME(a, b, count) (!memcmp((a), (b), (size_t)(count) * sizeof *(a)))

/* 1 when the bond lists and the positions of two sims are equal bit for bit */
static int same(const dem_sim *s, const dem_sim *t)
{
  const dem_bonds *a = &s->bd, *b = &t->bd;
  const int nb = a->n, n1 = s->p.n + 1;
  return a->n == b->n && s->p.n == t->p.n && s->pr.n == t->pr.n && SAME(a->i, b->i, nb) && SAME(a->j, b->j, nb) &&
         SAME(a->mix, b->mix, nb) && SAME(a->pair, b->pair, nb) && SAME(a->state, b->state, nb) &&
         SAME(a->fn, b->fn, nb) && SAME(a->fs, b->fs, nb) && SAME(a->mb, b->mb, nb) && SAME(a->kbn, b->kbn, nb) &&
         SAME(a->out, b->out, 3 * nb) && SAME(s->bstart, t->bstart, n1) && SAME(s->binc_off, t->binc_off, n1) &&
         SAME(s->binc, t->binc, nb) && SAME(s->pr.bonded, t->pr.bonded, s->pr.n) && SAME(s->p.x, t->p.x, s->p.n) &&
         SAME(s->p.y, t->p.y, s->p.n) && SAME(s->p.th, t->p.th, s->p.n);
}

static int in_disk(const dem_particle *p, void *ctx)
{
  const double *c = ctx;
  return hypot(p->x - c[0], p->y - c[1]) < c[2];
}

/* the box with its void; full: the reference twin */
static dem_sim *make(int full, int *gone)
{
  dem_sim *s = NULL;
  dem_material m;
  dem_material_default(&m);
  m.density = 2715.0;
  m.emod = 0.1e9;
  m.kratio = 2.5;
  m.friction = 0.5;
  m.damp_n = 0.7;
  m.pb_emod = 0.1e9;
  m.pb_kratio = 2.5;
  m.pb_ten = 0.1e6;
  m.pb_coh = 0.02e6;
  m.pb_phi = 2.4 * M_PI / 180.0;
  m.anneal = 1;
  int mat = -1;
  CHECK(dem_create(&s) == DOLINE_OK);
  CHECK(dem_set_threads(s, 1) == DOLINE_OK);
  CHECK(dem_material_add(s, &m, &mat) == DOLINE_OK);
  dem_assembly_params ap;
  dem_assembly_params_default(&ap);
  ap.width = 10.0;
  ap.height = 8.0;
  ap.seed = 3;
  ap.material = mat;
  ap.nthreads = 1;
  dem_assembly_report rep;
  CHECK(dem_assembly_generate(s, &ap, &rep) == DOLINE_OK);
  /* a void of radius 2 m in the middle of the box (x in [0, 10], y in [0, 8]) */
  double disk[3] = {ap.x0 + 5.0, ap.y0 + 4.0, 2.0};
  CHECK(dem_particles_delete_if(s, in_disk, disk, gone) == DOLINE_OK);
  s->anneal_full_csr = full;
  return s;
}

int main(void)
{
  int gone = 0, gone_ref = 0;
  dem_sim *s = make(0, &gone), *ref = make(1, &gone_ref);
  CHECK(gone > 10 && gone == gone_ref);
  int steps = 0, appended = 0, merged = 0, bad = 0;
  for (; steps < 6000 && !bad; steps++) {
    const int nb0 = s->bd.n, rb0 = s->rebuilds;
    if (dem_cycle(s, 1) != DOLINE_OK || dem_cycle(ref, 1) != DOLINE_OK) {
      fprintf(stderr, "cycle: %s\n", doline_errmsg());
      bad++;
      break;
    }
    const int grew = s->bd.n - nb0;
    appended += grew > 0;
    merged += grew > 0 && s->rebuilds == rb0 && grew <= 64;
    if (!same(s, ref)) {
      fprintf(stderr, "step %d: the merged lists differ from the full rebuild's (%d bonds, %d appended)\n", steps,
              s->bd.n, grew);
      bad++;
    }
  }
  printf("%d particles (%d removed), %d steps, %d breaks; bonds appended in %d steps, %d by the merge path; "
         "%d steps differ\n",
         dem_particle_count(s), gone, steps, dem_breaks_count(s), appended, merged, bad);
  CHECK(bad == 0);
  CHECK(dem_breaks_count(s) >= 50);
  CHECK(merged >= 20);
  dem_destroy(s);
  dem_destroy(ref);
  return check_report("test_bond_anneal_lists");
}
