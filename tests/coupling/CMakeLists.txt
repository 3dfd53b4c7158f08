doline_add_test(test_cpl_transfer SOURCES test_transfer.c LIBS doline::coupling LABELS unit)
doline_add_test(test_cpl_profile SOURCES test_profile.c LIBS doline::coupling LABELS unit)
doline_add_test(test_cpl_morphology SOURCES test_morphology.c LIBS doline::coupling LABELS unit)
