/* doline run, mode hybrid, end to end through the program (issue 7, DESIGN.md section 5):
 *  0. the built-in default case, cases/quickstart.ini (growth; 2 rounds here instead of 4): ok, the
 *     pictures and the stitched profiles of the rounds written, the guard quiet, the switch
 *     check and the edge jump as below;
 *  1. the same patch (40 m x 30 m of Table B1 disks in the 400 m x 400 m far field) with a 3 m
 *     cavity 12 m deep by method M1, one thread so the run is reproducible:
 *     - equilibrium at the switch: after 8000 coupled steps without a void the stitched surface
 *       has moved less than 1 % of the benchmark's peak subsidence (0.074 mm, Table 1; measured
 *       2.8e-9 m, 3.9e-7 m when the patch was switched at the settling's ratio 1e-6) and less
 *       than 1 % of this run's own peak |Uy| (0.24 mm); the patch reached the switch's solve
 *       ratio 1e-8 in its walls first and its walls then carried its weight to 1.7e-7 of it;
 *     - the stitched profile is continuous across the patch edge: the library's edge jump
 *       (DEM and BEM evaluated at the edge) below 5 % of the peak (measured 0.03 %), and no step
 *       between neighbouring 1 m samples next to the edge larger than 5 % of the peak;
 *     - against the single-domain BEM of the same far-field constants (the same case run as
 *       mode = bem; the removed weight lifts the box, DESIGN.md section 8): outside the patch,
 *       where only the far field answers the interface motion, |dUy| and |dUx| below 10 % of the
 *       BEM peak |Uy| (measured 6.6 % and 6.0 %); inside the patch below 35 % (measured 24 %:
 *       the disks near the surface are softer than the one far-field constant, paper Fig. 7c,
 *       so the trough over the cavity is deeper; the coupling itself is within 7.7 % on the
 *       lattice with exact constants, tests/hybrid and bench/RESULTS.md "Hybrid");
 *     - the guard saw nothing (no band break, band strain below 1e-3).
 *  2. damage forced into the band: a 30 m x 20 m patch whose lower part (below 10 m, holding
 *     the band's bottom) has 20 kPa bonds, a 3 m cavity 11 m deep:
 *     - stop_on_band_damage = true: exit 1, status failed, the message names the band and the
 *       key, the warning is in the run file (/warning, /hybrid guard) and in the log;
 *     - stop_on_band_damage = false (step cap 20 000): exit 0, the warning in /hybrid and the log.
 *   test_run_hybrid DOLINE_BIN WORKDIR */
#include "run_test.h"

#include <math.h>

/* A string attribute of /hybrid (malloc'ed; NULL on error). */
static char *hy_attr(const char *file, const char *name)
{
  doline_h5 *h = NULL;
  char *v = NULL;
  if (doline_h5_open(file, 0, &h) || doline_h5_get_attr(h, "/hybrid", name, &v))
    fprintf(stderr, "hy_attr %s /hybrid %s: %s\n", file, name, doline_errmsg());
  doline_h5_close(h);
  return v;
}

static double hy_num(const char *file, const char *name)
{
  char *v = hy_attr(file, name);
  double d = v ? atof(v) : NAN;
  printf("  /hybrid %s = %s\n", name, v ? v : "(missing)");
  free(v);
  return d;
}

