/* bem-bench end to end: the CSV has the documented columns, the box BEM reproduces the
 * reference numbers of DESIGN.md section 8 (an independent constant-element BEM converged to
 * about 0.3 %), Kirsch its closed form, and the differences telescope to the profile ends. */
#include "run_prog.h"

#include "check.h"
#include "doline/bem_analytic.h"

#define MAXN 1024

static const char *header =
    "x,ux_bem,uy_bem,ux_kirsch,uy_kirsch,ux_mindlin,uy_mindlin,"
    "dux_bem,duy_bem,dux_kirsch,duy_kirsch,dux_mindlin,duy_mindlin";

/* Reads the CSV into rows of 13 columns; returns the number of rows (-1 on a bad header). */
static int read_csv(const char *path, double rows[][13])
{
  FILE *f = fopen(path, "r");
  if (!f)
    return -1;
  char line[4096];
  int n = -1;
  if (fgets(line, sizeof line, f) && strncmp(line, header, strlen(header)) == 0 &&
      (line[strlen(header)] == '\n')) {
    n = 0;
    while (n < MAXN && fgets(line, sizeof line, f)) {
      char *p = line;
      for (int k = 0; k < 13; k++) {
        rows[n][k] = strtod(p, &p);
        if (*p == ',')
          p++;
      }
      n++;
    }
  }
  fclose(f);
  return n;
}

static int row_at(double rows[][13], int n, double x)
{
  for (int i = 0; i < n; i++)
    if (fabs(rows[i][0] - x) < 1e-9)
      return i;
  return 0;
}

static double rows[MAXN][13];

int main(int argc, char **argv)
{
  if (argc < 3)
    return 2;
  const char *prog = argv[1], *dir = argv[2];
  char cmd[2048], out[16384], csv[1024];
  snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
  CHECK(system(cmd) == 0);

  /* Defaults: box 400 m x 400 m, gravity loading, profile -200..200 m every 1 m. */
  snprintf(cmd, sizeof cmd, "cd '%s' && '%s' --csv box.csv --png box.png", dir, prog);
  CHECK(run_prog(cmd, out, sizeof out) == 0);
  printf("%s", out);
  snprintf(csv, sizeof csv, "%s/box.csv", dir);
  int n = read_csv(csv, rows);
  CHECK(n == 401);
  if (n != 401)
    return check_report("test_bem_bench");
  /* DESIGN.md section 8 (gravity): Uy(0) = -0.074, Uy(55) = +0.167, Ux(20) = -0.079,
   * Uy(150) = +0.054 mm. The reference is itself good to ~0.3 %, and it is quoted to 2-3
   * digits: 2 % of each value (3 % for the small far-field uplift) covers both. */
  CHECK_REL(rows[row_at(rows, n, 0)][2], -0.074e-3, 0.02);
  CHECK_REL(rows[row_at(rows, n, 55)][2], 0.167e-3, 0.02);
  CHECK_REL(rows[row_at(rows, n, 20)][1], -0.079e-3, 0.02);
  CHECK_REL(rows[row_at(rows, n, 150)][2], 0.054e-3, 0.03);
  /* Kirsch full plane: Uy(0) = -0.218 mm (section 8), closed form to 4 digits. */
  CHECK_REL(rows[row_at(rows, n, 0)][4], -0.21838e-3, 1e-3);
  /* Symmetry of the problem: Uy even, Ux odd in x, to the solver's round-off. */
  double asym = 0;
  for (int i = 0; i < n; i++)
    asym = fmax(asym, fabs(rows[i][2] - rows[n - 1 - i][2]) + fabs(rows[i][1] + rows[n - 1 - i][1]));
  CHECK_NEAR(asym, 0.0, 1e-3 * 0.074e-3);
  /* Roller sides: Ux = 0 at x = +-200 m (to the BEM's accuracy, 1 % of the peak |Ux|). */
  CHECK_NEAR(rows[n - 1][1], 0.0, 0.01 * 0.084e-3);
  /* The differences are U(x + dx/2) - U(x - dx/2): for Kirsch they equal the library's own
   * difference helper at every interior sample (the end samples' mid-points are clamped to
   * the box and rescaled, see apps/bem-bench/main.c). */
  {
    bem_analytic_params ap;
    bem_analytic_params_default(&ap);
    double x[MAXN], dux[MAXN], duy[MAXN], err = 0;
    for (int i = 0; i < n; i++) x[i] = rows[i][0];
    CHECK(bem_analytic_kirsch_surface_diff(&ap, (size_t)n, x, 1.0, dux, duy) == 0);
    for (int i = 1; i + 1 < n; i++)
      err = fmax(err, fmax(fabs(dux[i] - rows[i][9]), fabs(duy[i] - rows[i][10])));
    CHECK_NEAR(err, 0.0, 1e-6 * 0.01e-3); /* CSV carries 11 significant digits */
  }

  /* Uniform loading (Kirsch's assumption) in the box: Uy(0) = -0.488 mm (section 8). */
  snprintf(cmd, sizeof cmd, "cd '%s' && '%s' --load uniform --csv uniform.csv --png ''", dir, prog);
  CHECK(run_prog(cmd, out, sizeof out) == 0);
  snprintf(csv, sizeof csv, "%s/uniform.csv", dir);
  n = read_csv(csv, rows);
  CHECK(n == 401);
  if (n == 401)
    CHECK_REL(rows[row_at(rows, n, 0)][2], -0.488e-3, 0.02);

  /* Half plane: the BEM and Verruijt-Booker with the same fixed point (d = 4h) agree within
   * 2 % of the peak subsidence at every sample (issue 3, item 4). */
  snprintf(cmd, sizeof cmd, "cd '%s' && '%s' --mode halfplane --csv half.csv --png ''", dir, prog);
  CHECK(run_prog(cmd, out, sizeof out) == 0);
  snprintf(csv, sizeof csv, "%s/half.csv", dir);
  n = read_csv(csv, rows);
  CHECK(n == 401);
  double peak = 0, dmax = 0;
  for (int i = 0; i < n; i++) peak = fmax(peak, -rows[i][6]);
  for (int i = 0; i < n; i++)
    dmax = fmax(dmax, fmax(fabs(rows[i][2] - rows[i][6]), fabs(rows[i][1] - rows[i][5])));
  printf("half plane: max |BEM - Mindlin| = %.3f %% of the peak subsidence %.4f mm\n", 100 * dmax / peak, 1e3 * peak);
  CHECK_NEAR(dmax, 0.0, 0.02 * peak);

  /* The PNG is written (1200 x 900 RGB: the PNG header holds width and height). */
  snprintf(csv, sizeof csv, "%s/box.png", dir);
  FILE *f = fopen(csv, "rb");
  unsigned char h[24] = {0};
  CHECK(f && fread(h, 1, 24, f) == 24);
  if (f) fclose(f);
  CHECK(h[1] == 'P' && h[2] == 'N' && h[3] == 'G');
  CHECK(((h[16] << 24) | (h[17] << 16) | (h[18] << 8) | h[19]) == 1200);
  CHECK(((h[20] << 24) | (h[21] << 16) | (h[22] << 8) | h[23]) == 900);
  return check_report("test_bem_bench");
}
