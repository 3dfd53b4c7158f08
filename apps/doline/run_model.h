/* What `doline run` modes dem and hybrid share (private to apps/doline).
 *
 * The flow of a DEM-based run (run_dem.c):
 *   run_setup_read      the case -> run_setup: every key checked, FILE:LINE messages, before any
 *                       output exists;
 *   run_model_build     materials, the generated, settled and bonded assembly (paper A2) of the
 *                       DEM box: the whole [domain] box (mode dem) or the [patch] (mode hybrid,
 *                       settled inside walls standing where the interface will be);
 *   attach              mode dem: run_dem_attach (walls stay); mode hybrid: run_hybrid_attach
 *                       (far field, the switch); either fills the callbacks of run_model;
 *   the void            [void] method M1-M4: run_void_execute (run_void.c); growth:
 *                       run_growth_execute (run_growth.c, subrosion rounds); both only go through
 *                       the callbacks, so they work alike in both modes.
 *
 * Coordinates (m): x = 0 at the box centre (the void's x is relative to it), y = 0 at the top of
 * the generated box; the DEM box spans y in [-H, 0] (mode dem: [domain] height; hybrid:
 * [patch] depth) and x in [-W/2, W/2]. Depths of the void are measured below y_surface, the mean
 * height of the settled surface. Displacements are from the reference state (bonded
 * equilibrium before the void, mode hybrid: the switch), up and right positive.
 * Stresses: compression negative. */
#ifndef DOLINE_APP_RUN_MODEL_H
#define DOLINE_APP_RUN_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "doline/case.h"
#include "doline/dem.h"
#include "doline/dem_assembly.h"
#include "doline/dem_static.h"
#include "doline/io.h"
#include "run.h"

#define RUN_MAX_MATERIALS 16
#define RUN_MAX_LAYERS 16

/* One [material.NAME] section. */
typedef struct run_material {
  char name[64];          /* NAME */
  dem_material mat;       /* micro-properties, SI, pb_phi in rad */
  double rmin, rmax;      /* m */
  double porosity;        /* placement porosity (-) */
  double surface_gap;     /* surface_gap: gs / radius_min (-) */
  double gap;             /* surface gap gs, m (surface_gap x radius_min) */
  double wall_emod;       /* Pa */
  double wall_friction;   /* (-) */
  double damping;         /* local damping alpha (-) */
  int has_bem;            /* 1 if bem_modulus and bem_poisson are set */
  double bem_E, bem_nu;   /* plane-strain far-field constants, Pa, (-) */
  double bulk_density;    /* kg/m^3 (given, or density x (1 - porosity)) */
  double k0;              /* (-) */
} run_material;

/* Reads one [material.NAME] section (section = "material.NAME"). */
int run_material_read(const doline_case *c, const char *section, run_material *m);

/* [domain] placement as dem_assembly_params.placement (DEM_PLACE_EXPAND or DEM_PLACE_DEPOSIT). */
int run_placement_read(const doline_case *c);

typedef struct run_setup {
  const doline_case *c;
  int hybrid;                        /* 1: mode hybrid, 0: mode dem */
  dem_solver solver;                 /* [case] solver */
  long long seed;
  int threads;                       /* 0: OpenMP default */
  const char *assembly_dir;          /* [case] assembly: a run directory whose checkpoint holds
                                      * the settled box to start from (NULL: generate it) */
  double width, height, gravity;     /* [domain], m, m/s^2 */
  /* [patch] (mode hybrid) */
  double patch_width, patch_depth, band_width, band_strain_limit;
  int stop_on_band_damage;
  /* materials and layers; layer[k].material indexes mat[] (depths below the settled top) */
  int nmat;
  run_material mat[RUN_MAX_MATERIALS];
  int nlayers;
  dem_layer layer[RUN_MAX_LAYERS];
  char layer_name[RUN_MAX_LAYERS][64];
  /* the DEM box: the assembly generation parameters (box, radii, seed, ratios, caps; layers
   * point into layer[]); ap.x0 = -W/2, ap.y0 = -H */
  dem_assembly_params ap;
  /* [void] */
  char method[8];                    /* "M1", "M2", "M3", "M4" or "growth" */
  int circle;                        /* shape: 1 circle, 0 half-ellipse */
  double void_depth, void_x, void_radius, eccentricity, area0; /* m, m, m, m, m^2 */
  dem_growth_law law;
  int deletion_steps, reduction_steps;
  int sites;                         /* [void] sites: the void at this many sites of one assembly */
  double site_spacing;               /* m: between neighbouring sites */
  double reduction_factor;           /* radius multiplier per step = 1 - [void] reduction_factor */
  int max_rounds, rounds_after_collapse;
  double max_removed_volume, min_removed_volume, collapse_threshold; /* m^3, m^3, m */
  /* [equilibrium] */
  double settle_ratio, round_ratio;
  int64_t settle_max_steps, round_max_steps;
  double bonded_ratio;               /* bonded cycling of the box: bonded_ratio, else round_ratio */
  int64_t bonded_max_steps;          /* its cap: bonded_max_steps, else round_max_steps */
  int check_interval;
  double timestep_safety;
  int density_scaling;
  /* [output] */
  int snapshot_rounds, checkpoint_rounds, pictures, xdmf;
  const char *picture_colour;        /* "displacement" | "shear" | "material" */
  const char *hole_test;             /* "auto" | "on" | "off" */
  double profile_spacing, profile_half_width, depression_threshold; /* m, m, (-) */
} run_setup;

