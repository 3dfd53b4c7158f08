# Shared compile settings and the helpers every module uses.
set(DOLINE_WARNINGS -Wall -Wextra -Wshadow -Wno-unused-parameter)
if(DOLINE_WERROR)
  list(APPEND DOLINE_WARNINGS -Werror)
endif()
option(DOLINE_FUZZ "Build the libFuzzer harnesses (needs clang; implies ASan + UBSan)" OFF)
if(DOLINE_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DOLINE_FUZZ needs clang: cmake -DCMAKE_C_COMPILER=clang -DDOLINE_FUZZ=ON (apt-get install -y clang)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DOLINE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# doline_add_library(NAME SOURCES ... [DEPS ...] [PRIVATE_DEPS ...])
# Creates shared library libdoline-NAME, target doline_NAME, alias doline::NAME, installed and exported.
function(doline_add_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(doline_${name} SHARED ${A_SOURCES})
  add_library(doline::${name} ALIAS doline_${name})
  set_target_properties(doline_${name} PROPERTIES
    OUTPUT_NAME doline-${name} EXPORT_NAME ${name}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
    C_VISIBILITY_PRESET default)
  target_include_directories(doline_${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(doline_${name} PRIVATE ${DOLINE_WARNINGS})
  target_link_libraries(doline_${name} PUBLIC ${A_DEPS} PRIVATE ${A_PRIVATE_DEPS} ${MATH_LIBRARY})
  install(TARGETS doline_${name} EXPORT dolineTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set_property(GLOBAL APPEND PROPERTY DOLINE_LIBRARIES doline-${name})
endfunction()

# doline_add_executable(NAME SOURCES ... LIBS ...): an installed program.
function(doline_add_executable name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_compile_options(${name} PRIVATE ${DOLINE_WARNINGS})
  target_link_libraries(${name} PRIVATE ${A_LIBS} ${MATH_LIBRARY})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# doline_add_test(NAME SOURCES ... [LIBS ...] LABELS unit|verify|long [ARGS ...] [TIMEOUT s])
# Builds a test program and registers it with ctest under its labels.
function(doline_add_test name)
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;LIBS;LABELS;ARGS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_compile_options(${name} PRIVATE ${DOLINE_WARNINGS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${A_LIBS} ${MATH_LIBRARY})
  add_test(NAME ${name} COMMAND ${name} ${A_ARGS})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 600)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${A_LABELS}" TIMEOUT ${A_TIMEOUT}
    ENVIRONMENT "DOLINE_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=2;OPENBLAS_NUM_THREADS=1")
endfunction()
