/* [void] sites of doline run (run_void_int.h): the same void at further sites of the one
 * assembly, each excavated from the state before the first void, and the BEM comparison of the
 * mean over the sites.
 * Why: the surface signal of the benchmark (~0.1 mm) is the small difference between the roof
 * closing into the cavity and the column rebounding from the removed weight (both ~mm at the
 * wall), so the packing within a few metres of the wall sets much of it. On seed 1 of the
 * expanded 400 m box, sites 10 m apart gave near-field errors of 16-83 % (Uy) and 18-155 % (Ux)
 * of the BEM peak (bench/RESULTS.md, session 9): a single void is one sample of that scatter,
 * and a static excavation of the stored box costs seconds where a new box costs an hour. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "doline/io.h"
#include "run.h"
#include "run_model.h"
#include "run_void_int.h"

double run_void_near_diff(size_t n, const double *xrel, const double *a, const double *b, int c)
{
  double d = 0;
  for (size_t i = 0; i < n; i++)
    if (fabs(xrel[i]) <= RUN_NEAR_FIELD && isfinite(a[2 * i + c]))
      d = fmax(d, fabs(a[2 * i + c] - b[2 * i + c]));
  return d;
}

int run_void_peaks(size_t n, const double *u, double pk[2])
{
  double sub = 0, up = 0, ux = 0;
  for (size_t i = 0; i < n; i++) {
    ux = fmax(ux, fabs(u[2 * i]));
    sub = fmax(sub, -u[2 * i + 1]);
    up = fmax(up, fabs(u[2 * i + 1]));
  }
  pk[0] = ux;
  pk[1] = sub > 0 ? sub : up;
  return !(sub > 0);
}

/* The error columns of /sites and /sites_mean after their first three: rel_uy_ROW, rel_ux_ROW. */
static void error_columns(int nr, const char *const *row_names, const char **names, const char **units,
                          char (*buf)[32])
{
  for (int r = 0; r < nr; r++) {
    snprintf(buf[2 * r], sizeof buf[0], "rel_uy_%s", row_names[r]);
    snprintf(buf[2 * r + 1], sizeof buf[0], "rel_ux_%s", row_names[r]);
    names[3 + 2 * r] = buf[2 * r], names[4 + 2 * r] = buf[2 * r + 1];
    units[3 + 2 * r] = units[4 + 2 * r] = "1";
  }
}

/* Appends " ROW Uy a / Ux b %" per BEM row (from row[3 + 2 r], row[4 + 2 r]) to line; the new length. */
static int append_errors(char *line, size_t cap, int len, int nr, const char *const *row_names, const double *row)
{
  for (int r = 0; r < nr && len > 0 && (size_t)len < cap; r++)
    len += snprintf(line + len, cap - (size_t)len, "%s %s Uy %.1f / Ux %.1f %%", r ? "," : "", row_names[r],
                    100 * row[3 + 2 * r], 100 * row[4 + 2 * r]);
  return len;
}

/* The profiles, as /sites_profile and sites.csv: x (relative to the axis), the mean and s.d.
 * over the sites, the BEM rows, each site's. */
