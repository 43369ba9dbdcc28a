#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the benchmark's optional peer (OpenVDB), builds, and runs bench_remesh: the
# Remesher against fresh builds and against OpenVDB on the rig, blob and crowd sequences, in
# one run. Arguments go to bench_remesh (see bench/bench_remesh.cpp), e.g.
#   bash scripts/bench-remesh.sh --frames 40 --only rig
# The table goes to stdout and, as JSON, to out/bench_remesh.json.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/install-bench-deps.sh"
bash "$here/scripts/build.sh"
mkdir -p "$here/out"
"$here/build/bench/bench_remesh" --json "$here/out/bench_remesh.json" "$@"
