#!/usr/bin/env bash
# Fetches real meshes for the tests and examples: Debian's libcgal-demo package carries
# CGAL's data.tar.gz; the meshes below are taken out of it into a cache folder that git
# ignores (default .cache/meshes). Quick when they are already there. Never commit them.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cache=${1:-$here/.cache/meshes}
meshes=(bunny00.off head.off femur.off elephant.off cow.off fandisk.off)

missing=0
for m in "${meshes[@]}"; do [ -s "$cache/$m" ] || missing=1; done
((missing == 0)) && exit 0

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "fetch-meshes: downloading libcgal-demo"
if ! (cd "$work" && apt-get download -qq libcgal-demo 2>/dev/null); then
  sudo=()
  [ "$(id -u)" -ne 0 ] && command -v sudo >/dev/null && sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  (cd "$work" && apt-get download -qq libcgal-demo)
fi
deb=$(ls "$work"/libcgal-demo_*.deb)
dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$work" ./usr/share/doc/libcgal-dev/data.tar.gz
mkdir -p "$cache"
tar -xzf "$work/usr/share/doc/libcgal-dev/data.tar.gz" -C "$work" "${meshes[@]/#/data/meshes/}"
for m in "${meshes[@]}"; do mv "$work/data/meshes/$m" "$cache/$m"; done
echo "fetch-meshes: ${meshes[*]} in $cache"
