doline_add_test(test_dem_snapshot_h5 SOURCES test_snapshot_h5.c LIBS doline::dem LABELS unit)
doline_add_test(test_dem_snapshot_damage SOURCES test_snapshot_damage.c LIBS doline::dem LABELS unit)
