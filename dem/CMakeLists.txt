# libdoline-dem: the 2-D parallel-bond distinct element engine.
set(_omp "")
if(DOLINE_OPENMP)
  set(_omp OpenMP::OpenMP_C)
endif()
doline_module(dem DEPS doline::io PRIVATE_DEPS GSL::gsl PkgConfig::HDF5 doline_cholmod doline_lapack ${_omp})
