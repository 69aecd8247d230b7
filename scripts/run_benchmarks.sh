#!/usr/bin/env bash
# Reproduces the README's benchmark table: Release -O3 build with the IPOPT baseline, every Google
# Benchmark program with JSON output, the IPOPT comparison, and the scaling fit. Results go to
# ${GPCDDP_BENCH_DIR:-results/bench}/. Run it on an otherwise idle machine.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh --ipopt
scripts/build.sh -DGPCDDP_BUILD_IPOPT_BASELINE=ON
bin=${GPCDDP_BUILD_DIR:-build}/bin
out=${GPCDDP_BENCH_DIR:-results/bench}
mkdir -p "$out"
for b in bench_uq bench_ddp bench_montecarlo bench_mpc bench_mpc_suite; do
  "$bin/$b" --benchmark_out="$out/$b.json" --benchmark_out_format=json
done
"$bin/ipopt_vs_gpc_cddp" --repeats 3 --json "$out/ipopt_vs_gpc_cddp.json"
/usr/bin/python3 bench/fit_scaling.py "$out/bench_mpc.json"
