#!/usr/bin/env bash
# The main job: set-up, a Release build, then the most complete runnable capability.
# Until the hybrid DEM-BEM run exists this is the paper's Fig. 5 benchmark with the BEM:
# out/bem-bench.csv (surface profiles) and out/bem-bench.png (the four panels).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
mkdir -p out
./build/apps/bem-bench/bem-bench --csv out/bem-bench.csv --png out/bem-bench.png