/* Near field of the paper's comparison (B3, issue 5): |x - x_void| <= 40 m. */
#define RUN_NEAR_FIELD 40.0

/* Offset of site k (0-based) of [void] sites from [void] x: 0, +s, -s, +2 s, -2 s, ... */
static inline double run_site_offset(int k, double spacing)
{
  return (k % 2 ? 1.0 : -1.0) * (double)((k + 1) / 2) * spacing;
}

/* Reads and checks everything modes dem and hybrid need (DOLINE_EPARSE / DOLINE_ERANGE with a
 * FILE:LINE [section] key message); s->c = c. */
int run_setup_read(const doline_case *c, run_setup *s);

typedef struct run_model run_model;
typedef struct run_checkpoint run_checkpoint;

/* The model a void driver works on; the attach functions fill the callbacks. */
struct run_model {
  const run_setup *s;
  dem_sim *sim;
  dem_assembly_report assembly;  /* how the DEM box was generated */
  double y_surface;              /* m: mean settled surface height (depth reference) */
  double x_min, x_max;           /* m: the surface profile's extent (whole box for dem; the
                                  * [domain] width for hybrid: the stitched profile) */
  int resume_rounds;             /* set before attach: the sim is a growth checkpoint's, taken
                                  * in the rounds (hybrid: switched already, so attach only
                                  * rebuilds the far field and restore_reference the coupling) */
  /* Equilibrium to the solve ratio target within max_steps (mode dem: dem_equilibrate with
   * s->solver; hybrid: coupled cycling); *ratio and *steps (may be NULL) get the last ratio
   * and the steps taken. DOLINE_ENOCONV when the cap was reached (state kept). */
  int (*equilibrate)(run_model *m, double target, int64_t max_steps, double *ratio, int64_t *steps);
  /* After particles were deleted or radii changed (hybrid: the coupled time step). May be NULL. */
  int (*changed)(run_model *m);
  /* Surface displacement since the reference state at x[n] (ascending, m): u[2i] = (ux, uy). */
  int (*surface)(run_model *m, const double *x, size_t n, double *u);
  /* Resets the reference state of the surface displacements to now (before the void). */
  int (*reset_reference)(run_model *m);
  /* The reference state of the surface displacements as a blob (malloc'ed) and back, for
   * checkpoints in the rounds: after restore_reference, surface() measures from the reference
   * the blob was packed at. NULL when the mode cannot (its rounds write no checkpoints). */
  int (*pack_reference)(run_model *m, void **blob, size_t *size);
  int (*restore_reference)(run_model *m, const void *blob, size_t size);
  void *ctx;                     /* the attach function's own state */
  void (*detach)(run_model *m);  /* frees ctx (may be NULL) */
};

/* Creates the sim, adds the materials and generates the DEM box (s->ap). rep in m->assembly.
 * dir not NULL (and checkpoint_rounds > 0): checkpoints of stage "settling" into dir every
 * [output] checkpoint_interval (600 s when 0) of wall time while the box settles. */
int run_model_build(const run_setup *s, run_model *m, const char *dir, doline_progress *pg);
/* Continues the generation from a checkpoint of stage "settling" (run_model_restore, then
 * dem_assembly_resume with the case's materials): m as run_model_build leaves it, bit for bit. */
