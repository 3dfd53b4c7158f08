/* Depression depth and diameter (De, Di) of a surface profile. */
#include <math.h>

#include "doline/coupling.h"

int cpl_depression_measure(const double *x, const double *uy, size_t n, double threshold_frac,
                           cpl_depression *out)
{
  if (!x || !uy || !out || n < 3)
    return doline_error(DOLINE_EINVAL, "cpl_depression_measure: need a profile of at least 3 points");
  if (!(threshold_frac > 0 && threshold_frac < 1))
    return doline_error(DOLINE_ERANGE, "cpl_depression_measure: threshold fraction %g must be in (0, 1)",
                        threshold_frac);
  for (size_t i = 0; i < n; i++)
    if (!isfinite(x[i]) || !isfinite(uy[i]))
      return doline_error(DOLINE_EINVAL, "cpl_depression_measure: sample %zu (x %g m, uy %g m) is not "
                          "finite; leave such samples out", i, x[i], uy[i]);
  size_t k = 0;
  for (size_t i = 1; i < n; i++) {
    if (!(x[i] > x[i - 1]))
      return doline_error(DOLINE_EINVAL, "cpl_depression_measure: x must ascend (x[%zu] = %g after %g)",
                          i, x[i], x[i - 1]);
    if (uy[i] < uy[k])
      k = i;
  }
  *out = (cpl_depression){0, 0, x[k], x[k], x[k]};
  double De = -uy[k];
  if (!(De > 0))
    return DOLINE_OK;
  double level = -threshold_frac * De; /* uy below this is inside the depression */
  size_t l = k, r = k;
  while (l > 0 && uy[l - 1] < level) l--;
  while (r + 1 < n && uy[r + 1] < level) r++;
  if (l == 0 || r == n - 1)
    return doline_error(DOLINE_ERANGE,
                        "cpl_depression_measure: the depression reaches the end of the profile "
                        "[%g, %g] m at %g %% of De = %g m; extend the profile", x[0], x[n - 1],
                        100 * threshold_frac, De);
  /* Crossings between l-1 and l, and between r and r+1. */
  double xl = x[l - 1] + (level - uy[l - 1]) * (x[l] - x[l - 1]) / (uy[l] - uy[l - 1]);
  double xr = x[r] + (level - uy[r]) * (x[r + 1] - x[r]) / (uy[r + 1] - uy[r]);
  *out = (cpl_depression){De, xr - xl, x[k], xl, xr};
  return DOLINE_OK;
}
