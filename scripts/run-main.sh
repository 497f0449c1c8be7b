#!/usr/bin/env bash
# The main job: the SNS hip model's rhythm (the seed paper's Fig. 1) with its report and plot.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build/apps/nsprc/nsprc simulate sns-hip --out nsprc-out/sns-hip
