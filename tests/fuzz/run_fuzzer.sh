#!/usr/bin/env bash
# usage: run_fuzzer.sh FUZZER CORPUS_DIR SEED_DIR SECONDS
# Fuzzes from the seed files for SECONDS, fails on any finding, prints the execution count.
set -euo pipefail
fuzzer=$1 corpus=$2 seeds=$3 seconds=$4
mkdir -p "$corpus"
log=$(mktemp)
status=0
"$fuzzer" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$corpus/../$(basename "$fuzzer")-" "$corpus" "$seeds" >"$log" 2>&1 || status=$?
execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
echo "$(basename "$fuzzer"): $execs executions in ${seconds} s, exit status $status"
if [ "$status" -ne 0 ]; then
  tail -60 "$log"
  rm -f "$log"
  exit 1
fi
rm -f "$log"
