#!/bin/bash
# Keeps the Dead Sea suite's finished runs in cases/deadsea/results (see its README.md): the
# report over the runs in the suite's output directories (and any run or ensemble directories
# given), newer runs first, then the rows kept before; and each run's surface-profile picture
# (paper Fig. 14) as SETUP-dDEPTHm-sSEED-profiles.png.
#   bash tools/record-suite.sh [DOLINE_BINARY [RUN_OR_SUITE_DIR...]]   (default build/apps/doline)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/apps/doline}
shift || true
res=cases/deadsea/results
args=("$@")
for d in cases/deadsea/out-middle cases/deadsea/out-deep cases/deadsea/out; do
  [ -d "$d" ] && args+=("$d")
done
[ -f "$res/runs.csv" ] && args+=("$res/runs.csv")
if [ ${#args[@]} -eq 0 ]; then
  echo "record-suite: no suite output and no $res/runs.csv" >&2
  exit 1
fi
"$bin" report --output "$res" "${args[@]}"
# the picture of every run the table lists whose directory is here
tail -n +2 "$res/runs.csv" | cut -d, -f1-4 | while IFS=, read -r dir setup depth seed; do
  if [ -f "$dir/profiles.png" ] && [ -f "$dir/run.h5" ]; then
    cp "$dir/profiles.png" "$res/$setup-d${depth}m-s$seed-profiles.png"
  fi
done
echo "record-suite: $(($(wc -l < "$res/runs.csv") - 1)) runs in $res"
