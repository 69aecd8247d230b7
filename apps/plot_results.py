#!/usr/bin/python3
"""Turns a gpcddp result file (HDF5) into the paper's figures.

Planar models (the robot's Figure 2, the car):
                       <prefix>_a_gpc_cddp.png  <prefix>_b_gpc_mpc_cddp.png
                       <prefix>_c_gpc_mpc_cycles.png  <prefix>_d_mpc_cddp.png
3-D models (the quadrotor's Figure 3):
                       <prefix>_a_gpc_cddp.png  <prefix>_b_gpc_mpc_cddp.png
Any model with a gPC CDDP plan:
                       <prefix>_e_sobol.png (the position's total Sobol' indices over time)

usage: plot_results.py RESULT.h5 [--out-prefix PREFIX] [--max-realizations K]
"""
import argparse
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def confidence_radius(cov_xy, s):
    """sqrt(s * lambda_max(Sigma)): the paper's circular over-approximation of the region."""
    lam = np.linalg.eigvalsh(cov_xy)[-1]
    return np.sqrt(max(s, 0.0) * max(lam, 0.0))


def draw_obstacles_2d(ax, obstacles):
    for row in obstacles:
        ax.add_patch(Circle((row[0], row[1]), row[2], color="#e7a1c6", alpha=0.9, zorder=1))


def positions(f):
    """State indices of the position (/scenario/positions; older files: the first 2 or 3)."""
    if "scenario/positions" in f:
        return [int(i) for i in f["scenario/positions"][:]]
    return list(range(f["scenario/obstacles"].shape[1] - 1 if "scenario/obstacles" in f else 2))


def setup_2d(ax, f, title):
    draw_obstacles_2d(ax, f["scenario/obstacles"][:])
    a, b = positions(f)
    x0, xg = f["scenario/x0"][:], f["scenario/x_goal"][:]
    ax.plot(x0[a], x0[b], "ko", ms=5, zorder=5)
    ax.plot(xg[a], xg[b], "k*", ms=12, zorder=5)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)


def realizations(ax, f, method, k_max, color):
    a, b = positions(f)
    x = f[f"{method}/realizations/x"]
    for r in range(min(k_max, x.shape[0])):
        ax.plot(x[r, :, a], x[r, :, b], color=color, lw=0.6, alpha=0.5, zorder=2)


def summary_text(f, method):
    a = f[f"{method}/summary"].attrs
    return (f"reach {a['reach_rate']:.2f}, collision {a['collision_prob']:.2f} "
            f"[{a['collision_ci_low']:.2f}, {a['collision_ci_high']:.2f}]")


def planar_figures(f, prefix, k_max):
    out = []
    p = f["scenario"].attrs["p"]
    P = positions(f)
    a, b = P
    if "gpc_cddp" in f:
        fig, ax = plt.subplots(figsize=(5, 5))
        setup_2d(ax, f, "(a) gPC CDDP (open loop): mean, confidence region, realizations\n" + summary_text(f, "gpc_cddp"))
        realizations(ax, f, "gpc_cddp", k_max, "#4a7ab7")
        mean, cov, s = f["gpc_cddp/plan/mean"][:], f["gpc_cddp/plan/cov"][:], f["gpc_cddp/plan/s_p"][:]
        for k in range(0, mean.shape[0], 3):
            rad = confidence_radius(cov[k][np.ix_(P, P)], s[k])
            ax.add_patch(Circle((mean[k, a], mean[k, b]), rad, fill=False, color="#1f3f7a", lw=0.8, zorder=3))
        ax.plot(mean[:, a], mean[:, b], "-", color="#0b1f44", lw=2, zorder=4, label="mean")
        ax.legend(loc="upper left", fontsize=8)
        out.append(save(fig, prefix + "_a_gpc_cddp.png"))
    if "gpc_mpc_cddp" in f:
        fig, ax = plt.subplots(figsize=(5, 5))
        setup_2d(ax, f, "(b) gPC MPC CDDP: realizations\n" + summary_text(f, "gpc_mpc_cddp"))
        realizations(ax, f, "gpc_mpc_cddp", k_max, "#2e8b57")
        out.append(save(fig, prefix + "_b_gpc_mpc_cddp.png"))
        if "gpc_mpc_cddp/cycles" in f:
            fig, ax = plt.subplots(figsize=(5, 5))
            setup_2d(ax, f, f"(c) gPC MPC CDDP: realization 0 and the predictions\nof every 6th MPC cycle (p = {p})")
            x = f["gpc_mpc_cddp/realizations/x"][0]
            mean, cov, s = f["gpc_mpc_cddp/cycles/mean"][:], f["gpc_mpc_cddp/cycles/cov"][:], f["gpc_mpc_cddp/cycles/s_p"][:]
            colors = plt.cm.viridis(np.linspace(0, 0.9, mean.shape[0]))
            for c in range(0, mean.shape[0], 6):
                ax.plot(mean[c, :, a], mean[c, :, b], "-", color=colors[c], lw=1.2, zorder=3)
                for j in range(mean.shape[1]):
                    rad = confidence_radius(cov[c, j][np.ix_(P, P)], s[c, j])
                    ax.add_patch(Circle((mean[c, j, a], mean[c, j, b]), rad, fill=False, color=colors[c], lw=0.6, zorder=3))
            ax.plot(x[:, a], x[:, b], "k-", lw=1.5, zorder=4, label="realization 0")
            ax.legend(loc="upper left", fontsize=8)
            out.append(save(fig, prefix + "_c_gpc_mpc_cycles.png"))
    if "mpc_cddp" in f:
        fig, ax = plt.subplots(figsize=(5, 5))
        setup_2d(ax, f, "(d) MPC CDDP (deterministic): realizations\n" + summary_text(f, "mpc_cddp"))
        realizations(ax, f, "mpc_cddp", k_max, "#c0392b")
        out.append(save(fig, prefix + "_d_mpc_cddp.png"))
    return out


