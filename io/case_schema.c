/* The case-file schema: every section and key doline understands (doline/case.h).
 *
 * One row per key: section, key, type, SI unit, allowed range, flags, default (written as in
 * a case file, so defaults go through the same parser and range checks as user values),
 * enum choices, and a one-line description naming the paper's symbol and the source of the
 * default (Tables 1, 3, B1 and Appendix B of the reference paper; DESIGN.md sections 3-6).
 * A module that needs a new key adds a row here; nothing else has to change.
 * Ranges are plausibility ranges: wide enough for any real case, narrow enough that a unit
 * slip (a radius of 320 m meant as 320 mm, a modulus of 5 meant as 5 GPa) is caught. */
#include "doline/case.h"

#define REQ DOLINE_KEY_REQUIRED
#define OPT DOLINE_KEY_OPTIONAL
#define MINO DOLINE_KEY_MIN_OPEN
#define MAXO DOLINE_KEY_MAX_OPEN

#define DBL(sec, key, unit, lo, hi, fl, def, desc) \
  {sec, key, DOLINE_KEY_DOUBLE, unit, lo, hi, fl, def, NULL, desc}
#define INT(sec, key, lo, hi, fl, def, desc) {sec, key, DOLINE_KEY_INT, "1", lo, hi, fl, def, NULL, desc}
#define BOOL(sec, key, def, desc) {sec, key, DOLINE_KEY_BOOL, "", 0, 0, 0, def, NULL, desc}
#define STR(sec, key, fl, def, desc) {sec, key, DOLINE_KEY_STRING, "", 0, 0, fl, def, NULL, desc}
#define ENUM(sec, key, choices, def, desc) \
  {sec, key, DOLINE_KEY_ENUM, "", 0, 0, 0, def, choices, desc}
#define PATH(sec, key, type, fl, def, desc) {sec, key, type, "", 0, 0, fl, def, NULL, desc}

static const doline_section_spec sections[] = {
  {"case", 1, "what to run: name, mode, solver, seed, threads"},
  {"domain", 0, "the box: width, height, gravity (a free top, roller sides, a fixed bottom)"},
  {"material.*", 1, "one section per material, [material.NAME]: particle, contact and bond micro-properties (Table 3) and far-field elastic constants"},
  {"layer.*", 1, "horizontal layers, [layer.NAME]: which material between which depths; layers must cover the whole height"},
  {"patch", 0, "hybrid mode: the DEM patch around the void and its interface band with the BEM far field"},
  {"bem", 0, "boundary-element far field: element sizes and the initial-stress loading"},
  {"void", 0, "the void: creation method (paper B1) or subrosion growth law (paper B5.1) and collapse detection"},
  {"equilibrium", 0, "quasi-static equilibrium: solve-ratio targets and step caps"},
  {"output", 0, "results: directory, snapshots, checkpoints, pictures, profile and De/Di settings"},
  {"calibration", 0, "doline calibrate: simulated biaxial compression and direct tension tests of one material (paper 2.4.2, Table 4)"},
};

