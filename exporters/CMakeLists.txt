# SPDX-License-Identifier: GPL-3.0-or-later
add_library(ballmesh_exporters
  src/atomic_file.cpp src/ply.cpp src/obj.cpp src/mesh_stream.cpp src/whole_mesh_stream.cpp src/vertex_streams.cpp src/stored_mesh_check.cpp src/gltf.cpp src/rig_nodes.cpp src/png.cpp src/xyzr.cpp
  src/ball_colliders.cpp src/render_order.cpp src/meshopt_views.cpp src/turned_triangles.cpp src/outward_rounding.cpp src/grid_moves.cpp src/merged_vertices.cpp src/ball_collider_nodes.cpp src/tileset.cpp src/mesh_parts.cpp)
add_library(ballmesh::exporters ALIAS ballmesh_exporters)
# Position independent, as the runtime: the Python module links it into a shared object.
set_target_properties(ballmesh_exporters PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ballmesh_exporters PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(ballmesh_exporters PUBLIC ballmesh::runtime ballmesh::importers PRIVATE TinyGLTF::TinyGLTF draco::draco meshoptimizer::meshoptimizer stb glm::glm)
ballmesh_set_warnings(ballmesh_exporters)