static const char *guard_case =
    "[case]\nname = guard\nmode = hybrid\nseed = 1\nthreads = 1\n\n"
    "[material.b1]\ndensity = 2500 kg/m^3\ncontact_modulus = 5 GPa\nbond_modulus = 5 GPa\n"
    "tensile_strength = 1000 MPa\ncohesion = 1000 MPa\nfriction_angle = 30 deg\n"
    "bem_modulus = 3.5 GPa\nbem_poisson = 0.2\nbulk_density = 2030 kg/m^3\nk0 = 0.88\n\n"
    "[material.weak]\ndensity = 2500 kg/m^3\ncontact_modulus = 5 GPa\nbond_modulus = 5 GPa\n"
    "tensile_strength = 20 kPa\ncohesion = 20 kPa\nfriction_angle = 30 deg\n"
    "bem_modulus = 3.5 GPa\nbem_poisson = 0.2\nbulk_density = 2030 kg/m^3\nk0 = 0.88\n\n"
    "[layer.top]\nmaterial = b1\ntop = 0 m\nbottom = 10 m\n\n"
    "[layer.rest]\nmaterial = weak\ntop = 10 m\nbottom = 400 m\n\n"
    "[patch]\nwidth = 30 m\ndepth = 20 m\nband_width = 2 m\n\n"
    "[bem]\nelement_size = 1 m\n\n"
    "[void]\nmethod = M1\nshape = circle\ndepth = 11 m\nradius = 3 m\n\n"
    "[equilibrium]\nround_max_steps = 40000\n\n"
    "[output]\nprofile_spacing = 1 m\n";

