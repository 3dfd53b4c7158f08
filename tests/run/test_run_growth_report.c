/* doline report on synthetic run files: growth runs of known T/D_crit and De/Di (the /growth
 * and /stages tables run_growth.c writes, the case text of cases/deadsea/NAME.ini with the
 * depth and seed set) in an ensemble-like directory, plus a failed run and a run that is not
 * a growth run (both skipped). Checks the means and sample standard deviations of table5.csv
 * and table6.csv against the values put in, the collapse counts, the paper's values beside
 * them, the late-stage ordering line of report.md, and the Runs table's volume balance (the
 * subsidence area of a known last-round profile over the removed volume) and band record;
 * runs.csv, the record of the runs read: given back it stands for them, its rows and the run
 * files of the same tasks count once, a damaged row is refused with its line and column.
 * Usage: test DOLINE_BINARY WORKDIR. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "check.h"
#include "doline/case.h"
#include "doline/io.h"

static char *slurp(const char *path)
{
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)n + 1);
  if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
    free(s);
    s = NULL;
  }
  if (s)
    s[n] = 0;
  fclose(f);
  return s;
}

/* the case text with "depth = 30 m" and "seed = 1" replaced */
static char *case_text(const char *src, const char *name, int depth, int seed)
{
  char path[2048];
  snprintf(path, sizeof path, "%s/cases/deadsea/%s.ini", src, name);
  char *t = slurp(path);
  if (!t)
    return NULL;
  char *out = malloc(strlen(t) + 64);
  char *d = strstr(t, "depth = 30 m\nx = 0 m"), *s = strstr(t, "seed = 1\n");
  if (!out || !d || !s) {
    free(t), free(out);
    return NULL;
  }
  /* s comes before d in the file */
  size_t a = (size_t)(s - t), b = (size_t)(d - t);
  int k = sprintf(out, "%.*s", (int)a, t);
  k += sprintf(out + k, "seed = %d\n", seed);
  k += sprintf(out + k, "%.*s", (int)(b - a - strlen("seed = 1\n")), s + strlen("seed = 1\n"));
  k += sprintf(out + k, "depth = %d m\n%s", depth, d + strlen("depth = 30 m\n"));
  free(t);
  /* an [output] directory relative to where the run ran, which does not resolve from here: the
   * report needs none of the case's paths (it skipped every such run) */
  char *o2 = NULL;
  if (doline_case_text_override(out, "output", "directory", "gone/out", &o2) != DOLINE_OK)
    o2 = NULL;
  free(out);
  return o2;
}

static void write_run(const char *root, const char *src, const char *name, int depth, int seed,
                      const char *status, int growth, int collapse, double td, double onset, const double dedi[3])
{
  char dir[2048], path[2100];
  snprintf(dir, sizeof dir, "%s/%s-d%dm-s%d", root, name, depth, seed);
  mkdir(dir, 0777);
  snprintf(path, sizeof path, "%s/run.h5", dir);
  doline_h5 *h = NULL;
  CHECK(doline_h5_create(path, &h) == DOLINE_OK);
  char *text = case_text(src, name, depth, seed);
  CHECK(text != NULL);
  doline_h5_set_case_text(h, text ? text : "");
  free(text);
  doline_h5_set_attr(h, "/", "status", status);
  if (growth) {
    static const char *const nm[10] = {"rounds", "removed_volume", "collapse", "onset_round",
                                       "onset_volume", "td_crit", "td_kind", "T", "D", "steps"};
    double row[10] = {20, 326, collapse, collapse ? 5 : NAN, collapse ? onset : NAN, collapse ? td : NAN,
                      collapse ? 2 : 0, 10, 20, 1e6};
    CHECK(doline_h5_table_create(h, "/growth", 10, nm, NULL) == DOLINE_OK);
    CHECK(doline_h5_table_append(h, "/growth", row) == DOLINE_OK);
    static const char *const sn[6] = {"volume", "De", "Di", "De_Di", "round", "reached"};
    CHECK(doline_h5_table_create(h, "/stages", 6, sn, NULL) == DOLINE_OK);
    const double vol[3] = {100, 160, 220};
    for (int k = 0; k < 3; k++) {
      double r[6] = {vol[k], dedi[k] * 20, 20, dedi[k], 7 + 4 * k, 1};
      CHECK(doline_h5_table_append(h, "/stages", r) == DOLINE_OK);
    }
  }
  doline_h5_close(h);
}

/* Adds a last-round surface profile and a hybrid band record to a run file: 3 rounds, the
 * profile of round 3 a triangular trough uy = -2 (1 - |x| / 30) m on |x| <= 30 m (samples every
 * metre, kinks on samples: the trapezoids are exact), area 60 m^2; band 12 breaks, strain 0.0031. */
