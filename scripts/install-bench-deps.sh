#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the benchmarks' optional peers (OpenVDB), idempotently: bench_peers and
# bench_remesh measure ballmesh against OpenVDB's particles-to-mesh pipeline when CMake finds
# it, and report it skipped otherwise. Not needed to build, test or use ballmesh. As root it
# installs what is missing; otherwise it says what is missing and returns 0 (the benchmarks
# then skip OpenVDB).
set -euo pipefail
bench_packages=(
  libopenvdb-dev          # the voxel peer: ParticlesToLevelSet and volumeToMesh
  libboost-iostreams-dev  # Debian's FindOpenVDB.cmake asks for it
)
missing=()
for p in "${bench_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -eq 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "bench: ${missing[*]} missing (run as root to install); OpenVDB will be skipped" >&2
fi
