# libdoline-io: errors, version, logging, progress, atomic writes and CRC-32, HDF5 run files,
# case files (libinih). Every io/*.c joins the library (doline_module globs them).
doline_module(io PRIVATE_DEPS PkgConfig::HDF5 PkgConfig::INIH GSL::gsl)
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
# The source revision (git describe) of the build, refreshed at every build (io/version.c).
set(_rev_h ${CMAKE_CURRENT_BINARY_DIR}/generated/doline_revision.h)
add_custom_target(doline_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${_rev_h} -P ${PROJECT_SOURCE_DIR}/cmake/DolineRevision.cmake
  BYPRODUCTS ${_rev_h} COMMENT "" VERBATIM)
add_dependencies(doline_io doline_revision)
target_include_directories(doline_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
