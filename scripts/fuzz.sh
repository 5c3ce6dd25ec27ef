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
targets=(trace_reader scene_reader mesh_loader sweep_readers)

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
# 0 .ply, 1 .obj, 2 .off, 3 .stl, 4 .ply.xz. Small seeds of each (a
# tetrahedron): a big one makes every run slow.
m=build-fuzz/corpus/mesh_loader
mkdir -p $m
ply='ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n'
printf "\000$ply" > $m/tetra.ply
printf '\001v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nf 1 3 2\nf 1 2 4\nf 1//1 4//1 3//1\nf 2 3 4\n' > $m/tetra.obj
printf '\002OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' > $m/tetra.off
printf '\003solid t\nfacet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid t\n' > $m/tri.stl
{ printf '\004'; printf "$ply" | xz -c; } > $m/tetra.ply.xz
seed mesh_loader fuzz/regressions/mesh_loader_*.bin

# The sweep target's first byte picks the reader (fuzz_sweep_readers.cpp):
# 0 a spec, 1 a results table, 2 a point journal.
w=build-fuzz/corpus/sweep_readers
mkdir -p $w
for f in sweeps/*.yaml; do { printf '\000'; cat "$f"; } > "$w/$(basename "$f")"; done
printf '\001point,key,workload,frame,timing.frame_cycles\n0,"a,b",bundled,0,5961\n1,c,,1,1e+20\n' > $w/table.csv
printf '\002vpsim-sweep-point 1\nindex 0\nkey k\nspec 0123456789abcdef\nrank 0\nsimulator_seconds 0.5\nwall_seconds 1\nrows 1\nframe,timing.frame_cycles\n0,5961\nend\n' > $w/point.txt

for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/crashes/$t" build-fuzz/logs
  runs=()
  if [ "$seconds" -eq 0 ]; then runs=(-runs=0); fi
  echo "fuzz.sh: fuzz_$t for ${seconds} s"
  # The fuzzer's own status decides; the log is filtered afterwards (a
  # status read through a pipe with `|| true` after it is always 0).
  log=build-fuzz/logs/$t.log
  status=0
  build-fuzz/fuzz/fuzz_$t -max_total_time="$seconds" -rss_limit_mb=2048 \
    -timeout=30 -print_final_stats=1 "${runs[@]}" \
    -artifact_prefix="build-fuzz/crashes/$t/" "build-fuzz/corpus/$t" \
    >"$log" 2>&1 || status=$?
  grep -E '^(#[0-9]+ *DONE|stat::number_of_executed_units|==[0-9]+==|SUMMARY|INFO: (Running|Done))' "$log" || true
  if [ "$status" -ne 0 ]; then
    tail -n 60 "$log"
    echo "fuzz.sh: fuzz_$t failed (exit $status); inputs in build-fuzz/crashes/$t/"
    exit 1
  fi
done
echo "fuzz.sh: ${targets[*]}: 0 crashes in ${seconds} s each"
