/* Blow-up detection (issue 9, dem.h dem_set_blowup_limit): the rule's threshold exactly,
 * non-finite forces (coincident disks: a zero-length normal), an unstable time step caught
 * long before NaN, the diagnostic line and the fall-back to an in-memory snapshot. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "doline/dem.h"

/* One free disk R = 0.5 m, no gravity, fixed dt = 1e-3 s: the limit on
 * sqrt(v^2 + (omega R)^2) is f R / dt = 500 m/s (f = 1), for a pure rotation 1000 rad/s. */
static dem_sim *one_disk(double vx, double vy, double omega)
{
  dem_sim *s = NULL;
  dem_material m;
  dem_material_default(&m);
  int mi, id;
  CHECK(dem_create(&s) == DOLINE_OK && dem_material_add(s, &m, &mi) == DOLINE_OK);
  CHECK(dem_particle_add(s, 0, 0, 0.5, mi, &id) == DOLINE_OK && id == 0);
  CHECK(dem_set_timestep(s, 1e-3) == DOLINE_OK);
  CHECK(dem_particle_set_velocity(s, 0, vx, vy, omega) == DOLINE_OK);
  return s;
}

static int has(const char *msg, const char *part)
{
  int ok = strstr(msg, part) != NULL;
  if (!ok)
    fprintf(stderr, "  message lacks '%s': %s\n", part, msg);
  return ok;
}

/* A bonded stack of 24 disks on a floor wall under gravity; *dt gets the stable step. */
static dem_sim *stack(double *dt)
{
  dem_sim *s = NULL;
  dem_material m;
  dem_material_default(&m);
  int mi, id, w, nb;
  CHECK(dem_create(&s) == DOLINE_OK && dem_material_add(s, &m, &mi) == DOLINE_OK);
  for (int j = 0; j < 4; j++)
    for (int i = 0; i < 6; i++)
      CHECK(dem_particle_add(s, 0.64 * i + 0.32 * (j & 1), 0.32 + 0.5543 * j, 0.32, mi, &id) == DOLINE_OK);
  dem_wall floor = {-1.0, 0.0, 5.0, 0.0, 0, 0, 5e9, 0, 2.5, 0.5};
  CHECK(dem_wall_add(s, &floor, &w) == DOLINE_OK);
  CHECK(dem_set_gravity(s, 0, -9.81) == DOLINE_OK);
  CHECK(dem_bonds_install(s, 1e-3, &nb) == DOLINE_OK && nb > 20);
  CHECK(dem_timestep(s, dt) == DOLINE_OK && *dt > 0.0);
  return s;
}

