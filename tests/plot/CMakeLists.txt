# Tests of libdoline-plot. The PNG checks read the images back with cairo, so they link it too.
# cairo's font cache and fontconfig's configuration live until exit: lsan.supp suppresses
# leaks inside libfontconfig only (our own allocations stay checked).
set(_plot_tests test_plot_ticks test_plot_figure test_plot_picture test_plot_gallery)
foreach(t IN LISTS _plot_tests)
  doline_add_test(${t} SOURCES ${t}.c LIBS doline::plot PkgConfig::CAIRO LABELS unit)
  set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endforeach()
