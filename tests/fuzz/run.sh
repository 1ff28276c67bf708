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
"$out/mesh_fuzzer" -max_total_time="$seconds" -timeout=5 -print_final_stats=1 \
  "$out/corpus" tests/fuzz/corpus 2>&1 | tail -n 4
echo "fuzz: mesh loading fuzzed for ${seconds} s, no failures"