int run_model_resume_settling(const run_setup *s, run_model *m, run_checkpoint *ck, const char *dir,
                              doline_progress *pg);
/* Detaches and destroys the sim. */
void run_model_free(run_model *m);

/* mode dem (run_dem.c): the box keeps its walls; dynamic/static equilibrium by s->solver. */
int run_dem_attach(run_model *m, doline_h5 *h5);
/* mode hybrid (run_hybrid.c): far field from the case's layers and bem_* constants, the switch,
 * coupled equilibrium, the stitched profile, the band guard; what it did goes into h5 (/hybrid). */
int run_hybrid_attach(run_model *m, doline_h5 *h5);

/* [void] method M1-M4 (run_void.c): installs the circular cavity, equilibrates, writes /profile,
 * the CSV and the PNG into dir, fills res. */
int run_void_execute(run_model *m, doline_h5 *h5, const char *dir, doline_progress *pg,
                     run_results *res);
/* [void] method growth (run_growth.c): subrosion rounds (paper B5.1) to the stopping criterion,
 * per-round records in h5 and CSV, collapse onset, T/D and De/Di, a checkpoint when
 * run_checkpoint_due says so; fills res. resume (not NULL: a checkpoint of stage "growth"
 * whose sim m already holds) continues after its round. */
int run_growth_execute(run_model *m, doline_h5 *h5, const char *dir, doline_progress *pg,
                       struct run_checkpoint *resume, run_results *res);

/* ---- particle pictures (run_picture.c; any driver) ------------------------------------- */

/* The particle positions (by ID) and the bond-break count of a reference state (e.g. the one
 * reset_reference sets), for the displacement colouring and the breaks marked in a picture. */
typedef struct run_picture_ref run_picture_ref;
int run_picture_ref_create(const run_model *m, run_picture_ref **out);
void run_picture_ref_destroy(run_picture_ref *ref);
/* A PNG of the DEM box now (paper Figs. 8-11): disks coloured by s->picture_colour
 * (displacement: |u| since ref in mm; shear: the largest shear stress of the particle's intact
 * bonds in MPa; material: by material), bonds broken since ref marked as red segments between
 * the two particles (or at the bond centre when one is gone). ref NULL: displacement colouring
 * falls back to material. title may be NULL. */
int run_picture_write(const run_model *m, const run_picture_ref *ref, const char *path,
                      const char *title);

/* ---- additions (run-dem) ---- */

/* The whole DEM-based run into an open run file (run_exec.c calls it once the output
 * directory, log and run file exist): build, attach (dem or hybrid), the void; res filled. */
int run_dem_execute(const run_setup *s, doline_h5 *h5, const char *dir, int quiet,
                    struct run_checkpoint *resume, struct run_checkpoint *from, run_results *res);
/* A one-line description of the setup for the log. */
void run_dem_describe(const run_setup *s, char *buf, size_t size);

/* ---- checkpoints and restart (ckpt, run_checkpoint.c; issue 9) --------------------------- */

#define RUN_CHECKPOINT "checkpoint.ck"           /* the newest good checkpoint of a run */
#define RUN_CHECKPOINT_PREV "checkpoint.prev.ck" /* the one before it */

/* Writes DIR/checkpoint.ck (doline/io.h container) with the sections "meta" (stage, round,
 * doline version), "sim" (the DEM snapshot, dem_snapshot_write_mem), "model" and "driver"
 * (the callers' blobs, bytes as given; NULL with size 0: empty). stage: 1-31 characters naming
 * where the run is ("void", "growth", ...); round: the driver's counter. The new file is
 * written completely (atomically) before the previous checkpoint.ck is renamed to
 * checkpoint.prev.ck and the new one into place, so a crash at any moment leaves at least one
 * complete checkpoint. */
int run_checkpoint_write(const char *dir, const char *stage, long long round, const dem_sim *sim,
                         const void *model_blob, size_t model_size, const void *driver_blob,
                         size_t driver_size);
/* The same with any n named sections of the caller's instead of "model" and "driver" (e.g. the
 * GROWTH_NSECTIONS of run_growth_int.h); names must not be "meta" or "sim". Read them back
 * with run_checkpoint_section. */
