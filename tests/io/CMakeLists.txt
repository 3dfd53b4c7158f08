doline_add_test(test_error SOURCES test_error.c LIBS doline::io LABELS unit)
