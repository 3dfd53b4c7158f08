/* doline calibrate CASE: simulated rock tests of one material (paper 2.4.2, Appendix B4) and
 * its bulk properties as the paper's Table 4.
 *   doline calibrate CASE [--assemblies N] [--pressures "0,-1,-4"] [--workers N]
 *                         [--no-tension] [--no-rate-check] [--output DIR] [--quiet]
 * The case's first [material.NAME] is calibrated with the [calibration] settings; the sample
 * box is [domain] width x height. Output in [output] directory/[case] name (or --output):
 *   table4.md, table4.csv  the Table 4 rows (mean +- sd over the assemblies)
 *   calibration.h5         samples, peaks, fits (tables), every curve as a rows x columns dataset
 *                          /curves/aNN/pNN, /curves/aNN/tension (attributes columns, units)
 *   fig6.png               differential stress vs axial strain at -0.1, -1.5, -4 MPa (Fig. 6)
 *   fig7.png               peak envelope with the Mohr-Coulomb and Hoek-Brown fits, E and nu vs p
 *   calibrate.log          the log
 * Stresses are compression negative as in the paper; the figures plot magnitudes. */
#define _POSIX_C_SOURCE 200809L /* mkdir */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "doline/case.h"
#include "doline/dem.h"
#include "doline/dem_assembly.h"
#include "doline/dem_rocktest.h"
#include "doline/io.h"
#include "doline/plot.h"
#include "run_model.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

const char cmd_calibrate_summary[] = "simulated biaxial and tension tests of a material: Table 4, Figs. 6-7";

static void usage(FILE *f)
{
  fprintf(f, "usage: doline calibrate CASE [--assemblies N] [--pressures \"0,-1,-4\"] [--workers N]\n"
             "                        [--no-tension] [--no-rate-check] [--output DIR] [--quiet]\n"
             "  CASE: a case file with one [material.NAME] and a [calibration] section\n"
             "  (see cases/calibration-mud.ini); pressures in MPa, compression negative.\n");
}

static int mkdirs(const char *path)
{
  char buf[4096];
  if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf)
    return doline_error(DOLINE_EINVAL, "path too long: %s", path);
  for (char *q = buf + 1;; q++) {
    if (*q == '/' || *q == 0) {
      char c = *q;
      *q = 0;
      if (mkdir(buf, 0777) != 0 && errno != EEXIST)
        return doline_error(DOLINE_EIO, "cannot create directory %s: %s", buf, strerror(errno));
      *q = c;
      if (!c)
        break;
    }
  }
  return DOLINE_OK;
}

/* "0, -0.1, -5" (MPa) -> Pa. */
static int parse_pressures(const char *text, double **out, int *n)
{
  int cap = 1;
  for (const char *q = text; *q; q++)
    cap += *q == ',';
  double *v = malloc(sizeof(double) * (size_t)cap);
  if (!v)
    return doline_error(DOLINE_ENOMEM, "no memory for %d pressures", cap);
  int k = 0;
  const char *q = text;
  while (*q) {
    char *end;
    double x = strtod(q, &end);
    if (end == q || !isfinite(x) || x > 0) {
      free(v);
      return doline_error(DOLINE_EPARSE, "[calibration] pressures: '%s' is not a list of numbers <= 0 "
                          "(MPa, compression negative)", text);
    }
    v[k++] = x * 1e6;
    q = end;
    while (*q == ' ' || *q == '\t')
      q++;
    if (*q == ',')
      q++;
    else if (*q) {
      free(v);
      return doline_error(DOLINE_EPARSE, "[calibration] pressures: unexpected '%c' in '%s'", *q, text);
    }
  }
  if (k == 0) {
    free(v);
    return doline_error(DOLINE_EPARSE, "[calibration] pressures: empty list");
  }
  *out = v;
  *n = k;
  return DOLINE_OK;
}

typedef struct setup {
  char matname[128];
  dem_material mat;
  dem_calibration_params cp;
  double *pressures;
  int rate_check;
} setup;

#define GETD(sec, key, dst)                                                   \
  do {                                                                        \
    if ((rc = doline_case_get_double(c, sec, key, &(dst))))                   \
      return rc;                                                              \
  } while (0)

