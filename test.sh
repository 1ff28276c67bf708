#!/usr/bin/env bash
# The whole test suite: install what is missing, build warnings-as-errors, and
# run every test through CTest, once optimised and once under ASan + UBSan.
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
jobs=$(nproc)
for preset in release asan; do
  echo "== $preset"
  cmake --preset "$preset" -DRTB_WERROR=ON >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  ctest --preset "$preset" -j "$jobs"
done
