/* Broken bonds as crack marks (run_cracks.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "run_cracks.h"

typedef struct {
  long long pair; /* the two IDs, smaller first */
  int k;          /* the break's index: a pair's earliest break sorts first */
} crack_key;

static int cmp_key(const void *pa, const void *pb)
{
  const crack_key *a = pa, *b = pb;
  if (a->pair != b->pair)
    return (a->pair > b->pair) - (a->pair < b->pair);
  return (a->k > b->k) - (a->k < b->k);
}

static long long pair_of(const dem_break *e)
{
  unsigned a = (unsigned)e->id_a, b = (unsigned)e->id_b;
  return a < b ? ((long long)a << 32) | b : ((long long)b << 32) | a;
}

/* The earliest break of each pair in br[0 .. nbr-1], as keys in pair order (*nu of them,
 * malloc'ed; NULL when out of memory). */
static crack_key *first_per_pair(const dem_break *br, int nbr, int *nu)
{
  crack_key *key = malloc(sizeof *key * (size_t)(nbr > 0 ? nbr : 1));
  *nu = 0;
  if (!key)
    return NULL;
  for (int k = 0; k < nbr; k++)
    key[k].pair = pair_of(&br[k]), key[k].k = k;
  qsort(key, (size_t)nbr, sizeof *key, cmp_key);
  for (int j = 0; j < nbr; j++)
    if (j == 0 || key[j].pair != key[j - 1].pair)
      key[(*nu)++] = key[j];
  return key;
}

/* a mark 2 h long through (cx, cy) along the unit vector (tx, ty) */
static void mark(double *q, double cx, double cy, double tx, double ty, double h)
{
  q[0] = cx - h * tx, q[1] = cy - h * ty, q[2] = cx + h * tx, q[3] = cy + h * ty;
}

int run_crack_segments(const dem_break *br, int nbr, const int *ids, const double *x, const double *y,
                       const double *r, int n, double cross, double **seg, size_t *nseg)
{
  *seg = NULL;
  *nseg = 0;
  if (nbr <= 0)
    return DOLINE_OK;
  int max_id = 0;
  for (int i = 0; i < n; i++)
    max_id = ids[i] + 1 > max_id ? ids[i] + 1 : max_id;
  int nu = 0;
  crack_key *key = first_per_pair(br, nbr, &nu);
  int *at = malloc(sizeof *at * (size_t)(max_id ? max_id : 1));
  double *s = malloc(sizeof *s * 8 * (size_t)nbr); /* at most 2 segments per break */
  if (!key || !at || !s) {
    free(key), free(at), free(s);
    return doline_error(DOLINE_ENOMEM, "picture: no memory for %d broken bonds", nbr);
  }
  for (int i = 0; i < max_id; i++)
    at[i] = -1;
  for (int i = 0; i < n; i++)
    at[ids[i]] = i;
  size_t ns = 0;
  for (int j = 0; j < nu; j++) {
    const dem_break *e = &br[key[j].k];
    int ia = e->id_a >= 0 && e->id_a < max_id ? at[e->id_a] : -1;
    int ib = e->id_b >= 0 && e->id_b < max_id ? at[e->id_b] : -1;
    if ((ia < 0 || ib < 0) && cross <= 0)
      continue;
    if (ia < 0 || ib < 0) {
      double *q = s + 4 * ns;
      q[0] = e->x - cross, q[1] = e->y - cross, q[2] = e->x + cross, q[3] = e->y + cross;
      q[4] = e->x - cross, q[5] = e->y + cross, q[6] = e->x + cross, q[7] = e->y - cross;
      ns += 2;
      continue;
    }
    double dx = x[ib] - x[ia], dy = y[ib] - y[ia], d = hypot(dx, dy);
    double nx = d > 0 ? dx / d : 1.0, ny = d > 0 ? dy / d : 0.0;
    double len = r[ia] + r[ib], gap = d - len;
    if (gap <= len) {
      double c = r[ia] + 0.5 * gap;
      mark(s + 4 * ns++, x[ia] + c * nx, y[ia] + c * ny, -ny, nx, 0.5 * len);
    } else {
      mark(s + 4 * ns++, x[ia] + r[ia] * nx, y[ia] + r[ia] * ny, -ny, nx, r[ia]);
      mark(s + 4 * ns++, x[ib] - r[ib] * nx, y[ib] - r[ib] * ny, -ny, nx, r[ib]);
    }
  }
  free(key), free(at);
  *seg = s;
  *nseg = ns;
  return DOLINE_OK;
}

int run_cracks_merge(dem_break **set, int *n, int *cap, const dem_break *br, int nbr)
{
  if (nbr <= 0)
    return DOLINE_OK;
  int nu = 0; /* the new pairs' first breaks, in pair order */
  crack_key *key = first_per_pair(br, nbr, &nu);
  if (!key)
    return doline_error(DOLINE_ENOMEM, "cracks: no memory for %d broken bonds", nbr);
  if (*n + nu > *cap) {
    int c = *n + nu > 2 * *cap ? *n + nu : 2 * *cap;
    dem_break *ns = realloc(*set, sizeof *ns * (size_t)c);
    if (!ns) {
      free(key);
      return doline_error(DOLINE_ENOMEM, "cracks: no memory for %d broken pairs", c);
    }
    *set = ns, *cap = c;
  }
  /* merge from the back: the pairs already held keep their (earlier) break */
  dem_break *s = *set;
  int i = *n - 1, j = nu - 1, w = *n + nu - 1;
  while (j >= 0) {
    long long pi = i >= 0 ? pair_of(&s[i]) : -1;
    if (pi > key[j].pair) {
      s[w--] = s[i--];
    } else if (pi == key[j].pair) {
      j--; /* already broken before */
    } else {
      s[w--] = br[key[j--].k];
    }
  }
  /* w + 1 slots at the front are free when some pairs were held already: close the gap */
  int gap = w - i;
  if (gap > 0)
    memmove(s + i + 1, s + w + 1, sizeof *s * (size_t)(*n + nu - 1 - w));
  *n = *n + nu - gap;
  free(key);
  return DOLINE_OK;
}
