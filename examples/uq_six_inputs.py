#!/usr/bin/python3
"""A UQ study with gpcddp.uq: a model of six mixed inputs (two normal, two lognormal, a beta and
a truncated normal), its chaos of order 4 on a sparse grid, and its Sobol' indices checked
against a brute-force Monte Carlo (Saltelli's pick-freeze estimators, 10^5 base samples).

Run: PYTHONPATH=build/python /usr/bin/python3 examples/uq_six_inputs.py  (exit 1 if they differ)
"""

import sys
import time

import numpy as np

from gpcddp import uq

inputs = [
    uq.Normal(1.0, 0.2),
    uq.Normal(0.0, 0.5),
    uq.Lognormal(0.0, 0.25),
    uq.Lognormal(0.5, 0.1),
    uq.Beta(2.0, 5.0, 0.0, 2.0),
    uq.TruncatedNormal(0.0, 1.0, -1.5, 2.0),
]


def model(x):
    """x: (M, 6) in physical units -> (M,)."""
    return (x[:, 0] * x[:, 2] + np.sin(x[:, 1]) * x[:, 3]
            + 0.5 * x[:, 4] ** 2 + 0.3 * x[:, 5] * x[:, 0] + 0.1 * x[:, 5] ** 3)


start = time.perf_counter()
pce = uq.PolynomialChaos.project(model, inputs, 4, quadrature=uq.SparseQuadrature(inputs, 5))
chaos_seconds = time.perf_counter() - start


def draw(n, seed):
    return np.column_stack([v.sample(n, seed=seed * 10 + k) for k, v in enumerate(inputs)])


n = 100_000
a, b = draw(n, 1), draw(n, 2)
ya, yb = model(a), model(b)
variance = np.var(np.concatenate([ya, yb]))
first, total = np.empty(6), np.empty(6)
for k in range(6):
    abk = a.copy()
    abk[:, k] = b[:, k]
    yabk = model(abk)
    first[k] = np.mean(yb * (yabk - ya)) / variance          # Saltelli (2010)
    total[k] = 0.5 * np.mean((ya - yabk) ** 2) / variance    # Jansen (1999)

print(f"chaos of order 4 on a sparse grid: {chaos_seconds * 1e3:.1f} ms")
print(f"mean {pce.mean:.5f} (Monte Carlo {np.mean(ya):.5f}), "
      f"variance {pce.variance:.5f} (Monte Carlo {variance:.5f})")
print("input   first (gPC / MC)    total (gPC / MC)")
for k in range(6):
    print(f"  {k}     {pce.sobol_first[k]:.4f} / {first[k]:.4f}     "
          f"{pce.sobol_total[k]:.4f} / {total[k]:.4f}")
# The Monte Carlo estimators' own error at n = 10^5 is a few 1e-3.
worst = max(np.max(np.abs(pce.sobol_first - first)), np.max(np.abs(pce.sobol_total - total)))
print(f"largest difference {worst:.4f}")
sys.exit(0 if worst < 0.02 and abs(pce.variance / variance - 1) < 0.02 else 1)
