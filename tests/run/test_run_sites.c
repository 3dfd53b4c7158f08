/* [void] sites of `doline run` (mode dem, issue 5 item 1): the void at further sites of one
 * assembly, each from the state before the first void.
 * The coarse benchmark widened to 160 m so that three sites 20 m apart (x = 0, +20, -20 m) keep
 * their +-40 m near fields inside the box. What must hold:
 *  - site 1 is the run's own void: its profile is /profile's DEM row, bit for bit;
 *  - site 2 is the same excavation as a run of the stored assembly with [void] x = 20 m: the same
 *    state before the void (the snapshot), the same method and equilibrium, so its profile on the
 *    common samples equals that run's, bit for bit (one thread: the engine is deterministic); that
 *    run's default profile is the +-60 m the BEM box centred on its void covers;
 *  - the mean and standard deviation columns are those of the site columns;
 *  - site 1's near-field errors in /sites are the run's /comparison figures (the same rule);
 *  - every site deletes about the circle's share of particles (pi r^2 (1 - n) / (pi E[R^2])). */
#include "run_test.h"

#include <math.h>

static double *col(const char *file, const char *table, const char *name, size_t *n)
{
  double *d = h5_column(file, table, name, n);
  CHECK(d != NULL);
  return d;
}

int main(int argc, char **argv)
{
  if (argc < 3)
    return 2;
  const char *bin = argv[1], *work = argv[2], *src = getenv("DOLINE_SOURCE_DIR");
  if (!src)
    return 2;
  char casefile[4096], dir[4200], fa[4400], fb[4400];
  snprintf(casefile, sizeof casefile, "%s/cases/benchmark-cavity-coarse.ini", src);
  const char *common = "--set domain.width=160m --set output.profile_half_width=40m";
  CHECK(sh("rm -rf '%s' && mkdir -p '%s'", work, work) == 0);
  CHECK(sh("'%s' run --quiet --output '%s/a' %s --set void.sites=3 '%s'", bin, work, common, casefile) == 0);
  CHECK(strstr(out_buf, "benchmark-cavity-coarse: ok in") != NULL);
  snprintf(dir, sizeof dir, "%s/a/benchmark-cavity-coarse", work);
  CHECK(path_exists("%s/sites.csv", dir) && path_exists("%s/sites.png", dir));
  CHECK(strstr(out_buf, "sites.csv, sites.png") != NULL); /* the run's "wrote DIR: ..." line */
  snprintf(fa, sizeof fa, "%s/run.h5", dir);
  char *log = NULL;
  {
    char p[4400];
    snprintf(p, sizeof p, "%s/run.log", dir);
    log = slurp(p);
  }
  CHECK(log && strstr(log, "site 2 at x = 20 m:") && strstr(log, "site 3 at x = -20 m:"));
  CHECK(log && strstr(log, "mean over the 3 sites, 20 m apart: near field vs bem2d Uy"));
  free(log);
  /* the default profile of an off-centre void: as far as the BEM box centred on it reaches (+-60 m) */
  /* (and [output] hole_test = off: no /hole, which the small box has by default) */
  CHECK(sh("'%s' run --quiet --output '%s/b' --set domain.width=160m --set void.x=20m --set output.hole_test=off --set case.assembly='%s' '%s'",
           bin, work, dir, casefile) == 0);
  snprintf(fb, sizeof fb, "%s/b/benchmark-cavity-coarse/run.h5", work);
  {
    char p[4400];
    snprintf(p, sizeof p, "%s/b/benchmark-cavity-coarse/run.log", work);
    char *lb = slurp(p);
    CHECK(lb && strstr(lb, "the hole test is skipped ([output] hole_test = off)") && !strstr(lb, "hole test ("));
    free(lb);
    snprintf(p, sizeof p, "%s/run.log", dir);
    lb = slurp(p);
    CHECK(lb && strstr(lb, "hole test (")); /* auto: the coarse box has it */
    free(lb);
  }

  size_t n = 0, nb = 0, k = 0;
  double *x = col(fa, "/sites_profile", "x", &n);
  double *px = col(fa, "/profile", "x", &k);
  double *bx = col(fb, "/profile", "x", &nb);
  CHECK(n > 0 && k == n);
  int same_site1 = 1, same_site2 = 1, ncommon = 0, stats = 1;
  for (int c = 0; c < 2; c++) {
    char name[32];
    size_t m = 0;
    snprintf(name, sizeof name, "u%c_dem", c ? 'y' : 'x');
    double *main_u = col(fa, "/profile", name, &m);
    double *b_u = col(fb, "/profile", name, &m);
    snprintf(name, sizeof name, "u%c_site1", c ? 'y' : 'x');
    double *s1 = col(fa, "/sites_profile", name, &m);
    snprintf(name, sizeof name, "u%c_site2", c ? 'y' : 'x');
    double *s2 = col(fa, "/sites_profile", name, &m);
    snprintf(name, sizeof name, "u%c_site3", c ? 'y' : 'x');
    double *s3 = col(fa, "/sites_profile", name, &m);
    snprintf(name, sizeof name, "u%c_mean", c ? 'y' : 'x');
    double *mean = col(fa, "/sites_profile", name, &m);
    snprintf(name, sizeof name, "u%c_sd", c ? 'y' : 'x');
    double *sd = col(fa, "/sites_profile", name, &m);
    if (!main_u || !b_u || !s1 || !s2 || !s3 || !mean || !sd || !x || !px || !bx)
      return check_report("test_run_sites");
    for (size_t i = 0; i < n; i++) {
      same_site1 &= same_bits(s1[i], main_u[i]) && fabs(x[i] - px[i]) < 1e-9;
      /* the run at x = 20 m samples absolute x; site 2 samples 20 m + x */
      for (size_t j = 0; j < nb; j++)
        if (fabs(bx[j] - (x[i] + 20.0)) < 1e-9) {
          same_site2 &= same_bits(s2[i], b_u[j]);
          ncommon += c == 0;
        }
      double a = (s1[i] + s2[i] + s3[i]) / 3.0;
      double q = sqrt(((s1[i] - a) * (s1[i] - a) + (s2[i] - a) * (s2[i] - a) + (s3[i] - a) * (s3[i] - a)) / 2.0);
      stats &= fabs(mean[i] - a) <= 1e-15 + 1e-12 * fabs(a) && fabs(sd[i] - q) <= 1e-15 + 1e-9 * q;
    }
    free(main_u), free(b_u), free(s1), free(s2), free(s3), free(mean), free(sd);
  }
  /* samples -40..40 about x = 20 m; the run at 20 m samples -60..60 absolute: -20..60 in common */
  printf("site 1 = the run's profile: %d; site 2 = the run at x = 20 m on %d common samples: %d; mean, s.d.: %d\n",
         same_site1, ncommon, same_site2, stats);
  CHECK(same_site1);
  CHECK(ncommon == 81);
  CHECK(same_site2);
  CHECK(stats);

  /* site 1's errors = the run's comparison (bemsec is row 4 of /comparison) */
  size_t m = 0;
  double *sx = col(fa, "/sites", "x", &m);
  double *del = col(fa, "/sites", "deleted", &m);
  double *ruy = col(fa, "/sites", "rel_uy_bemsec", &m);
  double *rux = col(fa, "/sites", "rel_ux_bemsec", &m);
  double *cuy = col(fa, "/comparison", "rel_uy", &k);
  double *cux = col(fa, "/comparison", "rel_ux", &k);
  CHECK(m == 3 && k == 5);
  if (sx && del && ruy && rux && cuy && cux && m == 3 && k == 5) {
    CHECK(sx[0] == 0.0 && sx[1] == 20.0 && sx[2] == -20.0);
    CHECK(fabs(ruy[0] - cuy[4]) <= 1e-12 * cuy[4] && fabs(rux[0] - cux[4]) <= 1e-12 * cux[4]);
    /* pi 5^2 (1 - 0.2) / (pi 0.653) = 30.6 particles expected (radii 0.6-1 m); the coarse box's
     * porosity scatters by 0.02 and the circle's edge by a particle either way */
    for (int i = 0; i < 3; i++) {
      printf("site %d at x = %g m: %g particles deleted, near field vs bemsec Uy %.3f Ux %.3f\n", i + 1, sx[i], del[i],
             ruy[i], rux[i]);
      CHECK(del[i] >= 24 && del[i] <= 38);
    }
  }
  free(sx), free(del), free(ruy), free(rux), free(cuy), free(cux), free(x), free(px), free(bx);
  return check_report("test_run_sites");
}
