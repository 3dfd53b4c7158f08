/* Command-line options of bem-bench. */
#ifndef BEM_BENCH_OPTIONS_H
#define BEM_BENCH_OPTIONS_H

#include "doline/bem.h"

typedef struct bench_options {
  bem_benchmark_params p; /* model: the paper's benchmark by default */
  bem_mode mode;
  bem_loading load;
  double xmax, dx;        /* m: the profile samples x = -xmax, -xmax + dx, ..., xmax */
  const char *csv, *png;  /* output paths; NULL: not written */
} bench_options;

/* Fills o from argv. Returns 0 to run, 1 when help was printed, 2 on a bad argument (the
 * message is printed to stderr). */
int bench_parse(int argc, char **argv, bench_options *o);

#endif
