#!/usr/bin/env bash
# The main job on the built-in default: install what is missing, build, and
# print the projection worksheet of the default site (sites/gustavianum.toml).
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target rtb
build/release/tools/rtb explain "$@"
