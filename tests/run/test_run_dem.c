/* doline run mode dem end to end (issue 5): cases/benchmark-cavity-coarse.ini through the real
 * binary: generate, settle, bond, M1, equilibrium, the profile, the measured bulk properties and
 * the BEM box run with them. Asserts the files and the run file's contents, and the physics:
 *   - the removed particles' weight against the weight of the bulk circle the BEM removes
 *     (both from measured quantities: the cavity's own particles vs the circles' porosity);
 *   - the assembly's measured porosity, K0 and bulk density against what the generation
 *     reports and what a bonded granular column under gravity can give;
 *   - the DEM surface profile against the BEM with the measured constants: Uy above the
 *     cavity, the near-field max |DEM - BEM| of Uy, the sign pattern of Ux (the surface moves
 *     towards the cavity), the far field at rest;
 *   - the diagnostics that split the DEM-BEM difference (issue 5 item 1, run_void_int.h): the
 *     released forces' resultant is the deleted weight (equilibrium of the deleted set), the
 *     frame test's C22 and C66 against the oedometric M and E/(2(1 + nu)), the hole test's
 *     restored void (an elastic response) and its weight mode against the BEM;
 *   - [case] assembly: a run from the stored box repeats the profile bitwise; a tighter
 *     round_ratio on it (the box's bonded_ratio kept) moves the profile by < 1 % of the peaks;
 *     mismatching cases are refused with nothing written.
 * Tolerances are from 5 seeds of this case (bench/RESULTS.md, "Full-DEM benchmark (doline run
 * mode dem)"), not from one run: see the comments at each check.
 *   test_run_dem DOLINE_BIN WORKDIR */
#include "run_test.h"

#include <fcntl.h>
#include <math.h>
#include <signal.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double col1(const char *file, const char *table, const char *name)
{
  size_t n = 0;
  double *d = h5_column(file, table, name, &n);
  double v = d && n >= 1 ? d[0] : NAN;
  free(d);
  return v;
}

static char *attr_of(const char *file, const char *obj, const char *name)
{
  doline_h5 *h = NULL;
  char *v = NULL;
  if (doline_h5_open(file, 0, &h) || doline_h5_get_attr(h, obj, name, &v))
    fprintf(stderr, "attr %s %s %s: %s\n", file, obj, name, doline_errmsg());
  doline_h5_close(h);
  return v;
}

