/* The hybrid's far field (cpl_farfield): interface polyline, operator, surface solve.
 *  1. One layer: the interface polyline runs continuously from the top of the left side down,
 *     along the bottom and up the right side (neighbouring nodes no farther apart than an
 *     element), K is symmetric positive definite on a few probe vectors, u_I = 0 gives no
 *     surface motion.
 *  2. BEM-BEM: the ground with the patch meshed as a BEM region holding the cavity is solved
 *     at once; its interface displacement prescribed to cpl_farfield_surface reproduces its
 *     surface outside the patch (same far-field mesh: 1e-7 of the peak, round-off of two dense
 *     solves), and a rigid interface settlement drags the surface next to the patch down with it
 *     but not rigidly (the bottom is fixed): the trough decays towards the box sides.
 *  3. Two layers, the patch reaching into the second: the interface sides split at the layer
 *     boundary (five parts), the polyline stays continuous, the surface solve still works. */
#include <stdlib.h>

#include "check.h"
#include "doline/coupling.h"

static void polyline_checks(const cpl_farfield *ff, double h)
{
  const bem_ground *gd = cpl_farfield_ground(ff);
  const double *p = cpl_farfield_polyline(ff);
  size_t m = cpl_farfield_node_count(ff);
  double gap = 0, s_prev = -1, s_ok = 1;
  for (size_t k = 0; k + 1 < m; k++)
    gap = fmax(gap, hypot(p[2 * k + 2] - p[2 * k], p[2 * k + 3] - p[2 * k + 1]));
  /* arclength along the U increases monotonically */
  double D = -gd->patch_y0, W = gd->patch_x1 - gd->patch_x0;
  for (size_t k = 0; k < m; k++) {
    double x = p[2 * k], y = p[2 * k + 1], s;
    if (fabs(x - gd->patch_x0) < 1e-9 && y > gd->patch_y0 + 1e-9)
      s = -y;
    else if (fabs(x - gd->patch_x1) < 1e-9 && y > gd->patch_y0 + 1e-9)
      s = D + W + y - gd->patch_y0;
    else
      s = D + x - gd->patch_x0;
    if (!(s > s_prev))
      s_ok = 0;
    s_prev = s;
  }
  printf("polyline: %zu nodes, largest neighbour distance %.3f m (element size %.1f m), monotonic %d\n", m, gap, h,
         (int)s_ok);
  CHECK(s_ok);
  CHECK(gap <= 1.01 * h); /* mid-side nodes: h/2 apart, corner pairs (semi-discontinuous) < h */
  CHECK(fabs(p[1]) < h && fabs(p[2 * m - 1]) < h); /* starts and ends at the surface */
}

