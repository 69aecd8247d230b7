#!/usr/bin/env bash
# Installs the Debian packages gpcddp needs, only those that are missing.
# Idempotent and silent when everything is already present.
#   --sanitize  also clang and its sanitizer/libFuzzer runtimes (scripts/run_sanitized_tests.sh)
#   --ipopt     also IPOPT (the benchmark-only baseline, scripts/run_benchmarks.sh)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libtbb-dev libboost-dev
  libhdf5-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev
  libopenmpi-dev openmpi-bin
  python3-h5py python3-matplotlib python3-scipy python3-numpy
  python3-dev pybind11-dev python3-pytest
)
for extra in "$@"; do
  case "$extra" in
    --sanitize) packages+=(clang libclang-rt-14-dev) ;;
    --ipopt) packages+=(coinor-libipopt-dev) ;;
    *) echo "install_deps: unknown option '$extra' (allowed: --sanitize, --ipopt)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "install_deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
