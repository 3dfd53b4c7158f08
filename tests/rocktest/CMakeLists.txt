doline_add_test(test_rocktest_fit SOURCES test_rocktest_fit.c LIBS doline::dem LABELS unit)
