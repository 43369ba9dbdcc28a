# SPDX-License-Identifier: GPL-3.0-or-later
set(ballmesh_importer_sources
  src/import.cpp src/common/text.cpp src/common/weld.cpp src/xyzr/xyzr.cpp src/xyzr/xyzr_stream.cpp src/csv/csv.cpp src/pqr/pqr.cpp
  src/pdb/pdb.cpp src/pdb/bondi_radii.cpp src/sph/sphere_tree.cpp src/sph/sofa_sph.cpp
  src/ma/medial_axis.cpp src/gltf/gltf_data.cpp src/gltf/meshopt_decode.cpp src/gltf/glb_chunks.cpp src/gltf/gltf_spheres.cpp src/gltf/skinned_mesh.cpp src/rig/rig_pose.cpp src/json/json_balls.cpp
  src/mesh/mesh_import.cpp src/polar/polar_balls.cpp src/polar/polar_stages.cpp src/polar/delaunay_poles.cpp src/polar/power_crust.cpp
  src/surface_balls/surface_balls.cpp src/surface_balls/adaptive_sampling.cpp src/surface_balls/ball_cover.cpp src/surface_balls/ball_bridges.cpp
  src/surface_balls/union_measure.cpp src/surface_balls/closest_points.cpp src/surface_balls/shells.cpp
  src/surface_balls/local_genus.cpp src/surface_balls/touching_balls.cpp)
add_library(ballmesh_importers ${ballmesh_importer_sources})
add_library(ballmesh::importers ALIAS ballmesh_importers)
# Position independent, as the runtime: the Python module links it into a shared object.
set_target_properties(ballmesh_importers PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ballmesh_importers
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
  # detail/parallel.h: the runtime's loop over its parallel_for hook, for surface_balls().
  ${PROJECT_SOURCE_DIR}/runtime/src)
target_link_libraries(ballmesh_importers PUBLIC ballmesh::runtime PRIVATE TinyGLTF::TinyGLTF glm::glm draco::draco meshoptimizer::meshoptimizer CGAL::CGAL)
ballmesh_set_warnings(ballmesh_importers)
