#!/usr/bin/env bash
# The main job on the built-in default: install what is missing, build, print the
# projection worksheet of the default site (sites/gustavianum.toml) and render the
# default frame (the phantom seen through the table top, its linen half peeled,
# keystone exact) into out/, then cross-check that frame against the Embree ray caster
# and OpenGL (Mesa llvmpipe) by the rules of docs/crosscheck.md.
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target rtb
build/release/tools/rtb explain
build/release/tools/rtb render --out out
echo "demo: the frame is out/color.png (depth.exr, prim.exr, frame.json beside it)"
build/release/tools/rtb crosscheck --out out/crosscheck
