#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/).
# Measured on this 2-core machine: about 10 min to build, 75 s to run the 140 tests.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$root/build-asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DANCFDAE_SANITIZE=ON \
  -DANCFDAE_BUILD_BENCH=OFF -DANCFDAE_WERROR=ON >/dev/null
cmake --build "$root/build-asan" --parallel 2
cd "$root/build-asan"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure --parallel 2 --timeout 900
