doline_add_test(test_rocktest_fit SOURCES test_rocktest_fit.c LIBS doline::dem LABELS unit)
doline_add_test(test_rocktest_hook SOURCES test_rocktest_hook.c LIBS doline::dem LABELS unit)
doline_add_test(test_rocktest_calibration SOURCES test_rocktest_calibration.c LIBS doline::dem
  LABELS verify TIMEOUT 900)
# The command end to end on the shipped alluvium case, reduced to one assembly and two
# pressures: every output file is written, the Table 4 has its eleven paper rows and names the
# samples' packing.
if(TARGET doline)
  add_test(NAME calibrate_command COMMAND sh -c
    "rm -rf cal-out && $<TARGET_FILE:doline> calibrate ${PROJECT_SOURCE_DIR}/cases/calibration-alluvium.ini --assemblies 1 --pressures '-0.5,-1' --no-rate-check --quiet --output cal-out && for f in table4.md table4.csv calibration.h5 fig6.png fig7.png; do test -s cal-out/$f || exit 1; done && test -e cal-out/calibrate.log && test $(grep -c '^| ' cal-out/table4.md) -ge 18 && grep -q 'seeds 1-1, packed by radius expansion' cal-out/table4.md && grep -q 'biaxial test at -0.5 MPa' cal-out/table4.md && rm -rf cal-out && $<TARGET_FILE:doline> calibrate ${PROJECT_SOURCE_DIR}/cases/calibration-alluvium.ini --assemblies 1 --pressures '-0.5,-1' --no-tension --no-rate-check --quiet --output cal-out && grep -q '^| Direct tension strength .* | nan | nan | 0 |' cal-out/table4.md && grep -q 'compression peaks\\.' cal-out/table4.md"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(calibrate_command PROPERTIES LABELS verify TIMEOUT 600)
endif()