static int write_profiles(doline_h5 *h5, const char *dir, const run_void_sites_in *in, int ns, const double *u,
                          const double *mean, const double *sd)
{
  const size_t n = in->n, ncol = 5 + 2 * (size_t)in->nrows + 2 * (size_t)ns;
  char(*nb)[32] = malloc(ncol * sizeof *nb);
  const char **names = malloc(ncol * sizeof *names), **units = malloc(ncol * sizeof *units);
  double *row = malloc(ncol * sizeof *row);
  int rc = nb && names && units && row ? DOLINE_OK : doline_error(DOLINE_ENOMEM, "out of memory");
  doline_atomic *at = NULL;
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, RUN_SITES_CSV);
  if (!rc) {
    static const char *const first[5] = {"x", "ux_mean", "uy_mean", "ux_sd", "uy_sd"};
    size_t c = 0;
    for (; c < 5; c++)
      snprintf(nb[c], sizeof nb[0], "%s", first[c]);
    for (int r = 0; r < in->nrows; r++, c += 2) {
      snprintf(nb[c], sizeof nb[0], "ux_%s", in->row_names[r]);
      snprintf(nb[c + 1], sizeof nb[0], "uy_%s", in->row_names[r]);
    }
    for (int k = 0; k < ns; k++, c += 2) {
      snprintf(nb[c], sizeof nb[0], "ux_site%d", k + 1);
      snprintf(nb[c + 1], sizeof nb[0], "uy_site%d", k + 1);
    }
    for (c = 0; c < ncol; c++)
      names[c] = nb[c], units[c] = "m";
    rc = doline_h5_table_create(h5, "/sites_profile", ncol, names, units);
  }
  if (!rc)
    rc = doline_h5_set_attr(h5, "/sites_profile", "description",
                            "[void] sites: the excavation-induced surface displacement of every site on the same samples, x relative to each site's axis (x right, y up); mean and s.d. over the sites; the BEM rows of the comparison (the cavity on the axis)");
  if (!rc)
    rc = doline_atomic_begin(path, &at, NULL);
  FILE *f = rc ? NULL : doline_atomic_stream(at);
  for (size_t c = 0; f && c < ncol; c++)
    fprintf(f, "%s%s", c ? "," : "", names[c]);
  if (f)
    fputc('\n', f);
  for (size_t i = 0; !rc && i < n; i++) {
    size_t c = 0;
    row[c++] = in->xrel[i];
    row[c++] = mean[2 * i], row[c++] = mean[2 * i + 1], row[c++] = sd[2 * i], row[c++] = sd[2 * i + 1];
    for (int r = 0; r < in->nrows; r++)
      row[c++] = in->row_u[r][2 * i], row[c++] = in->row_u[r][2 * i + 1];
    for (int k = 0; k < ns; k++)
      row[c++] = u[2 * n * (size_t)k + 2 * i], row[c++] = u[2 * n * (size_t)k + 2 * i + 1];
    rc = doline_h5_table_append(h5, "/sites_profile", row);
    fprintf(f, "%.10g", row[0]);
    for (c = 1; c < ncol; c++)
      fprintf(f, ",%.10e", row[c]);
    fputc('\n', f);
  }
  if (f && !rc && ferror(f))
    rc = doline_error(DOLINE_EIO, "%s: write error", path);
  if (at) {
    if (rc)
      doline_atomic_abort(at);
    else
      rc = doline_atomic_commit(at);
  }
  free(nb);
  free(names);
  free(units);
  free(row);
  return rc;
}

/* sites.png: the four panels of Fig. 5 for the mean over the sites, mean +- s.d., and the BEM
 * rows (the last two given); dU by central differences of the samples (one spacing). */
static int write_picture(const char *dir, const run_void_sites_in *in, int ns, double spacing, const double *mean,
                         const double *sd)
{
  const size_t n = in->n;
  enum { NC = 5 };
  double *buf = malloc(sizeof(double) * 4 * n * NC);
  if (!buf)
    return doline_error(DOLINE_ENOMEM, "out of memory");
  const double *u[NC], *du[NC];
  double *uc[NC];
  for (int k = 0; k < NC; k++)
    uc[k] = buf + 4 * n * (size_t)k;
  for (size_t j = 0; j < 2 * n; j++) {
    uc[0][j] = mean[j];
    uc[1][j] = mean[j] + sd[j];
    uc[2][j] = mean[j] - sd[j];
  }
  const int r0 = in->nrows >= 2 ? in->nrows - 1 : 0, r1 = in->nrows >= 2 ? 0 : r0;
  memcpy(uc[3], in->row_u[r0], sizeof(double) * 2 * n);
  memcpy(uc[4], in->row_u[r1], sizeof(double) * 2 * n);
  for (int k = 0; k < NC; k++) {
    double *d = uc[k] + 2 * n;
    for (size_t i = 0; i < n; i++)
      for (int c = 0; c < 2; c++) {
        size_t a = i > 0 ? i - 1 : i, b = i + 1 < n ? i + 1 : i;
        d[2 * i + c] = b > a ? (uc[k][2 * b + c] - uc[k][2 * a + c]) / (double)(b - a) : NAN;
      }
    u[k] = uc[k];
    du[k] = d;
  }
  char path[4200], title[256], l0[64], l3[64], l4[64];
  snprintf(path, sizeof path, "%s/%s", dir, RUN_SITES_PNG);
  snprintf(title, sizeof title, "mean of %d voids %g m apart in one box (x from each void's axis)", ns, spacing);
  snprintf(l0, sizeof l0, "DEM, mean of %d sites", ns);
  snprintf(l3, sizeof l3, "BEM %s", in->row_names[r0]);
  snprintf(l4, sizeof l4, "BEM %s", in->row_names[r1]);
  const char *labels[NC] = {l0, "mean + s.d.", "mean - s.d.", l3, l4};
  int rc = run_plot_profiles(path, title, n, in->xrel, NC, u, du, labels);
  free(buf);
  return rc;
}

