#!/usr/bin/env bash
# Configures and builds nullspace in build/ (Release). Extra arguments go to
# cmake, e.g. -DNULLSPACE_SANITIZE=address,undefined with BUILD_DIR=build-asan.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build_dir" -G Ninja "${launcher[@]}" "$@" >/dev/null
ninja -C "$build_dir" -j"${JOBS:-$(nproc)}"
