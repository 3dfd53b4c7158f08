/* Checkpoints of doline run (apps/doline/run_checkpoint.c, issue 9): the newest and the
 * previous checkpoint, the fall-back with a logged warning when the newest is missing,
 * damaged, holds a bad snapshot behind a good checksum, or comes from another build; both
 * unusable: one message naming both files. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "run_model.h"

static dem_sim *chain(void)
{
  dem_sim *s = NULL;
  dem_material m;
  dem_material_default(&m);
  int mi, id, nb;
  CHECK(dem_create(&s) == DOLINE_OK && dem_material_add(s, &m, &mi) == DOLINE_OK);
  for (int i = 0; i < 12; i++)
    CHECK(dem_particle_add(s, 0.6 * i, 0.05 * (i % 3), 0.3, mi, &id) == DOLINE_OK);
  CHECK(dem_bonds_install(s, 0.01, &nb) == DOLINE_OK && nb > 5);
  CHECK(dem_set_gravity(s, 0, -9.81) == DOLINE_OK && dem_particle_fix(s, 0, DEM_FIX_ALL) == DOLINE_OK);
  return s;
}

static int same_state(const dem_sim *a, const dem_sim *b)
{
  void *ba = NULL, *bb = NULL;
  size_t na = 0, nb = 0;
  int ok = dem_snapshot_write_mem(a, &ba, &na) == DOLINE_OK && dem_snapshot_write_mem(b, &bb, &nb) == DOLINE_OK &&
           na == nb && memcmp(ba, bb, na) == 0;
  free(ba);
  free(bb);
  return ok;
}

static void flip(const char *path, long at)
{
  FILE *f = fopen(path, "r+b");
  if (!f)
    return;
  fseek(f, at, SEEK_SET);
  int c = fgetc(f);
  fseek(f, at, SEEK_SET);
  fputc(c ^ 0x10, f);
  fclose(f);
}

/* The log lines written while reading (warnings of the fall-back). */
static char logbuf[8192];

static int read_logged(const char *dir, run_checkpoint *ck)
{
  FILE *lf = tmpfile();
  doline_log_set_stream(lf);
  int rc = run_checkpoint_read(dir, ck);
  doline_log_set_stream(NULL);
  rewind(lf);
  size_t n = fread(logbuf, 1, sizeof logbuf - 1, lf);
  logbuf[n] = '\0';
  fclose(lf);
  return rc;
}

