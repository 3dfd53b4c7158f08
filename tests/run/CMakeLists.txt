# Tests of `doline run` (the run framework, mode bem) and `doline ensemble`, run as a user
# runs them.
set(_bin $<TARGET_FILE:doline>)
doline_add_test(test_run_bem SOURCES test_run_bem.c LIBS doline::io doline::bem LABELS verify
  ARGS ${_bin} ${CMAKE_CURRENT_BINARY_DIR}/run-bem TIMEOUT 300)
doline_add_test(test_run_errors SOURCES test_run_errors.c LIBS doline::io LABELS unit
  ARGS ${_bin} ${CMAKE_CURRENT_BINARY_DIR}/run-errors TIMEOUT 120)
add_dependencies(test_run_bem doline)
add_dependencies(test_run_errors doline)
# Mode dem (issue 5): the coarse benchmark end to end (about 15 s on 2 loaded cores), and
# the setup's refusals.
doline_add_test(test_run_dem SOURCES test_run_dem.c LIBS doline::io LABELS verify
  ARGS ${_bin} ${CMAKE_CURRENT_BINARY_DIR}/run-dem TIMEOUT 600)
doline_add_test(test_run_dem_errors SOURCES test_run_dem_errors.c LIBS doline::io LABELS unit
  ARGS ${_bin} ${CMAKE_CURRENT_BINARY_DIR}/run-dem-errors TIMEOUT 120)
add_dependencies(test_run_dem doline)
add_dependencies(test_run_dem_errors doline)
# [void] sites (issue 5 item 1): the void at three sites of one widened coarse box; site 2 must
# be the run of the stored box with its void there, bit for bit (one thread).
doline_add_test(test_run_sites SOURCES test_run_sites.c LIBS doline::io LABELS verify
  ARGS ${_bin} ${CMAKE_CURRENT_BINARY_DIR}/run-sites TIMEOUT 600)