int main(void)
{
  /* 1. The threshold: a motion of less than f Rmin per step passes, more fails at once. */
  dem_sim *s = one_disk(0.0, 499.0, 0.0);
  CHECK(dem_blowup_limit(s) == DEM_BLOWUP_DEFAULT);
  CHECK(dem_cycle(s, 3) == DOLINE_OK && dem_step(s) == 3);
  dem_destroy(s);
  s = one_disk(300.0, 400.0 * 1.001, 0.0); /* |v| = 500.24 m/s */
  doline_error_clear();
  CHECK(dem_cycle(s, 5) == DOLINE_ENUMERIC);
  CHECK(dem_step(s) == 1); /* stopped at the step that exceeded it */
  const char *msg = doline_errmsg();
  CHECK(has(msg, "dem: blow-up at step 1 (t = 0.001 s, dt = 0.001 s): particle ID 0: runaway motion: speed "
                 "500.3 m/s, rotation 0 rad/s x smallest radius 0.5 m: moves 0.5003 m in one step, limit 1 x "
                 "the smallest radius; "));
  CHECK(has(msg, "position (0.3, 0.4004) m, velocity (300, 400.4) m/s"));
  CHECK(has(msg, "force (0, 0) N"));
  /* a larger limit lets the same disk go; off lets any finite speed go */
  CHECK(dem_set_blowup_limit(s, 1.01) == DOLINE_OK && dem_blowup_limit(s) == 1.01);
  CHECK(dem_cycle(s, 2) == DOLINE_OK);
  CHECK(dem_set_blowup_limit(s, 0.0) == DOLINE_OK && dem_blowup_limit(s) == 0.0);
  CHECK(dem_particle_set_velocity(s, 0, 1e6, 0, 0) == DOLINE_OK && dem_cycle(s, 2) == DOLINE_OK);
  CHECK(dem_set_blowup_limit(s, NAN) == DOLINE_ERANGE);
  dem_destroy(s);
  /* rotation: 1.001 rad per step; and a combination of both just below the limit */
  s = one_disk(0.0, 0.0, -1001.0);
  CHECK(dem_cycle(s, 5) == DOLINE_ENUMERIC && dem_step(s) == 1);
  CHECK(has(doline_errmsg(), "particle ID 0: runaway motion: speed 0 m/s, rotation -1001 rad/s x smallest radius 0.5 m: moves 0.5005 m"));
  dem_destroy(s);
  s = one_disk(0.0, 353.0, 706.0); /* sqrt(353^2 + 353^2) = 499.2 m/s */
  CHECK(dem_cycle(s, 3) == DOLINE_OK);
  dem_destroy(s);

  /* 2. Non-finite force: two disks at the same centre have no contact normal (0/0). With
   * both fixed the velocities stay zero: only the force test of the last step sees it. */
  for (int fixed = 0; fixed < 2; fixed++) {
    dem_material m;
    dem_material_default(&m);
    int mi, a, b;
    CHECK(dem_create(&s) == DOLINE_OK && dem_material_add(s, &m, &mi) == DOLINE_OK);
    CHECK(dem_particle_add(s, 1.0, 2.0, 0.3, mi, &a) == DOLINE_OK);
    CHECK(dem_particle_add(s, 5.0, 2.0, 0.3, mi, &b) == DOLINE_OK);
    CHECK(dem_particle_add(s, 1.0, 2.0, 0.3, mi, &b) == DOLINE_OK && b == 2);
    if (fixed) {
      CHECK(dem_particle_fix(s, a, DEM_FIX_ALL) == DOLINE_OK);
      CHECK(dem_particle_fix(s, b, DEM_FIX_ALL) == DOLINE_OK);
    }
    /* free: the NaN velocity fails at once; fixed: the force test of the last step */
    CHECK(dem_cycle(s, 10) == DOLINE_ENUMERIC && dem_step(s) == (fixed ? 10 : 1));
    msg = doline_errmsg();
    CHECK(has(msg, fixed ? "dem: blow-up at step 10" : "dem: blow-up at step 1 "));
    CHECK(has(msg, "particle ID 0: force or moment not finite; position ("));
    if (fixed) /* a free disk has moved by NaN already */
      CHECK(has(msg, "not finite; position (1, 2) m, velocity (0, 0) m/s"));
    CHECK(has(msg, "force (-nan, -nan) N") || has(msg, "force (nan, nan) N"));
    dem_destroy(s);
  }

  /* 3. A bonded stack on a floor under gravity with 20 x the stable time step: the runaway
   * test stops it long before anything is non-finite; a snapshot taken before lets the
   * caller go back and continue with the stable step, as if nothing had happened. */
  double dt = 0.0;
  s = stack(&dt);
  CHECK(dem_cycle(s, 50) == DOLINE_OK);
  void *snap = NULL;
  size_t snap_n = 0;
  CHECK(dem_snapshot_write_mem(s, &snap, &snap_n) == DOLINE_OK && snap_n > 100);
  dem_sim *ref = NULL; /* the uninterrupted twin */
  CHECK(dem_snapshot_read_mem(&ref, snap, snap_n, "twin") == DOLINE_OK);
  CHECK(dem_set_timestep(s, 20.0 * dt) == DOLINE_OK);
  int rc = dem_cycle(s, 100000);
  CHECK(rc == DOLINE_ENUMERIC);
  int64_t at = dem_step(s);
  CHECK(at > 50 && at < 50 + 1000);
  msg = doline_errmsg();
  char want[64];
  snprintf(want, sizeof want, "dem: blow-up at step %lld (", (long long)at);
  CHECK(has(msg, want));
  CHECK(has(msg, "runaway motion: speed "));
  CHECK(has(msg, "position (") && has(msg, "velocity (") && has(msg, "force (") && has(msg, "moment "));
  fprintf(stderr, "  unstable step: %s\n", msg);
  /* every value is still finite: the rule fired first */
  int n = dem_particle_count(s);
  double *vx = malloc(sizeof(double) * (size_t)n);
  CHECK(dem_get_field(s, DEM_VX, n, NULL, vx) == DOLINE_OK);
  int finite = 1;
  for (int i = 0; i < n; i++)
    finite &= isfinite(vx[i]) != 0;
  CHECK(finite);
  free(vx);
  dem_destroy(s);
  /* fall back: the snapshot continues bitwise like the twin */
  CHECK(dem_snapshot_read_mem(&s, snap, snap_n, "fallback") == DOLINE_OK);
  CHECK(dem_cycle(s, 200) == DOLINE_OK && dem_cycle(ref, 200) == DOLINE_OK);
  double *ya = malloc(sizeof(double) * (size_t)n), *yb = malloc(sizeof(double) * (size_t)n);
  CHECK(dem_get_field(s, DEM_Y, n, NULL, ya) == DOLINE_OK);
  CHECK(dem_get_field(ref, DEM_Y, n, NULL, yb) == DOLINE_OK);
  CHECK(memcmp(ya, yb, sizeof(double) * (size_t)n) == 0);
  free(ya);
  free(yb);
  free(snap);
  dem_destroy(s);
  dem_destroy(ref);

  /* 4. Why the runaway test: with it off the unstable stack explodes (bonds break, disks fly
   * off at hundreds of m/s) without ever producing a non-finite value, so a NaN check alone
   * would let the run go on. The non-finite test stays on (coincident disks as in 2). */
  s = stack(&dt);
  CHECK(dem_set_timestep(s, 20.0 * dt) == DOLINE_OK && dem_set_blowup_limit(s, -1.0) == DOLINE_OK);
  CHECK(dem_cycle(s, 2000) == DOLINE_OK);
  n = dem_particle_count(s);
  double *u = malloc(sizeof(double) * (size_t)n), *v = malloc(sizeof(double) * (size_t)n);
  CHECK(dem_get_field(s, DEM_VX, n, NULL, u) == DOLINE_OK && dem_get_field(s, DEM_VY, n, NULL, v) == DOLINE_OK);
  double vmax = 0.0;
  for (int i = 0; i < n; i++)
    vmax = fmax(vmax, hypot(u[i], v[i]));
  fprintf(stderr, "  runaway test off, 2000 unstable steps: fastest disk %.4g m/s, all finite\n", vmax);
  CHECK(vmax * 20.0 * dt > 0.32); /* the runaway test would have stopped it */
  free(u);
  free(v);
  int a0, b0;
  CHECK(dem_particle_add(s, 100.0, 100.0, 0.3, 0, &a0) == DOLINE_OK);
  CHECK(dem_particle_add(s, 100.0, 100.0, 0.3, 0, &b0) == DOLINE_OK);
  CHECK(dem_cycle(s, 10) == DOLINE_ENUMERIC);
  CHECK(has(doline_errmsg(), "force or moment not finite"));
  dem_destroy(s);
  return check_report("test_dem_blowup");
}
