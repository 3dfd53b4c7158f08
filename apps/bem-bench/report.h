/* Outputs of bem-bench: the profile table (CSV), the Fig. 5 picture (PNG), the summary. */
#ifndef BEM_BENCH_REPORT_H
#define BEM_BENCH_REPORT_H

#include <stddef.h>
#include <stdio.h>

#include "options.h"

enum { MODEL_BEM = 0, MODEL_KIRSCH, MODEL_MINDLIN, NMODELS };

/* Surface profiles of the three models at n samples x[i] (m): u[m][2i] = (ux, uy) and the
 * differences du[m][2i] = U(x + dx/2) - U(x - dx/2), all in m. */
typedef struct bench_profiles {
  size_t n;
  double *x;
  double *u[NMODELS], *du[NMODELS];
} bench_profiles;

int bench_write_csv(const char *path, const bench_profiles *pr);
int bench_write_png(const char *path, const bench_options *o, const bench_profiles *pr);
void bench_print_summary(FILE *f, const bench_options *o, const bench_profiles *pr);

#endif
