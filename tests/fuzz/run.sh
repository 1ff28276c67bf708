#!/usr/bin/env bash
# Builds the mesh-loading fuzz target with clang (libFuzzer, ASan, UBSan) and runs it
# briefly from the seed corpus. Skips, saying so, when clang is not installed.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-20}
if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ not installed, mesh fuzzing skipped"
  exit 0
fi
out=build/fuzz
mkdir -p "$out/corpus"
clang++ -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
  -Iscene/include -Iprojection/include tests/fuzz/mesh_fuzzer.cpp scene/src/mesh_text.cpp \
  -o "$out/mesh_fuzzer"
if ! "$out/mesh_fuzzer" -max_total_time="$seconds" -timeout=5 -print_final_stats=1 \
  -artifact_prefix="$out/" "$out/corpus" tests/fuzz/corpus >"$out/log" 2>&1; then
  tail -n 40 "$out/log"
  echo "fuzz: mesh loading FAILED; the input that broke it is in $out/ (crash-*, oom-*, timeout-*)"
  exit 1
fi
tail -n 4 "$out/log"
echo "fuzz: mesh loading fuzzed for ${seconds} s, no failures"
