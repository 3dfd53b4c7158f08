# Analytical references of libdoline-bem (bem/analytic_*.c), each checked on its own.
doline_add_test(test_analytic_lame_kirsch SOURCES test_lame_kirsch.c LIBS doline::bem LABELS unit)
doline_add_test(test_analytic_line_loads SOURCES test_line_loads.c LIBS doline::bem LABELS unit)
doline_add_test(test_analytic_mindlin SOURCES test_mindlin.c LIBS doline::bem LABELS unit)