static int read_setup(const doline_case *c, setup *u)
{
  int rc;
  if (doline_case_section_count(c, "material.") < 1)
    return doline_error(DOLINE_EINVAL, "the case has no [material.NAME] section");
  const char *sec = doline_case_section_name(c, "material.", 0);
  snprintf(u->matname, sizeof u->matname, "%s", sec + strlen("material."));
  /* the same reader as doline run: the same keys, ranges and defaults */
  run_material rm;
  if ((rc = run_material_read(c, sec, &rm)))
    return rc;
  u->mat = rm.mat;

  dem_calibration_params *cp = &u->cp;
  memset(cp, 0, sizeof *cp);
  dem_rocktest_params *tp = &cp->test;
  dem_rocktest_params_default(tp);
  tp->rmin = rm.rmin;
  tp->rmax = rm.rmax;
  tp->porosity = rm.porosity;
  tp->gap_frac = rm.surface_gap;
  tp->wall_emod = rm.wall_emod;
  tp->wall_friction = rm.wall_friction;
  tp->damping = rm.damping;
  GETD("domain", "width", tp->width);
  GETD("domain", "height", tp->height);
  GETD("domain", "gravity", tp->settle_gravity);
  tp->placement = run_placement_read(c);
  const char *cal = "calibration";
  GETD(cal, "strain_rate", tp->strain_rate);
  GETD(cal, "strain_limit", tp->strain_limit);
  GETD(cal, "peak_cutoff", tp->peak_cutoff);
  GETD(cal, "post_peak_strain", tp->post_peak_strain);
  GETD(cal, "post_peak_drop", tp->post_peak_drop);
  GETD(cal, "elastic_low", tp->elastic_lo);
  GETD(cal, "elastic_high", tp->elastic_hi);
  GETD(cal, "style_window", tp->style_window);
  GETD(cal, "brittle_drop", tp->brittle_drop);
  GETD(cal, "ductile_drop", tp->ductile_drop);
  GETD(cal, "circle_fraction", tp->circle_frac);
  GETD(cal, "grip_fraction", tp->grip_frac);
  GETD(cal, "elastic_pressure", cp->elastic_pressure);
  GETD(cal, "seating_pressure", tp->seat_pressure);
  GETD(cal, "strain_increment", tp->strain_increment);
  GETD(cal, "increment_ratio", tp->increment_ratio);
  GETD(cal, "quasi_static_above", tp->increment_above);
  if (!(tp->elastic_hi > tp->elastic_lo) || !(tp->brittle_drop > tp->ductile_drop))
    return doline_error(DOLINE_ERANGE, "[calibration]: need elastic_low < elastic_high and "
                        "ductile_drop < brittle_drop");
  int tension, rcheck;
  long long workers, na, seed, threads;
  const char *plist;
  if ((rc = doline_case_get_bool(c, cal, "tension", &tension)) ||
      (rc = doline_case_get_bool(c, cal, "rate_check", &rcheck)) ||
      (rc = doline_case_get_int(c, cal, "workers", &workers)) ||
      (rc = doline_case_get_int(c, "case", "assemblies", &na)) ||
      (rc = doline_case_get_int(c, "case", "seed", &seed)) ||
      (rc = doline_case_get_int(c, "case", "threads", &threads)) ||
      (rc = doline_case_get_string(c, cal, "pressures", &plist)))
    return rc;
  if ((rc = parse_pressures(plist, &u->pressures, &cp->npressures)))
    return rc;
  cp->pressures = u->pressures;
  cp->tension = tension;
  cp->nassemblies = (int)na;
  cp->seed0 = (unsigned long)seed;
  long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  cp->nworkers = workers > 0 ? (int)workers : (threads > 0 ? (int)threads : (int)(ncpu > 0 ? ncpu : 1));
  u->rate_check = rcheck;
  return DOLINE_OK;
}

/* ------------------------------------------------------------------ progress */

typedef struct prog {
  doline_progress *pg;
} prog;

static void on_test(void *ctx, int done, int total, const dem_rocktest_result *r)
{
  prog *pr = ctx;
  doline_log_debug("test %d/%d: %s p = %g MPa: sigma1 %.4g MPa, sigma3 %.4g MPa, %s, %lld steps, %.1f s",
                   done, total, r->kind == DEM_TEST_TENSION ? "tension" : "biaxial", r->pressure / 1e6,
                   r->sigma1 / 1e6, r->sigma3 / 1e6, dem_failure_style_name(r->peak.style),
                   (long long)r->steps, r->seconds);
  if (pr->pg) {
    doline_progress_field(pr->pg, "last", "%s%.2gMPa", r->kind == DEM_TEST_TENSION ? "T" : "p",
                          r->pressure / 1e6);
    doline_progress_update(pr->pg, done);
  }
}

/* ------------------------------------------------------------------ outputs */

typedef struct row4 {
  const char *name, *symbol, *unit;
  dem_stat st;
  double scale; /* displayed = value / scale */
  int digits;
} row4;

static int table4_rows(const dem_calibration *cal, row4 *rows)
{
  int n = 0;
#define ROW(nm, sy, un, stv, sc, dg) rows[n++] = (row4){nm, sy, un, stv, sc, dg}
  ROW("Particle packing porosity", "n_eff", "-", cal->porosity, 1, 3);
  ROW("Bulk density", "rho_bulk", "kg m^-3", cal->bulk_density, 1, 0);
  ROW("Young's modulus (2-D in-plane)", "E_eff", "GPa", cal->E, 1e9, 3);
  ROW("Poisson's ratio (2-D in-plane)", "nu_eff", "-", cal->nu, 1, 3);
  ROW("Mohr-Coulomb: unconfined compressive strength", "UCS", "MPa", cal->mc_ucs, 1e6, 3);
  ROW("Mohr-Coulomb: unconfined tensile strength", "T", "MPa", cal->mc_t, 1e6, 3);
  ROW("Mohr-Coulomb: cohesion", "c", "MPa", cal->mc_c, 1e6, 3);
  ROW("Mohr-Coulomb: friction angle", "phi", "deg", cal->mc_phi, 1, 1);
  ROW("Hoek-Brown: unconfined compressive strength", "UCS", "MPa", cal->hb_ucs, 1e6, 3);
  ROW("Hoek-Brown: unconfined tensile strength", "T", "MPa", cal->hb_t, 1e6, 3);
  ROW("Hoek-Brown: ratio compressive/tensile strength", "UCS/T", "-", cal->hb_ratio, 1, 2);
  /* beyond the paper's rows */
  ROW("Young's modulus, plane-strain equivalent", "E_ps", "GPa", cal->E_ps, 1e9, 3);
  ROW("Poisson's ratio, plane-strain equivalent", "nu_ps", "-", cal->nu_ps, 1, 3);
  ROW("Direct tension strength", "T_dt", "MPa", cal->t_direct, 1e6, 3);
  ROW("Young's modulus in tension (2-D)", "E_t", "GPa", cal->E_tension, 1e9, 3);
  ROW("Poisson's ratio in tension (2-D)", "nu_t", "-", cal->nu_tension, 1, 3);
#undef ROW
  return n;
}

