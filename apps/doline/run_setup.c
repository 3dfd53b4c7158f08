/* The setup shared by `doline run` modes dem and hybrid (run_model.h): the case's keys to a
 * run_setup (checked before any output exists), and the generated, settled, bonded DEM box. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run_model.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Largest assembly a run may generate: the paper's 400 m x 400 m box at R 0.24-0.40 m has
 * ~390 000 particles; 4e6 stays within memory (~0.7 KB per particle while generating). */
#define RUN_MAX_PARTICLES 4.0e6

/* FILE:LINE: [section] key: message (as the case parser words its errors). */
static int setup_fail(const doline_case *c, int code, const char *sec, const char *key, const char *fmt, ...)
{
  char msg[700];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  int line = doline_case_line(c, sec, key);
  char where[32] = "";
  if (line > 0)
    snprintf(where, sizeof where, ":%d", line);
  return doline_error(code, "%s%s: [%s] %s: %s", doline_case_path(c), where, sec, key, msg);
}

/* Getters: the schema gives every key a default or the parser required it, so a failure
 * here is a programming error reported as such. */
static int gd(const doline_case *c, const char *sec, const char *key, double *v)
{
  return doline_case_get_double(c, sec, key, v);
}

static int gi(const doline_case *c, const char *sec, const char *key, long long *v)
{
  return doline_case_get_int(c, sec, key, v);
}

int run_material_read(const doline_case *c, const char *section, run_material *m)
{
  memset(m, 0, sizeof *m);
  if (strncmp(section, "material.", 9) || !doline_case_has_section(c, section))
    return doline_error(DOLINE_EINVAL, "%s: no section [%s]", doline_case_path(c), section);
  snprintf(m->name, sizeof m->name, "%s", section + 9);
  dem_material *d = &m->mat;
  dem_material_default(d);
  double phi = 0, gapf = 0;
  int anneal = 0, rc = 0;
  if ((rc = gd(c, section, "density", &d->density)) || (rc = gd(c, section, "contact_modulus", &d->emod)) ||
      (rc = gd(c, section, "stiffness_ratio", &d->kratio)) || (rc = gd(c, section, "friction", &d->friction)) ||
      (rc = gd(c, section, "normal_damping", &d->damp_n)) || (rc = gd(c, section, "shear_damping", &d->damp_s)) ||
      (rc = gd(c, section, "bond_modulus", &d->pb_emod)) ||
      (rc = gd(c, section, "bond_stiffness_ratio", &d->pb_kratio)) ||
      (rc = gd(c, section, "tensile_strength", &d->pb_ten)) || (rc = gd(c, section, "cohesion", &d->pb_coh)) ||
      (rc = gd(c, section, "friction_angle", &phi)) || (rc = gd(c, section, "moment_factor", &d->pb_mcf)) ||
      (rc = gd(c, section, "radius_multiplier", &d->pb_rmul)) ||
      (rc = doline_case_get_bool(c, section, "annealing", &anneal)) ||
      (rc = gd(c, section, "radius_min", &m->rmin)) || (rc = gd(c, section, "radius_max", &m->rmax)) ||
      (rc = gd(c, section, "porosity", &m->porosity)) || (rc = gd(c, section, "surface_gap", &gapf)) ||
      (rc = gd(c, section, "wall_modulus", &m->wall_emod)) ||
      (rc = gd(c, section, "wall_friction", &m->wall_friction)) ||
      (rc = gd(c, section, "local_damping", &m->damping)) || (rc = gd(c, section, "k0", &m->k0)))
    return rc;
  d->pb_phi = phi * M_PI / 180.0;
  d->anneal = anneal;
  m->surface_gap = gapf;
  m->gap = gapf * m->rmin;
  m->has_bem = doline_case_has(c, section, "bem_modulus") && doline_case_has(c, section, "bem_poisson");
  m->bem_E = m->bem_nu = NAN;
  if (m->has_bem && ((rc = gd(c, section, "bem_modulus", &m->bem_E)) || (rc = gd(c, section, "bem_poisson", &m->bem_nu))))
    return rc;
  if (doline_case_has(c, section, "bulk_density")) {
    if ((rc = gd(c, section, "bulk_density", &m->bulk_density)))
      return rc;
  } else {
    m->bulk_density = d->density * (1.0 - m->porosity);
  }
  return DOLINE_OK;
}