def sphere(ax, c, r, color, alpha):
    u, v = np.mgrid[0:2 * np.pi:24j, 0:np.pi:12j]
    ax.plot_surface(c[0] + r * np.cos(u) * np.sin(v), c[1] + r * np.sin(u) * np.sin(v), c[2] + r * np.cos(v),
                    color=color, alpha=alpha, linewidth=0)


def setup_3d(f, title):
    fig = plt.figure(figsize=(6, 5.5))
    ax = fig.add_subplot(projection="3d")
    for row in f["scenario/obstacles"][:]:
        sphere(ax, row[:3], row[3], "#e7a1c6", 0.6)
    x0, xg = f["scenario/x0"][:], f["scenario/x_goal"][:]
    ax.scatter(*x0[:3], color="k", s=15)
    ax.scatter(*xg[:3], color="k", marker="*", s=60)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(title, fontsize=10)
    return fig, ax


def equal_axes(ax, f, method):
    """Same scale on x, y and z so that spheres look like spheres."""
    pts = [f[f"{method}/realizations/x"][:, :, :3].reshape(-1, 3)]
    for row in f["scenario/obstacles"][:]:
        pts.append(np.array([row[:3] - row[3], row[:3] + row[3]]))
    pts = np.vstack(pts)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(np.maximum(hi - lo, 1e-3)))


def quadrotor_figures(f, prefix, k_max):
    out = []
    if "gpc_cddp" in f:
        fig, ax = setup_3d(f, "(a) gPC CDDP: mean, confidence balls, realizations\n" + summary_text(f, "gpc_cddp"))
        x = f["gpc_cddp/realizations/x"]
        for r in range(min(k_max, x.shape[0])):
            ax.plot(x[r, :, 0], x[r, :, 1], x[r, :, 2], color="#4a7ab7", lw=0.5, alpha=0.5)
        mean, cov, s = f["gpc_cddp/plan/mean"][:], f["gpc_cddp/plan/cov"][:], f["gpc_cddp/plan/s_p"][:]
        ax.plot(mean[:, 0], mean[:, 1], mean[:, 2], color="#0b1f44", lw=2)
        for k in range(0, mean.shape[0], 20):
            sphere(ax, mean[k, :3], confidence_radius(cov[k, :3, :3], s[k]), "#4a7ab7", 0.12)
        equal_axes(ax, f, "gpc_cddp")
        out.append(save(fig, prefix + "_a_gpc_cddp.png"))
    if "gpc_mpc_cddp" in f:
        fig, ax = setup_3d(f, "(b) gPC MPC CDDP: realizations\n" + summary_text(f, "gpc_mpc_cddp"))
        x = f["gpc_mpc_cddp/realizations/x"]
        for r in range(min(k_max, x.shape[0])):
            ax.plot(x[r, :, 0], x[r, :, 1], x[r, :, 2], color="#2e8b57", lw=0.6, alpha=0.6)
        equal_axes(ax, f, "gpc_mpc_cddp")
        out.append(save(fig, prefix + "_b_gpc_mpc_cddp.png"))
    return out


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def sobol_figure(f, prefix):
    """Total Sobol' indices of the plan's position coordinates per knot, one line per germ."""
    if "gpc_cddp/plan/sobol_total" not in f:
        return []
    total = f["gpc_cddp/plan/sobol_total"][:]
    germs = [text(g) for g in f["gpc_cddp/plan/sobol_germs"][:]]
    names = [text(n) for n in f["scenario/state_names"][:]]
    P = positions(f)
    t = np.arange(total.shape[0]) * f["scenario"].attrs["dt"]
    fig, axes = plt.subplots(1, len(P), figsize=(4 * len(P), 3.4), sharey=True)
    for ax, i in zip(np.atleast_1d(axes), P):
        for a, germ in enumerate(germs):
            ax.plot(t, total[:, i, a], lw=1.5, label=germ)
        ax.set_title(f"{names[i]}: total Sobol' indices (gPC CDDP plan)", fontsize=9)
        ax.set_xlabel("t [s]")
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].set_ylabel("share of the variance")
    np.atleast_1d(axes)[0].legend(fontsize=8)
    return [save(fig, prefix + "_e_sobol.png")]


def save(fig, path):
    fig.tight_layout()
    tmp = path + ".partial.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)  # never leave a half-written figure under the final name
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("result")
    ap.add_argument("--out-prefix", default=None)
    ap.add_argument("--max-realizations", type=int, default=100)
    args = ap.parse_args()
    if args.max_realizations < 1:
        ap.error("--max-realizations must be >= 1")
    try:
        f = h5py.File(args.result, "r")
    except OSError as e:
        print(f"plot_results.py: error: cannot open {args.result}: {e}", file=sys.stderr)
        return 2
    prefix = args.out_prefix or os.path.splitext(args.result)[0]
    out_dir = os.path.dirname(prefix)
    if out_dir and not os.path.isdir(out_dir):
        print(f"plot_results.py: error: --out-prefix {prefix}: directory {out_dir} does not exist",
              file=sys.stderr)
        return 2
    planar = len(positions(f)) == 2
    files = planar_figures(f, prefix, args.max_realizations) if planar else \
        quadrotor_figures(f, prefix, args.max_realizations)
    files += sobol_figure(f, prefix)
    for p in files:
        print("wrote", p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
