#!/usr/bin/env bash
# The test command: set-up; a warnings-as-errors Release build running every test but the
# `long` ones; the libFuzzer harnesses (clang, ASan+UBSan) for 60 s each; an ASan+UBSan
# build running the `unit` tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DDOLINE_WERROR=ON
cmake --build build -j"$jobs"
ctest --test-dir build -LE long --output-on-failure -j"$jobs"
cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=Debug -DDOLINE_FUZZ=ON
cmake --build build-fuzz -j"$jobs" --target fuzzers
ctest --test-dir build-fuzz -L fuzz --verbose -j"$jobs"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DDOLINE_SANITIZE=ON -DDOLINE_WERROR=ON
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan -L unit --output-on-failure -j"$jobs"