int main(int argc, char **argv)
{
  if (argc < 3)
    return 2;
  const char *bin = argv[1], *work = argv[2], *src = getenv("DOLINE_SOURCE_DIR");
  if (!src) {
    fprintf(stderr, "DOLINE_SOURCE_DIR is not set\n");
    return 2;
  }
  char qs[2048], file[2300], bfile[2300], path[2300];
  snprintf(qs, sizeof qs, "%s/cases/quickstart.ini", src);
  CHECK(sh("rm -rf '%s' && mkdir -p '%s'", work, work) == 0);

  /* ---- 0. the quick start (growth), two rounds: `doline run` without a case runs the built-in
   * copy of cases/quickstart.ini ---- */
  CHECK(sh("cd '%s' && '%s' run --quiet --set case.threads=1 --set void.max_rounds=2", work, bin) == 0);
  CHECK(strstr(out_buf, "quickstart: ok") != NULL);
  snprintf(file, sizeof file, "%s/out/quickstart/run.h5", work);
  char *st = h5_attr(file, "status"), *ctext = h5_attr(file, "case"), *ftext = slurp(qs);
  CHECK(st && !strcmp(st, "ok"));
  /* the stored text is the built-in one with the two overrides applied */
  CHECK(ctext && ftext && strstr(ftext, "max_rounds = 4") && strstr(ctext, "max_rounds = 2") &&
        strstr(ctext, "name = quickstart\n") && strstr(ctext, "mode = hybrid\n") &&
        strstr(ctext, "width = 40 m\ndepth = 30 m\n"));
  free(st);
  free(ctext);
  free(ftext);
  CHECK(path_exists("%s/out/quickstart/pictures/round0002-displacement.png", work));
  CHECK(path_exists("%s/out/quickstart/run.log", work));
  {
    doline_h5 *h = NULL;
    CHECK(doline_h5_open(file, 0, &h) == DOLINE_OK);
    CHECK(h && doline_h5_exists(h, "/profiles/r0002") == 1);
    doline_h5_close(h);
    double motion = hy_num(file, "switch_surface_motion"), jump = hy_num(file, "edge_jump_rel");
    CHECK(motion >= 0 && motion < 7.4e-7);
    CHECK(jump >= 0 && jump < 0.05);
    char *g = hy_attr(file, "guard");
    CHECK(g && !strncmp(g, "ok", 2));
    free(g);
  }

  /* ---- 1. M1 in the quick start's patch, and the same case in mode bem ---- */
  const char *m1 = "--set void.method=M1 --set void.shape=circle --set void.depth=12m --set void.radius=3m";
  CHECK(sh("'%s' run --quiet --set case.threads=1 %s --output '%s/m1' '%s'", bin, m1, work, qs) == 0);
  CHECK(strstr(out_buf, "quickstart: ok") != NULL);
  CHECK(sh("'%s' run --quiet %s --set case.mode=bem --set case.name=quickstart-bem-same --output '%s/m1' '%s'", bin,
           m1, work, qs) == 0);
  snprintf(file, sizeof file, "%s/m1/quickstart/run.h5", work);
  snprintf(bfile, sizeof bfile, "%s/m1/quickstart-bem-same/run.h5", work);
  st = h5_attr(file, "status");
  CHECK(st && !strcmp(st, "ok"));
  free(st);
  size_t n = 0, n1 = 0, n2 = 0, nb = 0, nb1 = 0, nb2 = 0;
  double *x = h5_column(file, "/profile", "x", &n), *uy = h5_column(file, "/profile", "uy_dem", &n1),
         *ux = h5_column(file, "/profile", "ux_dem", &n2);
  double *bx = h5_column(bfile, "/profile", "x", &nb), *buy = h5_column(bfile, "/profile", "uy_bem", &nb1),
         *bux = h5_column(bfile, "/profile", "ux_bem", &nb2);
  CHECK(x && uy && ux && bx && buy && bux && n == 401 && n1 == n && n2 == n && nb == n && nb1 == n && nb2 == n);
  if (x && uy && ux && bx && buy && bux && n == 401 && n1 == n && n2 == n && nb == n && nb1 == n && nb2 == n) {
    const double half = 20.0; /* the quick start's patch is 40 m wide */
    double peak = 0, hpeak = 0, dnear = 0, dfar = 0, dxnear = 0, dxfar = 0, step = 0;
    for (size_t i = 0; i < n; i++) {
      CHECK(fabs(x[i] - bx[i]) < 1e-12);
      peak = fmax(peak, fabs(buy[i]));
      hpeak = fmax(hpeak, fabs(uy[i]));
    }
    for (size_t i = 0; i < n; i++) {
      double d = fabs(uy[i] - buy[i]), dx = fabs(ux[i] - bux[i]);
      if (fabs(x[i]) <= half) {
        dnear = fmax(dnear, d);
        dxnear = fmax(dxnear, dx);
      } else {
        dfar = fmax(dfar, d);
        dxfar = fmax(dxfar, dx);
      }
      /* neighbouring samples within 3 m of either patch edge */
      if (i > 0 && fabs(fabs(x[i]) - half) <= 3.0 && fabs(fabs(x[i - 1]) - half) <= 3.0)
        step = fmax(step, fabs(uy[i] - uy[i - 1]));
    }
    printf("BEM peak |Uy| %.4g mm, hybrid %.4g mm; patch max |dUy| %.1f %%, |dUx| %.1f %%; far field max |dUy| "
           "%.1f %%, |dUx| %.1f %%; largest 1 m step next to the edges %.2f %% (of the BEM peak)\n",
           1e3 * peak, 1e3 * hpeak, 100 * dnear / peak, 100 * dxnear / peak, 100 * dfar / peak, 100 * dxfar / peak,
           100 * step / peak);
    CHECK(peak > 1e-4); /* the case's removed weight lifts the box by ~0.2 mm */
    CHECK(dfar < 0.10 * peak);
    CHECK(dxfar < 0.10 * peak);
    CHECK(dnear < 0.35 * peak);
    CHECK(dxnear < 0.35 * peak);
    CHECK(step < 0.05 * hpeak);
    double motion = hy_num(file, "switch_surface_motion"), jump = hy_num(file, "edge_jump_rel");
    CHECK(motion >= 0 && motion < 7.4e-7);       /* 1 % of the benchmark's 0.074 mm */
    CHECK(motion < 0.01 * hpeak);
    CHECK(jump >= 0 && jump < 0.05);
    CHECK(hy_num(file, "band_breaks") == 0);
    CHECK(hy_num(file, "strain_events") == 0);
    CHECK(hy_num(file, "band_particles") > 100);
    CHECK(hy_num(file, "interface_nodes") > 50);
    double dt = hy_num(file, "dt_coupled"), dtd = hy_num(file, "dt_dem");
    CHECK(dt > 0 && dt <= dtd); /* the far-field stiffness shortens the step */
    CHECK(hy_num(file, "farfield_build_time") > 0);
    CHECK(hy_num(file, "wall_force_mismatch") < 1e-3);
    /* the patch is brought to the switch's solve ratio in its walls (run_hybrid.c SWITCH_RATIO):
     * the wall forces frozen as F_w then carry its weight, with no net excess for the soft far
     * field to answer (the benchmark patch at the settling's 1e-6: 4.4e-5 of its weight, 2.9 %
     * surface motion; at 1e-8: 6e-7 sideways, 5e-9 vertically, 0.03 %) */
    CHECK(hy_num(file, "switch_ratio_target") <= 1e-8);
    CHECK(hy_num(file, "switch_ratio_before") < 1.5e-8); /* measured after the wall-slide step */
    CHECK(hy_num(file, "switch_settle_steps") > 0);
    double wgt = hy_num(file, "patch_weight"), imx = hy_num(file, "switch_force_imbalance_x"),
           imy = hy_num(file, "switch_force_imbalance_y");
    CHECK(wgt > 0.9 * 2030 * 9.81 * 40 * 30 && wgt < 1.1 * 2030 * 9.81 * 40 * 30);
    CHECK(fabs(imx) < 5e-6 * wgt && fabs(imy) < 5e-6 * wgt);
    char *g = hy_attr(file, "guard");
    CHECK(g && !strncmp(g, "ok", 2));
    free(g);
  }
  free(x);
  free(uy);
  free(ux);
  free(bx);
  free(buy);
  free(bux);

  /* ---- 2. the guard ---- */
  char gcase[2300];
  snprintf(gcase, sizeof gcase, "%s/guard.ini", work);
  FILE *f = fopen(gcase, "w");
  CHECK(f != NULL);
  if (f) {
    fputs(guard_case, f);
    fclose(f);
  }
  int rc = sh("'%s' run --quiet --set patch.stop_on_band_damage=true --output '%s/stop' '%s'", bin, work, gcase);
  CHECK(rc == 1);
  CHECK(strstr(out_buf, "interface band") != NULL && strstr(out_buf, "stop_on_band_damage") != NULL);
  snprintf(file, sizeof file, "%s/stop/guard/run.h5", work);
  st = h5_attr(file, "status");
  char *msg = h5_attr(file, "message"), *warn = h5_attr(file, "warning"), *g = hy_attr(file, "guard");
  CHECK(st && !strcmp(st, "failed"));
  CHECK(msg && strstr(msg, "interface band") && strstr(msg, "stop_on_band_damage"));
  CHECK(warn && strstr(warn, "WARNING") && strstr(warn, "interface band"));
  CHECK(g && strstr(g, "WARNING"));
  CHECK(hy_num(file, "band_breaks") + hy_num(file, "strain_events") >= 1);
  CHECK(hy_num(file, "patch_breaks") >= hy_num(file, "band_breaks"));
  if (hy_num(file, "band_breaks") > 0)
    CHECK(g && strstr(g, "% of the patch's"));
  free(st);
  free(msg);
  free(warn);
  free(g);
  snprintf(path, sizeof path, "%s/stop/guard/run.log", work);
  char *log = slurp(path);
  CHECK(log && strstr(log, "warn") && strstr(log, "inside the interface band"));
  free(log);

  rc = sh("'%s' run --quiet --set equilibrium.round_max_steps=20000 --output '%s/warn' '%s'", bin, work, gcase);
  CHECK(rc == 0);
  snprintf(file, sizeof file, "%s/warn/guard/run.h5", work);
  st = h5_attr(file, "status");
  g = hy_attr(file, "guard");
  CHECK(st && !strcmp(st, "ok"));
  CHECK(g && strstr(g, "WARNING"));
  CHECK(hy_num(file, "band_breaks") >= 1);
  free(st);
  free(g);
  snprintf(path, sizeof path, "%s/warn/guard/run.log", work);
  log = slurp(path);
  CHECK(log && strstr(log, "inside the interface band"));
  free(log);
  return check_report("test_run_hybrid");
}
