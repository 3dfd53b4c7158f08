doline_add_test(test_error SOURCES test_error.c LIBS doline::io LABELS unit)
doline_add_test(test_crc_atomic SOURCES test_crc_atomic.c LIBS doline::io LABELS unit)
doline_add_test(test_log_progress SOURCES test_log_progress.c LIBS doline::io LABELS unit)
doline_add_test(test_h5file SOURCES test_h5file.c LIBS doline::io LABELS unit)
