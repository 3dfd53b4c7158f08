# doline_module(NAME DEPS ... PRIVATE_DEPS ...): the library of a module directory from
# every *.c in it (so parallel work on one module never edits a shared source list).
# A directory without sources yet adds nothing.
function(doline_module name)
  cmake_parse_arguments(A "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
  list(SORT _src)
  if(_src)
    doline_add_library(${name} SOURCES ${_src} DEPS ${A_DEPS} PRIVATE_DEPS ${A_PRIVATE_DEPS})
  endif()
endfunction()
