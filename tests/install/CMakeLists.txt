# SPDX-License-Identifier: GPL-3.0-or-later
# A consumer of the installed ballmesh: find_package, link, run (tests/CMakeLists.txt drives it).
cmake_minimum_required(VERSION 3.20)
project(ballmesh_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ballmesh 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ballmesh::runtime ballmesh::importers ballmesh::exporters)