int run_checkpoint_write_sections(const char *dir, const char *stage, long long round,
                                  const dem_sim *sim, size_t n, const char *const *names,
                                  const void *const *data, const size_t *sizes);

/* Whether a driver should checkpoint at the end of round `round` (1-based): every [output]
 * checkpoint_rounds rounds, or once [output] checkpoint_interval seconds of wall time passed
 * since *last (doline_clock_seconds(): set it when the rounds start; it is reset to now
 * whenever this returns 1). Always 0 when checkpoint_rounds = 0 (no checkpoints). */
int run_checkpoint_due(const run_setup *s, long long round, double *last);

/* A checkpoint read back; the caller owns sim, model and driver (run_checkpoint_free). */
struct run_checkpoint {
  char stage[32];
  long long round;
  dem_sim *sim;
  void *model;           /* malloc'ed copy (NULL when empty) */
  size_t model_size;
  void *driver;          /* malloc'ed copy (NULL when empty) */
  size_t driver_size;
  char path[4200];       /* the file it came from */
  int fallback;          /* 1: checkpoint.ck was missing or damaged, checkpoint.prev.ck used */
  doline_ckpt *file;     /* the verified file, for run_checkpoint_section */
};

/* Reads DIR/checkpoint.ck; when it is missing or damaged (any section, the snapshot included)
 * logs a warning with the reason and falls back to DIR/checkpoint.prev.ck. Both unusable:
 * DOLINE_ECORRUPT (DOLINE_EIO when neither exists) with a message naming both files and why.
 * "meta" and "sim" must be there; "model" and "driver" are empty when absent. */
int run_checkpoint_read(const char *dir, run_checkpoint *ck);
/* A section of the checkpoint read (doline_ckpt_section: DOLINE_ECORRUPT when missing); the
 * data stay valid until run_checkpoint_free. Its ctx form suits growth_state_restore. */
int run_checkpoint_section(const run_checkpoint *ck, const char *name, const void **data, size_t *size);
int run_checkpoint_get(void *ck, const char *name, const void **data, size_t *size);

/* The run_model's own state as the "model" blob (malloc'ed): the case file's path and the
 * effective case text (so that --resume needs nothing but the checkpoint), the assembly
 * report, y_surface, x_min, x_max. The sim travels as the "sim" section. */
int run_model_pack(const run_model *m, void **blob, size_t *size);
/* The case path and text of a "model" blob (malloc'ed), to rebuild the setup on resume. */
int run_model_blob_case(const void *blob, size_t size, char **case_path, char **case_text);
/* The case a checkpoint holds, parsed with its relative paths taken from the original case
 * file's directory (so it is the case of the run that wrote the checkpoint). */
int run_checkpoint_case(const run_checkpoint *ck, doline_case **c);
/* The directory part of a path ("." without one), malloc'ed: where a case's relative paths
 * refer to. */
char *run_path_dir(const char *path);
/* Fills m (as run_model_build would, without generating) from a checkpoint read: the sim
 * moves from ck to m (ck->sim becomes NULL), its thread count set from s; the rest from
 * ck->model. DOLINE_ECORRUPT when the blob is not a model. */
int run_model_restore(const run_setup *s, run_model *m, run_checkpoint *ck);

/* ---- a stored assembly ([case] assembly; run_assembly_source.c) -------------------------- */

/* Reads the checkpoint of the run directory dir for case c's [case] assembly: it must be of
 * stage "assembly" (the settled, bonded box before any void) and its case must agree with c
 * on everything that makes the box: every key of [domain], [equilibrium] and [layer.*], the
 * particle, contact and bond keys of [material.*] (the same sections in the same order; the
 * far field's bem_modulus, bem_poisson, bulk_density, k0 may differ), [patch] width and
 * depth in mode hybrid, and [case] mode and seed (numbers compared in SI, defaults included).
 * Anything else ([void], [output], [bem], the band, [case] solver, threads, ...) may differ. A mismatch: DOLINE_EINVAL with
 * `CASE:LINE: [section] key: ...` naming both values. On success ck holds the box for
 * run_model_restore; the caller frees it with run_checkpoint_free. */
int run_assembly_source_read(const doline_case *c, const char *dir, run_checkpoint *ck);
void run_checkpoint_free(run_checkpoint *ck); /* frees the contents, leaves ck zeroed */

#endif
