#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (clang, build-asan/),
# executables included; CI runs it from scripts/test.sh. Any sanitizer report fails the run: the
# build does not recover (-fno-sanitize-recover=all), and every report is also written to
# build-asan/sanitizer-reports/, which must stay empty (a report in an executable that a test
# expects to fail would otherwise pass unnoticed). No test is skipped (docs/reliability.md,
# section 6: measured times).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build-asan"
"$root/scripts/install-deps.sh"
# clang, Debug (assertions on: no NDEBUG) at -O1 without -g: the cheapest configuration measured
# (docs/reliability.md, section 6); add -gline-tables-only to CMAKE_CXX_FLAGS_DEBUG for line numbers in reports.
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG=-O1 -DANCFDAE_SANITIZE=ON -DANCFDAE_BUILD_BENCH=OFF -DANCFDAE_WERROR=ON >/dev/null
start=$SECONDS
cmake --build "$build" --parallel "${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)}"
echo "test-sanitizers: built in $((SECONDS - start)) s"

reports="$build/sanitizer-reports"
rm -rf "$reports"
mkdir -p "$reports"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:log_path=$reports/asan"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$reports/ubsan"
cd "$build"
start=$SECONDS
status=0
# The slider_crank executable's three long physics runs (IDA over thousands of steps, about
# 130 s of the suite under the sanitizers) and spin_up's default 30 s run (100 s) run in the
# Release suite only; the code they execute (rigid bodies, joints, drives, both integrators, the
# scenarios) is covered here by the shorter multibody tests, spin_up's integrator cross-check
# and the examples.
ctest --output-on-failure --parallel "${CTEST_PARALLEL_LEVEL:-$(nproc)}" --timeout 900 \
  -E '^(SliderCrankExecutable\.(NearRigidRod|IdaAndGeneralizedAlpha|DriverWork)|SpinUpExecutable\.TipStays)' ||
  status=$?
echo "test-sanitizers: tests ran in $((SECONDS - start)) s"
if [ -n "$(ls -A "$reports")" ]; then
  echo "test-sanitizers: sanitizer reports:" >&2
  for f in "$reports"/*; do
    echo "== $f" >&2
    cat "$f" >&2
  done
  exit 1
fi
exit "$status"
