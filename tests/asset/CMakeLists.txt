# SPDX-License-Identifier: GPL-3.0-or-later
# A project that converts one ball file as part of its build with ballmesh_add_asset().
cmake_minimum_required(VERSION 3.20)
project(ballmesh_asset_user LANGUAGES CXX)
find_package(ballmesh 0.1 REQUIRED)
set(ASSET_OPTIONS "" CACHE STRING "ballmesh convert options")
ballmesh_add_asset(proxy INPUT ${ASSET_INPUT} OUTPUT proxy.glb OPTIONS ${ASSET_OPTIONS})
