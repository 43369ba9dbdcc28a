#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The main job: install, build, and mesh the bundled sample (ubiquitin, 1,231 atoms) into a
# GLB that the Embree validator has checked.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/build.sh"
mkdir -p "$here/out"
"$here/build/samples/ballmesh/ballmesh" convert "$here/samples/data/ubiquitin.xyzr" "$here/out/ubiquitin.glb" --validate