static int write_table4(const char *dir, const char *matname, const dem_calibration *cal,
                        const dem_calibration_params *cp, const char *rate_text)
{
  row4 rows[32];
  int n = table4_rows(cal, rows);
  char path[4200];
  snprintf(path, sizeof path, "%s/table4.md", dir);
  FILE *f = fopen(path, "w");
  if (!f)
    return doline_error(DOLINE_EIO, "cannot write %s: %s", path, strerror(errno));
  fprintf(f, "# Table 4: %s\n\n", matname);
  char from[64] = "no biaxial test (none ran)";
  if (isfinite(cal->elastic_pressure_used))
    snprintf(from, sizeof from, "the biaxial test at %g MPa", cal->elastic_pressure_used / 1e6);
  fprintf(f, "Simulated rock tests (doline calibrate), %d assemblies (seeds %lu-%lu, packed by "
             "%s), %d confining stresses%s; mean +- standard deviation over the assemblies. "
             "Stresses compression negative. E and nu from %s (elastic "
             "window %g-%g of the peak deviator); the first four rows are the 2-D in-plane pair "
             "of the disk assembly, the plane-strain equivalents (nu = nu2D/(1+nu2D), E = "
             "E2D(1-nu^2)) follow the paper's rows. Mohr-Coulomb: fit of the compression peaks of "
             "each assembly; Hoek-Brown (s = 1): compression%s peaks.\n\n",
          cal->nassemblies, cp->seed0, cp->seed0 + (unsigned long)cal->nassemblies - 1,
          cp->test.placement == DEM_PLACE_DEPOSIT ? "deposition" : "radius expansion",
          cal->npressures, cal->tension ? " and direct tension" : "", from,
          cp->test.elastic_lo, cp->test.elastic_hi, cal->tension ? " and tension" : "");
  fprintf(f, "| Parameter | Symbol | Unit | Value | SD | n |\n|---|---|---|---|---|---|\n");
  for (int i = 0; i < n; i++)
    fprintf(f, "| %s | %s | %s | %.*f | %.*f | %d |\n", rows[i].name, rows[i].symbol, rows[i].unit,
            rows[i].digits, rows[i].st.mean / rows[i].scale, rows[i].digits + 1,
            rows[i].st.sd / rows[i].scale, rows[i].st.n);
  fprintf(f, "\n## Peaks per confining stress (mean +- sd over assemblies)\n\n"
             "| p (MPa) | sigma1 (MPa) | sigma3 (MPa) | axial strain at peak | E2D (GPa) | nu2D | post-peak | breaks tension/shear at peak |\n"
             "|---|---|---|---|---|---|---|---|\n");
  const int nt = cal->npressures + cal->tension;
  for (int j = 0; j < nt; j++) {
    double s1 = 0, s1q = 0, s3 = 0, ep = 0, E = 0, nu = 0, bt = 0, bs = 0;
    int ne = 0, ns[3] = {0, 0, 0};
    for (int a = 0; a < cal->nassemblies; a++) {
      const dem_rocktest_result *r = &cal->tests[a * nt + j];
      s1 += r->sigma1 / cal->nassemblies;
      s1q += r->sigma1 * r->sigma1 / cal->nassemblies;
      s3 += r->sigma3 / cal->nassemblies;
      ep += r->eps_peak / cal->nassemblies;
      bt += (double)r->breaks_t_peak / cal->nassemblies;
      bs += (double)r->breaks_s_peak / cal->nassemblies;
      if (r->elastic_ok) {
        E += r->elastic.E2d;
        nu += r->elastic.nu2d;
        ne++;
      }
      ns[r->peak.style]++;
    }
    double sd1 = sqrt(fmax(0.0, s1q - s1 * s1));
    if (j < cal->npressures)
      fprintf(f, "| %g | %.3f +- %.3f | %.3f | %.4f | %.3f | %.3f | brittle %d, brittle-ductile %d, ductile %d | %.0f / %.0f |\n",
              cal->pressures[j] / 1e6, s1 / 1e6, sd1 / 1e6, s3 / 1e6, ep, ne ? E / ne / 1e9 : NAN,
              ne ? nu / ne : NAN, ns[DEM_BRITTLE], ns[DEM_BRITTLE_DUCTILE], ns[DEM_DUCTILE], bt, bs);
    else
      fprintf(f, "| tension | 0 | %.3f (T) | %.4f | %.3f | %.3f | brittle %d, brittle-ductile %d, ductile %d | %.0f / %.0f |\n",
              s3 / 1e6, ep, ne ? E / ne / 1e9 : NAN, ne ? nu / ne : NAN, ns[DEM_BRITTLE],
              ns[DEM_BRITTLE_DUCTILE], ns[DEM_DUCTILE], bt, bs);
  }
  /* the paper (2.4.2) sorts its curves into brittle and brittle-ductile only
   * (cases/calibration-results.md: the mud's classification) */
  fprintf(f, "\nPost-peak: brittle when the stress drops by >= %g %% within %g %% strain after the peak, "
             "ductile when by < %g %% (or still hardening at the end of the test), brittle-ductile "
             "between. The paper's two classes (2.4.2): its brittle-ductile is brittle-ductile + "
             "ductile here.\n", 100 * cp->test.brittle_drop, 100 * cp->test.style_window,
          100 * cp->test.ductile_drop);
  if (rate_text && *rate_text)
    fprintf(f, "\n## Quasi-static check (first assembly, half the strain rate, or half the increment where quasi-static)\n\n%s", rate_text);
  fprintf(f, "\nWall time %.1f s (%d workers).\n", cal->seconds, cp->nworkers);
  fclose(f);

  snprintf(path, sizeof path, "%s/table4.csv", dir);
  f = fopen(path, "w");
  if (!f)
    return doline_error(DOLINE_EIO, "cannot write %s: %s", path, strerror(errno));
  fprintf(f, "parameter,symbol,unit,mean,sd,n\n");
  for (int i = 0; i < n; i++)
    fprintf(f, "\"%s\",%s,%s,%.6g,%.6g,%d\n", rows[i].name, rows[i].symbol, rows[i].unit,
            rows[i].st.mean / rows[i].scale, rows[i].st.sd / rows[i].scale, rows[i].st.n);
  fclose(f);
  return DOLINE_OK;
}

