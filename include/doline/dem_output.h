/* doline/dem_output.h: particle snapshots in an HDF5 run file and the XDMF sidecar that lets
 * ParaView open them (part of libdoline-dem; DESIGN.md section 6).
 *
 * A snapshot is a group (e.g. "/snapshots/000003") holding, for the N particles in ascending
 * ID order and the M intact bonds:
 *   id[N] (int64), xy[N][2] (m), theta[N] (rad), v[N][2] (m/s), omega[N] (rad/s),
 *   radius[N] (m), material[N] (int64), displacement[N][2] (m, only with a reference state;
 *   NaN for particles the reference lacks), bonds[M][2] (int64: rows of the particle arrays),
 *   bond_force[M][3] (normal force N tension positive, shear force N, moment N m) and
 *   bond_sigma[M] (largest normal edge stress, Pa, COMPRESSION NEGATIVE),
 * with string attributes "time" (s), "step", "particles", "bonds".
 * This is for looking at and post-processing results; exact restart uses dem snapshots of the
 * engine (dem.h), which keep contact histories too. */
#ifndef DOLINE_DEM_OUTPUT_H
#define DOLINE_DEM_OUTPUT_H

#include <stddef.h>

#include "doline/dem.h"
#include "doline/io.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Positions of a reference state by particle ID, for displacements (all arrays n long). */
typedef struct dem_snapshot_ref {
  int n;
  const int *ids;   /* ascending */
  const double *x;  /* m */
  const double *y;  /* m */
} dem_snapshot_ref;

/* Writes the snapshot group (which must not exist yet). ref may be NULL (no displacement). */
int dem_h5_write_snapshot(const dem_sim *sim, doline_h5 *h, const char *group,
                          const dem_snapshot_ref *ref);

/* Writes an XDMF 3 file at xdmf_path describing the snapshot groups (in the file open as h,
 * referred to from the XML as h5_name, usually the HDF5 file name relative to the XDMF file)
 * as a temporal collection: the particles as a Polyvertex grid with every per-particle array
 * as an attribute, the bonds as a Polyline grid on the same points. Written atomically. */
int dem_xdmf_write(doline_h5 *h, const char *h5_name, const char *xdmf_path,
                   const char *const *groups, size_t ngroups);

#ifdef __cplusplus
}
#endif
#endif