static void add_profile(const char *root, const char *name, int depth, int seed)
{
  char path[2100];
  snprintf(path, sizeof path, "%s/%s-d%dm-s%d/run.h5", root, name, depth, seed);
  doline_h5 *h = NULL;
  CHECK(doline_h5_open(path, 1, &h) == DOLINE_OK);
  if (!h)
    return;
  static const char *const rn[1] = {"round"};
  CHECK(doline_h5_table_create(h, "/rounds", 1, rn, NULL) == DOLINE_OK);
  for (int r = 1; r <= 3; r++) {
    double v = r;
    CHECK(doline_h5_table_append(h, "/rounds", &v) == DOLINE_OK);
  }
  double x[201], u[402];
  for (int k = 0; k < 201; k++) {
    x[k] = k - 100.0;
    u[2 * k] = 0.0;
    u[2 * k + 1] = fabs(x[k]) <= 30.0 ? -2.0 * (1.0 - fabs(x[k]) / 30.0) : 0.0;
  }
  size_t d1[1] = {201}, d2[2] = {201, 2};
  CHECK(doline_h5_write_double(h, "/profiles/x", 1, d1, x, "m") == DOLINE_OK);
  CHECK(doline_h5_write_double(h, "/profiles/r0003", 2, d2, u, "m") == DOLINE_OK);
  CHECK(doline_h5_create_group(h, "/hybrid") == DOLINE_OK);
  CHECK(doline_h5_set_attr(h, "/hybrid", "band_breaks", "12") == DOLINE_OK);
  CHECK(doline_h5_set_attr(h, "/hybrid", "band_strain_max", "0.0031") == DOLINE_OK);
  CHECK(doline_h5_set_attr(h, "/", "doline_revision", "0123abc-test") == DOLINE_OK);
  doline_h5_close(h);
}

/* 1 when the line of text holding `key` ends with `tail` */
static int row_ends(const char *text, const char *key, const char *tail)
{
  const char *a = strstr(text, key), *e = a ? strchr(a, '\n') : NULL;
  size_t n = strlen(tail);
  return e && (size_t)(e - a) >= n && !strncmp(e - n, tail, n);
}

/* the row of table5.csv / table6.csv starting with key: its comma-separated fields */
static int csv_row(const char *path, const char *key, double *v, int nv)
{
  FILE *f = fopen(path, "r");
  if (!f)
    return 0;
  char line[2048];
  int found = 0;
  while (fgets(line, sizeof line, f))
    if (!strncmp(line, key, strlen(key))) {
      char *p = line + strlen(key);
      for (int k = 0; k < nv; k++) {
        v[k] = strtod(p, &p);
        if (*p == ',')
          p++;
      }
      found = 1;
      break;
    }
  fclose(f);
  return found;
}

