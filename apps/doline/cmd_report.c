/* doline report RUN... : the model's Tables 5 and 6 beside the paper's (issue 8 item 3).
 *
 * Each argument is a run directory (holding run.h5), a directory whose sub-directories are
 * runs (the output of `doline ensemble`), or a runs.csv an earlier report wrote (report.h: the
 * runs it lists count as if their files were there). A task (setup, depth, seed) met twice
 * counts once: the first argument's. Finished growth runs (status "ok", a /growth table)
 * are grouped by setup ([case] name: mud, alluvium, salt, alluvium-on-mud, salt-on-mud,
 * mud-on-salt are the paper's columns; other names get columns of their own) and by subrosion
 * depth ([void] depth: 20 / 30 / 40 m are the paper's shallow / middle / deep rows; others get
 * rows of their own). Per group: T/D_crit (mean, sd over the runs with a collapse onset, and
 * how many of the runs collapsed), the removed volume at the onset (Fig. 13b), and De/Di at
 * the Table 6 stages (100, 160, 220 m^3; middle depth). The sd is the sample standard
 * deviation (n - 1); one run gives no sd. Writes report.md, table5.csv, table6.csv and
 * runs.csv into --output DIR (default: the first argument, or the directory of a first
 * argument that is a runs.csv). */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "doline/case.h"
#include "doline/io.h"
#include "report.h"
#include "run.h"

const char cmd_report_summary[] = "Tables 5 and 6 (T/D at collapse, De/Di) of finished growth runs beside the paper's";

/* The paper's Table 5 (T/D_crit, mean and error) and Table 6 (De/Di at 30 m). */
#define NSETUP 6
static const char *const setup_name[NSETUP] = {"mud", "alluvium", "salt", "alluvium-on-mud", "salt-on-mud",
                                               "mud-on-salt"};
static const char *const setup_title[NSETUP] = {"Lacustrine mud", "Alluvium", "Salt", "Alluvium on mud",
                                                "Salt on mud", "Mud on salt"};
static const double depth_of_row[3] = {20.0, 30.0, 40.0};
static const char *const row_title[3] = {"Shallow (20 m)", "Middle (30 m)", "Deep (40 m)"};
static const double t5[3][NSETUP][2] = {
  {{0.66, 0.01}, {0.06, 0.05}, {0.02, 0.01}, {0.22, 0.05}, {0.17, 0.1}, {NAN, NAN}},
  {{0.57, 0.05}, {0.5, 0.29}, {0.03, 0.03}, {0.32, 0.08}, {0.48, 0.15}, {0.43, 0.1}},
  {{0.57, 0.02}, {0.97, 0.1}, {0.08, 0.01}, {0.27, 0.06}, {0.51, 0.03}, {NAN, NAN}}};
#define NSTAGE REPORT_NSTAGE
static const double stage_vol[NSTAGE] = {100, 160, 220};
static const char *const stage_title[NSTAGE] = {"Early", "Middle", "Late"};
/* columns of Table 6: mud, alluvium on mud, salt on mud */
static const int t6_setup[3] = {0, 3, 4};
static const double t6[NSTAGE][3][2] = {{{0.09, 0.01}, {0.13, 0.06}, {0.08, 0.05}},
                                        {{0.13, 0.02}, {0.25, 0.1}, {0.21, 0.08}},
                                        {{0.15, 0.02}, {0.37, 0.15}, {0.33, 0.11}}};

