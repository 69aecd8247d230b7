#!/usr/bin/python3
"""Figures of a stress-suite file (scenario_sweep's HDF5 output).

<prefix>_layouts.png   every layout (the quadrotor's seen from above): obstacles, guide path, the
                       gPC MPC CDDP realizations (green) and the deterministic MPC CDDP ones
                       (grey; the open loop's only in a sweep of it alone); title: reach and the
                       largest per-knot collision rate of the gPC MPC
<prefix>_table.png     per layout and method: reach and the largest per-knot collision rate with
                       its Clopper-Pearson 95 % interval, and the bound 1 - p

usage: plot_sweep.py SWEEP.h5 [--out-prefix PREFIX] [--max-realizations K] [--markdown]
  --markdown  also print the per-layout table of docs/experiments.md (gPC MPC CDDP: reach, the
              largest per-knot collision rate with its interval, fallback share, step median and
              largest, the farthest final distance from the goal; the robot's deterministic MPC's
              reach and collision rate, the quadrotor's largest tilt and deepest drop below the
              goal) and the suite's criteria
The methods are those the sweep ran (scenario_sweep --method).
"""
import argparse
import json
import math
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

METHODS = [("gpc_cddp", "gPC CDDP (open loop)", "#1f77b4"),
           ("gpc_mpc_cddp", "gPC MPC CDDP", "#2e8b57"),
           ("mpc_cddp", "MPC CDDP (deterministic)", "#7f7f7f")]


def methods_in(f):
    return [m for m in METHODS if m[0] in f["sweep"]]


def layouts_figure(f, prefix, k_max):
    count = int(f["sweep"].attrs["layouts"])
    cols = min(5, count)
    rows = math.ceil(count / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.2 * rows), squeeze=False)
    # The receding horizons' realizations (the open loop's cross them and hide the picture),
    # or the open loop's where the sweep ran nothing else.
    methods = [m for m in methods_in(f) if m[0] != "gpc_cddp"] or methods_in(f)
    # The title's method: the gPC MPC, else the first one the sweep ran.
    titled = "gpc_mpc_cddp" if "gpc_mpc_cddp" in f["sweep"] else methods[0][0]
    reach = f[f"sweep/{titled}/reach"][:]
    knot = f[f"sweep/{titled}/max_knot_collision_rate"][:]
    for i in range(rows * cols):
        ax = axes[i // cols][i % cols]
        if i >= count:
            ax.axis("off")
            continue
        g = f[f"layouts/{i}"]
        scenario = json.loads(g.attrs["config"])
        for o in scenario["obstacles"]:
            ax.add_patch(Circle(o["center"][:2], o["radius"], color="#e7a1c6", alpha=0.9,
                                zorder=1))
        if "guide" in g:
            path = g["guide"][:]
            ax.plot(path[:, 0], path[:, 1], "k--", lw=0.8, zorder=3)
        for method, _, color in methods[::-1]:
            x = g[f"{method}/x"]
            for r in range(min(k_max, x.shape[0])):
                ax.plot(x[r, :, 0], x[r, :, 1], color=color, lw=0.4, alpha=0.4, zorder=2)
        x0, xg = scenario["x0"], scenario["x_goal"]
        ax.plot(x0[0], x0[1], "ko", ms=4, zorder=5)
        ax.plot(xg[0], xg[1], "k*", ms=9, zorder=5)
        ax.set_aspect("equal")
        ax.set_title(f"{i}: reach {reach[i]:.2f}, knot coll. {knot[i]:.2f}", fontsize=8)
        ax.tick_params(labelsize=6)
    colors = {"#1f77b4": "blue", "#2e8b57": "green", "#7f7f7f": "grey"}
    drawn = ", ".join(f"{label} ({colors[color]})" for _, label, color in methods)
    fig.suptitle(f"Stress layouts: {drawn}, guide (dashed); titles: {titled}", fontsize=10)
    fig.tight_layout()
    name = f"{prefix}_layouts.png"
    fig.savefig(name, dpi=75)
    plt.close(fig)
    return name


def table_figure(f, prefix):
    count = int(f["sweep"].attrs["layouts"])
    bound = 1.0 - json.loads(f["sweep/config"][0])["p"]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(max(6, 0.45 * count + 2), 6), sharex=True)
    index = np.arange(count)
    width = 0.27
    methods = methods_in(f)
    for j, (method, label, color) in enumerate(methods):
        s = f[f"sweep/{method}"]
        offset = (j - 0.5 * (len(methods) - 1)) * width  # centred on the layout's tick
        top.bar(index + offset, s["reach"][:], width, color=color, label=label)
        rate = s["max_knot_collision_rate"][:]
        low, high = s["max_knot_ci_low"][:], s["max_knot_ci_high"][:]
        bottom.errorbar(index + offset, rate, yerr=[rate - low, high - rate], fmt="o",
                        color=color, ms=3, capsize=2, label=label)
    top.axhline(0.9, color="k", lw=0.8, ls=":")  # the suites' reach criterion
    top.set_ylabel("reach rate")
    top.set_ylim(0, 1.05)
    top.legend(fontsize=7, loc="lower left")
    bottom.axhline(bound, color="r", lw=0.8, ls="--", label=f"1 - p = {bound:.2f}")
    bottom.set_ylabel("largest per-knot\ncollision rate [95% CI]")
    bottom.set_xlabel("layout")
    bottom.set_xticks(index)
    bottom.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    name = f"{prefix}_table.png"
    fig.savefig(name, dpi=110)
    plt.close(fig)
    return name


