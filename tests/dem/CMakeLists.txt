# DEM engine tests (issue 4): closed forms and conservation laws.
set(_dem_unit test_dem_restitution test_dem_threads test_dem_pbond_pair test_dem_chain
  test_dem_restart test_dem_history test_dem_blowup test_assembly_anneal test_assembly_resume test_rocktest_cutoff
  test_rocktest_unconfined test_rocktest_stiffness_rest test_bond_anneal_lists test_dem_cycle_ratio
  test_rocktest_placement test_dem_guards)
foreach(t IN LISTS _dem_unit)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.c)
    doline_add_test(${t} SOURCES ${t}.c LIBS doline::dem LABELS unit)
  endif()
endforeach()
set(_dem_verify test_dem_lattice test_dem_energy test_rocktest_quasistatic)
foreach(t IN LISTS _dem_verify)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.c)
    doline_add_test(${t} SOURCES ${t}.c LIBS doline::dem LABELS verify)
  endif()
endforeach()
# Threads sleep rather than spin at barriers: on a busy shared machine (CI runs beside other
# jobs) spinning makes small multi-threaded tests crawl; results do not depend on it.
foreach(t IN LISTS _dem_unit _dem_verify)
  if(TEST ${t})
    set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "OMP_WAIT_POLICY=passive")
  endif()
endforeach()
