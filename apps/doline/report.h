/* The runs `doline report` reads, and their record: runs.csv, one row per finished growth run,
 * every quantity the tables are made of. A runs.csv given back to `doline report` stands for
 * those runs without their run.h5 (results kept in the repository, cases/deadsea/results). */
#ifndef DOLINE_APP_REPORT_H
#define DOLINE_APP_REPORT_H

#include <stddef.h>

#define REPORT_NSTAGE 3 /* De/Di at 100, 160, 220 m^3 removed (Table 6) */

typedef struct rrun {
  char path[4096];    /* the run directory (as recorded, for a row of a runs.csv) */
  char name[128];     /* [case] name */
  double depth;       /* m, [void] depth */
  long long seed;
  int collapse;
  double td, td_kind, onset_volume, removed; /* -, 1 cav / 2 col, m^3, m^3 */
  double dedi[REPORT_NSTAGE];
  double vsub;        /* m^3 per m: subsidence area of the last round's surface profile, -int uy dx */
  long long band_breaks; /* mode hybrid: bond breaks in the interface band (-1: not hybrid) */
  double band_strain; /* mode hybrid: largest band strain (-) */
  double wall;        /* s, the run's wall time (NAN: not recorded) */
  char version[64];   /* doline version that made the run ("" unknown) */
  char revision[64];  /* its source revision (git describe; "" unknown: runs before it was kept) */
  char case_hash[17]; /* FNV-1a 64 of the case text, hex: tells two runs of one task apart */
  int recorded;       /* 1: from a runs.csv */
} rrun;

typedef struct runs {
  rrun *r;
  size_t n, cap;
  int skipped;    /* run files that are not finished growth runs */
  int duplicates; /* the same task (setup, depth, seed) met again: the first one kept */
} runs;

/* FNV-1a 64 of a text as 16 hex digits. */
void report_case_hash(const char *text, char out[17]);

/* Appends a run unless its task is already there (then counts a duplicate, and warns when the
 * two differ in case text). DOLINE_ENOMEM. */
int report_add_run(runs *rs, const rrun *r);

/* Writes runs.csv (temporary file, renamed). DOLINE_EIO; DOLINE_EINVAL for a path or name the
 * format cannot hold (a comma, quote or line break). */
int report_write_runs(const char *path, const runs *rs);

/* Adds the rows of a runs.csv. DOLINE_EIO, DOLINE_EPARSE with file:line and the column. */
int report_read_runs(const char *path, runs *rs);

#endif
