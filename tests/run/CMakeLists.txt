# Tests of `doline run` (the run framework, mode bem) and `doline ensemble`, run as a user
# runs them.
set(_bin $<TARGET_FILE:doline>)
doline_add_test(test_run_bem SOURCES test_run_bem.c LIBS doline::io doline::bem LABELS verify
  ARGS ${_bin} ${CMAKE_CURRENT_BINARY_DIR}/run-bem TIMEOUT 300)
doline_add_test(test_run_errors SOURCES test_run_errors.c LIBS doline::io LABELS unit
  ARGS ${_bin} ${CMAKE_CURRENT_BINARY_DIR}/run-errors TIMEOUT 120)
add_dependencies(test_run_bem doline)
add_dependencies(test_run_errors doline)
doline_add_test(test_run_io SOURCES test_run_io.c LIBS doline::io LABELS unit
  ARGS ${CMAKE_CURRENT_BINARY_DIR}/run-io)
