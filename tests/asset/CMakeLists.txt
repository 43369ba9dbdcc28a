# SPDX-License-Identifier: GPL-3.0-or-later
# A project that converts one ball file as part of its build with ballmesh_add_asset(), and
# again in tiles, one build action per tile, with ballmesh_add_tiled_asset().
cmake_minimum_required(VERSION 3.20)
project(ballmesh_asset_user LANGUAGES CXX)
find_package(ballmesh 0.1 REQUIRED)
set(ASSET_OPTIONS "" CACHE STRING "ballmesh convert options")
ballmesh_add_asset(proxy INPUT ${ASSET_INPUT} OUTPUT proxy.glb OPTIONS ${ASSET_OPTIONS})
set(ASSET_TILES 5 CACHE STRING "tiles of the tiled asset")
ballmesh_add_tiled_asset(tiled_proxy INPUT ${ASSET_INPUT} OUTPUT tiled.ply TILES ${ASSET_TILES} OPTIONS ${ASSET_OPTIONS})
