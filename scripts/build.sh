#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs what is missing, then configures and builds ballmesh in build/ (Release).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/install-deps.sh"
bash "$here/scripts/install-npm.sh" "$here/build/npm"
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release \
  -DBALLMESH_BUILD_SAMPLES=ON -DBALLMESH_BUILD_TESTS=ON -DBALLMESH_BUILD_BENCH=ON
cmake --build "$here/build" -j "$(nproc)"
