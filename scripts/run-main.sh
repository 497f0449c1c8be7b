#!/usr/bin/env bash
# The main job: the SNS hip model's iPRC, adjoint against brute force (the seed paper's Fig. 2),
# with the agreement, the time of each method and the plot.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build/apps/nsprc/nsprc compare sns-hip --out nsprc-out/sns-hip
