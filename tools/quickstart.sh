#!/usr/bin/env bash
# The main job: set-up, a Release build, then `doline run` on the built-in default case
# (cases/quickstart.ini compiled into the program): a small hybrid DEM-BEM run (a bonded
# Table B1 DEM patch switched to the elastic BEM far field of a 400 m x 400 m box, then a
# cavity). out/quickstart/ receives run.h5 (the case, /results, /hybrid), run.log, the
# stitched surface profile (profile.csv, profile.png) and the particle picture(s).
# A few minutes on 2 cores. The BEM-only quick start: ./build/apps/doline run cases/quickstart-bem.ini
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
./build/apps/doline run --output out
