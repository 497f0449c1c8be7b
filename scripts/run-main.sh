#!/usr/bin/env bash
# The main job: the SNS hip model's iPRC, adjoint against brute force (Fitzpatrick et al.'s Fig. 2),
# with the agreement, the time of each method and the plot.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh nsprc  # the command-line tool alone: no tests, benchmarks or Python module
# Central differences at eps = 1e-3: the brute force then resolves the linear response (the
# Fitzpatrick et al.'s one-sided eps = 1e-2 is too coarse for h1, h2; try it with --eps 1e-2 without --central).
build/apps/nsprc/nsprc compare sns-hip --central --eps 1e-3 --out nsprc-out/sns-hip
