/* run_cracks.c: the crack marks of broken bonds. Geometry checked by hand-worked cases:
 *  - two disks (R 0.5, 0.3) 0.2 m apart along a 30-degree line: one segment 0.8 m long, normal
 *    to that line, centred halfway across the gap;
 *  - the same pair broken three times (annealed mud): still one mark;
 *  - a pair torn 10 m apart: no segment in the void between them, one mark on each face;
 *  - a pair with a deleted particle: a cross at the break's bond centre, or nothing if cross <= 0.
 * Exact to rounding (1e-12 m). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "run_cracks.h"

static dem_break brk(int a, int b, double x, double y)
{
  dem_break e;
  memset(&e, 0, sizeof e);
  e.id_a = a, e.id_b = b, e.x = x, e.y = y, e.mode = DEM_BREAK_TENSION;
  return e;
}

/* centre, length and the cosine between the segment and the unit vector (ux, uy) */
static void seg_shape(const double *q, double c[2], double *len, double ux, double uy, double *cosine)
{
  c[0] = 0.5 * (q[0] + q[2]), c[1] = 0.5 * (q[1] + q[3]);
  *len = hypot(q[2] - q[0], q[3] - q[1]);
  *cosine = fabs((q[2] - q[0]) * ux + (q[3] - q[1]) * uy) / *len;
}

int main(void)
{
  const double th = atan(1.0) * 4 / 6, ux = cos(th), uy = sin(th); /* 30 degrees */
  const double ra = 0.5, rb = 0.3, gap = 0.2, d = ra + rb + gap;
  /* particle IDs 7 (a) and 3 (b), listed b first: the IDs need not be in order */
  int ids[2] = {3, 7};
  double x[2] = {1.0 + d * ux, 1.0}, y[2] = {2.0 + d * uy, 2.0}, r[2] = {rb, ra};
  dem_break br[4] = {brk(7, 3, 0, 0), brk(3, 7, 0, 0), brk(7, 3, 0, 0), brk(7, 99, 4.0, 5.0)};
  double *seg = NULL, c[2], len, cosine;
  size_t ns = 0;

  /* near pair, broken three times: one segment */
  CHECK(run_crack_segments(br, 3, ids, x, y, r, 2, 0.1, &seg, &ns) == DOLINE_OK);
  CHECK(ns == 1);
  seg_shape(seg, c, &len, ux, uy, &cosine);
  CHECK_NEAR(c[0], 1.0 + (ra + 0.5 * gap) * ux, 1e-12);
  CHECK_NEAR(c[1], 2.0 + (ra + 0.5 * gap) * uy, 1e-12);
  CHECK_NEAR(len, ra + rb, 1e-12);
  CHECK_NEAR(cosine, 0.0, 1e-12); /* across the joining line */
  free(seg);

  /* the pair with deleted particle 99: a cross of half-width 0.1 at (4, 5); with cross 0, none */
  CHECK(run_crack_segments(br, 4, ids, x, y, r, 2, 0.1, &seg, &ns) == DOLINE_OK);
  CHECK(ns == 3);
  int crosses = 0;
  for (size_t k = 0; k < ns; k++) {
    seg_shape(seg + 4 * k, c, &len, 1.0, 0.0, &cosine);
    if (fabs(c[0] - 4.0) < 1e-12 && fabs(c[1] - 5.0) < 1e-12 && fabs(len - 0.2 * sqrt(2.0)) < 1e-12 &&
        fabs(cosine - sqrt(0.5)) < 1e-12)
      crosses++;
  }
  CHECK(crosses == 2);
  free(seg);
  CHECK(run_crack_segments(br, 4, ids, x, y, r, 2, 0.0, &seg, &ns) == DOLINE_OK);
  CHECK(ns == 1);
  free(seg);

  /* torn 10 m apart: two marks, each on its own particle's face, none near the midpoint */
  const double far = 10.0;
  x[0] = 1.0 + far * ux, y[0] = 2.0 + far * uy;
  CHECK(run_crack_segments(br, 1, ids, x, y, r, 2, 0.1, &seg, &ns) == DOLINE_OK);
  CHECK(ns == 2);
  for (size_t k = 0; k < ns; k++) {
    seg_shape(seg + 4 * k, c, &len, ux, uy, &cosine);
    double s = (c[0] - 1.0) * ux + (c[1] - 2.0) * uy; /* distance along the line from a */
    int on_a = fabs(s - ra) < 1e-12 && fabs(len - 2 * ra) < 1e-12;
    int on_b = fabs(s - (far - rb)) < 1e-12 && fabs(len - 2 * rb) < 1e-12;
    printf("torn pair mark %zu: %.3f m along the line, %.3f m long\n", k, s, len);
    CHECK(on_a || on_b);
    CHECK_NEAR(cosine, 0.0, 1e-12);
  }
  free(seg);

  /* no breaks: nothing, no allocation */
  CHECK(run_crack_segments(br, 0, ids, x, y, r, 2, 0.1, &seg, &ns) == DOLINE_OK);
  CHECK(ns == 0 && seg == NULL);
  /* run_cracks_merge: batches merged into one list sorted by pair that keeps each pair's first
   * break; drawing from it gives the segments of drawing from all the breaks */
  {
    dem_break all[7] = {brk(7, 3, 1, 0), brk(5, 2, 2, 0), brk(3, 7, 3, 0), brk(9, 1, 4, 0),
                        brk(2, 5, 5, 0), brk(7, 99, 6, 0), brk(1, 9, 7, 0)};
    dem_break *set = NULL;
    int nset = 0, cap = 0;
    CHECK(run_cracks_merge(&set, &nset, &cap, all, 3) == DOLINE_OK); /* (3,7) twice, (2,5) */
    CHECK(nset == 2);
    CHECK(run_cracks_merge(&set, &nset, &cap, all + 3, 4) == DOLINE_OK); /* (1,9) twice, (2,5), (7,99) */
    CHECK(nset == 4);
    /* sorted by pair: (1,9) (2,5) (3,7) (7,99), each with its first break's x */
    const int a[4] = {1, 2, 3, 7}, b[4] = {9, 5, 7, 99};
    const double x0[4] = {4, 2, 1, 6};
    for (int k = 0; k < 4 && k < nset; k++) {
      int lo = set[k].id_a < set[k].id_b ? set[k].id_a : set[k].id_b;
      int hi = set[k].id_a < set[k].id_b ? set[k].id_b : set[k].id_a;
      CHECK(lo == a[k] && hi == b[k]);
      CHECK(set[k].x == x0[k]);
    }
    CHECK(run_cracks_merge(&set, &nset, &cap, all, 0) == DOLINE_OK && nset == 4);
    int id9[6] = {1, 2, 3, 5, 7, 9}; /* 99 is gone: the (7, 99) pair is drawn as a cross */
    double xs[6] = {0, 1, 2, 3, 4, 5}, ys[6] = {0}, rs[6] = {0.4, 0.4, 0.4, 0.4, 0.4, 0.4};
    double *s1 = NULL, *s2 = NULL;
    size_t n1 = 0, n2 = 0;
    CHECK(run_crack_segments(all, 7, id9, xs, ys, rs, 6, 0.1, &s1, &n1) == DOLINE_OK);
    CHECK(run_crack_segments(set, nset, id9, xs, ys, rs, 6, 0.1, &s2, &n2) == DOLINE_OK);
    CHECK(n1 == n2 && n1 > 0 && memcmp(s1, s2, sizeof(double) * 4 * n1) == 0);
    free(s1), free(s2), free(set);
  }
  return check_report("test_run_cracks");
}
