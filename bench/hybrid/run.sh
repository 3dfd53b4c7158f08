#!/usr/bin/env bash
# The hybrid benchmark against the full-DEM benchmark, wall time side by side in one session
# (issue 7 item 4): cases/benchmark-cavity-hybrid.ini (100 m x 60 m DEM patch in the BEM far
# field of the 400 m x 400 m box) and cases/benchmark-cavity.ini (the whole 400 m box as DEM,
# ~390 000 particles), the same r = 5 m cavity 35 m deep, each from nothing to the compared
# profile. Runs them one after the other (MODE=seq, the default) or at the same time on one
# thread each (MODE=par: both see the same machine load), and prints both times and the ratio.
# Usage: bench/hybrid/run.sh [DOLINE_BINARY] [OUTDIR] [SEED]
#   THREADS (default 1: one thread per run), MODE (seq | par), SOLVER (the hybrid's [case]
#   solver, default the case's), FULL_PLACEMENT (default deposit).
# The full-DEM run takes 1-1.5 h on one core of the 2-core machine; the hybrid 4-8 min.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
doline=${1:-$root/build/apps/doline}
out=${2:-/tmp/doline-bench-hybrid}
seed=${3:-1}
threads=${THREADS:-1}
mode=${MODE:-seq}
placement=${FULL_PLACEMENT:-deposit}
hyset=()
[ -n "${SOLVER:-}" ] && hyset=(--set "case.solver=$SOLVER")
mkdir -p "$out"
echo "machine: $(nproc) cores; $(lscpu | grep 'Model name' | sed 's/ \+/ /g'); $(date -u +%FT%TZ)"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg); threads per run $threads, mode $mode, seed $seed"
export OMP_NUM_THREADS=$threads OMP_WAIT_POLICY=passive OPENBLAS_NUM_THREADS=1

run_hybrid() {
  /usr/bin/time -f '%e %U %M' -o "$out/hybrid.time" "$doline" run "$root/cases/benchmark-cavity-hybrid.ini" \
    --set "case.seed=$seed" "${hyset[@]}" --quiet --output "$out/hybrid" > "$out/hybrid.out" 2>&1
}
run_full() {
  /usr/bin/time -f '%e %U %M' -o "$out/full.time" "$doline" run "$root/cases/benchmark-cavity.ini" \
    --set "case.seed=$seed" --set "domain.placement=$placement" --quiet --output "$out/full" > "$out/full.out" 2>&1
}
if [ "$mode" = par ]; then
  run_hybrid & ph=$!
  run_full & pf=$!
  wait "$ph"; wait "$pf"
else
  run_hybrid
  run_full
fi
read -r hw hu hm < "$out/hybrid.time"
read -r fw fu fm < "$out/full.time"
echo "hybrid: $(tail -1 "$out/hybrid.out")"
echo "full:   $(tail -1 "$out/full.out")"
echo "hybrid wall $hw s, user $hu s, peak RSS $((hm / 1024)) MB"
echo "full   wall $fw s, user $fu s, peak RSS $((fm / 1024)) MB"
awk -v fw="$fw" -v hw="$hw" -v fu="$fu" -v hu="$hu" \
  'BEGIN { printf "wall-time ratio full / hybrid: %.1f; CPU ratio %s\n", fw / hw, (hu > 0 ? sprintf("%.1f", fu / hu) : "-") }'
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
