/* Calls one function of each installed doline library and prints the results. */
#include <stdio.h>

#include <doline/coupling.h>
#include <doline/io.h>

int main(void)
{
  printf("doline %s\n", doline_version());

  /* coupling: De/Di of a V-shaped trough 2 m deep; 5 % crossings at |x| = 9.5 m. */
  double x[21], uy[21];
  for (int i = 0; i < 21; i++) {
    x[i] = -20.0 + 2.0 * i;
    uy[i] = x[i] < -10 || x[i] > 10 ? 0.0 : -2.0 * (1.0 - (x[i] < 0 ? -x[i] : x[i]) / 10.0);
  }
  cpl_depression d;
  if (cpl_depression_measure(x, uy, 21, 0.05, &d) != DOLINE_OK) {
    fprintf(stderr, "consumer: %s\n", doline_errmsg());
    return 1;
  }
  printf("coupling: De %.3f m, Di %.3f m\n", d.De, d.Di);
  return d.De == 2.0 && d.Di > 18.99 && d.Di < 19.01 ? 0 : 1;
}
