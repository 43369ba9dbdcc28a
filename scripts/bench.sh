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
bench_packages=(
  libopenvdb-dev          # the voxel peer: ParticlesToLevelSet and volumeToMesh
  libboost-iostreams-dev  # Debian's FindOpenVDB.cmake asks for it
)
missing=()
for p in "${bench_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -eq 0 ]; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
  else
    echo "bench: ${missing[*]} missing (run as root to install); OpenVDB will be skipped" >&2
  fi
fi
bash "$here/scripts/build.sh"
mkdir -p "$here/out"
"$here/build/bench/bench_peers" --json "$here/out/bench_peers.json" "$@"
# The seed's Table 1 on polar balls (a few seconds).
"$here/build/bench/bench_polar" --json "$here/out/bench_polar.json"
