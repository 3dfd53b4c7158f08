/* test_assembly_resume: a generation interrupted in its settling and continued with
 * dem_assembly_resume gives the uninterrupted generation bit for bit (the point of the settle
 * checkpoints: a 400 m box settles for over an hour, and a killed run must not start again).
 * On a 12 m x 8 m mud box (annealing on, so the resume must also hand the caller's materials
 * back, with annealing only after the bonds):
 *  - a hook that only counts (every 500 steps) changes nothing: same positions, settling steps
 *    and bonds as without a hook, and it is called once per 500 settling steps;
 *  - a hook that copies the state (dem_snapshot_write_mem) and stops the generation at its
 *    second call: the generation returns the hook's code with the caller's materials back;
 *    the copy, read back and resumed, ends with the same positions, velocities, bonds, settling
 *    steps and porosity as the uninterrupted run, and its materials are the caller's;
 *  - a settle_hook_steps not a multiple of 10 and a resume with the wrong material count are
 *    DOLINE_EINVAL. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "doline/dem.h"
#include "doline/dem_assembly.h"
#include "rocktest_mud.h"

static void params(dem_assembly_params *ap)
{
  dem_assembly_params_default(ap);
  ap->width = 12.0;
  ap->height = 8.0;
  ap->seed = 5;
  ap->material = 0;
  ap->nthreads = 1;
}

static dem_sim *new_sim(void)
{
  dem_sim *s = NULL;
  dem_material m;
  rocktest_mud(&m);
  if (dem_create(&s) || dem_set_threads(s, 1) || dem_material_add(s, &m, NULL)) {
    dem_destroy(s);
    return NULL;
  }
  return s;
}

typedef struct hook_state {
  int calls, stop_at;   /* stop_at 0: never stop */
  int64_t last_steps;
  void *copy;
  size_t copy_size;
  dem_assembly_report rep;
} hook_state;

static int hook(void *ctx, const dem_sim *s, const dem_assembly_report *rep)
{
  hook_state *h = ctx;
  h->calls++;
  h->last_steps = rep->settle.steps;
  if (h->stop_at && h->calls == h->stop_at) {
    int rc = dem_snapshot_write_mem(s, &h->copy, &h->copy_size);
    h->rep = *rep;
    return rc ? rc : DOLINE_EUNSUP; /* any nonzero code: "stop here" */
  }
  return DOLINE_OK;
}

/* anneal and friction of material 0 as 10 * anneal + friction (-1 on error) */
static double mat0(const dem_sim *s)
{
  dem_material m;
  return s && dem_material_get(s, 0, &m) == DOLINE_OK ? 10.0 * m.anneal + m.friction : -1.0;
}

/* Positions, velocities of a sim (2 n doubles each) into freshly allocated arrays. */
static double *state(const dem_sim *s)
{
  int n = dem_particle_count(s);
  double *v = malloc(sizeof(double) * 4 * (size_t)n);
  if (v && (dem_get_field(s, DEM_X, n, NULL, v) || dem_get_field(s, DEM_Y, n, NULL, v + n) ||
            dem_get_field(s, DEM_VX, n, NULL, v + 2 * n) || dem_get_field(s, DEM_VY, n, NULL, v + 3 * n))) {
    free(v);
    return NULL;
  }
  return v;
}

