/* The growth state as checkpoint sections and back (run_growth_int.h). */
#include <stdlib.h>
#include <string.h>

#include "run_growth_int.h"

static const char *const sec_name[GROWTH_NSECTIONS] = {
  "growth.scalars", "growth.rows", "growth.ref_id", "growth.ref_x", "growth.ref_y",
  "growth.prof", "growth.mark_id", "growth.mark_u", "growth.prev_x", "growth.prev_y", "growth.profiles",
  "growth.cracks"};

void growth_state_sections(const growth_state *st, growth_scalars *sc, const char *names[GROWTH_NSECTIONS],
                           const void *data[GROWTH_NSECTIONS], size_t sizes[GROWTH_NSECTIONS])
{
  memset(sc, 0, sizeof *sc);
  sc->version = 2;
  sc->round = st->round, sc->onset = st->onset, sc->td_kind = st->td_kind, sc->nrows = st->nrows;
  sc->nref = st->nref, sc->nprof = st->nprof, sc->nmark = st->nmark, sc->ncol = GR_NCOL;
  sc->ncracks = st->ncracks;
  sc->removed = st->removed, sc->onset_volume = st->onset_volume, sc->td_crit = st->td_crit;
  sc->T = st->T, sc->D = st->D, sc->breaks_seen = st->breaks_seen, sc->steps = st->steps;
  for (int k = 0; k < GROWTH_NSECTIONS; k++)
    names[k] = sec_name[k];
  data[0] = sc, sizes[0] = sizeof *sc;
  data[1] = st->rows, sizes[1] = sizeof(double) * GR_NCOL * (size_t)st->nrows;
  data[2] = st->ref_id, sizes[2] = sizeof(int) * (size_t)st->nref;
  data[3] = st->ref_x, sizes[3] = sizeof(double) * (size_t)st->nref;
  data[4] = st->ref_y, sizes[4] = sizeof(double) * (size_t)st->nref;
  data[5] = st->prof_u, sizes[5] = sizeof(double) * 2 * (size_t)st->nprof; /* (ux, uy) pairs */
  data[6] = st->mark_id, sizes[6] = sizeof(int) * (size_t)st->nmark;
  data[7] = st->mark_u, sizes[7] = sizeof(double) * 2 * (size_t)st->nmark;
  data[8] = st->prev_x, sizes[8] = sizeof(double) * (size_t)st->nref;
  data[9] = st->prev_y, sizes[9] = sizeof(double) * (size_t)st->nref;
  data[10] = st->profs, sizes[10] = sizeof(double) * 2 * (size_t)st->nprof * (size_t)st->nrows;
  data[11] = st->cracks, sizes[11] = sizeof(dem_break) * (size_t)st->ncracks;
}

void growth_state_free(growth_state *st)
{
  free(st->rows), free(st->ref_id), free(st->ref_x), free(st->ref_y);
  free(st->prof_x), free(st->prof_u), free(st->mark_id), free(st->mark_u);
  free(st->prev_x), free(st->prev_y), free(st->profs), free(st->cracks);
  memset(st, 0, sizeof *st);
}

static int take(int (*get)(void *, const char *, const void **, size_t *), void *ctx, int k, size_t want,
                void **out)
{
  const void *d = NULL;
  size_t n = 0;
  int rc = get(ctx, sec_name[k], &d, &n);
  if (rc)
    return rc;
  if (n != want)
    return doline_error(DOLINE_ECORRUPT, "growth state: section '%s' holds %zu bytes, the counts say %zu",
                        sec_name[k], n, want);
  *out = NULL;
  if (want == 0)
    return DOLINE_OK;
  *out = malloc(want);
  if (!*out)
    return doline_error(DOLINE_ENOMEM, "growth state: cannot allocate %zu bytes", want);
  memcpy(*out, d, want);
  return DOLINE_OK;
}

int growth_state_restore(growth_state *st,
                         int (*get)(void *ctx, const char *name, const void **data, size_t *size),
                         void *ctx)
{
  memset(st, 0, sizeof *st);
  const void *d = NULL;
  size_t n = 0;
  int rc = get(ctx, sec_name[0], &d, &n);
  if (rc)
    return rc;
  growth_scalars sc;
  if (n != sizeof sc)
    return doline_error(DOLINE_ECORRUPT, "growth state: section '%s' holds %zu bytes, expected %zu", sec_name[0],
                        n, sizeof sc);
  memcpy(&sc, d, sizeof sc);
  if (sc.version != 2 || sc.ncol != GR_NCOL || sc.nrows < 0 || sc.nref < 0 || sc.nprof < 0 || sc.nmark < 0 ||
      sc.round < 0 || sc.nrows > sc.round || sc.ncracks < 0)
    return doline_error(DOLINE_ECORRUPT,
                        "growth state: version %d, %d columns (this build: 2, %d), %d rows of %d rounds",
                        (int)sc.version, (int)sc.ncol, GR_NCOL, (int)sc.nrows, (int)sc.round);
  st->round = sc.round, st->onset = sc.onset, st->td_kind = sc.td_kind, st->nrows = st->caprows = sc.nrows;
  st->nref = sc.nref, st->nprof = sc.nprof, st->nmark = sc.nmark;
  st->ncracks = st->capcracks = sc.ncracks;
  st->removed = sc.removed, st->onset_volume = sc.onset_volume, st->td_crit = sc.td_crit;
  st->T = sc.T, st->D = sc.D, st->breaks_seen = sc.breaks_seen, st->steps = sc.steps;
  void *p[GROWTH_NSECTIONS] = {0};
  size_t want[GROWTH_NSECTIONS] = {0,
                                   sizeof(double) * GR_NCOL * (size_t)sc.nrows,
                                   sizeof(int) * (size_t)sc.nref,
                                   sizeof(double) * (size_t)sc.nref,
                                   sizeof(double) * (size_t)sc.nref,
                                   sizeof(double) * 2 * (size_t)sc.nprof,
                                   sizeof(int) * (size_t)sc.nmark,
                                   sizeof(double) * 2 * (size_t)sc.nmark,
                                   sizeof(double) * (size_t)sc.nref,
                                   sizeof(double) * (size_t)sc.nref,
                                   sizeof(double) * 2 * (size_t)sc.nprof * (size_t)sc.nrows,
                                   sizeof(dem_break) * (size_t)sc.ncracks};
  for (int k = 1; k < GROWTH_NSECTIONS && !rc; k++)
    rc = take(get, ctx, k, want[k], &p[k]);
  st->rows = p[1], st->ref_id = p[2], st->ref_x = p[3], st->ref_y = p[4];
  st->prof_u = p[5], st->mark_id = p[6], st->mark_u = p[7], st->prev_x = p[8], st->prev_y = p[9];
  st->profs = p[10];
  st->cracks = p[11];
  if (rc) {
    growth_state_free(st);
    return rc;
  }
  /* prof_x is not state: run_growth.c rebuilds it from the setup (profile_init) */
  return DOLINE_OK;
}