int main(int argc, char **argv)
{
  if (argc < 3) {
    fprintf(stderr, "usage: %s DOLINE WORKDIR\n", argv[0]);
    return 2;
  }
  const char *src = getenv("DOLINE_SOURCE_DIR");
  if (!src)
    src = ".";
  char root[1024], cmd[16384];
  snprintf(root, sizeof root, "%s", argv[2]);
  snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", root, root);
  CHECK(system(cmd) == 0);
  /* per seed: De/Di early, middle, late; late 0.10, 0.15, 0.20 (mean 0.15, sd 0.05) */
  const double d_mud[3][3] = {{0.08, 0.12, 0.10}, {0.11, 0.15, 0.15}, {0.10, 0.13, 0.20}};
  const double d_aom[2][3] = {{0.1, 0.2, 0.3}, {0.2, 0.3, 0.4}};
  /* mud, 30 m: T/D 0.5, 0.6, 0.7 (mean 0.6, sd 0.1), onset 40, 50, 60 m^3 */
  for (int s = 0; s < 3; s++)
    write_run(root, src, "mud", 30, s + 1, "ok", 1, 1, 0.5 + 0.1 * s, 40 + 10 * s, d_mud[s]);
  /* alluvium on mud, 30 m: T/D 0.3, 0.4 (sd 0.0707); a third seed without collapse */
  for (int s = 0; s < 2; s++)
    write_run(root, src, "alluvium-on-mud", 30, s + 1, "ok", 1, 1, 0.3 + 0.1 * s, 90, d_aom[s]);
  add_profile(root, "mud", 30, 1); /* removed 326 m^3 (write_run): V_sub / removed = 60 / 326 */
  const double nanv[3] = {NAN, NAN, NAN};
  write_run(root, src, "alluvium-on-mud", 30, 3, "ok", 1, 0, NAN, NAN, nanv);
  /* salt at 20 m, one seed; a failed salt run and a non-growth run: skipped */
  write_run(root, src, "salt", 20, 1, "ok", 1, 1, 0.02, 400, nanv);
  write_run(root, src, "salt", 20, 2, "failed", 1, 1, 9.0, 1, nanv);
  write_run(root, src, "salt", 40, 1, "ok", 0, 0, NAN, NAN, nanv);

  snprintf(cmd, sizeof cmd, "'%s' report '%s' > '%s/out.txt' 2>&1", argv[1], root, root);
  int st = system(cmd);
  CHECK(st == 0);
  char p5[2100], p6[2100], pm[2100];
  snprintf(p5, sizeof p5, "%s/table5.csv", root);
  snprintf(p6, sizeof p6, "%s/table6.csv", root);
  snprintf(pm, sizeof pm, "%s/report.md", root);
  /* setup,depth,runs,collapsed,td_mean,td_sd,td_n,paper,paper_err,onset_mean,onset_sd,cav,col */
  double v[12];
  CHECK(csv_row(p5, "mud,30,", v, 11));
  CHECK_NEAR(v[0], 3, 0);
  CHECK_NEAR(v[1], 3, 0);
  CHECK_NEAR(v[2], 0.6, 1e-9);
  CHECK_NEAR(v[3], 0.1, 1e-9);
  CHECK_NEAR(v[5], 0.57, 1e-12);
  CHECK_NEAR(v[6], 0.05, 1e-12);
  CHECK_NEAR(v[7], 50, 1e-9);
  CHECK_NEAR(v[8], 10, 1e-9);
  CHECK_NEAR(v[10], 3, 0); /* T/D_col runs */
  CHECK(csv_row(p5, "alluvium-on-mud,30,", v, 11));
  CHECK_NEAR(v[0], 3, 0);
  CHECK_NEAR(v[1], 2, 0);
  CHECK_NEAR(v[2], 0.35, 1e-9);
  CHECK_NEAR(v[3], sqrt(0.005), 1e-9);
  CHECK_NEAR(v[5], 0.32, 1e-12);
  CHECK(csv_row(p5, "salt,20,", v, 11));
  CHECK_NEAR(v[0], 1, 0); /* the failed run is not counted */
  CHECK_NEAR(v[2], 0.02, 1e-12);
  CHECK(isnan(v[3]));     /* one run: no sd */
  CHECK_NEAR(v[5], 0.02, 1e-12);
  CHECK(!csv_row(p5, "salt,40,", v, 1)); /* not a growth run */
  /* Table 6: setup,depth,stage,volume,mean,sd,n,paper,err (stage is text: skip it by key) */
  CHECK(csv_row(p6, "mud,30,Late,", v, 6));
  CHECK_NEAR(v[0], 220, 0);
  CHECK_NEAR(v[1], 0.15, 1e-9);
  CHECK_NEAR(v[2], 0.05, 1e-9);
  CHECK_NEAR(v[3], 3, 0);
  CHECK_NEAR(v[4], 0.15, 1e-12);
  CHECK(csv_row(p6, "mud,30,Early,", v, 6));
  CHECK_NEAR(v[1], (0.08 + 0.11 + 0.10) / 3, 1e-9);
  CHECK(csv_row(p6, "alluvium-on-mud,30,Late,", v, 6));
  CHECK_NEAR(v[1], 0.35, 1e-9);
  CHECK_NEAR(v[3], 2, 0); /* the run without values does not count */
  CHECK_NEAR(v[4], 0.37, 1e-12);
  char *md = slurp(pm);
  CHECK(md != NULL);
  if (md) {
    CHECK(strstr(md, "Lacustrine mud") != NULL);
    CHECK(strstr(md, "0.60 ± 0.10 (3) \\| 0.57 ± 0.05") != NULL);
    CHECK(strstr(md, "holds (0.150 vs 0.350)") != NULL);
    /* the volume balance and the band of the run with a profile; "-" where there is none */
    CHECK(row_ends(md, "mud-d30m-s1 | mud | 30 | 1 | yes |", "| 0.18 | 12, 0.0031 |"));
    CHECK(row_ends(md, "mud-d30m-s2 | mud | 30 | 2 | yes |", "| nan | - |"));
    CHECK(strstr(md, "7 finished growth runs read (0 of them rows of a runs.csv; 2 skipped") != NULL);
    free(md);
  }
  /* --output into directories that do not exist yet: made, the same table written */
  snprintf(cmd, sizeof cmd, "rm -rf '%s/new' && '%s' report --output '%s/new/tables' '%s' > /dev/null 2>&1", root,
           argv[1], root, root);
  st = system(cmd);
  CHECK(st == 0);
  snprintf(pm, sizeof pm, "%s/new/tables/table5.csv", root);
  CHECK(csv_row(pm, "mud,30,", v, 11));
  CHECK_NEAR(v[2], 0.6, 1e-9);
  /* runs.csv: the record of the runs read. Given back alone it stands for the run files (the
   * same tables, %.17g round trip); given after the directory its rows are the same tasks
   * again: counted once. */
  char prun[2100], pcopy[2100];
  snprintf(prun, sizeof prun, "%s/runs.csv", root);
  char *rec = slurp(prun);
  CHECK(rec != NULL);
  int rows = 0;
  for (const char *q = rec; q && (q = strchr(q, '\n')); q++)
    rows++;
  CHECK_NEAR(rows, 8, 0); /* header + the 7 finished growth runs */
  CHECK(rec && strstr(rec, "/mud-d30m-s1,mud,30,1,1,") && strstr(rec, ",0123abc-test,")); /* the source revision */
  free(rec);
  snprintf(cmd, sizeof cmd, "mkdir -p '%s/rec' && cp '%s' '%s/rec/runs.csv' && '%s' report '%s/rec/runs.csv' > /dev/null 2>&1",
           root, prun, root, argv[1], root);
  CHECK(system(cmd) == 0);
  /* default output: the csv's directory; the tables are those of the run files, byte for byte */
  static const char *const tables[3] = {"table5.csv", "table6.csv", "runs.csv"};
  for (int k = 0; k < 3; k++) {
    char pa[2100], pb[2100];
    snprintf(pa, sizeof pa, "%s/%s", root, tables[k]);
    snprintf(pb, sizeof pb, "%s/rec/%s", root, tables[k]);
    char *ta = slurp(pa), *tb = slurp(pb);
    CHECK(ta && tb && !strcmp(ta, tb));
    free(ta), free(tb);
  }
  snprintf(pcopy, sizeof pcopy, "%s/rec/table5.csv", root);
  CHECK(csv_row(pcopy, "alluvium-on-mud,30,", v, 11));
  CHECK_NEAR(v[3], sqrt(0.005), 1e-9);
  snprintf(pcopy, sizeof pcopy, "%s/rec/report.md", root);
  md = slurp(pcopy);
  CHECK(md != NULL);
  if (md) {
    CHECK(strstr(md, "7 finished growth runs read (7 of them rows of a runs.csv") != NULL);
    CHECK(row_ends(md, "mud-d30m-s1 (recorded) | mud | 30 | 1 | yes |", "| 0.18 | 12, 0.0031 |"));
    free(md);
  }
  snprintf(cmd, sizeof cmd, "'%s' report --output '%s/both' '%s' '%s/rec/runs.csv' > /dev/null 2>&1", argv[1], root,
           root, root);
  CHECK(system(cmd) == 0);
  snprintf(pcopy, sizeof pcopy, "%s/both/report.md", root);
  md = slurp(pcopy);
  CHECK(md != NULL);
  if (md) {
    CHECK(strstr(md, "7 finished growth runs read (0 of them rows of a runs.csv; 2 skipped: not finished or not "
                     "growth; 7 duplicates") != NULL);
    free(md);
  }
  snprintf(pcopy, sizeof pcopy, "%s/both/table5.csv", root);
  CHECK(csv_row(pcopy, "mud,30,", v, 11));
  CHECK_NEAR(v[0], 3, 0);
  /* a damaged runs.csv: refused with its line and column, nothing written */
  snprintf(cmd, sizeof cmd,
           "sed '3s/,[0-9a-f]*$/,xyz/' '%s/rec/runs.csv' > '%s/bad.csv' && '%s' report --output '%s/badout' "
           "'%s/bad.csv' > '%s/bad.txt' 2>&1",
           root, root, argv[1], root, root, root);
  st = system(cmd);
  CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 2);
  snprintf(pcopy, sizeof pcopy, "%s/bad.txt", root);
  md = slurp(pcopy);
  CHECK(md && strstr(md, "bad.csv:3: column case_hash is \"xyz\"") != NULL);
  free(md);
  struct stat sb;
  snprintf(pcopy, sizeof pcopy, "%s/badout", root);
  CHECK(stat(pcopy, &sb) != 0);
  snprintf(cmd, sizeof cmd, "head -1 '%s/rec/runs.csv' | cut -d, -f1-5 > '%s/bad2.csv' && '%s' report '%s/bad2.csv' "
           "> '%s/bad.txt' 2>&1", root, root, argv[1], root, root);
  st = system(cmd);
  CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 2);
  md = slurp(pcopy);
  free(md);
  snprintf(pcopy, sizeof pcopy, "%s/bad.txt", root);
  md = slurp(pcopy);
  CHECK(md && strstr(md, "bad2.csv:1: not a runs.csv of doline report") != NULL);
  free(md);
  /* usage errors */
  snprintf(cmd, sizeof cmd, "'%s' report > /dev/null 2>&1", argv[1]);
  st = system(cmd);
  CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 2);
  snprintf(cmd, sizeof cmd, "'%s' report '%s/nonexistent' > /dev/null 2>&1", argv[1], root);
  st = system(cmd);
  CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 2);
  return check_report("test_run_growth_report");
}
