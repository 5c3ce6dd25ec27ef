#!/usr/bin/env bash
# Fresh machine to main job: install what is missing, build, and run
# `vpsim run` on the bundled default mesh. Extra arguments go to vpsim run.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build --target vpsim
build/tools/vpsim run "$@"
