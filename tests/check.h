/* Minimal assertion helpers for doline tests. Each CHECK prints file:line and the
 * values on failure and counts it; a test's main returns check_report(). */
#ifndef DOLINE_TEST_CHECK_H
#define DOLINE_TEST_CHECK_H

#include <math.h>
#include <stdio.h>

static int check_failures = 0;
static int check_count = 0;

#define CHECK(cond)                                                          \
  do {                                                                       \
    check_count++;                                                           \
    if (!(cond)) {                                                           \
      check_failures++;                                                      \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                        \
  } while (0)

/* |got - want| <= tol, printing both and the tolerance on failure. */
#define CHECK_NEAR(got, want, tol)                                             \
  do {                                                                         \
    double g_ = (got), w_ = (want), t_ = (tol);                                \
    check_count++;                                                             \
    if (!(fabs(g_ - w_) <= t_)) {                                              \
      check_failures++;                                                        \
      fprintf(stderr, "%s:%d: CHECK_NEAR failed: %s = %.12g, want %.12g +- %.3g (err %.3g)\n", \
              __FILE__, __LINE__, #got, g_, w_, t_, fabs(g_ - w_));            \
    }                                                                          \
  } while (0)

/* Relative: |got - want| <= rtol |want|. */
#define CHECK_REL(got, want, rtol)                                             \
  do {                                                                         \
    double g_ = (got), w_ = (want), r_ = (rtol);                               \
    check_count++;                                                             \
    if (!(fabs(g_ - w_) <= r_ * fabs(w_))) {                                   \
      check_failures++;                                                        \
      fprintf(stderr, "%s:%d: CHECK_REL failed: %s = %.12g, want %.12g, rel err %.3g > %.3g\n", \
              __FILE__, __LINE__, #got, g_, w_, fabs(g_ - w_) / fabs(w_), r_); \
    }                                                                          \
  } while (0)

static inline int check_report(const char *name)
{
  printf("%s: %d checks, %d failed\n", name, check_count, check_failures);
  return check_failures ? 1 : 0;
}

#endif
