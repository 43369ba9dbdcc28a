#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# A character made by Blender (make_character.py) through ballmesh: skinned GLB in every
# encoding, each checked by the Khronos validator, by ballmesh's validator at the bind pose
# (default threshold) and frame by frame, and imported back by Blender as an armature with a
# skinned mesh.
# Usage: run.sh BALLMESH VALIDATOR_COMMAND OUT_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bm=$1
validator=$2
out=$3
mkdir -p "$out"
blender -b --factory-startup --python "$here/make_character.py" -- "$out/character.glb" 2>&1 | grep "make_character:"
for enc in float quantize draco; do
  flag=""
  [ "$enc" = float ] || flag="--$enc"
  "$bm" convert "$out/character.glb" "$out/skinned-$enc.glb" $flag --validate -q
  echo "convert $enc: validated"
  $validator "$out/skinned-$enc.glb" | head -1 | sed "s/^/khronos $enc: /"
  "$bm" validate "$out/character.glb" "$out/skinned-$enc.glb" --animations --samples 1 --json > "$out/animations-$enc.json"
  python3 - "$out/animations-$enc.json" "$enc" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
bind, walk = d["animations"][0], d["animations"][1]
print(f"animations {sys.argv[2]}: bind pose {bind['frames_within_threshold']} of {bind['frames']} within the threshold; "
      f"'{walk['name']}' worst {walk['worst_deviation']:.4g} ({walk['worst_relative']:.3g} of the diagonal) at {walk['worst_time']:.3g} s")
PY
  if [ "$enc" = draco ] && [ ! -e "$(dirname "$(readlink -f "$(command -v blender)")")/3.4/python/lib/python3.11/site-packages/libextern_draco.so" ]; then
    # Debian packages Blender without the Draco library its glTF importer loads.
    echo "import_check: draco not imported: this Blender has no libextern_draco.so (Debian's 3.4 ships none)"
    continue
  fi
  blender -b --factory-startup --python "$here/import_check.py" -- "$out/skinned-$enc.glb" 2>&1 | grep "import_check:"
done
