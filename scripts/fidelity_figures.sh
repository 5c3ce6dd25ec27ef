#!/bin/sh
# The figures of issue 5's closing note: approximate vs cycle-level timing.
#   scripts/fidelity_figures.sh [BUILD_DIR]     (default: build)
# 1. bench/fidelity_bench on the bunny, fandisk and spot with every shipped
#    chip: both models' frame cycles on the same recorded steady-state frame,
#    their difference, simulator CPU time of each (medians of 5) and the speed
#    ratio, the cycle model's bottleneck stage; plus a synthetic lighting-bound
#    frame (8 lighting issues per vertex) until the lighting unit is merged.
# 2. vpsim run --fidelity cycle camera orbits (36 frames) per mesh and chip at
#    two distances: the error distribution over frames (min / median / max of
#    (approximate - cycle) / cycle) and how many frames each stage bound.
#    geforce2 orbits are transform-bound, pci-bus-starved ones bus-bound; the
#    first frame of every orbit uploads the index buffer (bus-bound).
# 3. bench/timing_only_bench: full vs timing-only frames.
# After the lighting unit (issue 4) is merged, a lit orbit is lighting-bound
# with e.g. `vpsim run --chip geforce2 --fidelity cycle` plus the lighting
# options that issue adds; fidelity_bench then times the real lit frames.
set -eu
cd "$(dirname "$0")/.."
BUILD=${1:-build}
MESHES=../shared/data/meshes
BUNNY=$MESHES/stanford_bunny_bun_zipper.ply.xz
FANDISK=$MESHES/ajc_fandisk.obj.xz
SPOT=$MESHES/odedstein_spot.obj.xz
ninja -C "$BUILD" vpsim fidelity_bench timing_only_bench >/dev/null

echo "== 1. same recorded frame, both timing models (fidelity_bench, CPU medians of 5)"
"$BUILD/bench/fidelity_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  "$BUNNY" "$FANDISK" "$SPOT" 2>/dev/null | sed -n '/^frame /,$p'

echo
echo "== 2. camera orbits, vpsim run --fidelity cycle (36 frames)"
printf '%-26s %-16s %5s %9s %9s %9s  %s\n' mesh chip dist min_% median_% max_% "bound frames"
for mesh in "$BUNNY" "$FANDISK" "$SPOT"; do
  for chip in geforce2 pci-bus-starved wide-simd bit-sliced; do
    for dist in 1 8; do
      "$BUILD/tools/vpsim" run --mesh "$mesh" --chip "$chip" --fidelity cycle \
        --distance-scale "$dist" --out "" |
        awk -v mesh="$(basename "$mesh" | cut -d. -f1)" -v chip="$chip" \
            -v dist="$dist" '
          $1 ~ /^[0-9]+$/ && NF >= 14 { bound[$14]++ }
          /^approximate vs cycle over/ {
            min = $8; med = $10; max = $12; sub(",", "", min); sub(",", "", med)
          }
          END {
            s = ""; for (b in bound) s = s b ":" bound[b] " ";
            printf "%-26s %-16s %5s %9s %9s %9s  %s\n", mesh, chip, dist, min, med, max, s
          }'
    done
  done
done

echo
echo "== 2b. vertex_fetch = indexed (geforce2 otherwise), 12-frame orbits: cache hit rate,"
echo "   transforms vs vertices, frame cycles vs stream fetch, model difference"
INDEXED=$(mktemp --suffix=.cfg)
printf 'name = geforce2-indexed\nvertex_fetch = indexed\n' > "$INDEXED"
OUT=$(mktemp -d)
for mesh in "$BUNNY" "$FANDISK" "$SPOT"; do
  stream_cycles=$("$BUILD/tools/vpsim" run --mesh "$mesh" --frames 12 --out "" |
    awk '/^fidelity/ { sub(",", "", $6); print $6 }')
  "$BUILD/tools/vpsim" run --mesh "$mesh" --chip "$INDEXED" --fidelity cycle --frames 12 \
    --out "$OUT" | awk -v mesh="$(basename "$mesh" | cut -d. -f1)" -v stream="$stream_cycles" '
      /^fidelity/ { cycles = $6; sub(",", "", cycles) }
      /^approximate vs cycle over/ {
        min = $8; med = $10; max = $12; sub(",", "", min); sub(",", "", med)
      }
      END { printf "%-26s indexed/stream frame cycles %s/%s  diff min %s median %s max %s\n",
                   mesh, cycles, stream, min, med, max }'
  grep -o '"vertex_cache.hit_rate":[^,]*' "$OUT/frames.json" | tail -1
  grep -o '"transform.vertices":[^,]*' "$OUT/frames.json" | tail -1
done
rm -rf "$INDEXED" "$OUT"

echo
echo "== 3. timing-only frames (timing_only_bench, CPU medians of 5)"
"$BUILD/bench/timing_only_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  "$BUNNY" 2>/dev/null | sed -n '/^case /,$p'