typedef struct lay_ref { const char *sec; double top, bottom; } lay_ref;

static int cmp_lay(const void *a, const void *b)
{
  const lay_ref *x = a, *y = b;
  return (x->top > y->top) - (x->top < y->top);
}

int run_placement_read(const doline_case *c)
{
  const char *place = "expand";
  doline_case_get_string(c, "domain", "placement", &place);
  return !strcmp(place, "deposit") ? DEM_PLACE_DEPOSIT : DEM_PLACE_EXPAND;
}

int run_setup_read(const doline_case *c, run_setup *s)
{
  memset(s, 0, sizeof *s);
  s->c = c;
  const char *path = doline_case_path(c);
  const char *mode = "", *solver = "dynamic", *method = "", *shape = "", *law = "constant";
  doline_case_get_string(c, "case", "mode", &mode);
  doline_case_get_string(c, "case", "solver", &solver);
  s->hybrid = !strcmp(mode, "hybrid");
  if (!s->hybrid && strcmp(mode, "dem"))
    return setup_fail(c, DOLINE_EINVAL, "case", "mode", "'%s' is not a DEM mode; allowed: dem, hybrid", mode);
  if (dem_solver_parse(solver, &s->solver))
    return setup_fail(c, DOLINE_EPARSE, "case", "solver", "'%s'; allowed: dynamic, static, static+dynamic", solver);
  long long v = 0;
  int rc;
  if ((rc = gi(c, "case", "seed", &s->seed)) || (rc = gi(c, "case", "threads", &v)))
    return rc;
  s->threads = (int)v;
  if (doline_case_has(c, "case", "assembly") && (rc = doline_case_get_string(c, "case", "assembly", &s->assembly_dir)))
    return rc;
  double thick = 1.0;
  if ((rc = gd(c, "domain", "width", &s->width)) || (rc = gd(c, "domain", "height", &s->height)) ||
      (rc = gd(c, "domain", "gravity", &s->gravity)) || (rc = gd(c, "domain", "thickness", &thick)))
    return rc;
  if (fabs(thick - 1.0) > 1e-12)
    return setup_fail(c, DOLINE_EUNSUP, "domain", "thickness",
                      "%g m: the DEM engine works per unit thickness; allowed: 1 m in mode = %s", thick, mode);
  if ((rc = gd(c, "patch", "width", &s->patch_width)) || (rc = gd(c, "patch", "depth", &s->patch_depth)) ||
      (rc = gd(c, "patch", "band_width", &s->band_width)) ||
      (rc = gd(c, "patch", "band_strain_limit", &s->band_strain_limit)) ||
      (rc = doline_case_get_bool(c, "patch", "stop_on_band_damage", &s->stop_on_band_damage)))
    return rc;

  /* Materials, in file order (index k in the sim = mat[k]). */
  size_t nm = doline_case_section_count(c, "material.");
  if (nm > RUN_MAX_MATERIALS)
    return setup_fail(c, DOLINE_EUNSUP, doline_case_section_name(c, "material.", RUN_MAX_MATERIALS), "density",
                      "%zu materials; allowed: at most %d", nm, RUN_MAX_MATERIALS);
  s->nmat = (int)nm;
  for (size_t i = 0; i < nm; i++)
    if ((rc = run_material_read(c, doline_case_section_name(c, "material.", i), &s->mat[i])))
      return rc;

  /* Layers by depth; the case parser already checked that they cover 0..height. */
  size_t nl = doline_case_section_count(c, "layer.");
  if (nl == 0)
    return doline_error(DOLINE_EPARSE, "%s: [layer.NAME]: no layer; allowed: layers covering 0 to [domain] height = %g m", path, s->height);
  if (nl > RUN_MAX_LAYERS)
    return setup_fail(c, DOLINE_EUNSUP, doline_case_section_name(c, "layer.", RUN_MAX_LAYERS), "top",
                      "%zu layers; allowed: at most %d in mode = %s", nl, RUN_MAX_LAYERS, mode);
  lay_ref lay[RUN_MAX_LAYERS];
  for (size_t i = 0; i < nl; i++) {
    lay[i].sec = doline_case_section_name(c, "layer.", i);
    if ((rc = gd(c, lay[i].sec, "top", &lay[i].top)) || (rc = gd(c, lay[i].sec, "bottom", &lay[i].bottom)))
      return rc;
  }
  qsort(lay, nl, sizeof lay[0], cmp_lay);
  double tol = 1e-9 * s->height;
  for (size_t i = 0; i < nl; i++) {
    double expect = i ? lay[i - 1].bottom : 0.0;
    if (fabs(lay[i].top - expect) > tol)
      return setup_fail(c, DOLINE_ERANGE, lay[i].sec, "top",
                        "%g m %s; allowed: each layer starts where the one above ends (%g m), layers cover 0 to %g m",
                        lay[i].top, lay[i].top > expect ? "leaves a gap" : "overlaps", expect, s->height);
  }
  if (fabs(lay[nl - 1].bottom - s->height) > tol)
    return setup_fail(c, DOLINE_ERANGE, lay[nl - 1].sec, "bottom",
                      "%g m leaves the rest of the box without material; allowed: the deepest layer ends at [domain] height = %g m",
                      lay[nl - 1].bottom, s->height);
  s->nlayers = (int)nl;
  int first = -1;
  for (size_t i = 0; i < nl; i++) {
    const char *mname = "";
    doline_case_get_string(c, lay[i].sec, "material", &mname);
    int k = -1;
    for (int j = 0; j < s->nmat; j++)
      if (!strcmp(s->mat[j].name, mname))
        k = j;
    if (k < 0)
      return setup_fail(c, DOLINE_EPARSE, lay[i].sec, "material", "no section [material.%s]; allowed: a NAME of a [material.NAME] section", mname);
    snprintf(s->layer_name[i], sizeof s->layer_name[i], "%s", lay[i].sec + 6);
    /* The outermost layers take everything beyond them: settling moves the surface. */
    s->layer[i].top = i == 0 ? -INFINITY : lay[i].top;
    s->layer[i].bottom = i + 1 == nl ? INFINITY : lay[i].bottom;
    s->layer[i].material = k;
    if (s->hybrid && !s->mat[k].has_bem)
      return setup_fail(c, DOLINE_EPARSE, lay[i].sec, "material",
                        "[material.%s] has no bem_modulus and bem_poisson; allowed: both set in mode = hybrid", mname);
    if (first < 0) {
      first = k;
    } else if (fabs(s->mat[k].rmin - s->mat[first].rmin) > 1e-12 || fabs(s->mat[k].rmax - s->mat[first].rmax) > 1e-12 ||
               fabs(s->mat[k].porosity - s->mat[first].porosity) > 1e-12) {
      /* One generation draws one radius distribution for the whole box (paper A2). */
      char msec[80];
      snprintf(msec, sizeof msec, "material.%s", mname);
      return setup_fail(c, DOLINE_EUNSUP, msec, "radius_min",
                        "radii %g-%g m, porosity %g differ from [material.%s] (%g-%g m, %g); allowed: the same radius_min, radius_max and porosity for every layer's material",
                        s->mat[k].rmin, s->mat[k].rmax, s->mat[k].porosity, s->mat[first].name, s->mat[first].rmin,
                        s->mat[first].rmax, s->mat[first].porosity);
    }
  }

  /* [void] */
  doline_case_get_string(c, "void", "method", &method);
  doline_case_get_string(c, "void", "shape", &shape);
  doline_case_get_string(c, "void", "growth_law", &law);
  snprintf(s->method, sizeof s->method, "%s", method);
  s->circle = !strcmp(shape, "circle");
  s->law = !strcmp(law, "power2") ? DEM_GROWTH_DOUBLE : !strcmp(law, "exp") ? DEM_GROWTH_EXP : DEM_GROWTH_CONSTANT;
  long long dsteps = 0, rsteps = 0, mrounds = 0, rac = 0, nsites = 1;
  double rf = 0;
  if ((rc = gd(c, "void", "depth", &s->void_depth)) || (rc = gd(c, "void", "x", &s->void_x)) ||
      (rc = gd(c, "void", "radius", &s->void_radius)) || (rc = gd(c, "void", "eccentricity", &s->eccentricity)) ||
      (rc = gd(c, "void", "area0", &s->area0)) || (rc = gi(c, "void", "deletion_steps", &dsteps)) ||
      (rc = gi(c, "void", "reduction_steps", &rsteps)) || (rc = gd(c, "void", "reduction_factor", &rf)) ||
      (rc = gi(c, "void", "max_rounds", &mrounds)) || (rc = gi(c, "void", "rounds_after_collapse", &rac)) ||
      (rc = gd(c, "void", "max_removed_volume", &s->max_removed_volume)) ||
      (rc = gd(c, "void", "min_removed_volume", &s->min_removed_volume)) ||
      (rc = gd(c, "void", "collapse_threshold", &s->collapse_threshold)) ||
      (rc = gi(c, "void", "sites", &nsites)) || (rc = gd(c, "void", "site_spacing", &s->site_spacing)))
    return rc;
  s->sites = (int)nsites;
  s->deletion_steps = (int)dsteps;
  s->reduction_steps = (int)rsteps;
  s->reduction_factor = 1.0 - rf;
  s->max_rounds = (int)mrounds;
  s->rounds_after_collapse = (int)rac;
  int growth = !strcmp(method, "growth");
  if (!growth && !s->circle)
    return setup_fail(c, DOLINE_EINVAL, "void", "shape",
                      "'%s' with method = %s; allowed: shape = circle for M1-M4 (the half-ellipse is the growth zone)", shape, method);
  if (growth && s->circle)
    return setup_fail(c, DOLINE_EINVAL, "void", "shape",
                      "circle with method = growth; allowed: shape = half-ellipse (paper B5.1)");
  if (s->sites > 1 && (growth || s->hybrid))
    return setup_fail(c, DOLINE_EUNSUP, "void", "sites",
                      "%d with %s; allowed: sites = 1, or more sites for M1-M4 in mode dem (a site starts from the state before the void; a hybrid far field would have to be restored with it)",
                      s->sites, growth ? "method = growth" : "mode hybrid");
  for (int k = 1; k < s->sites; k++) {
    /* every site's near field inside the box: its samples are never clamped to the walls */
    double xs = s->void_x + run_site_offset(k, s->site_spacing);
    if (fabs(xs) + RUN_NEAR_FIELD > 0.5 * s->width)
      return setup_fail(c, DOLINE_ERANGE, "void", "sites",
                        "%d sites %g m apart put site %d at x = %g m, its near field (+-%g m) outside the %g m wide box; allowed: |x| + %g m <= [domain] width / 2 at every site (fewer sites, a smaller site_spacing or a wider box)",
                        s->sites, s->site_spacing, k + 1, xs, RUN_NEAR_FIELD, s->width, RUN_NEAR_FIELD);
  }

  /* [equilibrium] */
  long long smax = 0, rmax = 0, ci = 0;
  if ((rc = gd(c, "equilibrium", "settle_ratio", &s->settle_ratio)) ||
      (rc = gd(c, "equilibrium", "round_ratio", &s->round_ratio)) ||
      (rc = gi(c, "equilibrium", "settle_max_steps", &smax)) || (rc = gi(c, "equilibrium", "round_max_steps", &rmax)) ||
      (rc = gi(c, "equilibrium", "check_interval", &ci)) ||
      (rc = gd(c, "equilibrium", "timestep_safety", &s->timestep_safety)) ||
      (rc = doline_case_get_bool(c, "equilibrium", "density_scaling", &s->density_scaling)))
    return rc;
  s->settle_max_steps = smax;
  s->round_max_steps = rmax;
  s->check_interval = (int)ci;
  long long bmax = rmax;
  s->bonded_ratio = s->round_ratio;
  if ((doline_case_has(c, "equilibrium", "bonded_ratio") &&
       (rc = gd(c, "equilibrium", "bonded_ratio", &s->bonded_ratio))) ||
      (doline_case_has(c, "equilibrium", "bonded_max_steps") &&
       (rc = gi(c, "equilibrium", "bonded_max_steps", &bmax))))
    return rc;
  s->bonded_max_steps = bmax;

  /* [output] */
  long long sn = 0, ck = 0;
  if ((rc = gi(c, "output", "snapshot_rounds", &sn)) || (rc = gi(c, "output", "checkpoint_rounds", &ck)) ||
      (rc = doline_case_get_bool(c, "output", "pictures", &s->pictures)) ||
      (rc = doline_case_get_bool(c, "output", "xdmf", &s->xdmf)) ||
      (rc = doline_case_get_string(c, "output", "picture_colour", &s->picture_colour)) ||
      (rc = doline_case_get_string(c, "output", "hole_test", &s->hole_test)) ||
      (rc = gd(c, "output", "profile_spacing", &s->profile_spacing)) ||
      (rc = gd(c, "output", "profile_half_width", &s->profile_half_width)) ||
      (rc = gd(c, "output", "depression_threshold", &s->depression_threshold)))
    return rc;
  s->snapshot_rounds = (int)sn;
  s->checkpoint_rounds = (int)ck;

  /* The DEM box: the whole [domain] (dem), or the patch (hybrid). */
  const run_material *m0 = &s->mat[first];
  double W = s->hybrid ? s->patch_width : s->width, H = s->hybrid ? s->patch_depth : s->height;
  const char *wsec = s->hybrid ? "patch" : "domain";
  if (!(W >= 8 * m0->rmax) || !(H >= 8 * m0->rmax))
    return setup_fail(c, DOLINE_ERANGE, wsec, W < 8 * m0->rmax ? "width" : (s->hybrid ? "depth" : "height"),
                      "a %g m x %g m box is too small for particles of radius up to %g m ([material.%s]); allowed: at least 8 radius_max = %g m each way",
                      W, H, m0->rmax, m0->name, 8 * m0->rmax);
  double rbar2 = (m0->rmin * m0->rmin + m0->rmin * m0->rmax + m0->rmax * m0->rmax) / 3.0; /* E[R^2], uniform R */
  double npart = (1.0 - m0->porosity) * W * H / (M_PI * rbar2);
  if (npart > RUN_MAX_PARTICLES)
    return setup_fail(c, DOLINE_ERANGE, wsec, "width",
                      "a %g m x %g m box at radii %g-%g m needs about %.3g particles; allowed: at most %.0e (larger radii or a smaller box)",
                      W, H, m0->rmin, m0->rmax, npart, RUN_MAX_PARTICLES);
  /* The void must lie in the DEM box, clear of its walls by a few particles. */
  double reach = s->circle ? s->void_radius : sqrt(s->area0 / M_PI);
  double margin = 4 * m0->rmax;
  if (fabs(s->void_x) + reach + margin > 0.5 * W)
    return setup_fail(c, DOLINE_ERANGE, "void", "x",
                      "%g m puts the zone (reaching %g m from its centre) within %g m of the DEM box side at +-%g m; allowed: |x| + %g m + 4 radius_max < [%s] width / 2",
                      s->void_x, reach, margin, 0.5 * W, reach, wsec);
  double vbot = s->void_depth + (s->circle ? s->void_radius : 0.0);
  if (vbot + margin > H)
    return setup_fail(c, DOLINE_ERANGE, "void", "depth",
                      "%g m: the zone reaches %g m, within 4 radius_max = %g m of the DEM box bottom at %g m; allowed: a deeper %s",
                      s->void_depth, vbot, margin, H, s->hybrid ? "[patch] depth" : "[domain] height");
  if (s->circle && s->void_depth - s->void_radius < 2 * m0->rmax)
    return setup_fail(c, DOLINE_ERANGE, "void", "radius",
                      "%g m at %g m depth leaves less than two particle radii (%g m) of cover; allowed: depth - radius >= 2 radius_max",
                      s->void_radius, s->void_depth, 2 * m0->rmax);
  if (s->circle && s->void_radius < 2 * m0->rmax)
    return setup_fail(c, DOLINE_ERANGE, "void", "radius",
                      "%g m is smaller than a particle diameter (%g m); allowed: radius >= 2 radius_max", s->void_radius,
                      2 * m0->rmax);
  /* The profile: whole DEM box (mode dem), the [domain] (hybrid, the stitched profile). Mode
   * dem compares it with a BEM box of the DEM box's width centred on the void, so an off-centre
   * void leaves |x| less of it (run_void.c uses the same default). */
  double half = s->hybrid ? 0.5 * s->width : 0.5 * W - fabs(s->void_x);
  if (s->profile_half_width > half * (1 + 1e-12))
    return setup_fail(c, DOLINE_ERANGE, "output", "profile_half_width",
                      "%g m reaches beyond the box%s; allowed: <= %g m (0: all of that)", s->profile_half_width,
                      s->hybrid || s->void_x == 0 ? "" : " or the BEM box centred on the void", half);
  double hw = s->profile_half_width > 0 ? s->profile_half_width : half;
  if (hw / s->profile_spacing > 1e6)
    return setup_fail(c, DOLINE_ERANGE, "output", "profile_spacing",
                      "%g m gives more than 2e6 samples over +-%g m; allowed: spacing >= %g m", s->profile_spacing, hw, hw / 1e6);

  dem_assembly_params *ap = &s->ap;
  dem_assembly_params_default(ap);
  ap->x0 = -0.5 * W;
  ap->y0 = -H;
  ap->width = W;
  ap->height = H;
  ap->rmin = m0->rmin;
  ap->rmax = m0->rmax;
  ap->porosity = m0->porosity;
  ap->seed = (unsigned long)s->seed;
  ap->material = first;
  ap->layers = s->layer;
  ap->nlayers = s->nlayers;
  ap->wall_emod = m0->wall_emod;
  ap->wall_friction = m0->wall_friction;
  /* The assembly's own 0.5 (dashpots lower the stable step, dem_assembly.h) unless the case
   * asks for a smaller one. */
  if (doline_case_has(c, "equilibrium", "timestep_safety") || s->timestep_safety < ap->timestep_safety)
    ap->timestep_safety = s->timestep_safety;
  ap->gap = m0->gap;
  ap->gravity = s->gravity;
  ap->damping = m0->damping;
  ap->settle_ratio = s->settle_ratio;
  ap->settle_steps = s->settle_max_steps;
  ap->bonded_ratio = s->bonded_ratio;
  ap->bonded_steps = s->bonded_max_steps;
  ap->density_scaling = s->density_scaling;
  ap->nthreads = s->threads;
  ap->placement = run_placement_read(c);
  return DOLINE_OK;
}

