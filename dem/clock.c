#define _POSIX_C_SOURCE 200809L /* clock_gettime in strict C11 */
#include <time.h>

#include "clock.h"

double dem_clock_seconds(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
