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
echo "install, find_package and ballmesh_add_asset: ok"
