# Finds every dependency; a missing one stops configuration and names the Debian package.
find_package(PkgConfig QUIET)
if(NOT PkgConfig_FOUND)
  message(FATAL_ERROR "pkg-config not found: apt-get install -y pkg-config")
endif()

macro(doline_require found what pkg)
  if(NOT ${found})
    message(FATAL_ERROR "${what} not found: install the Debian package with `apt-get install -y ${pkg}` (or run `bash tools/setup.sh`)")
  endif()
endmacro()

find_package(GSL QUIET)
doline_require(GSL_FOUND "GSL (GNU Scientific Library)" libgsl-dev)

# LAPACK and BLAS through OpenBLAS (Debian's OpenBLAS contains LAPACK).
set(BLA_VENDOR OpenBLAS)
find_package(BLAS QUIET)
find_package(LAPACK QUIET)
doline_require(BLAS_FOUND "OpenBLAS (BLAS)" libopenblas-dev)
doline_require(LAPACK_FOUND "OpenBLAS (LAPACK)" libopenblas-dev)
if(NOT TARGET doline_lapack)
  add_library(doline_lapack INTERFACE)
  target_link_libraries(doline_lapack INTERFACE ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})
endif()

# SuiteSparse 5 (Debian 12) ships neither CMake nor pkg-config files for CHOLMOD.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig)
set(CHOLMOD_OK FALSE)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY AND SUITESPARSECONFIG_LIBRARY)
  set(CHOLMOD_OK TRUE)
endif()
doline_require(CHOLMOD_OK "SuiteSparse CHOLMOD" libsuitesparse-dev)
if(NOT TARGET doline_cholmod)
  add_library(doline_cholmod INTERFACE)
  target_include_directories(doline_cholmod INTERFACE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(doline_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
endif()

pkg_check_modules(HDF5 QUIET IMPORTED_TARGET hdf5)
doline_require(HDF5_FOUND "HDF5 C library" libhdf5-dev)

pkg_check_modules(INIH QUIET IMPORTED_TARGET inih)
doline_require(INIH_FOUND "libinih (INI parser)" libinih-dev)

pkg_check_modules(CAIRO QUIET IMPORTED_TARGET cairo)
doline_require(CAIRO_FOUND "cairo (PNG figures)" libcairo2-dev)

if(DOLINE_OPENMP)
  find_package(OpenMP QUIET COMPONENTS C)
  doline_require(OpenMP_C_FOUND "OpenMP for C" "gcc (libgomp) / libomp-dev")
endif()

set(DOLINE_HAVE_MPI OFF)
if(DOLINE_MPI)
  find_package(MPI QUIET COMPONENTS C)
  doline_require(MPI_C_FOUND "Open MPI (set -DDOLINE_MPI=OFF to build without ensembles over MPI)" "libopenmpi-dev openmpi-bin")
  set(DOLINE_HAVE_MPI ON)
endif()

find_library(MATH_LIBRARY m)
