#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the npm packages the tests use into the build tree (build/npm), idempotently: the
# Khronos glTF validator, and three.js with Google's draco3d decoder (GLTFLoader reads the
# skinned files as a browser engine would), and 3d-tiles-renderer (TilesRenderer streams the
# tilesets of `ballmesh tiles join` as a 3D Tiles viewer would).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
prefix="${1:-$here/build/npm}"
packages=("gltf-validator@2.0.0-dev.3.10" "three@0.187.0" "draco3d@1.5.7" "3d-tiles-renderer@0.5.3")
have() {  # name@version
  local name=${1%@*} version=${1##*@}
  [ -f "$prefix/node_modules/$name/package.json" ] &&
    grep -q "\"version\": \"$version\"" "$prefix/node_modules/$name/package.json"
}
missing=()
for p in "${packages[@]}"; do have "$p" || missing+=("$p"); done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-npm: ${packages[*]} present"
  exit 0
fi
mkdir -p "$prefix"
# All at once: --no-save installs of one package at a time would remove the others.
npm install --prefix "$prefix" --no-audit --no-fund --no-save "${packages[@]}"
