#!/usr/bin/env bash
# Builds nullspace and runs its tests with ctest: all of them, or with
# --fast only the unit tier (ctest -L unit, under a minute). Labels:
# unit, accuracy, e2e, slow (cmake/test_labels.cmake). Other arguments go
# to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
select=()
if [ "${1:-}" = "--fast" ]; then
  select=(-L unit)
  shift
fi
build_dir=${BUILD_DIR:-build}
BUILD_DIR=$build_dir bash scripts/build.sh "$@"
ctest --test-dir "$build_dir" --output-on-failure -j"${JOBS:-$(nproc)}" \
  --timeout 1200 "${select[@]}"