static int write_h5(const char *dir, const doline_case *c, const dem_calibration *cal)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/calibration.h5", dir);
  doline_h5 *h;
  int rc = doline_h5_create(path, &h);
  if (rc)
    return rc;
  if ((rc = doline_h5_set_case_text(h, doline_case_text(c))))
    goto out;
  {
    const char *names[] = {"seed", "particles", "porosity", "bulk_density", "seconds"};
    const char *units[] = {"1", "1", "1", "kg/m^3", "s"};
    if ((rc = doline_h5_table_create(h, "/samples", 5, names, units)))
      goto out;
    for (int a = 0; a < cal->nassemblies; a++) {
      const dem_rocktest_sample *s = &cal->samples[a];
      double row[5] = {(double)s->seed, s->n, s->porosity, s->bulk_density, s->seconds};
      if ((rc = doline_h5_table_append(h, "/samples", row)))
        goto out;
    }
  }
  {
    const char *names[] = {"assembly", "tension", "pressure", "sigma1", "sigma3", "eps_peak",
                           "peak_at_cutoff", "style", "drop", "E2d", "nu2d", "E_ps", "nu_ps",
                           "elastic_ok", "E2d_circle", "nu2d_circle", "servo_err_max",
                           "servo_err_rms", "breaks_t_peak", "breaks_s_peak", "breaks_t",
                           "breaks_s", "bonds0", "kinetic0", "porosity0", "steps", "seconds", "dt"};
    const char *units[] = {"1", "1", "Pa", "Pa", "Pa", "1", "1", "1", "1", "Pa", "1", "Pa", "1",
                           "1", "Pa", "1", "Pa", "Pa", "1", "1", "1", "1", "1", "J/m", "1", "1", "s", "s"};
    enum { NP = sizeof names / sizeof names[0] };
    if ((rc = doline_h5_table_create(h, "/peaks", NP, names, units)) ||
        (rc = doline_h5_set_attr(h, "/peaks", "style_codes", "0 brittle, 1 brittle-ductile, 2 ductile")))
      goto out;
    const int nt = cal->npressures + cal->tension;
    for (int a = 0; a < cal->nassemblies; a++)
      for (int j = 0; j < nt; j++) {
        const dem_rocktest_result *r = &cal->tests[a * nt + j];
        double row[NP] = {a, r->kind == DEM_TEST_TENSION, r->pressure, r->sigma1, r->sigma3,
                          r->eps_peak, r->peak_at_cutoff, r->peak.style, r->peak.drop,
                          r->elastic.E2d, r->elastic.nu2d, r->elastic.E_ps, r->elastic.nu_ps,
                          r->elastic_ok, r->elastic_circle.E2d, r->elastic_circle.nu2d,
                          r->servo_err_max, r->servo_err_rms, r->breaks_t_peak, r->breaks_s_peak,
                          r->breaks_t, r->breaks_s, r->bonds0, r->kinetic0, r->porosity0, (double)r->steps,
                          r->seconds, r->dt};
        if ((rc = doline_h5_table_append(h, "/peaks", row)))
          goto out;
        char cp[128];
        if (r->kind == DEM_TEST_TENSION)
          snprintf(cp, sizeof cp, "/curves/a%02d/tension", a);
        else
          snprintf(cp, sizeof cp, "/curves/a%02d/p%02d", a, j);
        /* one rank-2 dataset per curve (rows x columns), the column names and units as
         * attributes: far faster than a table appended row by row */
        char cols[512] = "", cunits[256] = "";
        for (int k = 0; k < DEM_RT_NCOL; k++) {
          strcat(cols, dem_rocktest_column_name(k));
          strcat(cunits, dem_rocktest_column_unit(k));
          if (k + 1 < DEM_RT_NCOL)
            strcat(cols, ","), strcat(cunits, ",");
        }
        size_t dims[2] = {r->nrows, DEM_RT_NCOL};
        char pv[64];
        snprintf(pv, sizeof pv, "%g", r->pressure);
        if ((rc = doline_h5_write_double(h, cp, 2, dims, r->curve, "")) ||
            (rc = doline_h5_set_attr(h, cp, "columns", cols)) ||
            (rc = doline_h5_set_attr(h, cp, "units", cunits)) ||
            (rc = doline_h5_set_attr(h, cp, "pressure_Pa", pv)))
          goto out;
      }
  }
  {
    const char *names[] = {"assembly", "mc_ok", "mc_ucs", "mc_tensile", "mc_cohesion", "mc_phi",
                           "mc_r2", "hb_ok", "hb_ucs", "hb_m", "hb_tensile", "hb_r2"};
    const char *units[] = {"1", "1", "Pa", "Pa", "Pa", "deg", "1", "1", "Pa", "1", "Pa", "1"};
    if ((rc = doline_h5_table_create(h, "/fits", 12, names, units)))
      goto out;
    for (int a = 0; a < cal->nassemblies; a++) {
      const dem_mohr_coulomb *m = &cal->mc[a];
      const dem_hoek_brown *b = &cal->hb[a];
      double row[12] = {a, cal->mc_ok[a], m->ucs, m->tensile, m->cohesion, m->phi, m->r2,
                        cal->hb_ok[a], b->ucs, b->m, b->tensile, b->r2};
      if ((rc = doline_h5_table_append(h, "/fits", row)))
        goto out;
    }
  }
