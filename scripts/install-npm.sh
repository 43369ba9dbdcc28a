#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the npm packages the tests use into the build tree (build/npm), idempotently:
# the Khronos glTF validator.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
prefix="${1:-$here/build/npm}"
version=2.0.0-dev.3.10
if [ -f "$prefix/node_modules/gltf-validator/package.json" ] &&
   grep -q "\"version\": \"$version\"" "$prefix/node_modules/gltf-validator/package.json"; then
  echo "install-npm: gltf-validator $version present"
  exit 0
fi
mkdir -p "$prefix"
npm install --prefix "$prefix" --no-audit --no-fund --no-save "gltf-validator@$version"
