# Tests of the DEM tools: assembly generation, layers, void creation, measurement.
set(_unit test_tools_measure_lattice test_tools_strain_rate test_tools_voids test_tools_history
          test_tools_assembly_seed test_cavity)
foreach(t IN LISTS _unit)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.c)
    doline_add_test(${t} SOURCES ${t}.c LIBS doline::dem LABELS unit)
    # threads that sleep when idle: spinning OpenMP threads crawl on a loaded machine
    set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "OMP_WAIT_POLICY=passive")
  endif()
endforeach()
set(_verify test_tools_column test_tools_assembly_deposit)
foreach(t IN LISTS _verify)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.c)
    doline_add_test(${t} SOURCES ${t}.c LIBS doline::dem LABELS verify TIMEOUT 300)
    set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "OMP_WAIT_POLICY=passive")
  endif()
endforeach()
# Timing of the assembly generation (bench/RESULTS.md, section "DEM assembly").
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_dem_assembly.c)
  doline_add_test(bench_dem_assembly SOURCES bench_dem_assembly.c LIBS doline::dem LABELS long
                  TIMEOUT 7200)
  set_property(TEST bench_dem_assembly APPEND PROPERTY ENVIRONMENT "OMP_WAIT_POLICY=passive")
endif()
# The excavation increment by dynamic relaxation, the static step and both, side by side, from a
# run checkpoint (issue 10; bench/RESULTS.md): a program, not a test.
add_executable(bench_void_solvers bench_void_solvers.c)
target_link_libraries(bench_void_solvers PRIVATE doline::dem doline::io m)
