#!/usr/bin/env bash
# Outcomes that do not hang on rounding: builds a second tree with -ffp-contract=off (no fused
# multiply-adds: every rounding changes) into ${GPCDDP_FP_BUILD_DIR:-build-fp-contract-off}, runs
# the robot experiment (seeds 1, 2), the quadrotor experiment and the stress suite (20 layouts x
# 100) with both builds, and checks every outcome rate of the second against the Clopper-Pearson
# interval of the first's (scripts/compare_outcomes.py). About 10 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
fp=${GPCDDP_FP_BUILD_DIR:-build-fp-contract-off}
GPCDDP_BUILD_DIR=$fp scripts/build.sh -DCMAKE_CXX_FLAGS=-ffp-contract=off \
  -DGPCDDP_BUILD_TESTS=OFF -DGPCDDP_BUILD_BENCHMARKS=OFF
out=${GPCDDP_FP_OUT:-results/fp_contract}
mkdir -p "$out"
status=0
for b in build "$fp"; do
  tag=$(basename "$b")
  for s in 1 2; do
    "$b/bin/wheeled_robot" --seed "$s" --out "$out/${tag}_robot$s.h5" --overwrite >/dev/null
  done
  "$b/bin/quadrotor" --out "$out/${tag}_quadrotor.h5" --overwrite >/dev/null
  "$b/bin/scenario_sweep" --layouts 20 --realizations 100 --out "$out/${tag}_sweep.h5" \
    --overwrite >/dev/null
done
for f in robot1 robot2 quadrotor sweep; do
  echo "== $f"
  /usr/bin/python3 scripts/compare_outcomes.py "$out/build_$f.h5" "$out/$(basename "$fp")_$f.h5" ||
    status=1
done
exit $status
