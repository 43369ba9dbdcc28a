#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the benchmark's optional peers (OpenVDB), builds, and runs bench_peers: ballmesh
# against the bare regular triangulation, CGAL's union-of-balls mesher and OpenVDB on the
# same inputs in one run. Arguments go to bench_peers (see bench/bench_peers.cpp), e.g.
#   bash scripts/bench.sh --blobs 10000 --no-files
# The table goes to stdout and, as JSON, to out/bench_peers.json; then bench_polar (the
# seed's Table 1 on polar balls) to stdout and out/bench_polar.json.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/install-bench-deps.sh"
bash "$here/scripts/build.sh"
mkdir -p "$here/out"
"$here/build/bench/bench_peers" --json "$here/out/bench_peers.json" "$@"
# The seed's Table 1 on polar balls (a few seconds).
"$here/build/bench/bench_polar" --json "$here/out/bench_polar.json"
