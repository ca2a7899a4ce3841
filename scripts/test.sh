#!/usr/bin/env bash
# The test job: build with warnings as errors; install the library and build and run
# examples/consumer against the installed package; then run the whole GoogleTest suite with
# CTest (last, so its summary closes the output).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh" -DANCFDAE_WERROR=ON
cmake --install "$root/build" --prefix "$root/build/install" >/dev/null
cmake -S "$root/examples/consumer" -B "$root/build/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$root/build/install" >/dev/null
cmake --build "$root/build/consumer" >/dev/null
"$root/build/consumer/consumer"
cd "$root/build"
ctest --output-on-failure --parallel 2 --timeout 600
