# libdoline-io: errors, logging, progress, case files (libinih), HDF5 run files, checkpoints.
doline_add_library(io
  SOURCES error.c
  PRIVATE_DEPS PkgConfig::HDF5 PkgConfig::INIH)
