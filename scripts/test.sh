#!/usr/bin/env bash
# The test job: build with warnings as errors, then run the whole GoogleTest suite with CTest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh" -DANCFDAE_WERROR=ON
cd "$root/build"
ctest --output-on-failure --parallel 2 --timeout 600