int main(int argc, char **argv)
{
  if (argc < 3)
    return 2;
  const char *bin = argv[1], *work = argv[2], *src = getenv("DOLINE_SOURCE_DIR");
  if (!src)
    return 2;
  char casefile[4096], dir[4200], file[4400];
  snprintf(casefile, sizeof casefile, "%s/cases/benchmark-cavity-coarse.ini", src);
  CHECK(sh("rm -rf '%s' && mkdir -p '%s'", work, work) == 0);
  CHECK(sh("'%s' run --quiet --output '%s' '%s'", bin, work, casefile) == 0);
  CHECK(strstr(out_buf, "benchmark-cavity-coarse: ok in") != NULL);
  snprintf(dir, sizeof dir, "%s/benchmark-cavity-coarse", work);
  CHECK(path_exists("%s/run.h5", dir) && path_exists("%s/run.log", dir));
  CHECK(path_exists("%s/profile.csv", dir) && path_exists("%s/profile.png", dir));
  snprintf(file, sizeof file, "%s/run.h5", dir);
  char *status = h5_attr(file, "status"), *mode = h5_attr(file, "mode");
  CHECK(status && !strcmp(status, "ok"));
  CHECK(mode && !strcmp(mode, "dem"));
  free(status);
  free(mode);

  /* The assembly: 80 m x 60 m at radii 0.6-1.0 m and porosity 0.2 is (1 - 0.2) 4800 /
   * (pi E[R^2] = pi 0.653) = 1871 particles; bonded, settled to a porosity a little below
   * the placement's (0.191 in every generation measured, bench/RESULTS.md). */
  double np = col1(file, "/assembly", "particles"), por_a = col1(file, "/assembly", "porosity");
  CHECK(np > 1700 && np < 2050);
  CHECK(por_a > 0.17 && por_a < 0.2);
  CHECK(col1(file, "/assembly", "bonds") > np); /* a connected bonded network: > 1 bond per particle */

  /* Bulk properties at the cavity depth: the circles' porosity agrees with the whole box's
   * (2 circles of ~120 particles: +-0.01); (1 - n) rho against -syy / (g h): the stress
   * carries the column's weight (the walls take a little of it by friction 0.01, the circles'
   * porosity scatters by 0.01; 5 seeds: within 4.2 %): 7 %. K0 of the settled, then bonded
   * disk column: 5 seeds 0.72-0.90. */
  double por = col1(file, "/bulk", "porosity"), rho = col1(file, "/bulk", "bulk_density");
  double rho_s = col1(file, "/bulk", "bulk_density_stress"), k0 = col1(file, "/bulk", "k0");
  double E2d = col1(file, "/bulk", "E2d"), nu2d = col1(file, "/bulk", "nu2d");
  double Eps = col1(file, "/bulk", "E_ps"), nups = col1(file, "/bulk", "nu_ps");
  double q = col1(file, "/bulk", "q"), dsyy = col1(file, "/bulk", "dsyy"), dsxx = col1(file, "/bulk", "dsxx");
  double eyy = col1(file, "/bulk", "eps_yy"), exx = col1(file, "/bulk", "eps_xx"), M = col1(file, "/bulk", "M");
  printf("bulk: porosity %.4f (box %.4f), rho %.1f / %.1f kg/m^3, K0 %.3f; oedometric step q %.4g Pa: dsyy %.4g Pa, "
         "eps_yy %.4g, eps_xx %.3g: M %.4g GPa, E2D %.3g GPa nu2D %.3f, plane strain %.3g GPa %.3f\n",
         por, por_a, rho, rho_s, k0, q, dsyy, eyy, exx, M / 1e9, E2d / 1e9, nu2d, Eps / 1e9, nups);
  CHECK_NEAR(por, por_a, 0.015);
  CHECK_REL(rho, 2500 * (1 - por), 1e-12);
  CHECK_REL(rho_s, rho, 0.07);
  CHECK(k0 > 0.5 && k0 < 1.0);
  /* The oedometric step: the load q on the surface reaches the cavity depth (vertical
   * equilibrium of the column, less the wall friction: 5 seeds 0.97-1.05 of q) and the walls
   * keep the sides (eps_xx below 5 % of eps_yy); the strain is the intended 1e-5 order. */
  CHECK_REL(-dsyy, q, 0.10);
  CHECK(fabs(exx) < 0.05 * fabs(eyy));
  CHECK(eyy < -3e-6 && eyy > -3e-5);
  CHECK_REL(M, dsyy / eyy, 1e-9);
  /* The plane-strain rule nu = nu2D/(1+nu2D), E = E2D(1-nu^2) (DESIGN.md 8) exactly, and
   * nu from the oedometric stress ratio dsxx/dsyy = nu/(1-nu); E of the order of the
   * contact and bond moduli (5 GPa): 5 seeds E_ps 4.68-4.76 GPa, nu 0.19-0.20. */
  CHECK_REL(nups, nu2d / (1 + nu2d), 1e-9);
  CHECK_REL(Eps, E2d * (1 - nups * nups), 1e-9);
  CHECK_REL(dsxx / dsyy, nups / (1 - nups), 1e-9);
  CHECK(Eps > 3.5e9 && Eps < 6e9);
  CHECK(nups > 0.1 && nups < 0.3);

  /* The void: the deleted particles' weight against the bulk circle the BEM removes; the
   * cavity's ~30 particles against the circles' porosity: 5 seeds -3 % to +7 %; 10 %. */
  double vol = col1(file, "/results", "removed_volume");
  double circle = M_PI * 25.0;
  printf("removed %.3f m^2 of particles, (1 - n) pi r^2 = %.3f m^2\n", vol, (1 - por) * circle);
  CHECK_REL(vol * 2500, rho * circle, 0.10);

  /* The profile: DEM and BEM columns, bem-bench's layout. */
  size_t n = 0, n2 = 0, n3 = 0;
  double *x = h5_column(file, "/profile", "x", &n);
  double *uyd = h5_column(file, "/profile", "uy_dem", &n2), *uxd = h5_column(file, "/profile", "ux_dem", &n3);
  size_t n4 = 0, n5 = 0;
  double *uyb = h5_column(file, "/profile", "uy_bem2d", &n4), *uxb = h5_column(file, "/profile", "ux_bem2d", &n5);
  CHECK(x && uyd && uxd && uyb && uxb && n == 81 && n2 == n && n3 == n && n4 == n && n5 == n);
  char path[4400];
  snprintf(path, sizeof path, "%s/profile.csv", dir);
  char *csv = slurp(path);
  static const char head[] = "x,ux_dem,uy_dem,ux_bem2d,uy_bem2d,ux_bemps,uy_bemps,ux_kirsch,uy_kirsch,ux_mindlin,uy_mindlin,"
                             "ux_bemwall,uy_bemwall,ux_bemload,uy_bemload,ux_bemsec,uy_bemsec,dux_dem,duy_dem";
  CHECK(csv && !strncmp(csv, head, sizeof head - 1));
  free(csv);
  if (x && uyd && uxd && uyb && uxb && n == 81) {
    double peak = 0, dmax = 0, lx = 0, rx = 0, far = 0;
    for (size_t i = 0; i < n; i++) {
      peak = fmax(peak, -uyb[i]);
      dmax = fmax(dmax, fabs(uyd[i] - uyb[i]));
      if (x[i] >= -20 && x[i] <= -5)
        lx += uxd[i];
      if (x[i] >= 5 && x[i] <= 20)
        rx += uxd[i];
      if (fabs(x[i]) >= 35)
        far = fmax(far, fabs(uyd[i]));
    }
    double uy_axis = col1(file, "/results", "uy_axis");
    printf("BEM peak subsidence %.4f mm, DEM Uy(0) %.4f mm, near-field max |dUy| %.4f mm (%.1f %%), far field |Uy| <= %.4f mm\n",
           1e3 * peak, 1e3 * uy_axis, 1e3 * dmax, 100 * dmax / peak, 1e3 * far);
    /* The magnitude: the BEM with the measured constants gives 0.15-0.20 mm for this case
     * (5 seeds). The DEM subsides MORE than the BEM with its own measured constants: 5 seeds
     * Uy(0) DEM / BEM peak 1.49-3.18 (mean 2.4), near-field max |DEM - BEM| 0.75-2.86 of the
     * BEM peak (bench/RESULTS.md; the 15 % is for the paper's fine box, not this
     * coarse one: 9 particle diameters of cover). These bounds guard that state (a sign or
     * factor error in either side breaks them); they are not the acceptance. Where
     * the factor comes from (the /comparison rows bemwall, bemload and /hole, 5 seeds): the
     * box's bottom condition 0.99, the DEM's own released load 0.54-1.75 (mean 1.08), the
     * medium DEM / bemload 1.7-4.0: the DEM lifts by the deleted weight as the BEM does
     * (0.94-1.13) but its hole closes 1.3-1.5 x as much under a smooth pull (linear, elastic),
     * and Uy is the small difference of the two. */
    CHECK(peak > 0.1e-3 && peak < 0.3e-3);
    CHECK(uy_axis < 0);
    CHECK(-uy_axis >= 1.0 * peak && -uy_axis <= 3.5 * peak);
    CHECK(dmax <= 3.0 * peak);
    /* The surface moves towards the cavity: Ux > 0 on the left, < 0 on the right. */
    CHECK(lx > 0 && rx < 0);
    /* Far from the cavity the surface moves little: 5 seeds |Uy| at |x| >= 35 m below 0.25 of
     * the DEM's own subsidence above the cavity. */
    CHECK(far < 0.25 * -uy_axis);
  }
  free(x), free(uyd), free(uxd), free(uyb), free(uxb);

  /* /comparison (five rows: the 2-D pair, the plane-strain pair, the roller bottom, the DEM's
   * own load, the secant constants at the cavity's strain) and the attributes. */
  size_t nc = 0;
  double *rel = h5_column(file, "/comparison", "rel_uy", &nc);
  CHECK(rel && nc == 5);
  free(rel);
  /* The secant tensor at the cavity's wall strain: a larger strain than the small-strain frame
   * test's 1e-5, and a network no stiffer there (contacts open and slide, none close: the 400 m
   * box's E_ps falls by ~20 % from 1e-5 to 3e-4). */
  {
    double es = col1(file, "/frame_secant", "strain"), Es = col1(file, "/frame_secant", "E_ps");
    double E0 = col1(file, "/frame", "E_ps");
    printf("frame test: E_ps %.4g GPa at 1e-5, %.4g GPa at the cavity's wall strain %.3g\n", E0 / 1e9, Es / 1e9, es);
    CHECK(es > 1e-5 && es < 5e-3);
    CHECK(Es > 0 && Es <= 1.01 * E0);
  }

  /* The released load: the deleted particles were in equilibrium, so their forces on the
   * others add up to their weight, downwards (the pre-void solve ratio is 1e-6: 1e-3). The
   * contact points lie around the zone's radius (5 seeds 4.75-5.33 m). */
  double rfx = col1(file, "/released", "Fx"), rfy = col1(file, "/released", "Fy");
  double rw = col1(file, "/released", "weight"), rload = col1(file, "/released", "r_load");
  printf("released: resultant (%.4g, %.4g) N/m, deleted weight %.4g N/m, contact points at %.3f m\n", rfx, rfy, rw, rload);
  CHECK(rw > 0 && fabs(rfy + rw) < 1e-3 * rw && fabs(rfx) < 1e-3 * rw);
  CHECK(rload > 4.0 && rload < 6.0);

  /* The frame test: the same assembly's vertical constrained modulus as the oedometric step
   * (5 seeds C22/M 0.99-1.07: 10 %) and its shear modulus C66 against the E/(2(1 + nu)) that
   * isotropy gives the oedometric pair (5 seeds 0.94-1.09: 15 %). */
  double c22 = col1(file, "/frame", "C22"), c66 = col1(file, "/frame", "C66");
  printf("frame test: C22 %.4g GPa (M %.4g), C66 %.4g GPa (E/(2(1+nu)) %.4g)\n", c22 / 1e9, M / 1e9, c66 / 1e9,
         Eps / (2 * (1 + nups)) / 1e9);
  CHECK_REL(c22, M, 0.10);
  CHECK_REL(c66, Eps / (2 * (1 + nups)), 0.15);

  /* The hole test: the released forces put back undo the void (5 seeds 0.93-0.99 of its Uy:
   * the void's response is elastic), and the DEM lifts by the deleted weight as the BEM does
   * (5 seeds 0.94-1.13). */
  size_t nh = 0;
  double *hr = h5_column(file, "/hole", "ratio", &nh);
  CHECK(hr && nh == 5);
  if (hr && nh == 5) {
    printf("hole test DEM/BEM: weight %.3f, pressure %.3f, restored %.3f, smooth %.3f, at the centres %.3f\n", hr[0],
           hr[1], hr[2], hr[3], hr[4]);
    CHECK(hr[2] > 0.85 && hr[2] < 1.05);
    CHECK(hr[0] > 0.8 && hr[0] < 1.3);
  }
  free(hr);
  char *better = attr_of(file, "/results", "better_moduli");
  CHECK(better && (strstr(better, "2-D") || strstr(better, "plane-strain")));
  free(better);
  snprintf(path, sizeof path, "%s/run.log", dir);
  char *log = slurp(path);
  CHECK(log && strstr(log, "near field |x| <= 40 m") && strstr(log, "stiffness test") && strstr(log, "done in"));
  /* the box's three walls become rollers after the settling (run_dem_attach), before the
   * reference: the BEM box's sides are frictionless */
  CHECK(log && strstr(log, "mode dem: 3 walls made frictionless"));
  free(log);

  /* [case] assembly: a new run from this run's stored box is this run again after its
   * generation (the same box, the same steps), so its profile is bitwise the first one's;
   * a case that differs in what makes the box is refused before anything is written. */
  char again[4400], csv1[4400], csv2[4500];
  snprintf(again, sizeof again, "%s/from-box", work);
  CHECK(sh("'%s' run --quiet --output '%s' --set case.assembly='%s' '%s'", bin, again, dir, casefile) == 0);
  snprintf(csv1, sizeof csv1, "%s/profile.csv", dir);
  snprintf(csv2, sizeof csv2, "%s/benchmark-cavity-coarse/profile.csv", again);
  size_t s1 = 0, s2 = 0;
  char *p1 = slurp_n(csv1, &s1), *p2 = slurp_n(csv2, &s2);
  CHECK(p1 && p2 && s1 == s2 && !memcmp(p1, p2, s1));
  free(p1);
  free(p2);
  char rpath[4500];
  snprintf(rpath, sizeof rpath, "%s/benchmark-cavity-coarse/run.log", again);
  log = slurp(rpath);
  CHECK(log && strstr(log, "assembly from ") && !strstr(log, "generating the DEM box"));
  free(log);
  snprintf(rpath, sizeof rpath, "%s/benchmark-cavity-coarse/run.h5", again);
  char *af = h5_attr(rpath, "assembly_from");
  CHECK(af && strstr(af, "checkpoint.ck"));
  free(af);
  /* A tighter void equilibrium on the same stored box: [equilibrium] bonded_ratio keeps the
   * box's own cycling (the case's round_ratio, 1e-6), round_ratio 1e-8 then governs the rest.
   * The void reaches the new ratio and the profile moves by what 1e-6 had left: 0.14 % (Uy) /
   * 0.11 % (Ux) of the peaks on this box, so 1 % bounds it (a different box, e.g. another seed,
   * differs by tens of %). Without bonded_ratio the tighter round_ratio is refused. */
  char tight[4400];
  snprintf(tight, sizeof tight, "%s/tight", work);
  CHECK(sh("'%s' run --quiet --output '%s' --set case.assembly='%s' --set equilibrium.round_ratio=1e-8 "
           "--set equilibrium.bonded_ratio=1e-6 '%s'",
           bin, tight, dir, casefile) == 0);
  snprintf(rpath, sizeof rpath, "%s/benchmark-cavity-coarse/run.log", tight);
  log = slurp(rpath);
  const char *lr = log ? strstr(log, "void M1: ") : NULL;
  lr = lr ? strstr(lr, "last ratio ") : NULL;
  double void_ratio = lr ? strtod(lr + strlen("last ratio "), NULL) : NAN;
  CHECK(void_ratio > 0 && void_ratio <= 1e-8);
  CHECK(log && strstr(log, "assembly from ") && !strstr(log, "generating the DEM box"));
  free(log);
  snprintf(rpath, sizeof rpath, "%s/benchmark-cavity-coarse/run.h5", tight);
  CHECK(col1(rpath, "/assembly", "bonded_ratio") == col1(file, "/assembly", "bonded_ratio"));
  {
    size_t na = 0, nb = 0, nx = 0, nd = 0;
    double *ya = h5_column(file, "/profile", "uy_dem", &na), *yb = h5_column(rpath, "/profile", "uy_dem", &nb);
    double *xa = h5_column(file, "/profile", "ux_dem", &nx), *xb = h5_column(rpath, "/profile", "ux_dem", &nd);
    CHECK(ya && yb && xa && xb && na == nb && nx == nd && na == nx && na > 0);
    double pky = 0, pkx = 0, dy = 0, dx = 0;
    for (size_t i = 0; ya && yb && xa && xb && na == nb && na == nx && nx == nd && i < na; i++) {
      pky = fmax(pky, fabs(ya[i]));
      pkx = fmax(pkx, fabs(xa[i]));
      dy = fmax(dy, fabs(ya[i] - yb[i]));
      dx = fmax(dx, fabs(xa[i] - xb[i]));
    }
    printf("round_ratio 1e-8 on the stored box: profile moved by %.3g %% (Uy) / %.3g %% (Ux) of the peaks\n",
           100 * dy / pky, 100 * dx / pkx);
    CHECK(pky > 0 && pkx > 0 && dy < 0.01 * pky && dx < 0.01 * pkx);
    free(ya), free(yb), free(xa), free(xb);
  }
  char refused[4400];
  snprintf(refused, sizeof refused, "%s/refused", work);
  CHECK(sh("'%s' run --quiet --output '%s' --set case.assembly='%s' --set equilibrium.round_ratio=1e-8 '%s'", bin,
           refused, dir, casefile) == 2);
  CHECK(strstr(out_buf, "[equilibrium] round_ratio: the bonded cycling would be 1e-08 here") != NULL &&
        strstr(out_buf, "allowed: bonded_ratio = 1e-06") != NULL);
  CHECK(sh("'%s' run --quiet --output '%s' --set case.assembly='%s' --set material.benchmark.friction=0.4 '%s'", bin,
           refused, dir, casefile) == 2);
  CHECK(strstr(out_buf, "[material.benchmark] friction: 0.4 here, 0.5 in the assembly of") != NULL);
  CHECK(sh("'%s' run --quiet --output '%s' --set case.assembly='%s' --set case.seed=7 '%s'", bin, refused, dir,
           casefile) == 2);
  CHECK(strstr(out_buf, "[case] seed: 7 here, 1 in the assembly") != NULL);
  CHECK(!path_exists("%s", refused));
  /* its own output directory: the run would replace the box it starts from */
  CHECK(sh("'%s' run --quiet --output '%s' --set case.assembly='%s' '%s'", bin, work, dir, casefile) == 2);
  CHECK(strstr(out_buf, "this run's own output directory") != NULL);
  CHECK(path_exists("%s/checkpoint.ck", dir));

  /* A new run in a run's directory replaces it: a copy of the finished run, run again with a
   * settling cap it cannot meet, fails, and the earlier run's checkpoint and profile are gone
   * with it (--resume took that checkpoint, of the earlier case, for this run's). */
  char rerun[4400], rdir[4500];
  snprintf(rerun, sizeof rerun, "%s/rerun", work);
  snprintf(rdir, sizeof rdir, "%s/benchmark-cavity-coarse", rerun);
  CHECK(sh("mkdir -p '%s' && cp -r '%s' '%s/'", rerun, dir, rerun) == 0);
  CHECK(path_exists("%s/checkpoint.ck", rdir) && path_exists("%s/profile.csv", rdir));
  /* while another process holds the directory's lock a run is refused and writes nothing */
  char lockp[4600], logp[4600];
  snprintf(lockp, sizeof lockp, "%s/.doline.lock", rdir);
  snprintf(logp, sizeof logp, "%s/run.log", rdir);
  size_t nlog0 = 0, nlog1 = 0;
  char *log0 = slurp_n(logp, &nlog0);
  int ready[2] = {-1, -1};
  CHECK(pipe(ready) == 0);
  pid_t holder = fork();
  if (holder == 0) { /* the child holds the lock (a process's own lock never blocks itself) */
    close(ready[0]);
    int fd = open(lockp, O_RDWR | O_CREAT, 0644);
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    if (fd < 0 || fcntl(fd, F_SETLK, &fl) != 0)
      _exit(1);
    if (write(ready[1], "l", 1) != 1) /* held: the parent may go on */
      _exit(1);
    sleep(30);
    _exit(0);
  }
  close(ready[1]);
  char got = 0;
  CHECK(read(ready[0], &got, 1) == 1 && got == 'l');
  close(ready[0]);
  CHECK(sh("'%s' run --quiet --output '%s' '%s'", bin, rerun, casefile) == 1);
  CHECK(strstr(out_buf, "another doline run is writing this directory") != NULL);
  char *log1 = slurp_n(logp, &nlog1);
  CHECK(log0 && log1 && nlog0 == nlog1 && !memcmp(log0, log1, nlog0));
  free(log0), free(log1);
  kill(holder, SIGKILL);
  waitpid(holder, NULL, 0);
  CHECK(sh("'%s' run --quiet --output '%s' --set equilibrium.settle_max_steps=10 '%s'", bin, rerun, casefile) == 1);
  CHECK(!path_exists("%s/checkpoint.ck", rdir) && !path_exists("%s/profile.csv", rdir) &&
        !path_exists("%s/picture.png", rdir));
  CHECK(sh("'%s' run --quiet --resume '%s'", bin, rdir) == 2);
  CHECK(strstr(out_buf, "no usable checkpoint") != NULL);
  /* A run from a stored box resumes after the box's directory is gone (it was refused at the
   * parse: "[case] assembly: path ... does not exist"): the checkpoint has the box. */
  char src2[4400], from2[4400], rd2[4500], rh2[4600];
  snprintf(src2, sizeof src2, "%s/box-copy", work);
  snprintf(from2, sizeof from2, "%s/from-copy", work);
  snprintf(rd2, sizeof rd2, "%s/benchmark-cavity-coarse", from2);
  snprintf(rh2, sizeof rh2, "%s/run.h5", rd2);
  CHECK(sh("rm -rf '%s' && cp -r '%s' '%s'", src2, dir, src2) == 0);
  CHECK(sh("'%s' run --quiet --output '%s' --set case.assembly='%s' '%s'", bin, from2, src2, casefile) == 0);
  CHECK(sh("rm -rf '%s'", src2) == 0);
  {
    doline_h5 *h = NULL; /* as if killed before it ended */
    CHECK(doline_h5_open(rh2, 1, &h) == DOLINE_OK && doline_h5_set_attr(h, "/", "status", "running") == DOLINE_OK);
    CHECK(doline_h5_close(h) == DOLINE_OK);
  }
  CHECK(sh("'%s' run --quiet --resume '%s'", bin, rd2) == 0);
  char *st2 = h5_attr(rh2, "status");
  CHECK(st2 && !strcmp(st2, "ok"));
  free(st2);
  /* --resume of the finished first run: nothing to do, nothing redone (its profile stays) */
  size_t np0 = 0, np1 = 0;
  char *prof0 = slurp_n(csv1, &np0);
  CHECK(sh("'%s' run --quiet --resume '%s'", bin, dir) == 0);
  CHECK(strstr(out_buf, "nothing to resume") != NULL);
  char *prof1 = slurp_n(csv1, &np1);
  CHECK(prof0 && prof1 && np0 == np1 && !memcmp(prof0, prof1, np0));
  free(prof0), free(prof1);
  return check_report("test_run_dem");
}
