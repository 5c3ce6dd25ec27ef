#!/usr/bin/env bash
# Builds the libFuzzer targets with clang into build-fuzz/ and runs each for
# VPSIM_FUZZ_SECONDS seconds (default 60) from a seed corpus of the
# project's own files (traces, scenes, meshes). A crash, leak, timeout or
# out-of-memory stops the script with a non-zero exit and leaves the input
# in build-fuzz/crashes/TARGET/; turn it into a regression test.
# VPSIM_FUZZ_SECONDS=0 builds the targets and only runs the seed corpus.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${VPSIM_FUZZ_SECONDS:-60}
targets=(trace_reader scene_reader mesh_loader)

cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DVPSIM_BUILD_FUZZERS=ON -DVPSIM_BUILD_TESTS=OFF -DVPSIM_BUILD_BENCH=OFF
cmake --build build-fuzz --target "${targets[@]/#/fuzz_}"

seed() {  # seed TARGET FILE...: copies seeds into the target's corpus
  local dir=build-fuzz/corpus/$1
  shift
  mkdir -p "$dir"
  for f in "$@"; do [ -f "$f" ] && cp "$f" "$dir/"; done
  return 0
}
seed trace_reader tests/golden/*.vpt
seed scene_reader scenes/*.yaml scenes/*.json tests/golden/*.yaml
# The mesh target's first byte picks the extension (fuzz_mesh_loader.cpp):
# 0 .ply, 4 .ply.xz.
mkdir -p build-fuzz/corpus/mesh_loader
{ printf '\000'; xz -dc data/meshes/stanford_bunny_bun_zipper_res3.ply.xz; } \
  > build-fuzz/corpus/mesh_loader/bunny.ply
{ printf '\004'; cat data/meshes/stanford_bunny_bun_zipper_res3.ply.xz; } \
  > build-fuzz/corpus/mesh_loader/bunny.ply.xz

for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/crashes/$t"
  runs=()
  if [ "$seconds" -eq 0 ]; then runs=(-runs=0); fi
  echo "fuzz.sh: fuzz_$t for ${seconds} s"
  build-fuzz/fuzz/fuzz_$t -max_total_time="$seconds" -rss_limit_mb=2048 \
    -timeout=30 -print_final_stats=1 "${runs[@]}" \
    -artifact_prefix="build-fuzz/crashes/$t/" "build-fuzz/corpus/$t" 2>&1 |
    grep -E '^(#[0-9]+ *DONE|stat::number_of_executed_units|==[0-9]+==|SUMMARY|INFO: (Running|Done))' || true
  test "${PIPESTATUS[0]}" -eq 0 || { echo "fuzz.sh: fuzz_$t failed"; exit 1; }
done
echo "fuzz.sh: ${targets[*]}: 0 crashes in ${seconds} s each"
