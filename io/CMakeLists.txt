# libdoline-io: errors, version, logging, progress, atomic writes and CRC-32, HDF5 run files,
# case files (libinih). Every io/*.c joins the library (doline_module globs them).
doline_module(io PRIVATE_DEPS PkgConfig::HDF5 PkgConfig::INIH)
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
