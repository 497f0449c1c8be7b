#!/usr/bin/env bash
# Builds nsprc and runs every test: unit tests and the numerical validations.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
cd build
ctest --output-on-failure -j "$(nproc)" --timeout 900
