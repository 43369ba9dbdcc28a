#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the build tree into a temporary prefix, then: builds and runs the consumer, and
# checks that ballmesh_add_asset rebuilds exactly when it should.
# Usage: run.sh BUILD_DIR SOURCE_DIR SAMPLE
set -euo pipefail
build=$1 src=$2 sample=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/tests/install" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer" "$sample" "$work/consumer.glb"
test -s "$work/consumer.glb"

cp "$sample" "$work/input.xyzr"
cmake -S "$src/tests/asset" -B "$work/asset" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" -DASSET_INPUT="$work/input.xyzr" >/dev/null
runs() { cmake --build "$work/asset" 2>&1 | grep -c "ballmesh: .* -> proxy.glb" || true; }
[ "$(runs)" = 1 ] || { echo "first build did not convert"; exit 1; }
[ "$(runs)" = 0 ] || { echo "second build converted again"; exit 1; }
sleep 1; touch "$work/input.xyzr"
[ "$(runs)" = 1 ] || { echo "touching the input did not rebuild"; exit 1; }
cmake "$work/asset" -DASSET_OPTIONS="--paper" >/dev/null
[ "$(runs)" = 1 ] || { echo "changing the options did not rebuild"; exit 1; }
[ "$(runs)" = 0 ] || { echo "build after the option change converted again"; exit 1; }

# ballmesh_add_tiled_asset: one action per tile (Ninja runs them side by side), the joined
# PLY equal to convert's, nothing run again when nothing changed.
rm -rf "$work/tiled"
cmake -S "$src/tests/asset" -B "$work/tiled" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" -DASSET_INPUT="$work/input.xyzr" -DASSET_TILES=5 >/dev/null
log=$(cmake --build "$work/tiled" --target tiled_proxy -j 2 2>&1)
tile_actions=$(echo "$log" | grep -c "ballmesh: tiled.ply tile [0-4]$" || true)
[ "$tile_actions" = 5 ] || { echo "expected 5 tile actions, saw $tile_actions:"; echo "$log"; exit 1; }
echo "$log" | grep -q "ballmesh: 5 tiles -> tiled.ply" || { echo "no join action"; echo "$log"; exit 1; }
"$work/prefix/bin/ballmesh" convert -q "$work/input.xyzr" "$work/convert.ply"
cmp "$work/tiled/tiled.ply" "$work/convert.ply" || { echo "the tiled asset is not convert's mesh"; exit 1; }
again=$(cmake --build "$work/tiled" --target tiled_proxy 2>&1 | grep -c "ballmesh: " || true)
[ "$again" = 0 ] || { echo "a second tiled build ran $again actions"; exit 1; }
sleep 1; touch "$work/input.xyzr"
again=$(cmake --build "$work/tiled" --target tiled_proxy -j 2 2>&1 | grep -c "ballmesh: " || true)
[ "$again" = 7 ] || { echo "touching the input ran $again actions, not plan, 5 tiles and join"; exit 1; }
echo "ballmesh_add_tiled_asset: 5 tile actions, convert's bytes"
echo "install, find_package and ballmesh_add_asset: ok"
