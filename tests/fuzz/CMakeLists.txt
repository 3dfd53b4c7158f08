# libFuzzer harnesses (clang only): configure a separate build with
#   cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DDOLINE_FUZZ=ON
# and run `ctest --test-dir build-fuzz -L fuzz`. Each test fuzzes for DOLINE_FUZZ_SECONDS
# (60 by default) and prints the number of executions.
if(NOT DOLINE_FUZZ)
  return()
endif()
set(DOLINE_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz test runs")
add_custom_target(fuzzers) # builds every harness
function(doline_add_fuzzer name src corpus_seed)
  add_executable(${name} ${src})
  add_dependencies(fuzzers ${name})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/${name}-corpus)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
            bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${name}> ${corpus} ${corpus_seed}
            ${DOLINE_FUZZ_SECONDS})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 900)
endfunction()
doline_add_fuzzer(fuzz_case_parser fuzz_case_parser.c ${PROJECT_SOURCE_DIR}/tests/io/data doline::io)
doline_add_fuzzer(fuzz_dem_snapshot fuzz_dem_snapshot.c ${CMAKE_CURRENT_SOURCE_DIR}/seeds/dem_snapshot doline::dem doline::io)
doline_add_fuzzer(fuzz_checkpoint fuzz_checkpoint.c ${CMAKE_CURRENT_SOURCE_DIR}/seeds/checkpoint doline::dem doline::io)