static void usage(FILE *f)
{
  fprintf(f,
          "usage: doline report [--output DIR] RUN_OR_SUITE_DIR_OR_RUNS_CSV...\n"
          "Reads the finished growth runs (run.h5 with status \"ok\" and a /growth table) in the\n"
          "given run directories, or in the sub-directories of a `doline ensemble` output\n"
          "directory, and the runs listed in a runs.csv an earlier report wrote; groups them by\n"
          "[case] name and [void] depth, and writes the model's Table 5 (T/D at the collapse\n"
          "onset, paper 3.4) and Table 6 (De/Di at 100, 160, 220 m^3 removed, middle depth)\n"
          "beside the paper's, mean +- sd over the seeds: report.md, table5.csv, table6.csv,\n"
          "and runs.csv (one row per run read) in DIR (default: the first argument, or its\n"
          "directory when it is a runs.csv). A task (case name, depth, seed) met twice counts\n"
          "once, as the first argument has it.\n"
          "Exit status: 0 ok, 1 no finished growth run found or a file could not be written,\n"
          "2 usage.\n");
}

static double table_value(doline_h5 *h, const char *table, const char *col, size_t row)
{
  double *v = NULL, x = NAN;
  size_t n = 0;
  if (doline_h5_table_column(h, table, col, &v, &n) == DOLINE_OK && row < n)
    x = v[row];
  free(v);
  return x;
}

/* The subsidence area -int uy dx (m^3 per m of the 2-D section, trapezoids) of the last round's
 * surface profile (/profiles/rNNNN: ux, uy at /profiles/x); NAN when the file has none. Set
 * against the removed volume it is a volume balance. The removed volume is the particles' own
 * area (DESIGN.md section 3), the subsidence a bulk volume, so a cover that neither compacts nor
 * dilates gives 1/(1 - n), 1.22-1.25 at the packings' porosity n = 0.18-0.2; below that the
 * cover bulks, above it compacts or the ground around moves in. */
static double subsidence_area(doline_h5 *h)
{
  size_t nc = 0, nr = 0;
  if (doline_h5_table_size(h, "/rounds", &nc, &nr) != DOLINE_OK || nr == 0)
    return NAN;
  char pth[64];
  snprintf(pth, sizeof pth, "/profiles/r%04zu", nr);
  double *u = NULL, *x = NULL, a = NAN;
  int ru = 0, rx = 0;
  size_t du[2] = {0, 0}, dx[2] = {0, 0};
  if (doline_h5_read_double(h, pth, &ru, du, &u) == DOLINE_OK &&
      doline_h5_read_double(h, "/profiles/x", &rx, dx, &x) == DOLINE_OK && ru == 2 && du[1] == 2 && rx == 1 &&
      dx[0] == du[0] && du[0] > 1) {
    a = 0.0;
    for (size_t k = 1; k < du[0]; k++)
      a -= 0.5 * (u[2 * k + 1] + u[2 * k - 1]) * (x[k] - x[k - 1]);
  }
  free(u), free(x);
  return a;
}

