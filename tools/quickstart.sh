#!/usr/bin/env bash
# The main job: set-up, a Release build, then the most complete runnable capability.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
./build/apps/doline version
