# libdoline-dem: the 2-D parallel-bond distinct element engine.
set(_omp "")
if(DOLINE_OPENMP)
  set(_omp OpenMP::OpenMP_C)
endif()
doline_module(dem DEPS doline::io PRIVATE_DEPS GSL::gsl PkgConfig::HDF5 doline_cholmod doline_lapack ${_omp})
# The hot loops call sqrt on non-negative arguments only: without errno handling gcc emits the
# bare sqrtsd instruction instead of a checked call; no trapping math lets it if-convert
# (neither reorders arithmetic: results are unchanged, bit for bit).
set_source_files_properties(contact.c cycle.c PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
