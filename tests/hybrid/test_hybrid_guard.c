/* Issue 7 item 5: the validity guard fires when damage is forced into the band. A lattice patch
 * (R = 1 m) whose disks within the band width of the interface carry their own material is
 * settled with strong bonds and switched to the far field; then that material's bond strengths
 * are dropped to 1 kPa (dem_material_set) and the cavity is excavated: the strains it causes
 * (~1e-6, bond stresses of a few kPa) break band bonds. Checked: with stop_on_band_damage the
 * cycling stops with DOLINE_ERANGE at the first band break, the break lies in the band, the
 * warning is logged; without it the run goes on and counts; a band-strain limit below the
 * strains of the run stops it too; interior bonds (strong) never count. On the way, the
 * damaged driver's state is packed and restored (cpl_hybrid_pack / cpl_hybrid_restore, issue
 * 9): the restored one steps on bit for bit; truncated or altered states are refused. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "doline/io.h"
#include "hybrid_common.h"

static int in_cavity(const dem_particle *p, void *ctx)
{
  (void)ctx;
  return hypot(p->x, p->y + 35.0) < 5.0;
}

int main(void)
{
  lattice_spec sp;
  lattice_spec_centred(&sp);
  const double band = 5.0 * sp.R;
  sp.weak_band = band - sp.R; /* the weak disks lie well inside the band */
  sp.weak_strength = 1e15;    /* strong while settling */
  cpl_hybrid_params hp;
  cpl_hybrid_params_default(&hp);
  hp.band_width = band;
  hp.stop_on_band_damage = 1;
  hp.band_strain_limit = 1.0; /* breaks first */
  lattice L;
  cpl_farfield *ff;
  cpl_hybrid *hy;
  int rc = lattice_hybrid(&sp, &L, 1e-7, 1000000, &hp, &ff, &hy);
  CHECK(rc == DOLINE_OK);
  if (rc)
    return check_report("test_hybrid_guard");
  const int nsw = dem_breaks_count(L.sim); /* at the switch */
  CHECK(cpl_hybrid_cycle(hy, 200) == DOLINE_OK); /* strong band: nothing fires */
  cpl_hybrid_info in;
  cpl_hybrid_get_info(hy, &in);
  CHECK(in.band_breaks == 0 && in.strain_events == 0);

  dem_material weak;
  dem_material_get(L.sim, 1, &weak);
  weak.pb_ten = weak.pb_coh = 1e3;
  CHECK(dem_material_set(L.sim, 1, &weak) == DOLINE_OK);
  int ndel = 0;
  dem_particles_delete_if(L.sim, in_cavity, NULL, &ndel);
  cpl_hybrid_update_timestep(hy);

  FILE *log = tmpfile();
  doline_log_set_stream(log);
  int nb0 = dem_breaks_count(L.sim);
  rc = cpl_hybrid_cycle_to_equilibrium(hy, 1e-7, 200000, NULL);
  printf("stop on band damage: status %d (%s) after %lld coupled steps\n", rc, doline_errmsg(),
         (long long)dem_step(L.sim));
  CHECK(rc == DOLINE_ERANGE);
  cpl_hybrid_get_info(hy, &in);
  CHECK(in.band_breaks >= 1);
  int nb1 = dem_breaks_count(L.sim);
  CHECK(nb1 > nb0);
  const dem_break *br = dem_breaks(L.sim);
  double dmax = 0;
  for (int k = nb0; k < nb1; k++) {
    double dl = br[k].x - L.x0, dr = L.x1 - br[k].x, db = br[k].y + L.D;
    dmax = fmax(dmax, fmin(dl, fmin(dr, db)));
  }
  printf("  %d breaks, all within %.2f m of the interface (band %.1f m); counted %d\n", nb1 - nb0, dmax, band,
         in.band_breaks);
  CHECK(dmax <= band);
  CHECK(in.band_breaks == nb1 - nb0);
  /* the patch's count holds every break since the switch, the band's among them */
  CHECK(in.patch_breaks == nb1 - nsw && in.patch_breaks >= in.band_breaks);

  /* without the stop the run goes on and keeps counting */
  CHECK(cpl_hybrid_set_guard(hy, 1.0, 0) == DOLINE_OK);
  rc = cpl_hybrid_cycle(hy, 3000);
  CHECK(rc == DOLINE_OK);
  cpl_hybrid_get_info(hy, &in);
  printf("  going on: %d band breaks after %lld coupled steps, band strain up to %.3g\n", in.band_breaks,
         (long long)in.steps, in.band_strain_max);
  CHECK(in.band_breaks >= nb1 - nb0);

  /* the driver's state (issue 9: checkpoints of hybrid rounds): packed with a snapshot of the
   * sim, restored on a sim read back from it, the next 1000 coupled steps are the original's
   * bit for bit, guard counts included; damaged blobs are refused cleanly */
  {
    void *hb = NULL, *sb = NULL;
    size_t nh = 0, ns = 0;
    CHECK(cpl_hybrid_pack(hy, &hb, &nh) == DOLINE_OK && dem_snapshot_write_mem(L.sim, &sb, &ns) == DOLINE_OK);
    dem_sim *sim2 = NULL;
    cpl_hybrid *hy2 = NULL;
    CHECK(sb && dem_snapshot_read_mem(&sim2, sb, ns, "test") == DOLINE_OK);
    CHECK(sim2 && cpl_hybrid_restore(sim2, ff, hb, nh, &hy2) == DOLINE_OK);
    CHECK(cpl_hybrid_cycle(hy, 1000) == DOLINE_OK);
    CHECK(hy2 && cpl_hybrid_cycle(hy2, 1000) == DOLINE_OK);
    int np = dem_particle_count(L.sim), same = np == (sim2 ? dem_particle_count(sim2) : -1);
    double *a = malloc(sizeof(double) * (size_t)np), *b = malloc(sizeof(double) * (size_t)np);
    for (int f = 0; same && a && b && f < 2; f++) {
      dem_field fld = f ? DEM_Y : DEM_X;
      same = dem_get_field(L.sim, fld, np, NULL, a) == DOLINE_OK && dem_get_field(sim2, fld, np, NULL, b) == DOLINE_OK &&
             !memcmp(a, b, sizeof(double) * (size_t)np);
    }
    free(a);
    free(b);
    cpl_hybrid_info i1, i2;
    cpl_hybrid_get_info(hy, &i1);
    if (hy2)
      cpl_hybrid_get_info(hy2, &i2);
    CHECK(same && hy2 && i1.steps == i2.steps && i1.band_breaks == i2.band_breaks && i1.patch_breaks == i2.patch_breaks && i1.dt == i2.dt &&
          i1.band_strain_max == i2.band_strain_max && i1.n_band == i2.n_band && i1.n_surface == i2.n_surface);
    printf("  restored driver: %d particles bitwise equal after 1000 more coupled steps (%d band breaks, %lld steps "
           "in both); the state is %zu bytes\n", np, i1.band_breaks, (long long)i1.steps, nh);
    /* truncated at 12 offsets, and the tag or a count changed: each a clean DOLINE_ECORRUPT */
    int refused = 0, tries = 0;
    cpl_hybrid *bad = NULL;
    for (int k = 0; k < 12; k++, tries++) {
      size_t cut = (size_t)((double)nh * k / 12.0);
      refused += cpl_hybrid_restore(sim2, ff, hb, cut, &bad) == DOLINE_ECORRUPT && !bad;
    }
    unsigned char *c = malloc(nh);
    static const size_t at[] = {0, 8, 12, 20, 28, 36};
    for (size_t k = 0; c && k < sizeof at / sizeof at[0]; k++, tries++) {
      memcpy(c, hb, nh);
      c[at[k] + 1] ^= 0x5a;
      refused += cpl_hybrid_restore(sim2, ff, c, nh, &bad) == DOLINE_ECORRUPT && !bad;
    }
    printf("  damaged states refused: %d of %d (%s)\n", refused, tries, doline_errmsg());
    CHECK(refused == tries);
    free(c);
    cpl_hybrid_destroy(hy2);
    dem_destroy(sim2);
    free(hb);
    free(sb);
  }

  /* the strain limit: below the strains of the run, it stops at the next update */
  CHECK(cpl_hybrid_set_guard(hy, 0.1 * in.band_strain_max, 1) == DOLINE_OK);
  rc = cpl_hybrid_cycle(hy, 100);
  cpl_hybrid_get_info(hy, &in);
  printf("  strain limit %.3g: status %d (%s), %d strain events\n", 0.1 * in.band_strain_max, rc, doline_errmsg(),
         in.strain_events);
  CHECK(rc == DOLINE_ERANGE);
  CHECK(in.strain_events == 1);

  /* the warnings went to the log */
  fflush(log);
  rewind(log);
  char buf[4096];
  size_t got = fread(buf, 1, sizeof buf - 1, log);
  buf[got] = 0;
  doline_log_set_stream(NULL);
  fclose(log);
  CHECK(strstr(buf, "inside the interface band") != NULL);
  CHECK(strstr(buf, "band strain") != NULL);
  cpl_hybrid_destroy(hy);
  cpl_farfield_destroy(ff);
  dem_destroy(L.sim);
  return check_report("test_hybrid_guard");
}