def quadrotor_markdown_table(f):
    count = int(f["sweep"].attrs["layouts"])
    if "gpc_mpc_cddp" not in f["sweep"]:
        print("(no gpc_mpc_cddp in this sweep: the table is the gPC MPC's)")
        return
    g = f["sweep/gpc_mpc_cddp"]
    bound = 1.0 - json.loads(f["sweep/config"][0])["p"]
    print("| layout | rotation | start above the goal [m] | reach (0.3 m) | max knot coll. [95 % CI] | "
          "fallback | step median / max [ms] | farthest end [m] | max tilt | deepest below "
          "goal [m] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for i in range(count):
        scenario = json.loads(f[f"layouts/{i}"].attrs["config"])
        print(f"| {i} | {math.degrees(scenario['layout']['rotation']):.0f}° | "
              f"{scenario['x0'][2] - scenario['x_goal'][2]:.2f} | {g['reach'][i]:.2f} | "
              f"{g['max_knot_collision_rate'][i]:.2f} [{g['max_knot_ci_low'][i]:.2f}, "
              f"{g['max_knot_ci_high'][i]:.2f}] | {g['fallback_share'][i]:.3f} | "
              f"{1e3 * g['median_solve_time'][i]:.1f} / {1e3 * g['max_solve_time'][i]:.0f} | "
              f"{g['farthest_final_distance'][i]:.2f} | "
              f"{math.degrees(g['largest_tilt'][i]):.0f}° | {g['deepest_below_goal'][i]:.2f} |")
    reach, tilt, deep = g["reach"][:], g["largest_tilt"][:], g["deepest_below_goal"][:]
    print(f"\ngPC MPC CDDP: per-knot collision rate <= {bound:.2f} in "
          f"{int((g['max_knot_collision_rate'][:] <= bound + 1e-12).sum())} of {count} layouts; "
          f"reach >= 0.9 in {int((reach >= 0.9 - 1e-12).sum())}; tilt below 90° in "
          f"{int((tilt < math.pi / 2).sum())}; within 0.5 m of the goal's height in "
          f"{int((deep <= 0.5).sum())}; median fallback share "
          f"{np.median(g['fallback_share'][:]):.3f}")


def markdown_table(f):
    if f["sweep"].attrs.get("model", "wheeled_robot") == "quadrotor":
        quadrotor_markdown_table(f)
        return
    count = int(f["sweep"].attrs["layouts"])
    if "gpc_mpc_cddp" not in f["sweep"]:
        print("(no gpc_mpc_cddp in this sweep: the table is the gPC MPC's)")
        return
    g = f["sweep/gpc_mpc_cddp"]
    d = f["sweep/mpc_cddp"] if "mpc_cddp" in f["sweep"] else None
    fallback, farthest = g["fallback_share"][:], g["farthest_final_distance"][:]
    bound = 1.0 - json.loads(f["sweep/config"][0])["p"]
    print("| layout | across the line | goal [m] | parameters | gPC MPC reach | max knot coll. "
          "[95 % CI] | fallback | step median / max [ms] | farthest end [m] | MPC reach | "
          "MPC max knot coll. |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for i in range(count):
        scenario = json.loads(f[f"layouts/{i}"].attrs["config"])
        goal = np.array(scenario["x_goal"][:2])
        print(f"| {i} | {scenario['layout']['kind']} | {np.linalg.norm(goal):.2f} | "
              f"{scenario['parameters'][0]['distribution']} | {g['reach'][i]:.2f} | "
              f"{g['max_knot_collision_rate'][i]:.2f} [{g['max_knot_ci_low'][i]:.2f}, "
              f"{g['max_knot_ci_high'][i]:.2f}] | {fallback[i]:.3f} | "
              f"{1e3 * g['median_solve_time'][i]:.2f} / {1e3 * g['max_solve_time'][i]:.1f} | "
              f"{farthest[i]:.2f} | " +
              (f"{d['reach'][i]:.2f} | {d['max_knot_collision_rate'][i]:.2f} |" if d else
               "— | — |"))
    reach = g["reach"][:]
    print(f"\ngPC MPC CDDP: per-knot collision rate <= {bound:.2f} in "
          f"{int((g['max_knot_collision_rate'][:] <= bound + 1e-12).sum())} of {count} layouts; "
          f"reach >= 0.9 in {int((reach >= 0.9 - 1e-12).sum())}; median fallback share "
          f"{np.median(fallback):.3f}; farthest end {farthest.max():.2f} m")


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("sweep")
    parser.add_argument("--out-prefix")
    parser.add_argument("--max-realizations", type=int, default=40)
    parser.add_argument("--markdown", action="store_true")
    args = parser.parse_args(argv)
    prefix = args.out_prefix or os.path.splitext(args.sweep)[0]
    with h5py.File(args.sweep, "r") as f:
        for name in (layouts_figure(f, prefix, args.max_realizations), table_figure(f, prefix)):
            print(f"wrote {name}")
        if args.markdown:
            markdown_table(f)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
