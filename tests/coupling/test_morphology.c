/* De/Di of a Gaussian trough against its closed form; edge cases give clear errors. */
#include <string.h>

#include "check.h"
#include "doline/coupling.h"

int main(void)
{
  enum { N = 801 };
  double x[N], uy[N];
  const double A = 2.5, sig = 6.0, x0 = 3.0; /* m */
  for (int i = 0; i < N; i++) {
    x[i] = -100.0 + 0.25 * i;
    uy[i] = -A * exp(-(x[i] - x0) * (x[i] - x0) / (2 * sig * sig));
  }
  cpl_depression d;
  CHECK(cpl_depression_measure(x, uy, N, 0.05, &d) == DOLINE_OK);
  /* Gaussian: subsidence > f A where |x - x0| < sig z, z = sqrt(2 ln(1/f)). Linear
   * interpolation moves each crossing by at most u'' h^2 / (8 u') = (z^2 - 1) h^2 / (8 sig z)
   * = 2.65e-3 m on this 0.25 m grid, so Di is within 5.3e-3 m. */
  const double Di = 2 * sig * sqrt(2 * log(20.0));
  CHECK_NEAR(d.De, A, 1e-12);
  CHECK_NEAR(d.Di, Di, 5.3e-3);
  CHECK_NEAR(d.x_deepest, x0, 1e-12);
  CHECK_NEAR(0.5 * (d.x_left + d.x_right), x0, 2.7e-3);
  printf("De/Di = %.4f (closed form %.4f)\n", d.De / d.Di, A / Di);
  /* Heave only: no depression. */
  for (int i = 0; i < N; i++) uy[i] = 0.01;
  CHECK(cpl_depression_measure(x, uy, N, 0.05, &d) == DOLINE_OK);
  CHECK(d.De == 0 && d.Di == 0);
  /* A trough wider than the profile cannot be measured. */
  for (int i = 0; i < N; i++) uy[i] = -A * exp(-x[i] * x[i] / (2 * 80.0 * 80.0));
  CHECK(cpl_depression_measure(x, uy, N, 0.05, &d) == DOLINE_ERANGE);
  CHECK(strstr(doline_errmsg(), "extend the profile") != NULL);
  CHECK(cpl_depression_measure(x, uy, N, 1.5, &d) == DOLINE_ERANGE);
  /* A NaN sample (a deleted surface particle) is refused, not read as "no subsidence"
   * (uy[0]) or as a NaN edge (next to the deepest point) */
  for (int i = 0; i < N; i++) uy[i] = -A * exp(-(x[i] - x0) * (x[i] - x0) / (2 * sig * sig));
  uy[0] = NAN;
  CHECK(cpl_depression_measure(x, uy, N, 0.05, &d) == DOLINE_EINVAL);
  CHECK(strstr(doline_errmsg(), "not finite") != NULL);
  return check_report("test_cpl_morphology");
}