add_dependencies(test_run_sites doline)
set_property(TEST test_run_sites APPEND PROPERTY ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
# The diagnostic BEM box of run_void (issue 5 item 1): the benchmark's box, and the released
# geostatic forces as a load = the excavation.
doline_add_test(test_run_void_load SOURCES test_run_void_load.c ${PROJECT_SOURCE_DIR}/apps/doline/run_void_load.c
  LIBS doline::io doline::bem doline::dem LABELS unit)
target_include_directories(test_run_void_load PRIVATE ${PROJECT_SOURCE_DIR}/apps/doline)
# The frame test of run_void_elastic.c (cut to the frame) on the bonded lattice of known tensor.
doline_add_test(test_run_dem_frame SOURCES test_run_dem_frame.c ${PROJECT_SOURCE_DIR}/apps/doline/run_void_elastic.c
  ${PROJECT_SOURCE_DIR}/apps/doline/run_void_load.c LIBS doline::io doline::bem doline::dem LABELS unit)
target_include_directories(test_run_dem_frame PRIVATE ${PROJECT_SOURCE_DIR}/apps/doline ${PROJECT_SOURCE_DIR}/tests/hybrid)
doline_add_test(test_run_io SOURCES test_run_io.c LIBS doline::io LABELS unit
  ARGS ${CMAKE_CURRENT_BINARY_DIR}/run-io)
# 93-115 s each on the slow machine of session 10. (Session 9 raised the timeout to 1500 s when the
# stiffness cross-check's sample, not at rest, took 146-194 s per task; it rests since c3238a1.)
doline_add_test(test_ensemble SOURCES test_ensemble.c LIBS doline::io LABELS verify
  ARGS ${_bin} ${CMAKE_CURRENT_BINARY_DIR}/ensemble TIMEOUT 600)
# The same under mpirun (-np 2, then -np 3); skipped (77) without mpirun or without MPI.
add_test(NAME test_ensemble_mpi COMMAND test_ensemble ${_bin} ${CMAKE_CURRENT_BINARY_DIR}/ensemble-mpi mpi)
set_tests_properties(test_ensemble_mpi PROPERTIES LABELS verify TIMEOUT 600 SKIP_RETURN_CODE 77
  ENVIRONMENT "DOLINE_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=2;OPENBLAS_NUM_THREADS=1")
add_dependencies(test_ensemble doline)
foreach(t test_run_bem test_run_errors test_run_dem test_run_dem_errors test_run_sites test_run_io test_ensemble test_ensemble_mpi)
  set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endforeach()
# [void] method = growth (issue 8): the round loop of run_growth.c through the run_model
# callbacks, on a small bonded packing (strong: cavity sustained; weak: collapse detected).
doline_add_test(test_run_growth SOURCES test_run_growth.c ${PROJECT_SOURCE_DIR}/apps/doline/run_growth.c
  ${PROJECT_SOURCE_DIR}/apps/doline/run_growth_state.c
  ${PROJECT_SOURCE_DIR}/apps/doline/run_growth_picture.c ${PROJECT_SOURCE_DIR}/apps/doline/run_cracks.c
  ${PROJECT_SOURCE_DIR}/apps/doline/run_checkpoint.c
  ${PROJECT_SOURCE_DIR}/apps/doline/run_results.c
  LIBS doline::dem doline::io doline::plot doline::coupling LABELS verify
  ARGS ${CMAKE_CURRENT_BINARY_DIR}/run-growth TIMEOUT 600)
target_include_directories(test_run_growth PRIVATE ${PROJECT_SOURCE_DIR}/apps/doline)
set_property(TEST test_run_growth APPEND PROPERTY ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
# The paper's behaviours (issue 8 item 2): mud, alluvium and salt growth in a small full-DEM box
# (~6 CPU-min: long, CI skips it); then alluvium-on-mud and salt-on-mud in the same box against
# the uniform runs' onset volumes (~8 CPU-min; the fixture runs the uniform test first).
doline_add_test(test_growth_behaviour SOURCES test_growth_behaviour.c LIBS doline::io LABELS long
  ARGS ${_bin} ${CMAKE_CURRENT_BINARY_DIR}/growth-behaviour TIMEOUT 3600)
add_dependencies(test_growth_behaviour doline)
set_property(TEST test_growth_behaviour PROPERTY FIXTURES_SETUP growth_uniform)
add_test(NAME test_growth_layered COMMAND test_growth_behaviour ${_bin} ${CMAKE_CURRENT_BINARY_DIR}/growth-layered
  layered ${CMAKE_CURRENT_BINARY_DIR}/growth-behaviour)
set_tests_properties(test_growth_layered PROPERTIES LABELS long TIMEOUT 3600 FIXTURES_REQUIRED growth_uniform
  ENVIRONMENT "DOLINE_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1;OPENBLAS_NUM_THREADS=1")
# doline report (issue 8): Tables 5 and 6 from synthetic growth run files.
doline_add_test(test_run_growth_report SOURCES test_run_growth_report.c LIBS doline::io LABELS unit
  ARGS ${_bin} ${CMAKE_CURRENT_BINARY_DIR}/run-growth-report TIMEOUT 120)
add_dependencies(test_run_growth_report doline)
# The growth state as checkpoint sections (issue 8; for the checkpoints of issue 10).
doline_add_test(test_run_growth_state SOURCES test_run_growth_state.c
  ${PROJECT_SOURCE_DIR}/apps/doline/run_growth_state.c LIBS doline::io doline::dem LABELS unit)
target_include_directories(test_run_growth_state PRIVATE ${PROJECT_SOURCE_DIR}/apps/doline)
# Checkpoints of doline run (issue 9): newest / previous, fall-back with a warning.
doline_add_test(test_run_checkpoint SOURCES test_run_checkpoint.c
  ${PROJECT_SOURCE_DIR}/apps/doline/run_checkpoint.c LIBS doline::io doline::dem LABELS unit)
target_include_directories(test_run_checkpoint PRIVATE ${PROJECT_SOURCE_DIR}/apps/doline)
# doline run --resume (issue 9): killed with SIGKILL during the void and resumed = the
# uninterrupted run bit for bit; a blow-up in a resumed run; nothing to resume.
doline_add_test(test_run_resume SOURCES test_run_resume.c LIBS doline::io doline::dem LABELS verify
  ARGS ${_bin} ${CMAKE_CURRENT_BINARY_DIR}/run-resume TIMEOUT 900)
add_dependencies(test_run_resume doline)
set_property(TEST test_run_resume APPEND PROPERTY ENVIRONMENT "OMP_WAIT_POLICY=passive"
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
# mode hybrid end to end (issue 7): the quick start, M1 against mode bem of the same constants,
# the band guard; ~3-4 min on 2 loaded cores (9 min with a benchmark beside it)
doline_add_test(test_run_hybrid SOURCES test_run_hybrid.c LIBS doline::io LABELS verify
  ARGS ${_bin} ${CMAKE_CURRENT_BINARY_DIR}/run-hybrid TIMEOUT 1200)
add_dependencies(test_run_hybrid doline)
set_property(TEST test_run_hybrid APPEND PROPERTY ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
# particle pictures of run_picture.c (any DEM-based driver): displacement by ID, broken bonds
doline_add_test(test_run_picture SOURCES test_run_picture.c ${PROJECT_SOURCE_DIR}/apps/doline/run_picture.c
  ${PROJECT_SOURCE_DIR}/apps/doline/run_cracks.c
  LIBS doline::io doline::dem doline::plot PkgConfig::CAIRO LABELS unit ARGS ${CMAKE_CURRENT_BINARY_DIR}/run-picture)
target_include_directories(test_run_picture PRIVATE ${PROJECT_SOURCE_DIR}/apps/doline)
set_property(TEST test_run_picture APPEND PROPERTY ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
# the crack marks of the broken bonds (run_cracks.c): place, length, orientation, torn-apart pairs
doline_add_test(test_run_cracks SOURCES test_run_cracks.c ${PROJECT_SOURCE_DIR}/apps/doline/run_cracks.c
  LIBS doline::dem LABELS unit)
target_include_directories(test_run_cracks PRIVATE ${PROJECT_SOURCE_DIR}/apps/doline)
# The frame test at several depths of a stored assembly (DESIGN.md section 8: moduli vary with
# depth; bench/RESULTS.md "Full-DEM benchmark"): a program, not a test.
add_executable(frame_depths frame_depths.c ${PROJECT_SOURCE_DIR}/apps/doline/run_void_elastic.c
  ${PROJECT_SOURCE_DIR}/apps/doline/run_void_load.c)
target_link_libraries(frame_depths PRIVATE doline::io doline::bem doline::dem m)
target_include_directories(frame_depths PRIVATE ${PROJECT_SOURCE_DIR}/apps/doline)
# Surface profiles of several runs on one figure (the particle-size series of issue 5 item 3):
# a program, not a test.
add_executable(profile_overlay profile_overlay.c)
target_link_libraries(profile_overlay PRIVATE doline::plot doline::io m)
