#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, with AddressSanitizer and UBSan) in ./build-fuzz and runs
# each for SECONDS (default 60) on a copy of its seed corpus fuzz/corpus/<target>/, so the repo's
# corpus is never changed. Fails if a target finds a crash, a leak, undefined behaviour or an
# exception other than InputError; the input that did it is kept in build-fuzz/artifacts/.
#
#   scripts/run-fuzzers.sh [SECONDS] [JOBS]   JOBS: parallel compile jobs (default: all cores)
#
# Reproduce a finding: build-fuzz/fuzz/TARGET build-fuzz/artifacts/TARGET-crash-...
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
jobs="${2:-$(nproc)}"
targets=(parameter_file_fuzzer run_summary_fuzzer model_file_fuzzer)
scripts/install-deps.sh fuzzers

start=$(date +%s)
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS=-O1 -DNSPRC_BUILD_FUZZERS=ON -DNSPRC_BUILD_TESTS=OFF \
  -DNSPRC_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz -j "$jobs" --target "${targets[@]}"
built=$(date +%s)

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
mkdir -p build-fuzz/artifacts build-fuzz/logs
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=()
for target in "${targets[@]}"; do
  name="${target%_fuzzer}"
  mkdir -p "$work/$name"
  cp fuzz/corpus/"$name"/* "$work/$name/"
  log="build-fuzz/logs/$target.log"
  echo "fuzzing $target for $seconds s (seed corpus: $(ls fuzz/corpus/"$name" | wc -l) files)"
  if build-fuzz/fuzz/"$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -dict=fuzz/"$name".dict -artifact_prefix=build-fuzz/artifacts/"$target"- \
       -print_final_stats=1 "$work/$name" >"$log" 2>&1; then
    grep -E '^(#[0-9]+[[:space:]]+DONE|stat::number_of_executed_units)' "$log" | sed 's/^/  /' || true
  else
    echo "  FAILED: $target found a problem (log: $log)"
    grep -E -A40 'FINDING|ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error' "$log" |
      head -60 | sed 's/^/  /' || tail -40 "$log"
    failed+=("$target")
  fi
done
done_at=$(date +%s)
echo "fuzzers: build $((built - start)) s, runs $((done_at - built)) s"
echo "fuzzing: $((${#targets[@]} - ${#failed[@]})) passed, ${#failed[@]} failed"
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzzing failed: ${failed[*]} (inputs in build-fuzz/artifacts/)" >&2
  exit 1
fi
