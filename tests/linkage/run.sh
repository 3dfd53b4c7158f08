#!/usr/bin/env bash
# usage: run.sh BUILD_DIR CONSUMER_SRC WORK_DIR CC
set -euo pipefail
build=$1 src=$2 work=$3 cc=$4
rm -rf "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null

# 1. CMake package
cmake -S "$src" -B "$work/cmake-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_C_COMPILER="$cc" >/dev/null
cmake --build "$work/cmake-build" >/dev/null
out=$("$work/cmake-build/consumer")
echo "$out"
echo "linkage: cmake ok"

# 2. pkg-config (relocatable .pc: its prefix is found from the file's own location)
pcdir=$(dirname "$(find "$prefix" -name doline.pc | head -1)")
flags=$(PKG_CONFIG_PATH="$pcdir" pkg-config --cflags --libs doline)
libdir=$(PKG_CONFIG_PATH="$pcdir" pkg-config --variable=libdir doline)
"$cc" -std=c11 -Wall -Wextra -Werror "$src/consumer.c" -o "$work/consumer-pc" $flags -Wl,-rpath,"$libdir"
out2=$("$work/consumer-pc")
[ "$out" = "$out2" ] || { echo "linkage: the two consumers disagree"; exit 1; }
echo "linkage: pkg-config ok"