/* Reads one run file; 1 when it is a finished growth run. */
static int read_run(const char *dir, rrun *o)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/" RUN_FILE, dir);
  struct stat sb;
  if (stat(path, &sb))
    return 0;
  char *status = NULL, *text = NULL;
  int ok = 0;
  double wall = NAN;
  if (run_file_read(path, &status, &text, NULL, &wall, NULL, NULL) == DOLINE_OK && status &&
      !strcmp(status, "ok") && text) {
    memset(o, 0, sizeof *o);
    snprintf(o->path, sizeof o->path, "%s", dir);
    o->wall = wall;
    report_case_hash(text, o->case_hash);
    doline_case *c = NULL;
    o->depth = NAN;
    /* its paths are the run's, relative to where it ran (an [output] directory of gn/out from
     * another working directory does not resolve): the report needs none of them */
    if (doline_case_parse_string_map(text, path, NULL, NULL, 0, DOLINE_CASE_PATHS_UNCHECKED, &c) == DOLINE_OK) {
      const char *nm = NULL;
      if (doline_case_get_string(c, "case", "name", &nm) == DOLINE_OK && nm)
        snprintf(o->name, sizeof o->name, "%s", nm);
      doline_case_get_double(c, "void", "depth", &o->depth);
      long long sd = 0;
      if (doline_case_get_int(c, "case", "seed", &sd) == DOLINE_OK)
        o->seed = sd;
      doline_case_destroy(c);
    }
    doline_h5 *h = NULL;
    if (o->name[0] && doline_h5_open(path, 0, &h) == DOLINE_OK) {
      if (doline_h5_exists(h, "/growth") == 1) {
        o->collapse = table_value(h, "/growth", "collapse", 0) > 0;
        o->td = table_value(h, "/growth", "td_crit", 0);
        o->td_kind = table_value(h, "/growth", "td_kind", 0);
        o->onset_volume = table_value(h, "/growth", "onset_volume", 0);
        o->removed = table_value(h, "/growth", "removed_volume", 0);
        double *vol = NULL, *dd = NULL;
        size_t nv = 0, nd = 0;
        for (int k = 0; k < NSTAGE; k++)
          o->dedi[k] = NAN;
        if (doline_h5_table_column(h, "/stages", "volume", &vol, &nv) == DOLINE_OK &&
            doline_h5_table_column(h, "/stages", "De_Di", &dd, &nd) == DOLINE_OK && nv == nd)
          for (size_t q = 0; q < nv; q++)
            for (int k = 0; k < NSTAGE; k++)
              if (fabs(vol[q] - stage_vol[k]) < 1e-6)
                o->dedi[k] = dd[q];
        free(vol), free(dd);
        o->vsub = subsidence_area(h);
        o->band_breaks = -1;
        o->band_strain = NAN;
        char *bb = NULL, *bs = NULL;
        if (doline_h5_exists(h, "/hybrid") == 1 && doline_h5_get_attr(h, "/hybrid", "band_breaks", &bb) == DOLINE_OK &&
            doline_h5_get_attr(h, "/hybrid", "band_strain_max", &bs) == DOLINE_OK) {
          o->band_breaks = atoll(bb);
          o->band_strain = atof(bs);
        }
        free(bb), free(bs);
        char *ver = NULL, *rev = NULL;
        if (doline_h5_get_attr(h, "/", "doline_version", &ver) == DOLINE_OK && ver)
          snprintf(o->version, sizeof o->version, "%s", ver);
        if (doline_h5_get_attr(h, "/", "doline_revision", &rev) == DOLINE_OK && rev)
          snprintf(o->revision, sizeof o->revision, "%s", rev);
        free(ver), free(rev);
        ok = 1;
      }
      doline_h5_close(h);
    }
  }
  doline_error_clear();
  free(status), free(text);
  return ok;
}