out:;
  int rc2 = doline_h5_close(h);
  return rc ? rc : rc2;
}

/* Index of the pressure nearest to want (-1 if none within 1 kPa). */
static int find_p(const dem_calibration *cal, double want)
{
  for (int j = 0; j < cal->npressures; j++)
    if (fabs(cal->pressures[j] - want) < 1e3)
      return j;
  return -1;
}

static int write_figures(const char *dir, const char *matname, const dem_calibration *cal)
{
  char path[4200];
  const int nt = cal->npressures + cal->tension;
  int rc;
  /* Fig. 6: differential stress vs axial strain at -0.1, -1.5 and -4 MPa */
  {
    const double want[3] = {-0.1e6, -1.5e6, -4e6};
    plot_figure *fig = plot_figure_create(1, 3, 1500, 500);
    if (!fig)
      return DOLINE_ENOMEM;
    char title[256];
    snprintf(title, sizeof title, "%s: differential stress vs axial strain (Fig. 6)", matname);
    plot_figure_set_title(fig, title);
    for (int k = 0; k < 3; k++) {
      int j = find_p(cal, want[k]);
      char pt[64];
      snprintf(pt, sizeof pt, "p = %g MPa%s", want[k] / 1e6, j < 0 ? " (not run)" : "");
      plot_panel_set_labels(fig, 0, k, pt, "axial strain −ε_{yy} (%)", "σ_3 − σ_1 (MPa)");
      if (j < 0)
        continue;
      int na = cal->nassemblies < 5 ? cal->nassemblies : 5;
      for (int a = 0; a < na; a++) {
        const dem_rocktest_result *r = &cal->tests[a * nt + j];
        double *x = malloc(sizeof(double) * (r->nrows + 1)), *y = malloc(sizeof(double) * (r->nrows + 1));
        if (!x || !y) {
          free(x), free(y);
          plot_figure_destroy(fig);
          return DOLINE_ENOMEM;
        }
        for (size_t i = 0; i < r->nrows; i++) {
          const double *row = r->curve + DEM_RT_NCOL * i;
          x[i] = -100.0 * row[DEM_RT_EA];
          y[i] = (row[DEM_RT_SL] - row[DEM_RT_SA]) / 1e6;
        }
        char lab[32];
        snprintf(lab, sizeof lab, "seed %lu", cal->samples[a].seed);
        plot_style st = {0};
        plot_panel_add_series(fig, 0, k, x, y, r->nrows, lab, st);
        double px = -100.0 * r->eps_peak, py = (r->sigma3 - r->sigma1) / 1e6;
        plot_style ms = {PLOT_LINE_NONE, PLOT_MARKER_CIRCLE, PLOT_RGB(0xd62728), 0, 7, 0};
        plot_panel_add_series(fig, 0, k, &px, &py, 1, a == 0 ? "peak" : NULL, ms);
        free(x), free(y);
      }
    }
    snprintf(path, sizeof path, "%s/fig6.png", dir);
    rc = plot_figure_write_png(fig, path);
    plot_figure_destroy(fig);
    if (rc)
      return rc;
  }
  /* Fig. 7: envelope (sigma1 vs sigma3 magnitudes), E and nu vs p */
  {
    plot_figure *fig = plot_figure_create(1, 3, 1500, 500);
    if (!fig)
      return DOLINE_ENOMEM;
    char title[256];
    snprintf(title, sizeof title, "%s: failure envelopes and elastic parameters (Fig. 7)", matname);
    plot_figure_set_title(fig, title);
    plot_panel_set_labels(fig, 0, 0, "peak stresses, MC and HB fits", "−σ_3 (MPa)", "−σ_1 (MPa)");
    plot_panel_set_labels(fig, 0, 1, "Young's modulus (2-D) vs p", "−p (MPa)", "E_{2D} (GPa)");
    plot_panel_set_labels(fig, 0, 2, "Poisson's ratio (2-D) vs p", "−p (MPa)", "ν_{2D}");
    const int npt = cal->nassemblies * nt;
    double *x = malloc(sizeof(double) * (size_t)(npt + 200)), *y = malloc(sizeof(double) * (size_t)(npt + 200)),
           *z = malloc(sizeof(double) * (size_t)(npt + 200));
    if (!x || !y || !z) {
      free(x), free(y), free(z);
      plot_figure_destroy(fig);
      return DOLINE_ENOMEM;
    }
    int n = 0, ne = 0;
    double pmin = 0.0;
    for (int a = 0; a < cal->nassemblies; a++)
      for (int j = 0; j < nt; j++) {
        const dem_rocktest_result *r = &cal->tests[a * nt + j];
        x[n] = -r->sigma3 / 1e6;
        y[n] = -r->sigma1 / 1e6;
        pmin = fmin(pmin, r->sigma3);
        n++;
      }
    plot_style pts = {PLOT_LINE_NONE, PLOT_MARKER_CIRCLE, 0, 0, 6, 1};
    plot_panel_add_series(fig, 0, 0, x, y, (size_t)n, "peaks (CT, TT)", pts);
    /* fits with the mean parameters */
    int m = 0;
    if (cal->mc_ucs.n > 0) {
      double ucs = cal->mc_ucs.mean, T = cal->mc_t.mean, q = -ucs / T;
      for (int i = 0; i <= 100; i++) {
        double s3 = T + (pmin * 1.05 - T) * i / 100.0;
        x[m] = -s3 / 1e6;
        y[m] = -(ucs + q * s3) / 1e6;
        m++;
      }
      plot_style st = {PLOT_LINE_SOLID, PLOT_MARKER_NONE, PLOT_RGB(0x1f77b4), 2, 0, 0};
      plot_panel_add_series(fig, 0, 0, x, y, (size_t)m, "Mohr-Coulomb", st);
    }
    if (cal->hb_ucs.n > 0) {
      double s0 = -cal->hb_ucs.mean, mm = cal->hb_ratio.mean;
      m = 0;
      double tmax = s0 / mm;
      for (int i = 0; i <= 100; i++) {
        double s3c = -tmax + (-pmin * 1.05 + tmax) * i / 100.0; /* compression positive */
        double arg = mm * s0 * s3c + s0 * s0;
        x[m] = s3c / 1e6;
        y[m] = arg >= 0 ? (s3c + sqrt(arg)) / 1e6 : NAN;
        m++;
      }
      plot_style st = {PLOT_LINE_DASHED, PLOT_MARKER_NONE, PLOT_RGB(0x2ca02c), 2, 0, 0};
      plot_panel_add_series(fig, 0, 0, x, y, (size_t)m, "Hoek-Brown", st);
    }
    plot_panel_set_zero_line(fig, 0, 0, 1);
    for (int a = 0; a < cal->nassemblies; a++)
      for (int j = 0; j < cal->npressures; j++) {
        const dem_rocktest_result *r = &cal->tests[a * nt + j];
        if (!r->elastic_ok)
          continue;
        x[ne] = -cal->pressures[j] / 1e6;
        y[ne] = r->elastic.E2d / 1e9;
        z[ne] = r->elastic.nu2d;
        ne++;
      }
    plot_panel_add_series(fig, 0, 1, x, y, (size_t)ne, "CT", pts);
    plot_panel_add_series(fig, 0, 2, x, z, (size_t)ne, "CT", pts);
    if (cal->tension && cal->E_tension.n > 0) {
      double tx = 0.0, ty = cal->E_tension.mean / 1e9, tz = cal->nu_tension.mean;
      plot_style ts = {PLOT_LINE_NONE, PLOT_MARKER_SQUARE, PLOT_RGB(0xd62728), 0, 9, 0};
      plot_panel_add_series(fig, 0, 1, &tx, &ty, 1, "TT (mean)", ts);
      plot_panel_add_series(fig, 0, 2, &tx, &tz, 1, "TT (mean)", ts);
    }
    free(x), free(y), free(z);
    snprintf(path, sizeof path, "%s/fig7.png", dir);
    rc = plot_figure_write_png(fig, path);
    plot_figure_destroy(fig);
    if (rc)
      return rc;
  }
  return DOLINE_OK;
}