/* Settling checkpoints (stage "settling"): the settle hook writes the sim in its settling
 * state and the report so far, once per RUN_SETTLE_CHECKPOINT_S of wall time or [output]
 * checkpoint_interval if set; run_model_resume_settling continues from it. */
#define RUN_SETTLE_CHECKPOINT_S 600.0
#define RUN_SETTLE_HOOK_STEPS 1000

typedef struct settle_ck {
  run_model *m;
  const char *dir;
  double last, interval;
} settle_ck;

static int settle_hook(void *ctx, const dem_sim *sim, const dem_assembly_report *rep)
{
  settle_ck *k = ctx;
  double now = doline_clock_seconds();
  if (now - k->last < k->interval)
    return DOLINE_OK;
  (void)sim; /* it is k->m->sim */
  if (rep != &k->m->assembly) /* a resumed settling reports into m->assembly itself */
    k->m->assembly = *rep;
  void *blob = NULL;
  size_t n = 0;
  int rc = run_model_pack(k->m, &blob, &n);
  if (!rc)
    rc = run_checkpoint_write(k->dir, "settling", 0, k->m->sim, blob, n, NULL, 0);
  free(blob);
  if (rc)
    return doline_error_prefix(rc, "the settling checkpoint: ");
  doline_log_info("checkpoint %s/%s (stage settling, %lld steps, ratio %.3g) in %.2f s", k->dir, RUN_CHECKPOINT,
                  (long long)rep->settle.steps, rep->settle.ratio, doline_clock_seconds() - now);
  k->last = doline_clock_seconds();
  return DOLINE_OK;
}