static int cmp_str(const void *a, const void *b)
{
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* A run directory, a directory of runs (one level), or a runs.csv written by an earlier report. */
static int collect(const char *arg, runs *rs)
{
  rrun r;
  char path[4200];
  struct stat sb;
  if (!stat(arg, &sb) && S_ISREG(sb.st_mode))
    return report_read_runs(arg, rs);
  snprintf(path, sizeof path, "%s/%s", arg, RUN_FILE);
  if (!stat(path, &sb)) {
    if (read_run(arg, &r))
      return report_add_run(rs, &r);
    rs->skipped++;
    return DOLINE_OK;
  }
  DIR *d = opendir(arg);
  if (!d)
    return doline_error(DOLINE_EIO, "%s: neither a run directory nor a directory of runs: %s", arg,
                        strerror(errno));
  char **names = NULL;
  size_t n = 0, cap = 0;
  struct dirent *e;
  int rc = DOLINE_OK;
  while ((e = readdir(d))) {
    if (e->d_name[0] == '.')
      continue;
    if (n == cap) {
      cap = cap ? 2 * cap : 64;
      char **p = realloc(names, cap * sizeof *p);
      if (!p) {
        rc = doline_error(DOLINE_ENOMEM, "report: out of memory");
        break;
      }
      names = p;
    }
    names[n] = strdup(e->d_name);
    if (!names[n]) {
      rc = doline_error(DOLINE_ENOMEM, "report: out of memory");
      break;
    }
    n++;
  }
  closedir(d);
  if (!rc)
    qsort(names, n, sizeof *names, cmp_str);
  for (size_t i = 0; i < n && !rc; i++) {
    char sub[4096], file[4200];
    if (snprintf(sub, sizeof sub, "%s/%s", arg, names[i]) >= (int)sizeof sub)
      continue;
    snprintf(file, sizeof file, "%s/" RUN_FILE, sub);
    if (stat(file, &sb))
      continue;
    if (read_run(sub, &r))
      rc = report_add_run(rs, &r);
    else
      rs->skipped++;
  }
  for (size_t i = 0; i < n; i++)
    free(names[i]);
  free(names);
  return rc;
}

typedef struct stat1 {
  int n;          /* values */
  double mean, sd;
} stat1;

static void stat_add(double *sum, double *sum2, int *n, double v)
{
  if (isfinite(v))
    *sum += v, *sum2 += v * v, (*n)++;
}

static stat1 stat_of(double sum, double sum2, int n)
{
  stat1 s = {n, NAN, NAN};
  if (n > 0)
    s.mean = sum / n;
  if (n > 1)
    s.sd = sqrt(fmax(0.0, (sum2 - sum * sum / n) / (n - 1)));
  return s;
}

static int same_depth(double a, double b)
{
  return fabs(a - b) < 0.5;
}

static void fmt_stat(char *buf, size_t size, stat1 s, int prec)
{
  if (s.n == 0)
    snprintf(buf, size, "-");
  else if (s.n == 1)
    snprintf(buf, size, "%.*f (1)", prec, s.mean);
  else
    snprintf(buf, size, "%.*f ± %.*f (%d)", prec, s.mean, prec, s.sd, s.n);
}

static void fmt_paper(char *buf, size_t size, const double p[2])
{
  if (isnan(p[0]))
    snprintf(buf, size, "-");
  else
    snprintf(buf, size, "%g ± %g", p[0], p[1]);
}

/* The setups present: the paper's six in order, then any other names. */
static size_t setups(const runs *rs, const char **out, size_t cap)
{
  size_t n = 0;
  for (int k = 0; k < NSETUP && n < cap; k++)
    out[n++] = setup_name[k];
  for (size_t i = 0; i < rs->n && n < cap; i++) {
    int seen = 0;
    for (size_t k = 0; k < n; k++)
      seen |= !strcmp(out[k], rs->r[i].name);
    if (!seen)
      out[n++] = rs->r[i].name;
  }
  return n;
}

static size_t depths(const runs *rs, double *out, size_t cap)
{
  size_t n = 0;
  for (int k = 0; k < 3; k++)
    out[n++] = depth_of_row[k];
  for (size_t i = 0; i < rs->n && n < cap; i++) {
    int seen = 0;
    for (size_t k = 0; k < n; k++)
      seen |= same_depth(out[k], rs->r[i].depth);
    if (!seen && isfinite(rs->r[i].depth))
      out[n++] = rs->r[i].depth;
  }
  return n;
}

int cmd_report(int argc, char **argv)
{
  const char *outdir = NULL;
  int first = 0;
  const char *args[256];
  int nargs = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
      usage(stdout);
      return 0;
    }
    if (!strcmp(argv[i], "--output")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "doline report: --output needs a directory (see --help)\n");
        return 2;
      }
      outdir = argv[++i];
      continue;
    }
    if (argv[i][0] == '-') {
      fprintf(stderr, "doline report: unknown option %s (see --help)\n", argv[i]);
      return 2;
    }
    if (nargs < 256)
      args[nargs++] = argv[i];
    first = 1;
  }
  if (!first) {
    usage(stderr);
    return 2;
  }
  char firstdir[4096];
  struct stat sb0;
  if (!outdir && !stat(args[0], &sb0) && S_ISREG(sb0.st_mode)) {
    snprintf(firstdir, sizeof firstdir, "%s", args[0]);
    char *slash = strrchr(firstdir, '/');
    if (slash == firstdir)
      slash[1] = 0;
    else if (slash)
      *slash = 0;
    else
      snprintf(firstdir, sizeof firstdir, ".");
    outdir = firstdir;
  }
  if (!outdir)
    outdir = args[0];
  runs rs = {0};
  for (int i = 0; i < nargs; i++)
    if (collect(args[i], &rs)) {
      fprintf(stderr, "doline report: %s\n", doline_errmsg());
      free(rs.r);
      return 2;
    }
  if (rs.n == 0) {
    fprintf(stderr, "doline report: no finished growth run (run.h5 with status ok and /growth) in %s%s\n",
            args[0], nargs > 1 ? " ..." : "");
    free(rs.r);
    return 1;
  }
  const char *snames[64];
  double drow[64];
  size_t ns = setups(&rs, snames, 64), nd = depths(&rs, drow, 64);
  if (run_mkdirs(outdir) != DOLINE_OK) {
    fprintf(stderr, "doline report: %s\n", doline_errmsg());
    free(rs.r);
    return 1;
  }
  char p5[4200], p6[4200], pm[4200], pr[4200];
  snprintf(pr, sizeof pr, "%s/runs.csv", outdir);
  if (report_write_runs(pr, &rs) != DOLINE_OK) {
    fprintf(stderr, "doline report: %s\n", doline_errmsg());
    free(rs.r);
    return 1;
  }
  snprintf(p5, sizeof p5, "%s/table5.csv", outdir);
  snprintf(p6, sizeof p6, "%s/table6.csv", outdir);
  snprintf(pm, sizeof pm, "%s/report.md", outdir);
  FILE *f5 = fopen(p5, "w"), *f6 = fopen(p6, "w"), *fm = fopen(pm, "w");
  if (!f5 || !f6 || !fm) {
    fprintf(stderr, "doline report: cannot write into %s: %s\n", outdir, strerror(errno));
    if (f5) fclose(f5);
    if (f6) fclose(f6);
    if (fm) fclose(fm);
    free(rs.r);
    return 1;
  }
  fprintf(f5, "setup,depth_m,runs,collapsed,td_mean,td_sd,td_n,paper_td,paper_td_err,onset_volume_mean_m3,"
              "onset_volume_sd_m3,td_cav_runs,td_col_runs\n");
  fprintf(f6, "setup,depth_m,stage,volume_m3,dedi_mean,dedi_sd,dedi_n,paper_dedi,paper_dedi_err\n");
  fprintf(fm, "# Sinkhole growth: the model's Tables 5 and 6 beside the paper's\n\n");
  size_t nrec = 0;
  for (size_t i = 0; i < rs.n; i++)
    nrec += rs.r[i].recorded;
  fprintf(fm, "%zu finished growth runs read (%zu of them rows of a runs.csv; %d skipped: not finished or not "
              "growth; %d duplicates of a task met before, not counted).\n"
              "Cells: model mean ± sd (number of runs with a value) | paper. T/D_crit is T/D_cav "
              "(roof over cavity width) when the cavity is sustained at the onset, else T/D_col "
              "(the strong material's thickness over the destabilised-zone width); see README "
              "\"Sinkhole growth\".\n\n", rs.n, nrec, rs.skipped, rs.duplicates);
  /* Table 5 */
  fprintf(fm, "## Table 5: T/D at the collapse onset\n\n| depth |");
  for (size_t k = 0; k < ns; k++)
    fprintf(fm, " %s |", k < NSETUP ? setup_title[k] : snames[k]);
  fprintf(fm, "\n|---|");
  for (size_t k = 0; k < ns; k++)
    fprintf(fm, "---|");
  fprintf(fm, "\n");
  for (size_t d = 0; d < nd; d++) {
    if (d < 3)
      fprintf(fm, "| %s |", row_title[d]);
    else
      fprintf(fm, "| %g m |", drow[d]);
    for (size_t k = 0; k < ns; k++) {
      double s = 0, s2 = 0, v = 0, v2 = 0;
      int n = 0, nv = 0, runs_n = 0, coll = 0, ncav = 0, ncol = 0;
      for (size_t i = 0; i < rs.n; i++) {
        const rrun *r = &rs.r[i];
        if (strcmp(r->name, snames[k]) || !same_depth(r->depth, drow[d]))
          continue;
        runs_n++;
        coll += r->collapse;
        if (r->collapse) {
          stat_add(&s, &s2, &n, r->td);
          stat_add(&v, &v2, &nv, r->onset_volume);
          ncav += r->td_kind == 1, ncol += r->td_kind == 2;
        }
      }
      stat1 td = stat_of(s, s2, n), ov = stat_of(v, v2, nv);
      const double *pp = (d < 3 && k < NSETUP) ? t5[d][k] : (const double[2]){NAN, NAN};
      char a[96], b[64];
      fmt_stat(a, sizeof a, td, 2);
      fmt_paper(b, sizeof b, pp);
      if (runs_n == 0)
        fprintf(fm, " no runs \\| %s |", b);
      else
        fprintf(fm, " %s \\| %s; %d/%d collapsed |", a, b, coll, runs_n);
      if (runs_n > 0)
        fprintf(f5, "%s,%g,%d,%d,%.9g,%.9g,%d,%.9g,%.9g,%.9g,%.9g,%d,%d\n", snames[k], drow[d], runs_n, coll,
                td.mean, td.sd, td.n, pp[0], pp[1], ov.mean, ov.sd, ncav, ncol);
    }
    fprintf(fm, "\n");
  }
  /* Fig. 13b: removed volume at the onset */
  fprintf(fm, "\n## Removed volume at the collapse onset (m^3, paper Fig. 13b and 3.3)\n\n| depth |");
  for (size_t k = 0; k < ns; k++)
    fprintf(fm, " %s |", k < NSETUP ? setup_title[k] : snames[k]);
  fprintf(fm, "\n|---|");
  for (size_t k = 0; k < ns; k++)
    fprintf(fm, "---|");
  fprintf(fm, "\n");
  for (size_t d = 0; d < nd; d++) {
    fprintf(fm, "| %g m |", drow[d]);
    for (size_t k = 0; k < ns; k++) {
      double v = 0, v2 = 0, mx = 0;
      int nv = 0, runs_n = 0;
      for (size_t i = 0; i < rs.n; i++) {
        const rrun *r = &rs.r[i];
        if (strcmp(r->name, snames[k]) || !same_depth(r->depth, drow[d]))
          continue;
        runs_n++;
        mx = fmax(mx, r->removed);
        if (r->collapse)
          stat_add(&v, &v2, &nv, r->onset_volume);
      }
      char a[96];
      fmt_stat(a, sizeof a, stat_of(v, v2, nv), 0);
      if (runs_n == 0)
        fprintf(fm, " - |");
      else if (nv == 0)
        fprintf(fm, " none up to %.0f |", mx);
      else
        fprintf(fm, " %s |", a);
    }
    fprintf(fm, "\n");
  }
  /* Table 6 (middle depth) */
  fprintf(fm, "\n## Table 6: De/Di at the middle depth (30 m)\n\n| stage | volume (m^3) |");
  for (int k = 0; k < 3; k++)
    fprintf(fm, " %s |", setup_title[t6_setup[k]]);
  fprintf(fm, "\n|---|---|---|---|---|\n");
  double late[3] = {NAN, NAN, NAN};
  for (int st = 0; st < NSTAGE; st++) {
    fprintf(fm, "| %s | %g |", stage_title[st], stage_vol[st]);
    for (size_t k = 0; k < ns; k++) {
      int col6 = -1;
      for (int q = 0; q < 3; q++)
        if (k == (size_t)t6_setup[q])
          col6 = q;
      double s = 0, s2 = 0;
      int n = 0, runs_n = 0;
      for (size_t i = 0; i < rs.n; i++) {
        const rrun *r = &rs.r[i];
        if (strcmp(r->name, snames[k]) || !same_depth(r->depth, 30.0))
          continue;
        runs_n++;
        stat_add(&s, &s2, &n, r->dedi[st]);
      }
      stat1 dd = stat_of(s, s2, n);
      const double *pp = col6 >= 0 ? t6[st][col6] : (const double[2]){NAN, NAN};
      if (runs_n > 0)
        fprintf(f6, "%s,30,%s,%g,%.9g,%.9g,%d,%.9g,%.9g\n", snames[k], stage_title[st], stage_vol[st], dd.mean,
                dd.sd, dd.n, pp[0], pp[1]);
      if (col6 >= 0) {
        char a[96], b[64];
        fmt_stat(a, sizeof a, dd, 2);
        fmt_paper(b, sizeof b, pp);
        fprintf(fm, " %s \\| %s |", runs_n ? a : "no runs", b);
        if (st == NSTAGE - 1)
          late[col6] = dd.mean;
      }
    }
    fprintf(fm, "\n");
  }
  fprintf(fm, "\nLate-stage ordering De/Di(mud) < De/Di(alluvium on mud) (paper: 0.15 < 0.37): ");
  if (isfinite(late[0]) && isfinite(late[1]))
    fprintf(fm, "%s (%.3f vs %.3f)\n", late[0] < late[1] ? "holds" : "does NOT hold", late[0], late[1]);
  else
    fprintf(fm, "not measurable (a run did not reach 220 m^3 or has no sinkhole there)\n");
  fprintf(fm, "\n## Runs\n\nV_sub: the subsidence area of the last round's surface profile (-integral of uy dx, m^3 "
              "per m), over the removed volume (the removed particles' own area): 1/(1 - n), about 1.22-1.25 at the "
              "packings' porosity n = 0.18-0.2, when the cover neither compacts nor dilates; below that the cover "
              "bulks, above it compacts or the ground around moves in. Band: mode hybrid's interface band, its bond breaks and largest "
              "strain (the guard's limit is [patch] band_strain_limit): damage there means the elastic far field "
              "no longer stands for the ground it replaces, and the run's numbers are the patch's, not the paper's "
              "full box's.\n\n| run | setup | depth (m) | seed | collapse | onset (m^3) | T/D | kind | removed (m^3) | "
              "De/Di 100 / 160 / 220 | V_sub / removed | band breaks, max strain |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (size_t i = 0; i < rs.n; i++) {
    const rrun *r = &rs.r[i];
    char band[64] = "-";
    if (r->band_breaks >= 0)
      snprintf(band, sizeof band, "%lld, %.2g", r->band_breaks, r->band_strain);
    fprintf(fm, "| %s%s | %s | %g | %lld | %s | %.1f | %.3f | %s | %.1f | %.3f / %.3f / %.3f | %.2f | %s |\n", r->path,
            r->recorded ? " (recorded)" : "", r->name, r->depth, r->seed, r->collapse ? "yes" : "no", r->onset_volume, r->td,
            r->td_kind == 1 ? "cav" : r->td_kind == 2 ? "col" : "-", r->removed, r->dedi[0], r->dedi[1], r->dedi[2],
            r->removed > 0 ? r->vsub / r->removed : NAN, band);
  }
  int bad = fclose(f5) | fclose(f6) | fclose(fm);
  free(rs.r);
  if (bad) {
    fprintf(stderr, "doline report: writing into %s failed\n", outdir);
    return 1;
  }
  printf("doline report: %zu runs -> %s, %s, %s, %s\n", rs.n, pm, p5, p6, pr);
  return 0;
}
