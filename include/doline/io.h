/* doline/io.h: the shared I/O layer (libdoline-io): version, logging, progress,
 * HDF5 run files, atomic checkpoint writes. Case files are in doline/case.h. */
#ifndef DOLINE_IO_H
#define DOLINE_IO_H

#include "doline/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* "MAJOR.MINOR.PATCH" of the installed libraries. */
const char *doline_version(void);

/* Space-separated optional features this build has, e.g. "openmp mpi". */
const char *doline_build_features(void);

#ifdef __cplusplus
}
#endif
#endif
