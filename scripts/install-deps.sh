#!/usr/bin/env bash
# Install the Debian 12 packages that ancfdae's build, tests and benchmarks need (pkgconf: CMake
# finds serial HDF5 by its pkg-config name; binutils: nm and c++filt for the test
# kernel_symbols; clang, libclang-rt-14-dev and llvm: the sanitizer build, libFuzzer, and
# llvm-symbolizer for readable sanitizer reports; clang-format: the format
# check; pybind11, numpy, HDF5, dask.distributed, pandas, tqdm, pytest and h5py: the Python
# module, its sweeps and tests). Idempotent: installs only what is missing (after apt-get
# update) and prints what it installs. Run as root (or with sudo available).
set -euo pipefail

packages=(
  g++ binutils cmake ninja-build pkgconf
  clang libclang-rt-14-dev llvm clang-format
  libsundials-dev libsuitesparse-dev libeigen3-dev
  libcli11-dev nlohmann-json3-dev libspectra-dev libmuparser-dev
  libgtest-dev libbenchmark-dev
  python3-vtk9 python3-matplotlib
  python3-dev python3-numpy pybind11-dev libhdf5-dev
  python3-distributed python3-pandas python3-tqdm python3-pytest python3-h5py
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: missing ${missing[*]}; run as root" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
