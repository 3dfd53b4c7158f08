# Analytical references of libdoline-bem (bem/analytic_*.c), each checked on its own.
doline_add_test(test_bem_lame_kirsch SOURCES test_lame_kirsch.c LIBS doline::bem LABELS unit)
doline_add_test(test_bem_line_loads SOURCES test_line_loads.c LIBS doline::bem LABELS unit)