/* Quasi-static check: the first assembly's tests at 0, -0.1 and -4 MPa (those in the list)
 * again at half the strain rate (half the strain increment where the loading is quasi-static),
 * run by dem_calibrate with the others (rate_setup); the relative change of the peak. */
static const double rate_want[3] = {0.0, -0.1e6, -4e6};

static void rate_setup(setup *u, double *buf)
{
  dem_calibration_params *cp = &u->cp;
  cp->nrate = 0;
  cp->rate_pressures = buf;
  cp->rate_factor = 0.5;
  if (!u->rate_check)
    return;
  for (int k = 0; k < 3; k++)
    for (int j = 0; j < cp->npressures; j++)
      if (fabs(cp->pressures[j] - rate_want[k]) < 1e3) {
        buf[cp->nrate++] = rate_want[k];
        break;
      }
}

static int rate_check(const setup *u, const dem_calibration *cal, char *text, size_t size)
{
  size_t len = 0;
  text[0] = 0;
  const dem_rocktest_params *tp = &u->cp.test;
  len += (size_t)snprintf(text + len, size - len,
                          "| p (MPa) | loading | sigma1 (MPa) | halved: loading | sigma1 (MPa) | change | E2D change |\n"
                          "|---|---|---|---|---|---|---|\n");
  for (int k = 0; k < cal->nrate; k++) {
    const double want = cal->rate_pressures[k];
    int j = find_p(cal, want);
    if (j < 0)
      continue;
    const dem_rocktest_result *r = &cal->rate_tests[k];
    const dem_rocktest_result *f = &cal->tests[j];
    double d = (r->sigma1 - f->sigma1) / f->sigma1;
    double de = f->elastic_ok && r->elastic_ok ? (r->elastic.E2d - f->elastic.E2d) / f->elastic.E2d : NAN;
    char l0[64], l1[64];
    if (tp->strain_increment > 0 && want >= tp->increment_above) {
      snprintf(l0, sizeof l0, "quasi-static, increment %g", tp->strain_increment);
      snprintf(l1, sizeof l1, "increment %g, moves at %g/s", tp->strain_increment * cal->rate_factor,
               tp->strain_rate * cal->rate_factor);
    } else {
      snprintf(l0, sizeof l0, "%g/s", tp->strain_rate);
      snprintf(l1, sizeof l1, "%g/s", tp->strain_rate * cal->rate_factor);
    }
    /* no E2D change without both elastic fits: say which curve had none */
    char ec[64];
    if (isfinite(de))
      snprintf(ec, sizeof ec, "%+.1f %%", 100 * de);
    else
      snprintf(ec, sizeof ec, "no elastic fit (%s)",
               !f->elastic_ok && !r->elastic_ok ? "both" : !f->elastic_ok ? "first" : "halved");
    doline_log_info("rate check p = %g MPa: sigma1 %.4g MPa (%s), %.4g MPa (%s): %+.1f %%, E2D %s", want / 1e6,
                    f->sigma1 / 1e6, l0, r->sigma1 / 1e6, l1, 100 * d, ec);
    if (len < size)
      len += (size_t)snprintf(text + len, size - len, "| %g | %s | %.4f | %s | %.4f | %+.1f %% | %s |\n",
                              want / 1e6, l0, f->sigma1 / 1e6, l1, r->sigma1 / 1e6, 100 * d, ec);
  }
  return DOLINE_OK;
}

