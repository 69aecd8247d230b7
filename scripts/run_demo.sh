#!/usr/bin/env bash
# One command from a fresh machine: install what is missing, build, and run the main demo — the
# paper's wheeled-robot experiment with all three methods (gPC CDDP, gPC MPC CDDP, MPC CDDP) on
# 100 realizations — writing results/wheeled_robot.h5 and its figures results/wheeled_robot_*.png.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
mkdir -p results
build/bin/wheeled_robot --config data/wheeled_robot.json --out results/wheeled_robot.h5 --overwrite "$@"
/usr/bin/python3 apps/plot_results.py results/wheeled_robot.h5
