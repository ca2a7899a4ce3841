#!/usr/bin/env bash
# libFuzzer: build the fuzz targets (clang, ASan + UBSan, -DANCFDAE_FUZZ=ON) in build-fuzz/ and run
# each for SECONDS (default 60, both targets at once) on its seed corpus fuzz/corpus/<target>/ with
# the dictionary fuzz/dict/<target>.dict. Fails on any crash, uncaught exception, sanitizer report,
# hang (an input running longer than 10 s) or memory blow-up (over 2048 MB). The input that failed
# is left in build-fuzz/findings/<target>/, the fuzzer's log in build-fuzz/logs/<target>.log;
# reproduce with build-fuzz/fuzz/fuzz_<target> FILE. New corpus entries go to build-fuzz/corpus/,
# the seed corpus in the repository is not modified.
set -euo pipefail
seconds=${1:-60}
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || { echo "usage: scripts/fuzz.sh [SECONDS]  (a positive integer, default 60)" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build-fuzz"
"$root/scripts/install-deps.sh"
# Debug keeps assertions; -O1 without -g is the cheapest sanitizer build that runs fast enough.
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG=-O1 -DANCFDAE_FUZZ=ON -DANCFDAE_BUILD_TESTS=OFF -DANCFDAE_BUILD_BENCH=OFF \
  -DANCFDAE_WERROR=ON >/dev/null
start=$SECONDS
cmake --build "$build" --parallel "${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)}" --target fuzz_model_file fuzz_element_cli
echo "fuzz: built in $((SECONDS - start)) s; running each target for $seconds s"

export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
targets=(model_file element_cli)
pids=()
for t in "${targets[@]}"; do
  mkdir -p "$build/corpus/$t" "$build/findings/$t" "$build/logs"
  "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -dict="$root/fuzz/dict/$t.dict" -artifact_prefix="$build/findings/$t/" \
    "$build/corpus/$t" "$root/fuzz/corpus/$t" >"$build/logs/$t.log" 2>&1 &
  pids+=($!)
done
failed=0
for i in "${!targets[@]}"; do
  t=${targets[$i]}
  if wait "${pids[$i]}"; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$build/logs/$t.log")
    cov=$(grep -o 'cov: [0-9]*' "$build/logs/$t.log" | tail -1)
    echo "fuzz: $t: no findings in $seconds s ($runs inputs, $cov)"
  else
    failed=1
    echo "fuzz: $t: FAILED; the end of $build/logs/$t.log:" >&2
    tail -n 60 "$build/logs/$t.log" >&2
    echo "fuzz: $t: failing input(s): $(ls "$build/findings/$t")" >&2
  fi
done
exit "$failed"