int main(void)
{
  dem_assembly_params ap;
  params(&ap);

  /* the uninterrupted generation */
  dem_sim *s0 = new_sim();
  dem_assembly_report r0;
  CHECK(s0 && dem_assembly_generate(s0, &ap, &r0) == DOLINE_OK);
  double *v0 = s0 ? state(s0) : NULL;
  const int n = s0 ? dem_particle_count(s0) : 0;
  printf("uninterrupted: %d particles, settle %lld steps (ratio %.3g), %d bonds, porosity %.5f\n", n,
         (long long)r0.settle.steps, r0.settle.ratio, r0.bonds, r0.porosity);
  CHECK(r0.settle.converged && r0.settle.steps > 1000);

  /* a counting hook changes nothing */
  hook_state hc = {0};
  ap.settle_hook = hook;
  ap.settle_hook_ctx = &hc;
  ap.settle_hook_steps = 500;
  dem_sim *s1 = new_sim();
  dem_assembly_report r1;
  CHECK(s1 && dem_assembly_generate(s1, &ap, &r1) == DOLINE_OK);
  double *v1 = s1 ? state(s1) : NULL;
  CHECK(v0 && v1 && dem_particle_count(s1) == n && !memcmp(v0, v1, sizeof(double) * 4 * (size_t)n));
  CHECK(r1.settle.steps == r0.settle.steps && r1.bonds == r0.bonds && r1.porosity == r0.porosity);
  CHECK(hc.calls == (int)((r0.settle.steps - 1) / 500)); /* after every full chunk that did not converge */
  CHECK(hc.last_steps == 500 * (int64_t)hc.calls);
  printf("counting hook: %d calls, the same assembly bit for bit: %s\n", hc.calls,
         v0 && v1 && !memcmp(v0, v1, sizeof(double) * 4 * (size_t)n) ? "yes" : "no");

  /* stopped at the second call, copied, resumed */
  hook_state hs = {0};
  hs.stop_at = 2;
  ap.settle_hook_ctx = &hs;
  dem_sim *s2 = new_sim();
  dem_assembly_report r2;
  CHECK(s2 && dem_assembly_generate(s2, &ap, &r2) == DOLINE_EUNSUP);
  CHECK(hs.copy && hs.rep.settle.steps == 1000);
  CHECK(mat0(s2) == 10.5); /* the caller's, after the stop */
  dem_sim *s3 = NULL;
  CHECK(hs.copy && dem_snapshot_read_mem(&s3, hs.copy, hs.copy_size, "settling copy") == DOLINE_OK);
  dem_material mats[1];
  rocktest_mud(&mats[0]);
  if (s3) {
    CHECK(mat0(s3) == 0.5); /* the settling copy: no annealing */
    CHECK(dem_assembly_resume(s3, &ap, mats, 2, &hs.rep) == DOLINE_EINVAL);
    dem_assembly_report r3 = hs.rep;
    hs.stop_at = 0;
    CHECK(dem_assembly_resume(s3, &ap, mats, 1, &r3) == DOLINE_OK);
    double *v3 = state(s3);
    int same = v0 && v3 && dem_particle_count(s3) == n && !memcmp(v0, v3, sizeof(double) * 4 * (size_t)n);
    CHECK(same);
    CHECK(r3.settle.steps == r0.settle.steps && r3.bonds == r0.bonds && r3.porosity == r0.porosity &&
          r3.bonds_intact == r0.bonds_intact && r3.y_surface == r0.y_surface);
    CHECK(dem_bond_count(s3) == dem_bond_count(s0));
    CHECK(mat0(s3) == 10.5);
    CHECK(r3.seconds >= hs.rep.seconds && r3.settle.seconds >= hs.rep.settle.seconds);
    printf("stopped after %lld settling steps, resumed: %lld settling steps, %d bonds, the same assembly bit "
           "for bit: %s\n", (long long)hs.rep.settle.steps, (long long)r3.settle.steps, r3.bonds,
           same ? "yes" : "no");
    free(v3);
  }

  /* bad input */
  ap.settle_hook_steps = 505;
  dem_sim *s4 = new_sim();
  CHECK(s4 && dem_assembly_generate(s4, &ap, NULL) == DOLINE_EINVAL);
  printf("settle_hook_steps 505: %s\n", doline_errmsg());

  free(v0), free(v1), free(hs.copy);
  dem_destroy(s0), dem_destroy(s1), dem_destroy(s2), dem_destroy(s3), dem_destroy(s4);
  return check_report("test_assembly_resume");
}
