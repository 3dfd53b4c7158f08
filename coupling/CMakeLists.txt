# libdoline-coupling: interface band, transfer operators and the hybrid driver.
set(_deps doline::io)
foreach(lib dem bem)
  if(TARGET doline::${lib})
    list(APPEND _deps doline::${lib})
  endif()
endforeach()
doline_module(coupling DEPS ${_deps} PRIVATE_DEPS GSL::gsl doline_cholmod doline_lapack)
