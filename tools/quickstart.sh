#!/usr/bin/env bash
# The main job: set-up, a Release build, then `doline run` on the built-in default case
# (cases/quickstart-bem.ini compiled into the program). Until the hybrid DEM-BEM mode lands it
# is the elastic far field of a 5 m cavity (mode bem): out/quickstart-bem/ receives run.h5,
# run.log, profile.csv and profile.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
./build/apps/doline run --output out
