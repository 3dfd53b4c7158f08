# Test suite. Labels: unit (fast, also run under ASan+UBSan), verify (physics against
# closed forms and end-to-end pipelines, minutes at most), long (benchmarks CI skips).
# Every tests/DIR/CMakeLists.txt joins the suite.
file(GLOB _dirs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT _dirs)
foreach(f IN LISTS _dirs)
  get_filename_component(d ${f} DIRECTORY)
  add_subdirectory(${d})
endforeach()
