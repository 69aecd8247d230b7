#!/usr/bin/env bash
# Configures and builds gpcddp (Release, -O3) into ${GPCDDP_BUILD_DIR:-build}.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${GPCDDP_BUILD_DIR:-build}
jobs=${GPCDDP_JOBS:-$(nproc)}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build_dir" -j "$jobs"
