#!/usr/bin/env bash
# Runs every libFuzzer target of a GPCDDP_BUILD_FUZZERS build for a bounded time, starting from
# a copy of its corpus (tests/fuzz/corpus/<target>, plus the regressions). A crash leaves the
# input in ${GPCDDP_FUZZ_ARTIFACTS:-fuzz-artifacts}/: add it to tests/fuzz/regressions/ and fix.
#   scripts/run_fuzzers.sh BUILD_DIR SECONDS
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:?build directory}
seconds=${2:-30}
((seconds > 0)) || exit 0
artifacts=${GPCDDP_FUZZ_ARTIFACTS:-fuzz-artifacts}
mkdir -p "$artifacts"
for kind in scenario command_line; do
  work=$(mktemp -d)
  cp tests/fuzz/corpus/"$kind"/* tests/fuzz/regressions/"$kind"/* "$work"/ 2>/dev/null || true
  echo "fuzz_$kind: ${seconds} s" >&2
  "$build_dir"/fuzz/fuzz_"$kind" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$artifacts/$kind-" "$work" >/dev/null 2>"$artifacts/$kind.log" ||
    { tail -n 40 "$artifacts/$kind.log" >&2; rm -rf "$work"; exit 1; }
  grep -E "stat::number_of_executed_units|cov:" "$artifacts/$kind.log" | tail -n 2 >&2 || true
  rm -rf "$work"
done
