#!/usr/bin/env bash
# DEM throughput against the LAMMPS peer, measured in one session (issue 4 item 9).
# Usage: bench/dem/run.sh [DOLINE_BINARY] [ROUNDS]
# Needs Debian's `lammps` and `openmpi-bin` (measuring tools, not project dependencies):
#   apt-get install -y lammps openmpi-bin
# Each round runs, back to back: LAMMPS np 1 and 2, doline bench contacts with 1 and 2
# threads, doline bench bonded with 1 and 2 threads; then the 390 625-particle bonded
# assembly once for peak memory. Prints one line per measurement. On a machine shared with
# other jobs, libgomp's spinning barrier stalls when a thread is descheduled; the runs with
# OMP_WAIT_POLICY=passive show the threads without that effect.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
doline=${1:-$root/build/apps/doline}
rounds=${2:-1}
peer=${PEER:-$root/../shared/bench/lammps/run.sh}
echo "machine: $(nproc) cores; $(lscpu | grep 'Model name' | sed 's/ \+/ /g')"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq "$rounds"); do
  for np in 1 2; do
    echo "round $r lammps np $np: $("$peer" 200 200 2000 "$np" | tail -1)"
  done
  for t in 1 2; do
    echo "round $r doline contacts threads $t: $("$doline" bench contacts --nx 200 --ny 200 --steps 2000 --threads "$t" | tail -1)"
  done
  echo "round $r doline contacts threads 2 OMP_WAIT_POLICY=passive: $(OMP_WAIT_POLICY=passive "$doline" bench contacts --threads 2 | tail -1)"
  for t in 1 2; do
    echo "round $r doline bonded threads $t: $("$doline" bench bonded --threads "$t" | tail -1)"
  done
  echo "round $r doline bonded threads 2 OMP_WAIT_POLICY=passive: $(OMP_WAIT_POLICY=passive "$doline" bench bonded --threads 2 | tail -1)"
  echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
done
"$doline" bench bonded --nx 625 --ny 625 --steps 20 --threads 2 | grep -E 'bench bonded|peak_rss'
