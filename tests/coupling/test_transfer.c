/* The band transfer P: exact for linear fields, work-consistent, and P^T conserves the
 * resultant force and moment (consequences of the linear reproduction, see coupling.h); the
 * automatic support grows where the band is sparse (a settled surface below the ground); forced
 * particles join the band whatever their distance and enter the fit where a support holds them. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "doline/coupling.h"

/* Jittered hexagonal packing of spacing h (m) in [x0,x1] x [y0,y1]: a disk assembly stand-in. */
static size_t make_particles(double x0, double x1, double y0, double y1, double h, double **xy)
{
  size_t cap = (size_t)((x1 - x0) / h + 2) * (size_t)((y1 - y0) / (0.866 * h) + 2);
  double *p = malloc(2 * cap * sizeof *p);
  size_t n = 0;
  unsigned s = 12345u;
  for (int j = 0; y0 + 0.866 * h * (j + 0.5) < y1; j++)
    for (int i = 0; x0 + h * (i + 0.5 + 0.5 * (j & 1)) < x1; i++) {
      s = s * 1664525u + 1013904223u;
      double jx = ((s >> 8) / 16777216.0 - 0.5) * 0.2 * h;
      s = s * 1664525u + 1013904223u;
      double jy = ((s >> 8) / 16777216.0 - 0.5) * 0.2 * h;
      p[2 * n] = x0 + h * (i + 0.5 + 0.5 * (j & 1)) + jx;
      p[2 * n + 1] = y0 + 0.866 * h * (j + 0.5) + jy;
      n++;
    }
  *xy = p;
  return n;
}

/* The interface of a 100 m x 60 m patch below the ground surface y = 0: left side down,
 * bottom, right side up, nodes every `ds` metres. */
static size_t make_interface(double ds, double **xy)
{
  size_t nside = (size_t)(60.0 / ds + 0.5), nbot = (size_t)(100.0 / ds + 0.5);
  size_t n = 2 * nside + nbot + 1, k = 0;
  double *p = malloc(2 * n * sizeof *p);
  for (size_t i = 0; i < nside; i++, k++) { p[2 * k] = -50; p[2 * k + 1] = -(double)i * ds; }
  for (size_t i = 0; i < nbot; i++, k++) { p[2 * k] = -50 + i * ds; p[2 * k + 1] = -60; }
  for (size_t i = 0; i <= nside; i++, k++) { p[2 * k] = 50; p[2 * k + 1] = -60 + i * ds; }
  *xy = p;
  return n;
}

/* The linear displacement field u = c + A x (amplitudes ~1e-3 m) of the particles xy gathered
 * by t to the nn nodes: the largest error against the field at the nodes, m. */
static const double A[2][2] = {{1.3e-5, -2.1e-5}, {0.7e-5, 3.9e-5}}, c[2] = {1e-3, -2e-3};

static double linear_error(const cpl_transfer *t, const double *xy, size_t np, const double *node, size_t nn)
{
  double *u = malloc(2 * np * sizeof *u), *un = malloc(2 * nn * sizeof *un), err = 0;
  for (size_t p = 0; p < np; p++)
    for (int k = 0; k < 2; k++)
      u[2 * p + k] = c[k] + A[k][0] * xy[2 * p] + A[k][1] * xy[2 * p + 1];
  cpl_transfer_gather(t, u, un);
  for (size_t n = 0; n < nn; n++)
    for (int k = 0; k < 2; k++)
      err = fmax(err, fabs(un[2 * n + k] - (c[k] + A[k][0] * node[2 * n] + A[k][1] * node[2 * n + 1])));
  free(u);
  free(un);
  return err;
}

