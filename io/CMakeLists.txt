# libdoline-io: errors, version, logging, progress, case files (libinih), HDF5 run files, checkpoints.
doline_add_library(io
  SOURCES error.c version.c
  PRIVATE_DEPS PkgConfig::HDF5 PkgConfig::INIH)
set(_features "")
if(DOLINE_OPENMP)
  string(APPEND _features "openmp ")
endif()
if(DOLINE_HAVE_MPI)
  string(APPEND _features "mpi ")
endif()
if(DOLINE_SANITIZE)
  string(APPEND _features "sanitize ")
endif()
string(STRIP "${_features}" _features)
target_compile_definitions(doline_io PRIVATE
  DOLINE_VERSION_STRING="${PROJECT_VERSION}" DOLINE_FEATURES_STRING="${_features}")
