#!/usr/bin/env bash
# The test job (CI runs it): build with warnings as errors; install the library and build and run
# examples/consumer against the installed package; run the suite again under ASan + UBSan
# (scripts/test-sanitizers.sh) and each libFuzzer target for ANCFDAE_FUZZ_SECONDS (default 60,
# scripts/fuzz.sh); then run the whole GoogleTest suite with CTest (last, so its summary closes
# the output).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
start=$SECONDS
"$root/scripts/build.sh" -DANCFDAE_WERROR=ON
cmake --install "$root/build" --prefix "$root/build/install" >/dev/null
cmake -S "$root/examples/consumer" -B "$root/build/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$root/build/install" >/dev/null
cmake --build "$root/build/consumer" >/dev/null
"$root/build/consumer/consumer"
release=$((SECONDS - start))
"$root/scripts/test-sanitizers.sh"
sanitizers=$((SECONDS - start - release))
"$root/scripts/fuzz.sh" "${ANCFDAE_FUZZ_SECONDS:-60}"
fuzz=$((SECONDS - start - release - sanitizers))
echo "test.sh: Release build and consumer $release s, sanitizer suite $sanitizers s, fuzzing $fuzz s;" \
  "the Release suite:"
cd "$root/build"
ctest --output-on-failure --parallel 2 --timeout 600
