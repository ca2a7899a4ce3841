#!/usr/bin/env bash
# Install missing dependencies, then configure and build ancfdae (Release, with the Python
# package) in build/.
# Extra arguments are passed to the CMake configure step.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
# The Python package with Debian's interpreter (a python3 earlier on PATH may lack numpy).
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DANCFDAE_PYTHON=ON \
  -DPython3_EXECUTABLE=/usr/bin/python3 "$@" >/dev/null
cmake --build "$root/build" --parallel 2