/* The generation's parameters with the settle hook set when dir takes checkpoints. */
static dem_assembly_params with_hook(const run_setup *s, settle_ck *k, run_model *m, const char *dir)
{
  dem_assembly_params ap = s->ap;
  if (dir && s->checkpoint_rounds > 0) {
    double iv = 0.0;
    doline_case_get_double(s->c, "output", "checkpoint_interval", &iv);
    k->m = m;
    k->dir = dir;
    k->last = doline_clock_seconds();
    k->interval = iv > 0.0 ? iv : RUN_SETTLE_CHECKPOINT_S;
    ap.settle_hook = settle_hook;
    ap.settle_hook_ctx = k;
    ap.settle_hook_steps = RUN_SETTLE_HOOK_STEPS;
  }
  return ap;
}

static void log_assembly(const dem_assembly_report *r)
{
  doline_log_info("assembly: %d particles, %d bonds; relax %lld steps %.1f s, settle %lld steps %.1f s (ratio %.3g), bonded %lld steps %.1f s (ratio %.3g); porosity %.4f, bulk density %.1f kg/m^3, surface at y = %.4f m; %.1f s",
                  r->particles, r->bonds, (long long)r->relax.steps, r->relax.seconds, (long long)r->settle.steps,
                  r->settle.seconds, r->settle.ratio, (long long)r->bonded.steps, r->bonded.seconds, r->bonded.ratio,
                  r->porosity, r->bulk_density, r->y_surface, r->seconds);
}

