/* The growth round loop's state as checkpoint sections and back (run_growth_state.c): a state
 * with rows, reference, profile and markers survives the round trip byte for byte; a section
 * of the wrong size, a missing section and a foreign column count are DOLINE_ECORRUPT. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "run_growth_int.h"

typedef struct table {
  const char *names[GROWTH_NSECTIONS];
  const void *data[GROWTH_NSECTIONS];
  size_t sizes[GROWTH_NSECTIONS];
  int drop;   /* section index to leave out, -1 none */
  int shrink; /* section index to report 8 bytes short, -1 none */
} table;

static int get(void *ctx, const char *name, const void **data, size_t *size)
{
  table *t = ctx;
  for (int k = 0; k < GROWTH_NSECTIONS; k++)
    if (!strcmp(t->names[k], name) && k != t->drop) {
      *data = t->data[k];
      *size = t->sizes[k] - (k == t->shrink ? 8 : 0);
      return DOLINE_OK;
    }
  return doline_error(DOLINE_ECORRUPT, "no section '%s'", name);
}

int main(void)
{
  growth_state st;
  memset(&st, 0, sizeof st);
  st.round = 7, st.removed = 114.1, st.onset = 5, st.onset_volume = 81.5, st.td_crit = 0.42;
  st.td_kind = 2, st.T = 13, st.D = 31, st.breaks_seen = 12345, st.steps = 987654321;
  st.nrows = st.caprows = 7;
  st.rows = malloc(sizeof(double) * GR_NCOL * 7);
  for (int k = 0; k < GR_NCOL * 7; k++)
    st.rows[k] = k * 0.5 - 3;
  st.nref = 5;
  st.ref_id = malloc(sizeof(int) * 5), st.ref_x = malloc(sizeof(double) * 5), st.ref_y = malloc(sizeof(double) * 5);
  st.prev_x = malloc(sizeof(double) * 5), st.prev_y = malloc(sizeof(double) * 5);
  for (int k = 0; k < 5; k++) {
    st.ref_id[k] = 3 * k + 1, st.ref_x[k] = k * 1.25, st.ref_y[k] = -k * 2.5;
    st.prev_x[k] = k == 2 ? NAN : k * 1.5, st.prev_y[k] = -k * 2.25;
  }
  st.nprof = 4;
  st.prof_x = malloc(sizeof(double) * 4), st.prof_u = malloc(sizeof(double) * 8);
  for (int k = 0; k < 8; k++)
    st.prof_u[k] = k == 3 ? NAN : -0.01 * k;
  for (int k = 0; k < 4; k++)
    st.prof_x[k] = k;
  st.profs = malloc(sizeof(double) * 2 * 4 * 7); /* every round's profile */
  for (int k = 0; k < 2 * 4 * 7; k++)
    st.profs[k] = k == 9 ? NAN : 0.001 * k - 0.02;
  st.nmark = 2;
  st.mark_id = malloc(sizeof(int) * 2), st.mark_u = malloc(sizeof(double) * 4);
  st.mark_id[0] = 10, st.mark_id[1] = 11;
  for (int k = 0; k < 4; k++)
    st.mark_u[k] = 0.1 * k;

  growth_scalars sc;
  table t;
  t.drop = t.shrink = -1;
  growth_state_sections(&st, &sc, t.names, t.data, t.sizes);
  for (int k = 0; k < GROWTH_NSECTIONS; k++)
    for (int q = 0; q < k; q++)
      CHECK(strcmp(t.names[k], t.names[q]) != 0);
  growth_state r;
  CHECK(growth_state_restore(&r, get, &t) == DOLINE_OK);
  CHECK(r.round == 7 && r.onset == 5 && r.td_kind == 2 && r.nrows == 7 && r.nref == 5 && r.nprof == 4 &&
        r.nmark == 2);
  CHECK(r.removed == 114.1 && r.onset_volume == 81.5 && r.td_crit == 0.42 && r.T == 13 && r.D == 31);
  CHECK(r.breaks_seen == 12345 && r.steps == 987654321);
  CHECK(memcmp(r.rows, st.rows, sizeof(double) * GR_NCOL * 7) == 0);
  CHECK(memcmp(r.ref_id, st.ref_id, sizeof(int) * 5) == 0);
  CHECK(memcmp(r.ref_x, st.ref_x, sizeof(double) * 5) == 0 && memcmp(r.ref_y, st.ref_y, sizeof(double) * 5) == 0);
  CHECK(memcmp(r.prof_u, st.prof_u, sizeof(double) * 8) == 0); /* NAN bit pattern too */
  CHECK(memcmp(r.mark_id, st.mark_id, sizeof(int) * 2) == 0 && memcmp(r.mark_u, st.mark_u, sizeof(double) * 4) == 0);
  CHECK(memcmp(r.prev_x, st.prev_x, sizeof(double) * 5) == 0 && memcmp(r.prev_y, st.prev_y, sizeof(double) * 5) == 0);
  CHECK(memcmp(r.profs, st.profs, sizeof(double) * 2 * 4 * 7) == 0);
  CHECK(r.prof_x == NULL); /* not state: rebuilt from the setup */
  growth_state_free(&r);

  t.shrink = 3;
  CHECK(growth_state_restore(&r, get, &t) == DOLINE_ECORRUPT);
  CHECK(r.rows == NULL && r.ref_id == NULL);
  t.shrink = -1, t.drop = 9;
  CHECK(growth_state_restore(&r, get, &t) == DOLINE_ECORRUPT);
  t.drop = -1;
  sc.ncol = GR_NCOL + 1;
  CHECK(growth_state_restore(&r, get, &t) == DOLINE_ECORRUPT);
  sc.ncol = GR_NCOL, sc.nrows = 9; /* more rows than rounds */
  CHECK(growth_state_restore(&r, get, &t) == DOLINE_ECORRUPT);
  growth_state_free(&st);
  return check_report("test_run_growth_state");
}
