# Tests of the programs in apps/, run as a user runs them.
doline_add_test(test_bem_bench SOURCES test_bem_bench.c LIBS doline::bem LABELS verify
  ARGS $<TARGET_FILE:bem-bench> ${CMAKE_CURRENT_BINARY_DIR}/bem-bench-out)
doline_add_test(test_bem_bench_args SOURCES test_bem_bench_args.c LABELS unit
  ARGS $<TARGET_FILE:bem-bench> ${CMAKE_CURRENT_BINARY_DIR}/bem-bench-args)
add_dependencies(test_bem_bench bem-bench)
add_dependencies(test_bem_bench_args bem-bench)
