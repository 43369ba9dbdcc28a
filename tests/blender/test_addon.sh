#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The Blender add-on end to end (test_addon.py inside Blender), then the Khronos validator on
# the GLBs it exported.
# Usage: test_addon.sh ZIP BALLMESH SHARED_DATA VALIDATOR_COMMAND OUT_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
zip=$1
bm=$2
shared=$3
validator=$4
out=$5
rm -rf "$out"
mkdir -p "$out"
# A private Blender user folder: installing the add-on must not touch the machine's own.
export BLENDER_USER_CONFIG="$out/config" BLENDER_USER_SCRIPTS="$out/scripts"
blender -b --factory-startup --python "$here/make_character.py" -- "$out/character.glb" 2>&1 | grep "make_character:"
blender -b --factory-startup --python "$here/test_addon.py" -- "$zip" "$bm" "$shared" "$out/character.glb" "$out" 2>&1 |
  grep -E "test_addon:|Traceback|Error" || true
for glb in "$out/bunny-1500.sph.glb" "$out/apbs-1UBQ.pdb.glb" "$out/character-posed.glb"; do
  $validator "$glb" | head -1 | sed "s|^|khronos $(basename "$glb"): |"
done
# The same add-on with its module renamed as one compiled for Python 3.10: it says so.
mismatch="$out/mismatch/scripts/addons"
mkdir -p "$mismatch"
cp -r "$out/scripts/addons/ballmesh_addon" "$mismatch/"
for so in "$mismatch"/ballmesh_addon/lib/ballmesh/_ballmesh.*.so; do mv "$so" "$mismatch/ballmesh_addon/lib/ballmesh/_ballmesh.cpython-310-x86_64-linux-gnu.so"; done
BLENDER_USER_SCRIPTS="$out/mismatch/scripts" blender -b --factory-startup --python "$here/check_mismatch.py" -- \
  "$shared/sph/bunny-1500.sph" 2>&1 | grep "check_mismatch:"