static void set_extent(const run_setup *s, run_model *m)
{
  m->y_surface = m->assembly.y_surface;
  double half = s->hybrid ? 0.5 * s->width : 0.5 * s->ap.width;
  m->x_min = -half;
  m->x_max = half;
}

int run_model_resume_settling(const run_setup *s, run_model *m, run_checkpoint *ck, const char *dir,
                              doline_progress *pg)
{
  int rc = run_model_restore(s, m, ck);
  if (rc)
    return rc;
  doline_progress_field(pg, "stage", "assembly");
  doline_log_info("continuing the settling of %s: %d particles, %lld steps done (ratio %.3g), %.1f s spent",
                  ck->path, dem_particle_count(m->sim), (long long)m->assembly.settle.steps,
                  m->assembly.settle.ratio, m->assembly.seconds);
  dem_material *mats = malloc(sizeof *mats * (size_t)(s->nmat > 0 ? s->nmat : 1));
  if (!mats)
    return doline_error(DOLINE_ENOMEM, "out of memory");
  for (int k = 0; k < s->nmat; k++)
    mats[k] = s->mat[k].mat;
  settle_ck k;
  dem_assembly_params ap = with_hook(s, &k, m, dir);
  rc = dem_assembly_resume(m->sim, &ap, mats, s->nmat, &m->assembly);
  free(mats);
  log_assembly(&m->assembly);
  if (rc)
    return doline_error_prefix(rc, "generating the assembly: ");
  set_extent(s, m);
  return DOLINE_OK;
}