int main(void)
{
  char dir[] = "/tmp/doline-runckXXXXXX";
  if (!mkdtemp(dir))
    return 1;
  char cur[256], prev[256], path[256];
  snprintf(cur, sizeof cur, "%s/%s", dir, RUN_CHECKPOINT);
  snprintf(prev, sizeof prev, "%s/%s", dir, RUN_CHECKPOINT_PREV);

  dem_sim *sim = chain();
  CHECK(dem_cycle(sim, 100) == DOLINE_OK);
  const char model1[] = "model after round 1";
  CHECK(run_checkpoint_write(dir, "growth", 1, sim, model1, sizeof model1, NULL, 0) == DOLINE_OK);
  CHECK(access(cur, F_OK) == 0 && access(prev, F_OK) != 0);
  dem_sim *at1 = NULL; /* the state of round 1 */
  {
    void *b = NULL;
    size_t n = 0;
    CHECK(dem_snapshot_write_mem(sim, &b, &n) == DOLINE_OK && dem_snapshot_read_mem(&at1, b, n, NULL) == DOLINE_OK);
    free(b);
  }
  CHECK(dem_cycle(sim, 100) == DOLINE_OK);
  const char model2[] = "model after round 2";
  const double drv[3] = {2.0, -0.5, 1e-3};
  CHECK(run_checkpoint_write(dir, "growth", 2, sim, model2, sizeof model2, drv, sizeof drv) == DOLINE_OK);
  CHECK(access(prev, F_OK) == 0);
  snprintf(path, sizeof path, "%s/checkpoint.new.ck", dir);
  CHECK(access(path, F_OK) != 0); /* no leftovers */

  /* the newest */
  run_checkpoint ck;
  CHECK(read_logged(dir, &ck) == DOLINE_OK);
  CHECK(!strcmp(ck.stage, "growth") && ck.round == 2 && !ck.fallback && logbuf[0] == '\0');
  CHECK(ck.model_size == sizeof model2 && !memcmp(ck.model, model2, sizeof model2));
  CHECK(ck.driver_size == sizeof drv && !memcmp(ck.driver, drv, sizeof drv));
  CHECK(ck.sim && same_state(ck.sim, sim));
  CHECK(strstr(ck.path, RUN_CHECKPOINT) != NULL);
  /* and it continues bitwise */
  CHECK(dem_cycle(ck.sim, 50) == DOLINE_OK && dem_cycle(sim, 50) == DOLINE_OK && same_state(ck.sim, sim));
  run_checkpoint_free(&ck);
  CHECK(ck.sim == NULL && ck.file == NULL);

  /* the newest damaged: back to round 1, with a warning saying why */
  flip(cur, 300);
  CHECK(read_logged(dir, &ck) == DOLINE_OK);
  CHECK(ck.round == 1 && ck.fallback == 1 && ck.driver == NULL && ck.driver_size == 0);
  CHECK(ck.model_size == sizeof model1 && !memcmp(ck.model, model1, sizeof model1));
  CHECK(ck.sim && same_state(ck.sim, at1));
  CHECK(strstr(logbuf, "warn: checkpoint ") && strstr(logbuf, "checksum mismatch") &&
        strstr(logbuf, "resuming from the previous one") && strstr(logbuf, "(round 1)"));
  printf("fall-back: %s", logbuf);
  run_checkpoint_free(&ck);

  /* missing (a crash between the two renames) */
  unlink(cur);
  CHECK(read_logged(dir, &ck) == DOLINE_OK && ck.round == 1 && ck.fallback);
  CHECK(strstr(logbuf, "No such file or directory") != NULL);
  run_checkpoint_free(&ck);

  /* a good container around a bad snapshot, and one from another build */
  unsigned char junk[64] = {'D', 'O', 'L', 'D', 'E', 'M', '0', '1'};
  unsigned char meta[80] = {'D', 'O', 'L', 'R', 'U', 'N', 'M', '1', 'g'};
  snprintf((char *)meta + 48, 32, "%s", doline_version());
  const char *names[2] = {"meta", "sim"};
  const void *data[2] = {meta, junk};
  size_t sizes[2] = {sizeof meta, sizeof junk};
  CHECK(doline_ckpt_write(cur, 2, names, data, sizes) == DOLINE_OK);
  CHECK(read_logged(dir, &ck) == DOLINE_OK && ck.round == 1 && ck.fallback);
  CHECK(strstr(logbuf, "section 'sim'") && strstr(logbuf, "checksum mismatch"));
  run_checkpoint_free(&ck);
  snprintf((char *)meta + 48, 32, "0.0.0-other");
  void *snap = NULL;
  CHECK(dem_snapshot_write_mem(sim, &snap, &sizes[1]) == DOLINE_OK);
  data[1] = snap;
  CHECK(doline_ckpt_write(cur, 2, names, data, sizes) == DOLINE_OK);
  free(snap);
  CHECK(read_logged(dir, &ck) == DOLINE_OK && ck.round == 1 && ck.fallback);
  CHECK(strstr(logbuf, "written by doline 0.0.0-other") != NULL);
  run_checkpoint_free(&ck);

  /* both unusable */
  flip(prev, 200);
  doline_error_clear();
  CHECK(read_logged(dir, &ck) == DOLINE_ECORRUPT && ck.sim == NULL);
  const char *m = doline_errmsg();
  CHECK(strstr(m, "no usable checkpoint in ") && strstr(m, "checkpoint.ck") && strstr(m, "checkpoint.prev.ck"));
  printf("both damaged: %s\n", m);
  unlink(cur);
  unlink(prev);
  CHECK(read_logged(dir, &ck) == DOLINE_EIO);

  /* named sections of the caller's */
  const char *nm[3] = {"growth.scalars", "growth.rows", "growth.empty"};
  const double rows[4] = {1, 2, 3, 4};
  const void *dd[3] = {"abc", rows, NULL};
  size_t ds[3] = {4, sizeof rows, 0};
  CHECK(run_checkpoint_write_sections(dir, "growth", 7, sim, 3, nm, dd, ds) == DOLINE_OK);
  const char *reserved[1] = {"sim"};
  CHECK(run_checkpoint_write_sections(dir, "growth", 8, sim, 1, reserved, dd, ds) == DOLINE_EINVAL);
  CHECK(run_checkpoint_write(dir, "", 1, sim, NULL, 0, NULL, 0) == DOLINE_EINVAL);
  CHECK(read_logged(dir, &ck) == DOLINE_OK && ck.round == 7 && !ck.fallback && ck.model == NULL);
  const void *d = NULL;
  size_t n = 0;
  CHECK(run_checkpoint_get(&ck, "growth.rows", &d, &n) == DOLINE_OK && n == sizeof rows && !memcmp(d, rows, n));
  CHECK(run_checkpoint_section(&ck, "growth.empty", &d, &n) == DOLINE_OK && n == 0);
  CHECK(run_checkpoint_section(&ck, "growth.nope", &d, &n) == DOLINE_ECORRUPT);
  run_checkpoint_free(&ck);

  /* the run_model with its case text as the "model" blob, and back */
  const char *src = getenv("DOLINE_SOURCE_DIR");
  char casep[1024];
  snprintf(casep, sizeof casep, "%s/cases/benchmark-cavity-coarse.ini", src ? src : ".");
  doline_case *c = NULL;
  CHECK(doline_case_load(casep, &c) == DOLINE_OK);
  char *ct0 = c ? strdup(doline_case_text(c)) : NULL;
  if (c) {
    run_setup st;
    memset(&st, 0, sizeof st);
    st.c = c;
    st.threads = 1;
    run_model rm;
    memset(&rm, 0, sizeof rm);
    rm.s = &st;
    rm.sim = sim;
    rm.assembly.particles = 12;
    rm.assembly.porosity = 0.2125;
    rm.assembly.settle.steps = 12345;
    rm.y_surface = -0.375;
    rm.x_min = -40.0;
    rm.x_max = 40.0;
    void *blob = NULL;
    size_t bn = 0;
    CHECK(run_model_pack(&rm, &blob, &bn) == DOLINE_OK && bn > strlen(doline_case_text(c)));
    char *cp = NULL, *ct = NULL;
    CHECK(run_model_blob_case(blob, bn, &cp, &ct) == DOLINE_OK);
    CHECK(cp && ct && !strcmp(cp, doline_case_path(c)) && !strcmp(ct, doline_case_text(c)));
    free(cp);
    free(ct);
    CHECK(run_model_blob_case(blob, bn - 1, &cp, &ct) == DOLINE_ECORRUPT && !cp && !ct);
    CHECK(run_checkpoint_write(dir, "assembly", 0, sim, blob, bn, NULL, 0) == DOLINE_OK);
    free(blob);
    CHECK(read_logged(dir, &ck) == DOLINE_OK && !strcmp(ck.stage, "assembly"));
    run_model back;
    CHECK(run_model_restore(&st, &back, &ck) == DOLINE_OK && ck.sim == NULL);
    CHECK(back.s == &st && back.sim && same_state(back.sim, sim));
    CHECK(back.assembly.particles == 12 && back.assembly.porosity == 0.2125 && back.assembly.settle.steps == 12345);
    CHECK(back.y_surface == -0.375 && back.x_min == -40.0 && back.x_max == 40.0);
    dem_destroy(back.sim);
    run_checkpoint_free(&ck);
    /* a blob that is not a model */
    CHECK(run_checkpoint_write(dir, "assembly", 0, sim, "x", 1, NULL, 0) == DOLINE_OK);
    CHECK(read_logged(dir, &ck) == DOLINE_OK);
    CHECK(run_model_restore(&st, &back, &ck) == DOLINE_ECORRUPT && strstr(doline_errmsg(), "not a doline run model"));
    run_checkpoint_free(&ck);
    /* when a driver checkpoints: every checkpoint_rounds rounds, or after checkpoint_interval */
    st.checkpoint_rounds = 3;
    double last = 0.0;
    CHECK(!run_checkpoint_due(&st, 1, &last) && !run_checkpoint_due(&st, 2, &last) && last == 0.0);
    CHECK(run_checkpoint_due(&st, 3, &last) && last > 0.0 && run_checkpoint_due(&st, 6, NULL));
    st.checkpoint_rounds = 0;
    CHECK(!run_checkpoint_due(&st, 3, &last));
    doline_case_destroy(c);
    char *t2 = NULL;
    c = NULL;
    CHECK(doline_case_text_override(ct0, "output", "checkpoint_interval", "0.05 s", &t2) == DOLINE_OK);
    CHECK(doline_case_parse_string_at(t2, "interval.ini", ".", &c) == DOLINE_OK);
    free(t2);
    if (c) {
      st.c = c;
      st.checkpoint_rounds = 1000;
      double t0 = last;
      CHECK(!run_checkpoint_due(&st, 1, &last) || last - t0 >= 0.05);
      nanosleep(&(struct timespec){0, 60000000L}, NULL);
      CHECK(run_checkpoint_due(&st, 2, &last) && !run_checkpoint_due(&st, 3, &last));
      doline_case_destroy(c);
    }
  }
  free(ct0);

  dem_destroy(sim);
  dem_destroy(at1);
  unlink(cur);
  unlink(prev);
  rmdir(dir);
  return check_report("test_run_checkpoint");
}
