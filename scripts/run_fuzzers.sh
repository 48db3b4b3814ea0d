#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/*_fuzzer.cc) with clang,
# AddressSanitizer and UndefinedBehaviorSanitizer, and runs each for a bounded
# time from its seed corpus (tests/fuzz/corpus/<name>/).
#
#   scripts/run_fuzzers.sh [SECONDS_EACH] [FUZZER...]
#
# SECONDS_EACH defaults to $FUZZ_SECONDS or 60. Exits non-zero when a build
# fails or any fuzzer reports a crash, a leak, a sanitizer error, a timeout
# (> 10 s for one input) or memory over 2 GB; the reproducer is left in
# $BUILD_DIR/artifacts/. Prints the executions per target.
set -euo pipefail

cd "$(dirname "$0")/.."
seconds="${1:-${FUZZ_SECONDS:-60}}"
shift || true
build="${BUILD_DIR:-build-fuzz}"

launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
if [[ ! -f "$build/build.ninja" ]]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DNULLSPACE_BUILD_FUZZERS=ON -DNULLSPACE_SANITIZE=address,undefined \
    -DNULLSPACE_BUILD_TESTS=OFF -DNULLSPACE_BUILD_BENCH=OFF "${launcher[@]}"
fi

names=("$@")
if [[ ${#names[@]} -eq 0 ]]; then
  for src in tests/fuzz/*_fuzzer.cc; do
    names+=("$(basename "$src" .cc)")
  done
fi
ninja -C "$build" -j "${FUZZ_JOBS:-2}" "${names[@]}"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
mkdir -p "$build/artifacts"
status=0
summary=()
for name in "${names[@]}"; do
  short="${name%_fuzzer}"
  corpus="$build/corpus/$short"
  mkdir -p "$corpus"
  log="$build/$name.log"
  echo "== $name: ${seconds} s"
  if "$build/$name" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
      -artifact_prefix="$build/artifacts/$name-" \
      "$corpus" "tests/fuzz/corpus/$short" > "$log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
    grep -E -A30 'ERROR|SUMMARY|Test unit written' "$log" | head -80 || true
  fi
  runs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}')
  summary+=("$name: $result, ${runs:-?} executions (log: $log)")
done
printf '%s\n' "${summary[@]}"
exit "$status"
