#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs npm's gltfpack (1.3, meshoptimizer's glTF optimiser) into build/npm-bench,
# idempotently, builds, and runs bench_gltfpack: ballmesh's --meshopt files against
# `gltfpack -cc` of ballmesh's float GLB, on the same meshes, in one run (bench/bench_gltfpack.cpp
# says what is measured). Arguments go to bench_gltfpack, e.g. --blobs 10000. The table goes
# to stdout and, as JSON, to out/bench_gltfpack.json.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
prefix="$here/build/npm-bench"
if ! grep -q '"version": "1.3.0"' "$prefix/node_modules/gltfpack/package.json" 2>/dev/null; then
  mkdir -p "$prefix"
  npm install --prefix "$prefix" --no-audit --no-fund --no-save gltfpack@1.3.0
fi
bash "$here/scripts/build.sh"
mkdir -p "$here/out"
"$here/build/bench/bench_gltfpack" "$prefix/node_modules/.bin/gltfpack" --json "$here/out/bench_gltfpack.json" "$@"
