#!/usr/bin/env bash
# The test job (CI runs it): build with warnings as errors; install the library and build and run
# examples/consumer against the installed package, and import the installed Python package; run the suite again under ASan + UBSan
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
# The installed Python package imports from the prefix alone and runs a model.
(cd /tmp && PYTHONPATH=$(echo "$root"/build/install/lib/python3.*/dist-packages) /usr/bin/python3 -c \
  "import ancfdae, sys; r = ancfdae.run(ancfdae.Model.from_json(sys.argv[1])); assert r.ok, r.reason;
print('installed ancfdae', ancfdae.__version__, 'from', ancfdae.__file__, 'ran the example:', r.status)" \
  "$root/examples/modal.json")
release=$((SECONDS - start))
"$root/scripts/test-sanitizers.sh"
sanitizers=$((SECONDS - start - release))
"$root/scripts/fuzz.sh" "${ANCFDAE_FUZZ_SECONDS:-60}"
fuzz=$((SECONDS - start - release - sanitizers))
echo "test.sh: Release build and consumer $release s, sanitizer suite $sanitizers s, fuzzing $fuzz s;" \
  "the Release suite:"
cd "$root/build"
ctest --output-on-failure --parallel 2 --timeout 600
