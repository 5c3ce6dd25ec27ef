#!/usr/bin/env bash
# Wall time of `vpsim sweep` on a spec (default the CI spec), one process
# against 2 MPI ranks, each run REPS times (default 5) into a fresh folder
# (--restart); prints each run's seconds, the medians, rows per second and
# the ratio. The tables of the two are compared byte for byte.
# usage: bench/sweep_wall.sh [BUILD_DIR] [SPEC] [REPS]
set -euo pipefail
build=${1:-build}
spec=${2:-$(dirname "$0")/../sweeps/ci.yaml}
reps=${3:-5}
vpsim="$build/tools/vpsim"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
time_run() {  # prints the wall seconds of "$@"
  local start end
  start=$(date +%s.%N)
  "$@" > /dev/null
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN {printf "%.3f\n", b - a}' 
}

single=() ranks=()
for ((i = 0; i < reps; ++i)); do
  single+=("$(time_run "$vpsim" sweep "$spec" --quiet --restart --out "$work/single")")
  ranks+=("$(time_run mpirun -n 2 --oversubscribe "$vpsim" sweep "$spec" --quiet --restart \
               --out "$work/ranks")")
done
cmp "$work/single/results.csv" "$work/ranks/results.csv"
rows=$(($(wc -l < "$work/single/results.csv") - 1))
ms=$(printf '%s\n' "${single[@]}" | median)
mr=$(printf '%s\n' "${ranks[@]}" | median)
echo "spec $spec: $rows rows; $reps runs each (wall seconds)"
echo "1 process: ${single[*]}"
echo "2 ranks:   ${ranks[*]}"
awk -v r="$rows" -v s="$ms" -v m="$mr" 'BEGIN {
  printf "median 1 process %.3f s (%.0f rows/s), 2 ranks %.3f s (%.0f rows/s), " \
         "1 process / 2 ranks %.2f\n", s, r / s, m, r / m, s / m}' 
