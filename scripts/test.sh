#!/usr/bin/env bash
# Fresh machine to passing tests: install what is missing, build, run every
# test; then the same under AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
jobs=$(nproc)

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build
ctest --test-dir build --output-on-failure -j "$jobs"

# The sanitizer build: tests only (no benchmarks).
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DVPSIM_SANITIZE=ON \
  -DVPSIM_BUILD_BENCH=OFF -DCMAKE_CXX_FLAGS=-O1
cmake --build build-asan
ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 \
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs"

# The libFuzzer targets (clang), each for VPSIM_FUZZ_SECONDS (default 60).
scripts/fuzz.sh
echo "test.sh: all tests passed (normal and sanitizer builds, fuzzers)"
