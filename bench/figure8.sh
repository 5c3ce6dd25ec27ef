#!/usr/bin/env bash
# The paper's Figure 8: modelled speed-up against the number of lights (1..8)
# on the bunny, from `vpsim run --lights N` (its "lighting:" line: the
# lighting unit's SIMD issues float32 / fixed point, and the T&L estimate).
# usage: bench/figure8.sh [BUILD_DIR] [extra vpsim run options...]
set -euo pipefail
build=${1:-build}
shift || true
mesh_opt=()
full="$(dirname "$0")/../../shared/data/meshes/stanford_bunny_bun_zipper.ply.xz"
if [ -f "$full" ]; then mesh_opt=(--mesh "$full"); fi
for n in 1 2 3 4 5 6 7 8; do
  "$build/tools/vpsim" run "${mesh_opt[@]}" --lights "$n" --frames 4 --out "" "$@" |
    grep '^lighting:'
done
