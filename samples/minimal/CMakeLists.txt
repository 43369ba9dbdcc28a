# SPDX-License-Identifier: GPL-3.0-or-later
add_executable(ballmesh_minimal main.cpp)
target_link_libraries(ballmesh_minimal PRIVATE ballmesh::runtime ballmesh::exporters)
ballmesh_set_warnings(ballmesh_minimal)
