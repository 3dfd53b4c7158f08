# Tests of the DEM tools: assembly generation, layers, void creation, measurement.
set(_unit test_dem_measure_lattice test_dem_strain_rate test_dem_voids test_dem_history
          test_dem_assembly_seed)
foreach(t IN LISTS _unit)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.c)
    doline_add_test(${t} SOURCES ${t}.c LIBS doline::dem LABELS unit)
  endif()
endforeach()
set(_verify test_dem_column test_dem_reduce)
foreach(t IN LISTS _verify)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.c)
    doline_add_test(${t} SOURCES ${t}.c LIBS doline::dem LABELS verify TIMEOUT 300)
  endif()
endforeach()
# Timing of the assembly generation (bench/RESULTS.md, section "DEM assembly").
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_dem_assembly.c)
  doline_add_test(bench_dem_assembly SOURCES bench_dem_assembly.c LIBS doline::dem LABELS long
                  TIMEOUT 7200)
endif()
