#!/usr/bin/env bash
# The whole test suite: install what is missing, fetch the real test meshes, build
# warnings-as-errors, run every test through CTest, once optimised and once under
# ASan + UBSan, then fuzz every reader and the rasteriser's draw calls briefly.
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
scripts/fetch-meshes.sh   # real meshes from Debian's libcgal-demo, into .cache/meshes
jobs=$(nproc)
for preset in release asan; do
  echo "== $preset"
  cmake --preset "$preset" -DRTB_WERROR=ON >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  ctest --preset "$preset" -j "$jobs"
done
tests/fuzz/run.sh 20      # every reader and the draw calls under libFuzzer (tests/fuzz), 20 s each
