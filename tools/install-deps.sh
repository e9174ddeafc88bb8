#!/usr/bin/env bash
# Installs the Debian packages rvdsim needs, only those missing. Runs
# apt-get update once before installing. Needs root (or sudo) to install.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config gfortran
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libslicot-dev liblapack-dev libblas-dev
  liberfa-dev libgeographiclib-dev
  openmpi-bin libopenmpi-dev libhdf5-dev python3-h5py
  clang libclang-rt-14-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-matplotlib
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "rvdsim: installing missing packages: ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
  sudo=""
elif command -v sudo >/dev/null 2>&1; then
  sudo="sudo"
else
  echo "rvdsim: need root (or sudo) to install: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
