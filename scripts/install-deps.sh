#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the Debian 12 packages ballmesh builds and tests with, idempotently.
# Run as root on a fresh Debian 12 (bookworm). Packages already present are left alone.
set -euo pipefail

packages=(
  build-essential   # g++ 12, make
  cmake             # build system (3.25)
  ninja-build       # ballmesh_add_tiled_asset's test: one Ninja action per tile, side by side
  libcgal-dev       # regular triangulation, exact predicates, constrained Delaunay (the core)
  libgmp-dev        # CGAL's exact number types
  libmpfr-dev
  libboost-dev      # CGAL is built on Boost headers
  libtbb-dev        # oneTBB: ballmesh::tbb_parallel_for (patches, classification, validation)
  libglm-dev        # vector math outside the CGAL code
  catch2            # unit tests (Catch2 v2)
  libcli11-dev      # command line parsing for the ballmesh tool
  libtinygltf-dev   # glTF JSON and GLB container
  nlohmann-json3-dev  # tinygltf's JSON library
  libdraco-dev      # KHR_draco_mesh_compression payloads
  libmeshoptimizer-dev  # vertex-cache and vertex-fetch order, EXT_meshopt_compression
  libembree-dev     # ray queries of the validator and the preview renderer
  libstb-dev        # PNG writing (stb_image_write) and the renderer's labels (stb_easy_font)
  clang-14          # the importers' sanitizer and libFuzzer builds
  libclang-rt-14-dev
  libglfw3-dev      # the sample viewer: window and input
  libimgui-dev      # the sample viewer: Dear ImGui with its GLFW and OpenGL 3 backends
  libgl-dev         # the sample viewer: OpenGL headers and libGL
  xvfb              # the viewer's screenshot test: a virtual X server (xvfb-run)
  xauth             # xvfb-run needs it
  libgl1-mesa-dri   # Mesa's software OpenGL (llvmpipe) for that test
  slurmctld         # `ballmesh tiles slurm`'s scripts run on a single-node cluster the test starts
  slurmd
  slurm-client      # sbatch, squeue, sinfo
  python3-dev       # the Python module (python/): Debian's Python 3.11, which Blender 3.4 runs too
  pybind11-dev      # the Python module's bindings (and their CMake config)
  python3-pybind11  # pybind11 for `pip install --no-build-isolation .`
  python3-numpy     # the Python module's arrays
  python3-pytest    # the Python module's tests
  python3-setuptools  # `pip install .` (setup.py drives the project's CMake)
  python3-pip
  python3-venv      # the install test: pip into a virtual environment
)

missing=()
# Node.js and npm run the Khronos glTF validator in the tests (the npm package itself is
# installed into the build tree by scripts/install-npm.sh).
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}; run this script as root" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
