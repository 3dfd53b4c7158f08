# Tests of libdoline-bem against closed forms (Lame, Kirsch, uniaxial strain) and the
# benchmark reference numbers of DESIGN.md section 8.
doline_add_test(test_bem_lame SOURCES test_bem_lame.c LIBS doline::bem LABELS unit)
doline_add_test(test_bem_kirsch SOURCES test_bem_kirsch.c LIBS doline::bem LABELS unit)
doline_add_test(test_bem_convergence SOURCES test_bem_convergence.c LIBS doline::bem LABELS unit)
doline_add_test(test_bem_benchmark SOURCES test_bem_benchmark.c LIBS doline::bem LABELS verify)
doline_add_test(test_bem_layers SOURCES test_bem_layers.c LIBS doline::bem LABELS unit)
doline_add_test(test_bem_operator SOURCES test_bem_operator.c LIBS doline::bem doline_lapack LABELS verify)
doline_add_test(test_bem_halfplane SOURCES test_bem_halfplane.c LIBS doline::bem LABELS verify)
doline_add_test(test_bem_ground SOURCES test_bem_ground.c LIBS doline::bem LABELS verify)
doline_add_test(test_bem_mesh_sizes SOURCES test_bem_mesh_sizes.c LIBS doline::bem LABELS unit)
doline_add_test(bench_bem SOURCES bench_bem.c LIBS doline::bem LABELS long)
doline_add_test(test_bem_api SOURCES test_bem_api.c LIBS doline::bem LABELS unit)
doline_add_test(test_bem_shapes SOURCES test_bem_shapes.c LIBS doline::bem LABELS unit)
