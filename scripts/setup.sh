#!/usr/bin/env bash
# Installs the Debian 12 packages stickbot needs, only those that are missing.
# Works as root; otherwise uses sudo. Prints what it installs to stderr.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev            # linear algebra
  libopenblas-openmp-dev   # fast GEMM for nn (OpenMP build: shares our thread pool)
  libopencv-dev            # cameras, projection, Kalman filter, video output
  libhdf5-dev              # datasets and model files (C++ API)
  libsuitesparse-dev       # CHOLMOD for the offline retargeting solve
  liburdfdom-dev           # URDF parsing
  nlohmann-json3-dev       # JSON
  libcli11-dev             # command line
  libgtest-dev libgmock-dev libbenchmark-dev   # tests and benchmarks
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present" >&2
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
