#!/usr/bin/env bash
# One command from a fresh machine: install what is missing, build, run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
mkdir -p results
build/bin/uq_quadrature --family hermite --order 8 --out results/hermite8.h5
/usr/bin/python3 - <<'PY'
import h5py
with h5py.File("results/hermite8.h5") as f:
    print("family", f.attrs["family"], "order", f.attrs["order"])
    for x, w in zip(f["nodes"][:], f["weights"][:]):
        print(f"  node {x:+.15f}  weight {w:.15e}")
PY
