#!/usr/bin/python3
"""Compares the outcomes of two result files of the same experiment (wheeled_robot, quadrotor or
scenario_sweep output): for every method, the reach rate, the largest per-knot collision rate and
the trajectory collision probability of the second file must lie within the Clopper-Pearson 95 %
interval of the first file's. Exit status 1 if any does not.

usage: compare_outcomes.py REFERENCE.h5 OTHER.h5
"""
import sys

import h5py
from scipy.stats import beta

METHODS = ("gpc_cddp", "gpc_mpc_cddp", "mpc_cddp")


def interval(rate, n, confidence=0.95):
    x = round(rate * n)
    a = 1 - confidence
    lo = 0.0 if x == 0 else beta.ppf(a / 2, x, n - x + 1)
    hi = 1.0 if x == n else beta.ppf(1 - a / 2, x + 1, n - x)
    return lo, hi


def rows(f):
    """(label, reach, max knot collision rate, collision probability, realizations) per method."""
    if "sweep" in f:
        n = int(f["sweep"].attrs["realizations"])
        for m in METHODS:
            s = f[f"sweep/{m}"]
            for i, (r, k, c) in enumerate(zip(s["reach"][:], s["max_knot_collision_rate"][:],
                                              s["collision_prob"][:])):
                yield f"layout {i} {m}", r, k, c, n
    else:
        n = int(f["scenario"].attrs["realizations"])
        for m in METHODS:
            if m in f:
                a = f[f"{m}/summary"].attrs
                yield m, a["reach_rate"], a["max_knot_collision_rate"], a["collision_prob"], n


def main(argv):
    if len(argv) != 2:
        print(__doc__)
        return 2
    with h5py.File(argv[0], "r") as ref, h5py.File(argv[1], "r") as other:
        outside = total = 0
        for (label, *a, n), (_, *b, _) in zip(rows(ref), rows(other)):
            for name, x, y in zip(("reach", "max knot", "collision"), a, b):
                lo, hi = interval(x, n)
                total += 1
                if not lo - 1e-12 <= y <= hi + 1e-12:
                    outside += 1
                    print(f"{label} {name}: {y:.3f} outside [{lo:.3f}, {hi:.3f}] of {x:.3f}")
        print(f"{total - outside} of {total} outcome rates within the reference's 95 % intervals")
        return 1 if outside else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
