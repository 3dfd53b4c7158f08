# Test suite. Labels: unit (fast, also run under ASan+UBSan), verify (physics against
# closed forms and end-to-end pipelines, minutes at most), long (benchmarks CI skips).
foreach(dir io plot dem bem coupling apps linkage)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