int run_model_build(const run_setup *s, run_model *m, const char *dir, doline_progress *pg)
{
  memset(m, 0, sizeof *m);
  m->s = s;
  int rc = dem_create(&m->sim);
  for (int k = 0; k < s->nmat && !rc; k++) {
    int idx = -1;
    rc = dem_material_add(m->sim, &s->mat[k].mat, &idx);
    if (!rc && idx != k)
      rc = doline_error(DOLINE_EINVAL, "material %s got index %d, expected %d", s->mat[k].name, idx, k);
  }
  if (!rc && s->threads > 0)
    rc = dem_set_threads(m->sim, s->threads);
  if (rc) {
    run_model_free(m);
    return rc;
  }
  doline_progress_field(pg, "stage", "assembly");
  doline_log_info("generating the DEM box %g m x %g m at (%g, %g) m: radii %g-%g m, porosity %g, seed %lu, placement %s",
                  s->ap.width, s->ap.height, s->ap.x0, s->ap.y0, s->ap.rmin, s->ap.rmax, s->ap.porosity, s->ap.seed,
                  s->ap.placement == DEM_PLACE_DEPOSIT ? "deposit" : "expand");
  settle_ck k;
  dem_assembly_params ap = with_hook(s, &k, m, dir);
  rc = dem_assembly_generate(m->sim, &ap, &m->assembly);
  log_assembly(&m->assembly);
  if (rc) {
    doline_error_prefix(rc, "generating the assembly: ");
    return rc; /* the sim is kept for inspection; run_model_free frees it */
  }
  set_extent(s, m);
  return DOLINE_OK;
}

void run_model_free(run_model *m)
{
  if (!m)
    return;
  if (m->detach)
    m->detach(m);
  m->detach = NULL;
  m->ctx = NULL;
  dem_destroy(m->sim);
  m->sim = NULL;
}