int cmd_calibrate(int argc, char **argv)
{
  const char *case_path = NULL, *outdir = NULL, *plist = NULL;
  int quiet = 0, no_tension = 0, no_rate = 0;
  long na = -1, workers = -1;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      usage(stdout);
      return 0;
    } else if (!strcmp(a, "--quiet")) {
      quiet = 1;
    } else if (!strcmp(a, "--no-tension")) {
      no_tension = 1;
    } else if (!strcmp(a, "--no-rate-check")) {
      no_rate = 1;
    } else if ((!strcmp(a, "--assemblies") || !strcmp(a, "--workers") || !strcmp(a, "--output") ||
                !strcmp(a, "--pressures")) && i + 1 < argc) {
      const char *v = argv[++i];
      char *end;
      if (!strcmp(a, "--output"))
        outdir = v;
      else if (!strcmp(a, "--pressures"))
        plist = v;
      else {
        long x = strtol(v, &end, 10);
        if (*end || x < 1 || x > 1000) {
          fprintf(stderr, "doline calibrate: %s %s: need an integer in 1..1000\n", a, v);
          return 2;
        }
        if (!strcmp(a, "--assemblies"))
          na = x;
        else
          workers = x;
      }
    } else if (a[0] == '-' || case_path) {
      fprintf(stderr, "doline calibrate: unexpected argument '%s'\n", a);
      usage(stderr);
      return 2;
    } else {
      case_path = a;
    }
  }
  if (!case_path) {
    usage(stderr);
    return 2;
  }
  doline_case *c = NULL;
  if (doline_case_load(case_path, &c)) {
    fprintf(stderr, "doline calibrate: %s\n", doline_errmsg());
    return 2;
  }
  setup u;
  memset(&u, 0, sizeof u);
  if (read_setup(c, &u)) {
    fprintf(stderr, "doline calibrate: %s: %s\n", case_path, doline_errmsg());
    free(u.pressures);
    doline_case_destroy(c);
    return 2;
  }
  if (plist) {
    free(u.pressures);
    u.pressures = NULL;
    if (parse_pressures(plist, &u.pressures, &u.cp.npressures)) {
      fprintf(stderr, "doline calibrate: --pressures: %s\n", doline_errmsg());
      doline_case_destroy(c);
      return 2;
    }
    u.cp.pressures = u.pressures;
  }
  if (na > 0)
    u.cp.nassemblies = (int)na;
  if (workers > 0)
    u.cp.nworkers = (int)workers;
  if (no_tension)
    u.cp.tension = 0;
  if (no_rate)
    u.rate_check = 0;
  const char *level = NULL, *name = NULL, *root = NULL;
  doline_case_get_string(c, "case", "log_level", &level);
  doline_case_get_string(c, "case", "name", &name);
  doline_case_get_string(c, "output", "directory", &root);
  doline_log_level lv;
  if (level && doline_log_level_parse(level, &lv) == DOLINE_OK)
    doline_log_set_level(quiet && lv > DOLINE_LOG_WARN ? DOLINE_LOG_WARN : lv);
  char dir[4096];
  if (outdir)
    snprintf(dir, sizeof dir, "%s", outdir);
  else
    snprintf(dir, sizeof dir, "%s/%s", root, name);
  int status = 0;
  FILE *logf = NULL;
  doline_progress *pg = NULL;
  dem_calibration cal;
  memset(&cal, 0, sizeof cal);
  if (mkdirs(dir)) {
    fprintf(stderr, "doline calibrate: %s\n", doline_errmsg());
    status = 1;
    goto done;
  }
  char path[4200];
  snprintf(path, sizeof path, "%s/calibrate.log", dir);
  logf = fopen(path, "w");
  if (logf)
    doline_log_set_copy(logf);
  doline_log_info("calibrate %s: material %s, %d assemblies (seed %lu), %d pressures%s, rate %g/s, "
                  "%d workers, output %s", case_path, u.matname, u.cp.nassemblies, u.cp.seed0,
                  u.cp.npressures, u.cp.tension ? " + tension" : "", u.cp.test.strain_rate,
                  u.cp.nworkers, dir);
  double rate_p[3];
  rate_setup(&u, rate_p);
  const int total = u.cp.nassemblies * (u.cp.npressures + (u.cp.tension ? 1 : 0)) + u.cp.nrate;
  prog pr = {NULL};
  if (doline_progress_create("calibrate", total, &pg) == DOLINE_OK) {
    if (quiet)
      doline_progress_set_mode(pg, DOLINE_PROGRESS_QUIET);
    pr.pg = pg;
  }
  u.cp.progress = on_test;
  u.cp.ctx = &pr;
  double t0 = doline_clock_seconds();
  if (dem_calibrate(&u.mat, &u.cp, &cal)) {
    doline_log_error("calibrate failed: %s", doline_errmsg());
    status = 1;
    goto done;
  }
  if (pg)
    doline_progress_finish(pg, total);
  char rate_text[2048] = "";
  if (u.rate_check && rate_check(&u, &cal, rate_text, sizeof rate_text)) {
    doline_log_error("rate check failed: %s", doline_errmsg());
    status = 1;
    goto done;
  }
  const double t_all = doline_clock_seconds() - t0;
  cal.seconds = t_all;
  doline_log_info("tests %.1f s (%d, with %d of the rate check)", t_all, total, u.cp.nrate);
  doline_log_info("E2D %.4g GPa (+- %.2g), nu2D %.3f; MC UCS %.4g MPa, T %.4g MPa, c %.4g MPa, phi %.1f deg;"
                  " HB UCS %.4g MPa, T %.4g MPa, UCS/T %.2f; direct T %.4g MPa",
                  cal.E.mean / 1e9, cal.E.sd / 1e9, cal.nu.mean, cal.mc_ucs.mean / 1e6,
                  cal.mc_t.mean / 1e6, cal.mc_c.mean / 1e6, cal.mc_phi.mean, cal.hb_ucs.mean / 1e6,
                  cal.hb_t.mean / 1e6, cal.hb_ratio.mean, cal.t_direct.mean / 1e6);
  if (write_table4(dir, u.matname, &cal, &u.cp, rate_text) || write_h5(dir, c, &cal) ||
      write_figures(dir, u.matname, &cal)) {
    doline_log_error("writing the results: %s", doline_errmsg());
    status = 1;
    goto done;
  }
  doline_log_info("wrote %s/table4.md, table4.csv, calibration.h5, fig6.png, fig7.png", dir);
done:
  doline_progress_destroy(pg);
  dem_calibration_free(&cal);
  free(u.pressures);
  doline_case_destroy(c);
  if (logf) {
    doline_log_set_copy(NULL);
    fclose(logf);
  }
  return status;
}
