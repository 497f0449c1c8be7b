#!/usr/bin/env bash
# Builds nsprc with AddressSanitizer and UndefinedBehaviorSanitizer (GCC, -O1 with debug
# information and assertions on) in ./build-sanitize and runs the unit tests there. Any memory
# error, leak or undefined behaviour aborts the test that hit it, and the script fails.
#
#   scripts/run-sanitizers.sh [JOBS]    JOBS: parallel compile and test jobs (default: all cores)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${1:-$(nproc)}"
scripts/install-deps.sh sanitizers

flags="-O1 -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
# Exported, not only given to this configure: the examples test configures its own project
# against the installed (instrumented) libraries, and CMake takes these as that project's flags.
export CXXFLAGS="$flags" CFLAGS="$flags" LDFLAGS="-fsanitize=address,undefined"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"

start=$(date +%s)
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DNSPRC_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-sanitize -j "$jobs"
built=$(date +%s)
(cd build-sanitize && ctest -L unit --output-on-failure -j "$jobs" --timeout 1800)
done_at=$(date +%s)
echo "sanitizers: build $((built - start)) s, unit tests $((done_at - built)) s"
