#!/usr/bin/env bash
# Builds the libFuzzer targets (the "fuzz" preset: clang, ASan, UBSan; tests/fuzz/
# CMakeLists.txt) and runs each for a short while from its seed corpus in
# tests/fuzz/corpus/<name>, with libFuzzer's limits: 5 s an input, 2 GB of memory. Any
# crash, sanitizer report, time-out or out-of-memory fails the run, and the input that
# caused it is kept in build/fuzz/run/<name>/. Usage: tests/fuzz/run.sh [seconds each]
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-20}
if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ is not installed (scripts/setup.sh installs it)" >&2
  exit 1
fi
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
failed=()
for name in mesh site scene matrix raster volume template; do
  out=build/fuzz/run/$name
  mkdir -p "$out/corpus"
  dict=()
  [ -f "tests/fuzz/$name.dict" ] && dict=(-dict="tests/fuzz/$name.dict")
  # Teem leaks some of its error state on malformed headers (and its zlib state when a gzip
  # stream fails to decode, which the reader now checks first with zlib): the one
  # check the volume target goes without (docs/conventions.md, "Hostile input and fuzzing").
  leaks=()
  [ "$name" = volume ] && leaks=(-detect_leaks=0)
  asan=${ASAN_OPTIONS:-}
  [ "$name" = volume ] && asan=detect_leaks=0
  if ASAN_OPTIONS=$asan build/fuzz/tests/fuzz/${name}_fuzzer -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$out/" "${leaks[@]}" "${dict[@]}" "$out/corpus" \
    "tests/fuzz/corpus/$name" >"$out/log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$out/log" | grep -o '[0-9]*$' || echo "?")
    echo "fuzz: $name: $runs inputs in ${seconds} s, no failures"
  else
    tail -n 40 "$out/log"
    echo "fuzz: $name FAILED; the input that broke it is in $out/ (crash-*, oom-*, timeout-*)"
    failed+=("$name")
  fi
done
((${#failed[@]} == 0)) || { echo "fuzz: failed: ${failed[*]}" >&2; exit 1; }
