#!/usr/bin/env bash
# Builds nullspace and runs its whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
BUILD_DIR=$build_dir bash scripts/build.sh "$@"
ctest --test-dir "$build_dir" --output-on-failure -j"${JOBS:-$(nproc)}" \
  --timeout 1200