int main(void)
{
  const double h = 2.0;
  bem_ground gd;
  bem_ground_defaults(&gd);
  gd.mat[0] = (bem_material){7e9, 0.15, 2256.0, 0.18};
  gd.h = h;
  gd.has_patch = 1;
  gd.patch_x0 = -40;
  gd.patch_x1 = 40;
  gd.patch_y0 = -52;
  cpl_farfield *ff = NULL;
  CHECK(cpl_farfield_create(&gd, &ff) == DOLINE_OK);
  if (!ff) {
    printf("%s\n", doline_errmsg());
    return check_report("test_hybrid_farfield");
  }
  size_t n = cpl_farfield_size(ff);
  printf("one layer: %zu dofs, built in %.3f s, asymmetry of K_raw %.2e\n", n, cpl_farfield_build_time(ff),
         bem_operator_asymmetry(cpl_farfield_operator(ff)));
  polyline_checks(ff, h);
  const double *K = bem_operator_K(cpl_farfield_operator(ff));
  double *u = calloc(n, sizeof *u);
  for (int probe = 0; probe < 3; probe++) {
    for (size_t i = 0; i < n; i++)
      u[i] = probe == 0 ? (i % 2 == 1) : probe == 1 ? sin(0.37 * (double)i) : (double)((i * 7919) % 13) - 6.0;
    double q = 0;
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < n; j++)
        q += u[i] * K[i * n + j] * u[j];
    CHECK(q > 0);
  }
  double xs[6] = {-200, -120, -60, -40, 40, 150}, us[12];
  for (size_t i = 0; i < n; i++)
    u[i] = 0;
  CHECK(cpl_farfield_surface(ff, u, xs, 6, us) == DOLINE_OK);
  double z = 0;
  for (int i = 0; i < 12; i++)
    z = fmax(z, fabs(us[i]));
  CHECK(z < 1e-15);
  /* a point inside the patch is refused */
  double xin = 0;
  CHECK(cpl_farfield_surface(ff, u, &xin, 1, us) == DOLINE_EINVAL);

  /* API errors: no patch; bad hybrid parameters; a patch with no particles in the band */
  bem_ground g0 = gd;
  g0.has_patch = 0;
  cpl_farfield *bad = NULL;
  CHECK(cpl_farfield_create(&g0, &bad) == DOLINE_EINVAL && bad == NULL);
  dem_sim *sim = NULL;
  dem_create(&sim);
  cpl_hybrid_params hp;
  cpl_hybrid_params_default(&hp);
  cpl_hybrid *hy = NULL;
  hp.band_width = 0;
  CHECK(cpl_hybrid_create(sim, ff, &hp, &hy) == DOLINE_ERANGE && hy == NULL);
  hp.band_width = 4;
  hp.update_interval = 0;
  CHECK(cpl_hybrid_create(sim, ff, &hp, &hy) == DOLINE_ERANGE && hy == NULL);
  hp.update_interval = 1;
  CHECK(cpl_hybrid_create(sim, ff, &hp, &hy) == DOLINE_EINVAL && hy == NULL);
  printf("empty patch: %s\n", doline_errmsg());
  dem_destroy(sim);

  /* 2. BEM-BEM */
  bem_ground g2 = gd;
  g2.mesh_patch = 1;
  g2.has_cavity = 1;
  g2.cavity_x = 0;
  g2.cavity_y = -35;
  g2.cavity_r = 5;
  bem_model *m2 = NULL;
  bem_ground_info inf;
  CHECK(bem_ground_model(&g2, &m2, &inf) == DOLINE_OK);
  bem_solution *s2 = NULL;
  CHECK(m2 && bem_solve(m2, &s2) == DOLINE_OK);
  const double *nodes = bem_operator_nodes(cpl_farfield_operator(ff));
  CHECK(bem_solution_displacement(s2, inf.far[0], n / 2, nodes, u) == DOLINE_OK);
  enum { NS = 33 };
  double xq[NS], xy[2 * NS], ua[2 * NS], ub[2 * NS];
  int k = 0;
  for (int i = 0; i < NS; i++) {
    double x = -200 + 400.0 * i / (NS - 1);
    if (x > -40 && x < 40)
      continue;
    xq[k] = x;
    xy[2 * k] = x;
    xy[2 * k + 1] = 0;
    k++;
  }
  CHECK(bem_solution_displacement(s2, inf.far[0], (size_t)k, xy, ua) == DOLINE_OK);
  CHECK(cpl_farfield_surface(ff, u, xq, (size_t)k, ub) == DOLINE_OK);
  double peak = 0, err = 0;
  for (int i = 0; i < 2 * k; i++) {
    peak = fmax(peak, fabs(ua[i]));
    err = fmax(err, fabs(ua[i] - ub[i]));
  }
  printf("BEM-BEM: far-field surface from the single-domain u_I vs the single-domain surface: %.2e m "
         "(peak %.3e m)\n", err, peak);
  CHECK(err < 1e-7 * peak);
  /* a rigid downward interface translation drags the surface nearby down, not the box sides */
  for (size_t i = 0; i < n; i++)
    u[i] = (i % 2) ? -1e-3 : 0.0;
  double xe[2] = {-40.5, -199.0}, ue[4];
  CHECK(cpl_farfield_surface(ff, u, xe, 2, ue) == DOLINE_OK);
  printf("rigid 1 mm interface settlement: surface uy %.3e m at the patch edge, %.3e m at the box side\n", ue[1],
         ue[3]);
  CHECK(ue[1] < -0.5e-3 && ue[1] > -1.01e-3);
  CHECK(fabs(ue[3]) < 0.6 * fabs(ue[1])); /* 2-D: the settlement trough decays slowly (log-like) */
  bem_solution_destroy(s2);
  bem_model_destroy(m2);
  cpl_farfield_destroy(ff);

  /* 3. two layers */
  bem_ground g3 = gd;
  g3.nlayers = 2;
  g3.y_bottom[0] = -30;
  g3.y_bottom[1] = -400;
  g3.mat[1] = (bem_material){20e9, 0.25, 2400.0, 0.33};
  cpl_farfield *f3 = NULL;
  CHECK(cpl_farfield_create(&g3, &f3) == DOLINE_OK);
  if (f3) {
    printf("two layers: %zu dofs, built in %.3f s\n", cpl_farfield_size(f3), cpl_farfield_build_time(f3));
    polyline_checks(f3, h);
    size_t n3 = cpl_farfield_size(f3);
    double *u3 = calloc(n3, sizeof *u3);
    for (size_t i = 0; i < n3; i++)
      u3[i] = (i % 2) ? -1e-3 : 0.0;
    CHECK(cpl_farfield_surface(f3, u3, xe, 2, ue) == DOLINE_OK);
    printf("two layers, rigid 1 mm settlement: surface uy %.3e m at the patch edge\n", ue[1]);
    CHECK(ue[1] < -0.5e-3 && ue[1] > -1.01e-3);
    free(u3);
    cpl_farfield_destroy(f3);
  }
  free(u);
  return check_report("test_hybrid_farfield");
}