int main(void)
{
  double *part, *node;
  size_t np = make_particles(-50, 50, -60, 0, 0.64, &part);
  size_t nn = make_interface(2.0, &node);
  cpl_transfer_params prm = {.band_width = 2.0, .support_radius = 0};
  cpl_transfer *t = NULL;
  CHECK(cpl_transfer_create(node, nn, part, np, &prm, &t) == DOLINE_OK);
  if (!t) {
    fprintf(stderr, "%s\n", doline_errmsg());
    return 1;
  }
  size_t nb = cpl_transfer_band_count(t);
  printf("particles %zu, band %zu, nodes %zu, nnz %zu\n", np, nb, nn, cpl_transfer_nnz(t));
  CHECK(nb > 0 && nb < np);
  /* A full band needs no support growth. */
  double gmax = 0;
  CHECK(cpl_transfer_support_growth(t, &gmax) == 0 && gmax == 1.0);

  /* 1. A linear displacement field (linear_error) is transferred exactly;
   * round-off of the 3x3 fit over ~100 weights stays far below 1e-12 m. */
  CHECK_NEAR(linear_error(t, part, np, node, nn), 0.0, 1e-12);
  double *u = malloc(2 * np * sizeof *u), *un = malloc(2 * nn * sizeof *un);

  /* 2. No spurious work: f_I . (P u) = (P^T f_I) . u. */
  double *f = malloc(2 * nn * sizeof *f), *fp = calloc(2 * np, sizeof *fp);
  unsigned s = 777u;
  for (size_t i = 0; i < 2 * nn; i++) {
    s = s * 1664525u + 1013904223u;
    f[i] = ((s >> 8) / 16777216.0 - 0.5) * 1e5;
  }
  for (size_t i = 0; i < 2 * np; i++) {
    s = s * 1664525u + 1013904223u;
    u[i] = ((s >> 8) / 16777216.0 - 0.5) * 1e-3;
  }
  cpl_transfer_gather(t, u, un);
  cpl_transfer_scatter_add(t, f, fp);
  double w1 = 0, w2 = 0, wabs = 0;
  for (size_t n = 0; n < 2 * nn; n++) { w1 += f[n] * un[n]; wabs += fabs(f[n] * un[n]); }
  for (size_t p = 0; p < 2 * np; p++) w2 += fp[p] * u[p];
  CHECK_NEAR(w1 - w2, 0.0, 1e-12 * wabs);

  /* 3. Resultant force and moment about the origin are conserved by P^T. */
  double Fn[2] = {0, 0}, Fp[2] = {0, 0}, Mn = 0, Mp = 0, fabs_sum = 0;
  for (size_t n = 0; n < nn; n++) {
    Fn[0] += f[2 * n]; Fn[1] += f[2 * n + 1];
    Mn += node[2 * n] * f[2 * n + 1] - node[2 * n + 1] * f[2 * n];
    fabs_sum += fabs(f[2 * n]) + fabs(f[2 * n + 1]);
  }
  for (size_t p = 0; p < np; p++) {
    Fp[0] += fp[2 * p]; Fp[1] += fp[2 * p + 1];
    Mp += part[2 * p] * fp[2 * p + 1] - part[2 * p + 1] * fp[2 * p];
  }
  CHECK_NEAR(Fp[0], Fn[0], 1e-11 * fabs_sum);
  CHECK_NEAR(Fp[1], Fn[1], 1e-11 * fabs_sum);
  CHECK_NEAR(Mp, Mn, 1e-11 * fabs_sum * 100.0); /* lever arms up to ~100 m */

  /* 4. Particles outside the band receive nothing. */
  const size_t *bi = cpl_transfer_band_indices(t);
  char *in = calloc(np, 1);
  for (size_t b = 0; b < nb; b++) in[bi[b]] = 1;
  int outside_zero = 1;
  for (size_t p = 0; p < np; p++)
    if (!in[p] && (fp[2 * p] != 0 || fp[2 * p + 1] != 0)) outside_zero = 0;
  CHECK(outside_zero);

  /* 7. Forced particles join the band whatever their distance (the hybrid's wall-touching
   * disks): one 30 m from every node (in no support: P unchanged), one 2-2.5 m from the left
   * side below the top node (in the support of the nodes there: the fit takes it, and a linear
   * field is still transferred exactly), and a band particle (already in: not counted). */
  {
    unsigned char *forced = calloc(np, 1);
    size_t far = 0, near = 0;
    double dfar = INFINITY, dnear = INFINITY;
    for (size_t p = 0; p < np; p++) {
      double d1 = hypot(part[2 * p], part[2 * p + 1] + 30), d2 = hypot(part[2 * p] + 47.7, part[2 * p + 1] + 1.0);
      if (d1 < dfar) dfar = d1, far = p;
      if (d2 < dnear) dnear = d2, near = p;
    }
    printf("near one at (%g, %g) m\n", part[2 * near], part[2 * near + 1]);
    /* outside the 2 m band, within the 3 m support of the node at (-50, 0) or (-50, -2) */
    CHECK(part[2 * near] + 50 > 2.0 && fmin(hypot(part[2 * near] + 50, part[2 * near + 1]),
                                             hypot(part[2 * near] + 50, part[2 * near + 1] + 2)) < 2.9);
    forced[far] = forced[near] = forced[bi[0]] = 1;
    cpl_transfer_params pf = prm;
    pf.forced = forced;
    cpl_transfer *tf = NULL;
    CHECK(cpl_transfer_create(node, nn, part, np, &pf, &tf) == DOLINE_OK);
    if (tf) {
      size_t nbf = cpl_transfer_band_count(tf);
      const size_t *bf = cpl_transfer_band_indices(tf);
      int has_far = 0, has_near = 0;
      for (size_t b = 0; b < nbf; b++)
        has_far |= bf[b] == far, has_near |= bf[b] == near;
      printf("forced: band %zu -> %zu (%zu forced), nnz %zu -> %zu\n", nb, nbf, cpl_transfer_forced_count(tf),
             cpl_transfer_nnz(t), cpl_transfer_nnz(tf));
      CHECK(nbf == nb + 2 && cpl_transfer_forced_count(tf) == 2 && has_far && has_near);
      CHECK(cpl_transfer_nnz(tf) > cpl_transfer_nnz(t)); /* the near one is in a support */
      CHECK_NEAR(linear_error(tf, part, np, node, nn), 0.0, 1e-12);
      /* the far one gets no force from any node */
      double *ff = calloc(2 * np, sizeof *ff);
      cpl_transfer_scatter_add(tf, f, ff);
      CHECK(ff[2 * far] == 0 && ff[2 * far + 1] == 0 && (ff[2 * near] != 0 || ff[2 * near + 1] != 0));
      free(ff);
      cpl_transfer_destroy(tf);
    }
    free(forced);
  }
  cpl_transfer_destroy(t);

  /* 5. A band thinner than one particle row cannot determine a linear fit: clear error. */
  prm.band_width = 0.05;
  t = (cpl_transfer *)1;
  CHECK(cpl_transfer_create(node, nn, part, np, &prm, &t) == DOLINE_EINVAL);
  CHECK(t == NULL);
  CHECK(strstr(doline_errmsg(), "interface node") != NULL);
  printf("thin band: %s\n", doline_errmsg());

  /* 6. The settled surface 2.4 m below the far field's ground (the mud patch's mean surface is
   * 1.47 m below; 2.4 m leaves the top nodes surely short): they have too few band particles
   * within the automatic 3 m support; it grows there, and the fit still reproduces a linear field
   * exactly (a property of the MLS fit, whatever the support). A given 3 m support fails. */
  double *low;
  size_t nl = make_particles(-50, 50, -60, -2.4, 0.64, &low);
  prm.band_width = 2.0;
  prm.support_radius = 0;
  CHECK(cpl_transfer_create(node, nn, low, nl, &prm, &t) == DOLINE_OK);
  if (t) {
    size_t ng = cpl_transfer_support_growth(t, &gmax);
    printf("surface at -2.4 m: %zu nodes grew their support, up to %.3g x\n", ng, gmax);
    CHECK(ng >= 2 && ng <= 6); /* the top one or two nodes of each side */
    CHECK(gmax > 1.0 && gmax <= 3.06);
    CHECK_NEAR(linear_error(t, low, nl, node, nn), 0.0, 1e-12);
    cpl_transfer_destroy(t);
  }
  prm.support_radius = 3.0;
  t = (cpl_transfer *)1;
  CHECK(cpl_transfer_create(node, nn, low, nl, &prm, &t) == DOLINE_EINVAL && t == NULL);
  printf("given 3 m support: %s\n", doline_errmsg());
  free(low);

  free(in); free(f); free(fp); free(u); free(un); free(part); free(node);
  return check_report("test_cpl_transfer");
}
