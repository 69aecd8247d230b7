#!/usr/bin/python3
"""gpcddp's uq module against OpenTURNS and SciPy on the same tasks, measured in one run.

Tasks: Gauss-Hermite and Gauss-Legendre rules of n = 20 and 1000 points (time); the Ishigami
function (a = 7, b = 0.1, uniform on [-pi, pi]^3) projected on the total-degree Legendre chaos of
degree r = 8 and 12 with the tensor Gauss rule of r + 2 points per dimension (time, and the
largest deviation of the first-order and total Sobol' indices from the closed form); the Sobol'
indices from the coefficients (time). Ours come from build/bin/bench_uq (Google Benchmark, JSON);
OpenTURNS (Debian's python3-openturns) and SciPy are timed here, best of 5.

usage: /usr/bin/python3 bench/compare_openturns_scipy.py [--bench build/bin/bench_uq]
Prints a markdown table (docs/performance.md keeps the last one).
"""
import argparse
import json
import math
import subprocess
import sys
import timeit

import numpy as np
import scipy
import scipy.special

try:
    import openturns as ot
except ImportError:
    sys.exit("compare_openturns_scipy.py: error: needs OpenTURNS (apt-get install python3-openturns)")

A, B = 7.0, 0.1
PI = math.pi
V1 = 0.5 * (1 + B * PI ** 4 / 5) ** 2
V2 = A * A / 8
V13 = B * B * PI ** 8 * (1 / 18 - 1 / 50)
V = V1 + V2 + V13
FIRST = [V1 / V, V2 / V, 0.0]
TOTAL = [(V1 + V13) / V, V2 / V, V13 / V]


def best(f, repeat=5):
    """Best wall time of f() in seconds over `repeat` calls (after one warm-up)."""
    f()
    return min(timeit.repeat(f, number=1, repeat=repeat))


def ours(bench):
    out = subprocess.run([bench, "--benchmark_format=json", "--benchmark_repetitions=5",
                          "--benchmark_report_aggregates_only=true",
                          "--benchmark_filter=BM_GaussRule/(hermite|legendre)(_large)?/(20|1000)$"
                          "|BM_ProjectIshigami|BM_SobolFromCoefficients"],
                         check=True, capture_output=True, text=True).stdout
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    res = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        name = b["run_name"]
        res[name] = (b["real_time"] * scale[b["time_unit"]], b.get("sobol_error"))
    return res


def ot_gauss(kind, n):
    dist = ot.Normal() if kind == "hermite" else ot.Uniform(-1, 1)
    return lambda: ot.GaussProductExperiment(dist, [n]).generateWithWeights()


def scipy_gauss(kind, n):
    return (lambda: scipy.special.roots_hermitenorm(n)) if kind == "hermite" else \
        (lambda: scipy.special.roots_legendre(n))


def ot_ishigami(r):
    dist = ot.ComposedDistribution([ot.Uniform(-PI, PI)] * 3)
    f = ot.SymbolicFunction(["x1", "x2", "x3"], ["sin(x1)+7*sin(x2)^2+0.1*x3^4*sin(x1)"])
    basis = ot.OrthogonalProductPolynomialFactory([ot.LegendreFactory()] * 3)
    terms = basis.getEnumerateFunction().getStrataCumulatedCardinal(r)
    holder = {}

    def run():
        x, w = ot.GaussProductExperiment(dist, [r + 2] * 3).generateWithWeights()
        algo = ot.FunctionalChaosAlgorithm(x, w, f(x), dist, ot.FixedStrategy(basis, terms),
                                           ot.IntegrationStrategy())
        algo.run()
        holder["result"] = algo.getResult()

    t = best(run)
    s = ot.FunctionalChaosSobolIndices(holder["result"])
    err = max(max(abs(s.getSobolIndex(i) - FIRST[i]), abs(s.getSobolTotalIndex(i) - TOTAL[i]))
              for i in range(3))
    ts = best(lambda: [(s.getSobolIndex(i), s.getSobolTotalIndex(i)) for i in range(3)])
    return t, err, ts, terms


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", default="build/bin/bench_uq")
    args = ap.parse_args()
    mine = ours(args.bench)

    def our(name):
        return mine[name][0]

    rows = []
    for kind in ("hermite", "legendre"):
        for n in (20, 1000):
            key = f"BM_GaussRule/{kind}{'_large' if n >= 1000 else ''}/{n}"
            rows.append((f"Gauss-{kind.capitalize()} rule, n = {n}", our(key),
                         best(ot_gauss(kind, n)), best(scipy_gauss(kind, n)), ""))
    for r in (8, 12):
        t_ot, err_ot, ts_ot, terms = ot_ishigami(r)
        t_us, err_us = mine[f"BM_ProjectIshigami/{r}"]
        rows.append((f"Ishigami chaos, r = {r} ({terms} terms, {(r + 2) ** 3} nodes)", t_us, t_ot,
                     None, f"Sobol' error: ours {err_us:.1e}, OpenTURNS {err_ot:.1e}"))
        rows.append((f"Sobol' indices from those coefficients, r = {r}",
                     our(f"BM_SobolFromCoefficients/{r}"), ts_ot, None, ""))

    def fmt(t):
        if t is None:
            return "—"
        return f"{t * 1e3:.3g} ms" if t >= 1e-3 else f"{t * 1e6:.3g} µs"

    print(f"OpenTURNS {ot.__version__}, SciPy {scipy.__version__}, NumPy {np.__version__}; "
          "ours: median of 5 (Google Benchmark), the others best of 5\n")
    print("| task | gpcddp | OpenTURNS | SciPy | note |")
    print("|---|---|---|---|---|")
    for task, t_us, t_ot, t_sp, note in rows:
        print(f"| {task} | {fmt(t_us)} | {fmt(t_ot)} | {fmt(t_sp)} | {note} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
