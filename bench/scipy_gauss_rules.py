#!/usr/bin/env python3
"""SciPy's Gauss rules on the n of bench_uq's BM_GaussRule/*_large cases, for the side-by-side
table in docs/performance.md.

  /usr/bin/python3 bench/scipy_gauss_rules.py [--repeats R] [--json FILE]

Same families and parameters as the benchmark: roots_hermitenorm (probabilists' Hermite, the
normal density), roots_legendre, roots_genlaguerre(n, 0.5), roots_jacobi(n, 1.5, -0.5). Prints the
best of R wall-clock times (ms) per case, and how many weights come back non-finite or exactly 0
(SciPy's rules are for the weight functions, not the probability densities: the scale does not
matter for the timing).
"""
import argparse
import json
import sys
import time
import warnings

import numpy as np
import scipy
from scipy import special

CASES = [
    ("hermite", lambda n: special.roots_hermitenorm(n)),
    ("legendre", lambda n: special.roots_legendre(n)),
    ("laguerre", lambda n: special.roots_genlaguerre(n, 0.5)),
    ("jacobi", lambda n: special.roots_jacobi(n, 1.5, -0.5)),
]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", help="write the results to this file")
    args = parser.parse_args()
    results = []
    print(f"SciPy {scipy.__version__}, NumPy {np.__version__}, Python {sys.version.split()[0]}")
    for name, rule in CASES:
        for n in (1000, 10000):
            best = float("inf")
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # overflow warnings of the large rules
                for _ in range(args.repeats):
                    start = time.perf_counter()
                    _, w = rule(n)
                    best = min(best, time.perf_counter() - start)
            bad = int(np.count_nonzero(~np.isfinite(w)))
            zero = int(np.count_nonzero(w == 0))
            results.append({"family": name, "n": n, "ms": best * 1e3,
                            "nonfinite_weights": bad, "zero_weights": zero})
            print(f"{name:9s} n={n:5d}: {best * 1e3:9.2f} ms  "
                  f"(non-finite weights {bad}, zero weights {zero})")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as out:
            json.dump(results, out, indent=1)


if __name__ == "__main__":
    main()
