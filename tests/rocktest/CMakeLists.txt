doline_add_test(test_rocktest_fit SOURCES test_rocktest_fit.c LIBS doline::dem LABELS unit)
doline_add_test(test_rocktest_calibration SOURCES test_rocktest_calibration.c LIBS doline::dem
  LABELS verify TIMEOUT 900)