int run_void_sites(run_model *m, const run_void_sites_in *in, doline_h5 *h5, const char *dir)
{
  const run_setup *s = m->s;
  const int ns = s->sites, nr = in->nrows;
  const size_t n = in->n;
  if (ns < 2)
    return DOLINE_OK;
  if (nr > RUN_SITES_MAX_ROWS)
    return doline_error(DOLINE_EINVAL, "run_void_sites: %d BEM rows, at most %d", nr, RUN_SITES_MAX_ROWS);
  double *u = malloc(sizeof(double) * 2 * n * (size_t)ns);
  double *pts = malloc(sizeof(double) * (n ? n : 1));
  double *mean = calloc(2 * n + 1, sizeof(double)), *sd = calloc(2 * n + 1, sizeof(double));
  double *xs = malloc(sizeof(double) * (size_t)ns), *axis = malloc(sizeof(double) * (size_t)ns);
  int *ndel = malloc(sizeof(int) * (size_t)ns);
  int rc = u && pts && mean && sd && xs && axis && ndel ? DOLINE_OK
                                                         : doline_error(DOLINE_ENOMEM, "out of memory for %d sites", ns);
  size_t i0 = 0; /* the sample nearest the axis */
  for (size_t i = 1; i < n; i++)
    if (fabs(in->xrel[i]) < fabs(in->xrel[i0]))
      i0 = i;
  if (!rc) {
    memcpy(u, in->dem_u, sizeof(double) * 2 * n);
    xs[0] = in->zone->cx;
    ndel[0] = in->removed;
  }
  dem_sim *keep = m->sim;
  for (int k = 1; k < ns && !rc; k++) {
    /* the state before the first void; the model's callbacks (equilibrium, surface line by
     * particle ID from the same reference) work on whatever m->sim is */
    dem_sim *copy = NULL;
    if ((rc = dem_snapshot_read_mem(&copy, in->snap, in->snap_size, "the state before the void")))
      break;
    m->sim = copy;
    dem_zone z = *in->zone;
    z.cx += run_site_offset(k, s->site_spacing);
    xs[k] = z.cx;
    dem_void_report vr;
    memset(&vr, 0, sizeof vr);
    rc = dem_void_install(m->sim, &z, in->method, in->params, in->driver, &vr);
    if (rc == DOLINE_ENOCONV) {
      doline_log_warn("site %d: %s; its profile is of the state reached", k + 1, doline_errmsg());
      doline_error_clear();
      rc = DOLINE_OK;
    }
    ndel[k] = vr.removed;
    for (size_t i = 0; i < n; i++)
      pts[i] = z.cx + in->xrel[i];
    if (!rc)
      rc = m->surface(m, pts, n, u + 2 * n * (size_t)k);
    m->sim = keep;
    dem_destroy(copy);
    if (rc)
      rc = doline_error_prefix(rc, "[void] site %d at x = %g m: ", k + 1, z.cx);
  }
  if (rc)
    goto out;

  /* per sample: mean and standard deviation over the sites */
  for (size_t j = 0; j < 2 * n; j++) {
    double a = 0, q = 0;
    for (int k = 0; k < ns; k++)
      a += u[2 * n * (size_t)k + j];
    a /= ns;
    for (int k = 0; k < ns; k++) {
      double d = u[2 * n * (size_t)k + j] - a;
      q += d * d;
    }
    mean[j] = a;
    sd[j] = sqrt(q / (ns - 1));
  }
  for (int k = 0; k < ns; k++)
    axis[k] = u[2 * n * (size_t)k + 2 * i0 + 1];

  /* per site and for the mean: near-field errors against each BEM row, % of its peaks */
  double pk[RUN_SITES_MAX_ROWS][2], err_mean[RUN_SITES_MAX_ROWS][2], sd_max[2] = {0, 0};
  for (size_t i = 0; i < n; i++)
    if (fabs(in->xrel[i]) <= RUN_NEAR_FIELD)
      for (int c = 0; c < 2; c++)
        sd_max[c] = fmax(sd_max[c], sd[2 * i + c]);
  for (int r = 0; r < nr; r++) {
    run_void_peaks(n, in->row_u[r], pk[r]);
    for (int c = 0; c < 2; c++)
      err_mean[r][c] = run_void_near_diff(n, in->xrel, mean, in->row_u[r], c) / pk[r][c];
  }
  const char *names[3 + 2 * RUN_SITES_MAX_ROWS];
  char nbuf[2 * RUN_SITES_MAX_ROWS][32];
  const char *units[3 + 2 * RUN_SITES_MAX_ROWS];
  names[0] = "x", names[1] = "deleted", names[2] = "uy_axis";
  units[0] = "m", units[1] = "1", units[2] = "m";
  error_columns(nr, in->row_names, names, units, nbuf);
  const size_t ncol = 3 + 2 * (size_t)nr;
  rc = doline_h5_table_create(h5, "/sites", ncol, names, units);
  if (!rc)
    rc = doline_h5_set_attr(h5, "/sites", "description",
                            "[void] sites: the void at each site (x), excavated from the state before the first void by the same method and equilibrium; "
                            "deleted particles (M1/M2; M3/M4: reduced), Uy at the sample nearest the site's axis, and the near-field (|x - x_site| <= 40 m) max |DEM - BEM| of each BEM row (the first site's rows, the cavity on the axis) over its peak (Uy: subsidence, or |Uy| when it only rises; Ux: |Ux|); "
                            "/sites_mean: the same for the mean profile over the sites and the largest standard deviation between them; /sites_profile (and sites.csv): the profiles");
  for (int k = 0; k < ns && !rc; k++) {
    double row[3 + 2 * RUN_SITES_MAX_ROWS];
    const double *uk = u + 2 * n * (size_t)k;
    row[0] = xs[k], row[1] = ndel[k], row[2] = axis[k];
    char line[512];
    int len = snprintf(line, sizeof line, "site %d at x = %g m: %d particles, Uy above the cavity %.4f mm; near field vs", k + 1,
                       xs[k], ndel[k], 1e3 * axis[k]);
    for (int r = 0; r < nr; r++) {
      row[3 + 2 * r] = run_void_near_diff(n, in->xrel, uk, in->row_u[r], 1) / pk[r][1];
      row[4 + 2 * r] = run_void_near_diff(n, in->xrel, uk, in->row_u[r], 0) / pk[r][0];
    }
    append_errors(line, sizeof line, len, nr, in->row_names, row);
    doline_log_info("%s", line);
    rc = doline_h5_table_append(h5, "/sites", row);
  }
  if (!rc) {
    const char *mn[3 + 2 * RUN_SITES_MAX_ROWS], *mu[3 + 2 * RUN_SITES_MAX_ROWS];
    char mb[2 * RUN_SITES_MAX_ROWS][32];
    double row[3 + 2 * RUN_SITES_MAX_ROWS];
    mn[0] = "sites", mn[1] = "sd_uy", mn[2] = "sd_ux";
    mu[0] = "1", mu[1] = mu[2] = "m";
    row[0] = ns, row[1] = sd_max[1], row[2] = sd_max[0];
    char line[512];
    int len = snprintf(line, sizeof line, "mean over the %d sites, %g m apart: near field vs", ns, s->site_spacing);
    error_columns(nr, in->row_names, mn, mu, mb);
    for (int r = 0; r < nr; r++)
      row[3 + 2 * r] = err_mean[r][1], row[4 + 2 * r] = err_mean[r][0];
    len = append_errors(line, sizeof line, len, nr, in->row_names, row);
    const int rl = nr - 1; /* the scale of the spread: the last row's peaks (bemsec) */
    if (len > 0 && (size_t)len < sizeof line)
      snprintf(line + len, sizeof line - (size_t)len,
               "; largest s.d. between the sites Uy %.1f / Ux %.1f %% of the %s peaks (s.e. of the mean %.1f / %.1f %%)",
               100 * sd_max[1] / pk[rl][1], 100 * sd_max[0] / pk[rl][0], in->row_names[rl],
               100 * sd_max[1] / pk[rl][1] / sqrt(ns), 100 * sd_max[0] / pk[rl][0] / sqrt(ns));
    doline_log_info("%s", line);
    rc = doline_h5_table_create(h5, "/sites_mean", ncol, mn, mu);
    if (!rc)
      rc = doline_h5_table_append(h5, "/sites_mean", row);
  }
  if (!rc)
    rc = write_profiles(h5, dir, in, ns, u, mean, sd);
  if (!rc)
    rc = write_picture(dir, in, ns, s->site_spacing, mean, sd);
out:
  free(u);
  free(pts);
  free(mean);
  free(sd);
  free(xs);
  free(axis);
  free(ndel);
  return rc;
}
