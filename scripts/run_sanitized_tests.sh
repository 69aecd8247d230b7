#!/usr/bin/env bash
# The whole test suite a second time, built by clang with AddressSanitizer + UndefinedBehavior-
# Sanitizer (-O1, assertions on) into ${GPCDDP_SANITIZE_DIR:-build-sanitize}, plus a short
# bounded libFuzzer run of each fuzz target (${GPCDDP_FUZZ_SECONDS:-30} s each; 0 skips it).
# Any sanitizer report fails the run. A unity build (four sources per translation unit) compiles
# the shared Eigen instantiations once per batch rather than once per source (a fifth less build
# time here); the normal build stays one file per unit, so it still catches a source that forgets
# an include.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh --sanitize
build_dir=${GPCDDP_SANITIZE_DIR:-build-sanitize}
CC=clang CXX=clang++ cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO= -DGPCDDP_SANITIZE=ON -DGPCDDP_BUILD_FUZZERS=ON \
  -DGPCDDP_BUILD_BENCHMARKS=OFF -DGPCDDP_WITH_MPI=OFF -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=4 >/dev/null
cmake --build "$build_dir" -j "${GPCDDP_JOBS:-$(nproc)}"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Seven tests run in the normal build only: the quadrotor experiment's outcome tests (the whole
# experiment three times; its deterministic MPC's collision rate, 400 s sanitized), the
# uncertain-pose robot's (three times), the two stress suites (9 robot and 3 quadrotor layout
# runs), the one-vs-two-threads determinism test (the robot experiment twice) and the 50-digit
# check of the 10000-point Gauss rules (1.3 s in Release, 50-digit sweeps of 10^4 steps); their
# code paths (the quadrotor model, the gPC solver, the guide, the app layer, realizations on two
# threads, the large-n rules at n = 1000 and 10000) are exercised here by the other tests.
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" \
  -E 'ExperimentApps.(QuadrotorMpcReaches.*|QuadrotorDeterministicMpc.*|StressLayouts.*|SameSeedSameDatasetsForOneAndTwoThreads|RobotWithAnUncertainPose.*)|GaussQuadratureLargeN.MatchesFiftyDigitReferenceAtOrder10000'
scripts/run_fuzzers.sh "$build_dir" "${GPCDDP_FUZZ_SECONDS:-30}"
