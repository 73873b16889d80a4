#!/usr/bin/env bash
# Installs the system packages froth needs (Debian), then configures and builds the release
# preset. Safe to run again: apt-get is only called for packages that are missing.
set -euo pipefail
cd "$(dirname "$0")/../.."

packages=(build-essential cmake ccache libcgal-dev libboost-program-options-dev libeigen3-dev
  libgmp-dev libmpfr-dev libhdf5-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libhwy-dev python3-matplotlib python3-h5py evolver-nox librsvg2-bin time
  pybind11-dev python3-dev python3-numpy python3-pytest python3-paraview xvfb ffmpeg)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