static const doline_key_spec keys[] = {
  /* ------------------------------------------------------------ [case] */
  STR("case", "name", REQ, NULL, "run name; the run writes into [output] directory/NAME"),
  STR("case", "description", 0, "", "free text kept with the results"),
  ENUM("case", "mode", "hybrid|dem|bem", "hybrid",
       "hybrid: DEM patch in a BEM far field (DESIGN 5); dem: full-DEM box; bem: elastic far field only"),
  ENUM("case", "solver", "dynamic|static|static+dynamic", "dynamic",
       "dynamic: cycle with the real bond strengths; static: bonds unbreakable while cycling after a deletion, then reset (paper B5.1); static+dynamic: both in turn"),
  INT("case", "seed", 0, 2147483647, 0, "1",
      "random seed of the assembly: seed N gives the same assembly on the same build and thread count"),
  INT("case", "assemblies", 1, 1000, 0, "1",
      "random assemblies to run (seeds seed, seed+1, ...); the paper ran 2-10 per setup"),
  INT("case", "threads", 0, 4096, 0, "0", "OpenMP threads (0: OMP_NUM_THREADS or all cores)"),
  PATH("case", "assembly", DOLINE_KEY_PATH_IN, OPT, NULL,
       "run directory whose checkpoint holds a settled box (stage assembly) to start from instead of generating one; its case must agree on what makes the box ([domain], [equilibrium], [layer.*], the particle, contact and bond keys of [material.*], [patch] width and depth, [case] mode and seed)"),
  ENUM("case", "log_level", "error|warn|info|debug", "info", "least important log messages shown"),

  /* ------------------------------------------------------------ [domain] */
  DBL("domain", "width", "m", 1, 1e5, 0, "400 m", "box width W (paper B2: 400 m)"),
  DBL("domain", "height", "m", 1, 1e5, 0, "400 m", "box height H (paper B2: 400 m)"),
  DBL("domain", "gravity", "m/s^2", 0, 100, 0, "9.81 m/s^2", "gravitational acceleration g (Table B1)"),
  ENUM("domain", "placement", "expand|deposit", "expand",
       "modes dem/hybrid and doline calibrate's samples: how the DEM box is filled before settling (paper A2): expand = random placement at reduced radii, then radius expansion; deposit = disks dropped one by one onto the pile (dem_assembly.h DEM_PLACE_DEPOSIT, ~3.5 x less CPU to settle)"),
  DBL("domain", "thickness", "m", 0, 1e3, MINO, "1 m",
      "out-of-plane thickness t: forces, masses and volumes are per t (DESIGN 3)"),

  /* ------------------------------------------------------------ [material.NAME] */
  DBL("material.*", "density", "kg/m^3", 100, 3e4, REQ, NULL,
      "particle (grain) density rho (Table 3: mud 2715, alluvium 2750, salt 2500; Table B1: 2500)"),
  DBL("material.*", "porosity", "1", 0, 1, MINO | MAXO, "0.2",
      "porosity n of the generated assembly before settling (Tables 3 and B1: 0.2)"),
  DBL("material.*", "radius_min", "m", 0, 50, MINO, "0.24 m", "smallest particle radius Rmin (Table B1)"),
  DBL("material.*", "radius_max", "m", 0, 50, MINO, "0.4 m",
      "largest particle radius Rmax, radii uniform in [Rmin, Rmax] (Table B1: Rmax/Rmin 1.66, mean 0.32 m)"),
  DBL("material.*", "contact_modulus", "Pa", 1e5, 1e13, REQ, NULL,
      "linear contact Young's modulus E*, kn = A E*/L (Table 3: 0.1, 0.2, 1 GPa; Table B1: 5 GPa)"),
  DBL("material.*", "stiffness_ratio", "1", 0, 100, MINO, "2.5",
      "contact normal/shear stiffness ratio kn/ks (Tables 3 and B1)"),
  DBL("material.*", "friction", "1", 0, 10, 0, "0.5", "contact friction coefficient mu (Tables 3 and B1)"),
  DBL("material.*", "wall_modulus", "Pa", 1e5, 1e13, 0, "5 GPa",
      "Young's modulus Ew of particle-wall contacts (Table 3)"),
  DBL("material.*", "wall_friction", "1", 0, 10, 0, "0.01",
      "friction at the walls and between particles during settling (paper A2)"),
  DBL("material.*", "surface_gap", "1", 0, 1, 0, "0.021",
      "surface gap gs as a fraction of radius_min: contacts and bonds form below it (Table B1: 2.1e-2 Rmin)"),
  DBL("material.*", "normal_damping", "1", 0, 1, 0, "0.7",
      "critical damping ratio beta_n of the normal dashpot (Table B1)"),
  DBL("material.*", "shear_damping", "1", 0, 1, 0, "0", "critical damping ratio beta_s of the shear dashpot (Table B1)"),
  DBL("material.*", "local_damping", "1", 0, 1, MAXO, "0.7",
      "local non-viscous damping alpha, F_d = -alpha |F| sign(v) (DESIGN 3)"),
  DBL("material.*", "bond_modulus", "Pa", 1e5, 1e13, REQ, NULL,
      "parallel-bond Young's modulus Eb (Table 3: 0.1, 0.2, 1 GPa; Table B1: 5 GPa)"),
  DBL("material.*", "bond_stiffness_ratio", "1", 0, 100, MINO, "2.5",
      "bond normal/shear stiffness ratio kbn/kbs (Table B1)"),
  DBL("material.*", "tensile_strength", "Pa", 0, 1e13, REQ, NULL,
      "bond tensile strength sigma_c (Table 3: 0.1, 0.5, 1 MPa; Table B1: 1000 MPa)"),
  DBL("material.*", "cohesion", "Pa", 0, 1e13, REQ, NULL,
      "bond cohesion c (Table 3: 0.02, 0.5, 1 MPa; Table B1: 1000 MPa)"),
  DBL("material.*", "friction_angle", "deg", 0, 90, REQ | MAXO, NULL,
      "bond friction angle phi, tau_c = c - sigma tan(phi) (Table 3: 2.4, 34, 54 deg; Table B1: 30 deg)"),
  DBL("material.*", "moment_factor", "1", 0, 1, 0, "1",
      "bond moment contribution factor beta (Potyondy and Cundall 2004)"),
  DBL("material.*", "radius_multiplier", "1", 0, 2, MINO, "1", "bond radius multiplier lambda, Rb = lambda min(R1, R2)"),
  BOOL("material.*", "annealing", "false",
       "broken bonds re-form when two particles of this material touch again (paper B5.1, the mud)"),
  DBL("material.*", "bem_modulus", "Pa", 1e5, 1e13, OPT, NULL,
      "plane-strain Young's modulus E of this material in the BEM far field (Table 1: 5.337 GPa in 2-D, see DESIGN 8); needed by modes hybrid and bem"),
  DBL("material.*", "bem_poisson", "1", 0, 0.5, OPT | MAXO, NULL,
      "plane-strain Poisson ratio nu in the BEM far field (Table 1: 0.39); needed by modes hybrid and bem"),
  DBL("material.*", "bulk_density", "kg/m^3", 100, 3e4, OPT, NULL,
      "bulk density of the geostatic far-field stress (Table 1: 2100); when unset density x (1 - porosity)"),
  DBL("material.*", "k0", "1", 0, 10, 0, "0.26",
      "earth pressure coefficient at rest K0 = sigma_xx / sigma_yy of the geostatic state (Table 1)"),

  /* ------------------------------------------------------------ [layer.NAME] */
  STR("layer.*", "material", REQ, NULL, "material of the layer: NAME of a [material.NAME] section"),
  DBL("layer.*", "top", "m", 0, 1e5, REQ, NULL, "depth of the layer top below the initial surface"),
  DBL("layer.*", "bottom", "m", 0, 1e5, REQ | MINO, NULL,
      "depth of the layer bottom; the layers must cover 0 to the domain height without gaps"),

  /* ------------------------------------------------------------ [patch] */
  DBL("patch", "width", "m", 0, 1e5, MINO, "100 m",
      "width of the DEM patch, centred on the void (the paper's near field is +-40 m, B3)"),
  DBL("patch", "depth", "m", 0, 1e5, MINO, "60 m", "depth of the DEM patch bottom below the surface"),
  DBL("patch", "band_width", "m", 0, 100, MINO, "2 m",
      "width of the interface band of patch particles coupled to the far field (a few diameters, DESIGN 5)"),
  BOOL("patch", "stop_on_band_damage", "false",
       "stop the run, instead of warning, when a bond breaks in the band or its strain passes the limit"),
  DBL("patch", "band_strain_limit", "1", 0, 1, MINO | MAXO, "1e-3",
      "band strain beyond which the linear far field is reported as no longer valid (DESIGN 5.6)"),

  /* ------------------------------------------------------------ [bem] */
  DBL("bem", "element_size", "m", 0, 100, MINO, "2 m",
      "element length on the ground surface and boundaries next to the DEM patch and the cavity (mode bem with one layer: only when set, else min(r/3, depth/10) as bem-bench)"),
  DBL("bem", "far_element_size", "m", 0.1, 1e4, OPT, NULL,
      "largest element length, far from the patch and the cavity (unset: width/20; mode bem with one layer: width/20 on the surface, height/8 on the sides and bottom, as bem-bench)"),
  ENUM("bem", "load", "gravity|uniform", "gravity",
       "initial stress at the cavity: the geostatic gradient, or uniform at the centre value as Kirsch assumes (DESIGN 8)"),
  ENUM("bem", "mode", "box|halfplane|fullplane", "box",
       "mode = bem: the [domain] box (free top, roller sides, fixed bottom), a half plane (free surface, no box) or the full plane (cavity only, as Kirsch)"),
  INT("bem", "cavity_elements", 8, 4096, 0, "64", "quadratic elements on the cavity (bem-bench --elements)"),
  DBL("bem", "fixed_depth_ratio", "1", 0, 1e3, MINO, "4",
      "d/h: the fixed point at depth d below the cavity axis of the Mindlin and half-plane displacements (paper B3: 4 or 11.43)"),

  /* ------------------------------------------------------------ [void] */
  ENUM("void", "method", "M1|M2|M3|M4|growth", "growth",
       "M1 instant deletion, M2 incremental deletion, M3/M4 whole/incremental radius reduction (paper B1); growth: subrosion rounds (B5.1)"),
  ENUM("void", "shape", "circle|half-ellipse", "half-ellipse",
       "zone shape: a circle (M1-M4) or the vertical half-ellipse with fixed eccentricity that grows"),
  DBL("void", "depth", "m", 0, 1e5, MINO, "35 m",
      "depth of the zone: circle centre (Table B1: 35 m) or flat side of the half-ellipse (paper: 20, 30, 40 m)"),
  DBL("void", "x", "m", -1e5, 1e5, 0, "0 m", "horizontal position of the zone relative to the box centre"),
  DBL("void", "radius", "m", 0, 1e4, MINO, "5 m", "radius r of a circular zone (Table B1)"),
  DBL("void", "eccentricity", "m", 0, 1e4, 0, "2.64 m", "linear eccentricity e of the growing half-ellipse (paper B5.1)"),
  DBL("void", "area0", "m^2", 0, 1e6, MINO, "16.3 m^2",
      "particle area A0 removed in round 1, A_i = f(i) A0 (paper B9)"),
  ENUM("void", "growth_law", "constant|power2|exp", "constant",
       "f(i) = 1, 2^(i-1) or e^(i-1) (paper B5.1; the paper's results use constant)"),
  INT("void", "deletion_steps", 1, 1e4, 0, "15", "M2: incremental deletion steps (paper B1)"),
  INT("void", "reduction_steps", 1, 1e4, 0, "50", "M3/M4: radius reduction steps (paper B1)"),
  DBL("void", "reduction_factor", "1", 0, 1, MINO | MAXO, "0.05",
      "M3/M4: radius reduction per step (50 steps of 5 % leave 7.7 %, paper B1)"),
  INT("void", "sites", 1, 15, 0, "1",
      "M1-M4, mode dem: the same void at this many sites of the one assembly, each from the state before the void (the first at x, then x + s, x - s, x + 2 s, ...), compared with the BEM as a mean over the sites (sites.csv)"),
  DBL("void", "site_spacing", "m", 0, 1e5, MINO, "20 m", "sites > 1: the distance s between neighbouring sites"),
  INT("void", "max_rounds", 1, 1e6, 0, "200", "growth: largest number of rounds"),
  DBL("void", "max_removed_volume", "m^3", 0, 1e9, 0, "0 m^3",
      "growth: stop when the removed volume (particle area x t) reaches it; 0 = no limit"),
  INT("void", "rounds_after_collapse", 0, 1e6, 0, "5", "growth: rounds still run after the collapse onset"),
  DBL("void", "min_removed_volume", "m^3", 0, 1e9, 0, "0 m^3",
      "growth: rounds_after_collapse stops no run before this removed volume (Table 6's stages: 220 m^3)"),
  DBL("void", "collapse_threshold", "m", 0, 100, MINO, "0.05 m",
      "collapse onset: surface and subsurface above the zone move more than this in one round (DESIGN 3)"),

  /* ------------------------------------------------------------ [equilibrium] */
  DBL("equilibrium", "settle_ratio", "1", 0, 1, MINO | MAXO, "1e-6",
      "mean solve ratio ending gravity settling and bonding (paper A2: 1e-6)"),
  DBL("equilibrium", "round_ratio", "1", 0, 1, MINO | MAXO, "1e-5",
      "mean solve ratio ending each quasi-static round (paper A1: 1e-5)"),
  INT("equilibrium", "settle_max_steps", 1, 1e12, 0, "2000000",
      "step cap of settling: reaching it is reported as non-convergence"),
  INT("equilibrium", "round_max_steps", 1, 1e12, 0, "500000", "step cap of one round"),
  DBL("equilibrium", "bonded_ratio", "1", 0, 1, OPT | MINO | MAXO, NULL,
      "mean solve ratio ending the cycling of the box once bonded (paper A2); unset: round_ratio. Part of the stored box ([case] assembly), so round_ratio may then differ"),
  INT("equilibrium", "bonded_max_steps", 1, 1e12, OPT, NULL, "step cap of the bonded cycling; unset: round_max_steps"),
  INT("equilibrium", "check_interval", 1, 1e6, 0, "100", "steps between solve-ratio evaluations"),
  DBL("equilibrium", "timestep_safety", "1", 0, 1, MINO, "0.5",
      "dt = safety x min(sqrt(m/k), sqrt(I/k_rot)) (DESIGN 3); 0.5 because the normal dashpots (beta_n 0.7) cut the stable step to 0.52 of the undamped one and 0.8 stalls settling near ratio 0.3 (bench/RESULTS.md, DEM assembly)"),
  BOOL("equilibrium", "density_scaling", "false", "scale masses for a larger quasi-static time step (reported)"),

  /* ------------------------------------------------------------ [output] */
  PATH("output", "directory", DOLINE_KEY_PATH_OUT, 0, "out",
       "output directory, created if missing (its parent must exist)"),
  INT("output", "snapshot_rounds", 0, 1e6, 0, "1", "snapshot every N rounds (0: initial and final only)"),
  INT("output", "checkpoint_rounds", 0, 1e6, 0, "10",
      "checkpoint every N rounds, and once the assembly is built (0: none; doline run --resume)"),
  DBL("output", "checkpoint_interval", "s", 0, 1e7, 0, "0 s",
      "also checkpoint at the end of a round once this much wall time passed since the last one (0: by rounds only)"),
  BOOL("output", "pictures", "true", "PNG pictures of the snapshots (paper Figs. 8-11)"),
  ENUM("output", "hole_test", "auto|on|off", "auto",
       "M1-M4, mode dem: the hole test (/hole: 5 static solves of copies of the whole box); auto: up to 20000 particles"),
  ENUM("output", "picture_colour", "displacement|shear|material", "displacement",
       "colouring of particle pictures: displacement, max shear stress or material"),
  DBL("output", "profile_spacing", "m", 0, 100, MINO, "1 m", "spacing of the surface profile samples"),
  DBL("output", "profile_half_width", "m", 0, 1e5, 0, "0 m",
      "surface profile samples x in [-w, w] about the box centre; 0: the whole [domain] width"),
  DBL("output", "depression_threshold", "1", 0, 1, MINO | MAXO, "5 %",
      "Di is the width where subsidence exceeds this fraction of De (DESIGN 3)"),
  BOOL("output", "xdmf", "true", "write an XDMF sidecar so ParaView opens the snapshots"),

  /* ------------------------------------------------------------ [calibration] (doline calibrate) */
  STR("calibration", "pressures", 0, "0, -0.1, -0.5, -1, -1.5, -2, -3, -4, -5",
      "confining stresses of the biaxial tests in MPa, compression negative, comma separated (paper 2.4.2)"),
  BOOL("calibration", "tension", "true", "also a direct tension test with particle grips per assembly"),
  DBL("calibration", "strain_rate", "1", 1e-7, 1, 0, "0.002",
      "axial strain rate of platens and grips, per second (quasi-static: halving it changes the peak by < 5 %)"),
  DBL("calibration", "strain_limit", "1", 0, 0.5, MINO, "0.03", "largest axial strain of a test"),
  DBL("calibration", "peak_cutoff", "1", 0, 0.5, 0, "0",
      "peak and elastic part sought only up to this axial strain (paper Fig. 6a: 0.02 for the mud); 0: strain_limit"),
  DBL("calibration", "post_peak_strain", "1", 0, 0.5, 0, "0.005",
      "a test stops once the strain passed the peak by this much and the stress fell by post_peak_drop"),
  DBL("calibration", "post_peak_drop", "1", 0, 1, MINO | MAXO, "0.2", "fraction of the peak lost before a test may stop"),
  DBL("calibration", "elastic_pressure", "Pa", -1e9, 0, 0, "-0.1 MPa",
      "Table 4 E and nu come from the biaxial test at this confining stress (paper Fig. B5: -0.1 MPa)"),
  DBL("calibration", "elastic_low", "1", 0, 1, 0, "0.1", "elastic window: from this fraction of the peak deviator ..."),
  DBL("calibration", "elastic_high", "1", 0, 1, MINO, "0.5", "... to this fraction (before the peak)"),
  DBL("calibration", "style_window", "1", 0, 0.5, MINO, "0.005",
      "post-peak window (axial strain after the peak) in which the stress drop is measured"),
  DBL("calibration", "brittle_drop", "1", 0, 1, MINO | MAXO, "0.2", "brittle: the stress drops by at least this fraction of the peak in the window"),
  DBL("calibration", "ductile_drop", "1", 0, 1, MINO | MAXO, "0.05", "ductile: it drops by less than this; brittle-ductile between"),
  DBL("calibration", "circle_fraction", "1", 0, 0.5, MINO, "0.35",
      "radius of the measurement circle in the sample centre over min(width, height)"),
  DBL("calibration", "grip_fraction", "1", 0, 0.4, MINO | MAXO, "0.15",
      "direct tension: height of each grip band (particles moved with the grip) over the sample height"),
  INT("calibration", "workers", 0, 64, 0, "0", "tests run at once (one thread each); 0: [case] threads, or the cores"),
  DBL("calibration", "seating_pressure", "Pa", -1e8, 0, 0, "0 MPa",
      "bond under min(p, this) and unload to p before the test (PFC's seating stress); 0: bond at p, the paper's procedure (5.3)"),
  DBL("calibration", "strain_increment", "1", 0, 0.01, MAXO, "0",
      "quasi-static loading: the platens move by this axial strain, stop, and the sample is cycled to increment_ratio; 0: continuous at strain_rate"),
  DBL("calibration", "increment_ratio", "1", 0, 1, MINO, "1e-3", "solve ratio that ends each increment's relaxation"),
  DBL("calibration", "quasi_static_above", "Pa", -1e9, 0, 0, "-1000 MPa",
      "with strain_increment > 0, only the tests at confining stresses >= this load quasi-statically (0 MPa: the unconfined only)"),
  BOOL("calibration", "rate_check", "true",
       "repeat the first assembly's tests at 0, -0.1 and -4 MPa at half the strain rate (half the increment where quasi-static) and report the change"),
};

const doline_key_spec *doline_case_schema(size_t *n)
{
  if (n)
    *n = sizeof keys / sizeof keys[0];
  return keys;
}

const doline_section_spec *doline_case_sections_schema(size_t *n)
{
  if (n)
    *n = sizeof sections / sizeof sections[0];
  return sections;
}
