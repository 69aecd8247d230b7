#!/usr/bin/env bash
# One command from a fresh machine: install what is missing, build, run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
ctest --test-dir "${GPCDDP_BUILD_DIR:-build}" --output-on-failure -j "$(nproc)"
