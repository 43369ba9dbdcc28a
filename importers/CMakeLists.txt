# SPDX-License-Identifier: GPL-3.0-or-later
add_library(ballmesh_importers src/xyzr/xyzr.cpp)
add_library(ballmesh::importers ALIAS ballmesh_importers)
target_include_directories(ballmesh_importers PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(ballmesh_importers PUBLIC ballmesh::runtime)
ballmesh_set_warnings(ballmesh_importers)
