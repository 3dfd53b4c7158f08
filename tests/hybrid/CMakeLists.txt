# Hybrid DEM-BEM tests (issue 7): a bonded hexagonal lattice patch (lattice.h, the stand-in for a
# generated assembly) coupled to the BEM far field.
doline_add_test(test_hybrid_switch SOURCES test_hybrid_switch.c LIBS doline::coupling LABELS verify TIMEOUT 600)
doline_add_test(test_hybrid_farfield SOURCES test_hybrid_farfield.c LIBS doline::coupling LABELS unit)
# the static solve with the far field on the band against coupled dynamic relaxation (issue 10)
doline_add_test(test_hybrid_static SOURCES test_hybrid_static.c LIBS doline::coupling LABELS verify TIMEOUT 900)
doline_add_test(test_hybrid_guard SOURCES test_hybrid_guard.c LIBS doline::coupling LABELS verify TIMEOUT 600)
# particles that leave the patch are deleted and counted (the far field holds none)
doline_add_test(test_hybrid_escape SOURCES test_hybrid_escape.c LIBS doline::coupling LABELS verify TIMEOUT 600)
# a disk touching an interface wall beyond the band width joins the band (its wall force carried)
doline_add_test(test_hybrid_forced_band SOURCES test_hybrid_forced_band.c LIBS doline::coupling LABELS unit)
# a loose (unbonded) grain on the ground is not a surface particle of the profile
doline_add_test(test_hybrid_surface SOURCES test_hybrid_surface.c LIBS doline::coupling LABELS unit)
# R = 0.5 m lattice, 80 m x 52 m patch (4770 disks): ~30 s
doline_add_test(test_hybrid_cavity SOURCES test_hybrid_cavity.c LIBS doline::coupling LABELS verify
                ARGS 0.5 80 60 1e-7 5 TIMEOUT 900)
# finer lattice, R = 0.25 m (19 000 disks)
add_test(NAME test_hybrid_cavity_fine COMMAND test_hybrid_cavity 0.25 160 120 1e-7 5)
set_tests_properties(test_hybrid_cavity_fine PROPERTIES LABELS long TIMEOUT 3600
  ENVIRONMENT "DOLINE_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=2;OPENBLAS_NUM_THREADS=1")
# the full-DEM box of the R = 1 m lattice (46 000 disks) against the hybrid, side by side: ~10 min
add_test(NAME test_hybrid_fullbox COMMAND test_hybrid_cavity 1 40 30 1e-7 5 fullbox)
set_tests_properties(test_hybrid_fullbox PROPERTIES LABELS long TIMEOUT 7200
  ENVIRONMENT "DOLINE_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=2;OPENBLAS_NUM_THREADS=1")
# a generated Table B1 assembly (dem_assembly_generate) switched to the far field: ~30 s
doline_add_test(test_hybrid_assembly SOURCES test_hybrid_assembly.c LIBS doline::coupling LABELS verify TIMEOUT 900)
