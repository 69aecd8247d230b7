#!/usr/bin/python3
"""Fits time per DDP iteration ~ c * size^e to bench_mpc's BM_GpcIterationScaling results:
against the expanded state size n(K+1) (orders r = 1..4 at H = 10) and against the horizon H
(r = 2). Usage: fit_scaling.py bench_mpc.json"""
import json
import sys

import numpy as np


def main(path):
    runs = [b for b in json.load(open(path))["benchmarks"]
            if b["name"].startswith("BM_GpcIterationScaling") and b.get("run_type") != "aggregate"]
    by_order = sorted((b["expanded_state"], b["ms_per_iteration"]) for b in runs if b["H"] == 10)
    by_horizon = sorted((b["H"], b["ms_per_iteration"]) for b in runs
                        if b["expanded_state"] == 30)
    for label, points in (("expanded state n(K+1), H = 10", by_order),
                          ("horizon H, n(K+1) = 30", by_horizon)):
        x = np.array([p[0] for p in points], dtype=float)
        y = np.array([p[1] for p in points], dtype=float)
        exponent, log_c = np.polyfit(np.log(x), np.log(y), 1)
        print(f"time per iteration vs {label}:")
        for xi, yi in points:
            print(f"  {xi:6.0f}  {yi:8.3f} ms")
        print(f"  fitted exponent {exponent:.2f} (time ~ {np.exp(log_c):.3g} ms * size^{exponent:.2f})")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/bench/bench_mpc.json")
