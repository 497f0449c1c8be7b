#!/usr/bin/env bash
# Configures and builds nsprc (Release) in ./build. Re-running only rebuilds what changed.
# With arguments, builds only those targets (scripts/build.sh nsprc: the command-line tool alone).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
targets=()
for target in "$@"; do targets+=(--target "$target"); done
cmake --build build -j "$(nproc)" "${targets[@]}"
