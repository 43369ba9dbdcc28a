# SPDX-License-Identifier: GPL-3.0-or-later
find_package(CLI11 REQUIRED)
# The tool's logic, testable without a process: main.cpp only parses arguments.
add_library(ballmesh_cli STATIC convert.cpp animation_check.cpp tiles_command.cpp)
target_include_directories(ballmesh_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ballmesh_cli PUBLIC ballmesh::runtime ballmesh::importers ballmesh::exporters)
ballmesh_set_warnings(ballmesh_cli)

add_executable(ballmesh main.cpp)
target_link_libraries(ballmesh PRIVATE ballmesh_cli CLI11::CLI11)
ballmesh_set_warnings(ballmesh)
