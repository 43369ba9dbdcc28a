# SPDX-License-Identifier: GPL-3.0-or-later
add_library(ballmesh_runtime
  src/build.cpp
  src/canonical_order.cpp
  src/mesh_union.cpp
  src/meeting_balls.cpp
  src/tiles/tile_plan.cpp
  src/tiles/tile_run.cpp
  src/tiles/tile_files.cpp
  src/tiles/out_of_core.cpp
  src/tiles/streamed_plan.cpp
  src/tiles/streamed_split.cpp
  src/tiles/join_stream.cpp
  src/tiles/seam_check.cpp
  src/tiles/tiled_build.cpp
  src/patch_stage.cpp
  src/parallel_tbb.cpp
  src/balls.cpp
  src/status.cpp
  src/mesh_topology.cpp
  src/boundary_loops.cpp
  src/arc_sampling.cpp
  src/mesh_cleanup.cpp
  src/mesh_self_check.cpp
  src/icosphere.cpp
  src/cgal/dual_complex.cpp
  src/remesh/remesher.cpp
  src/remesh/ball_groups.cpp
  src/remesh/mesh_groups.cpp
  src/remesh/rigid_motion.cpp
  src/remesh/kept_triangulation_cgal.cpp
  src/remesh/local_repair_cgal.cpp
  src/cgal/boundary_vertices.cpp
  src/cgal/boundary_arcs.cpp
  src/cgal/patch_tessellation.cpp
  src/ball_grid.cpp
  src/validation_json.cpp
  src/contact_rule.cpp
  src/surface_sampling.cpp
  src/cgal/surface_distance.cpp
  src/cgal/self_intersections.cpp
  src/cgal/triangle_cuts.cpp
  src/skinning/skin_weights.cpp
  src/skinning/linear_blend.cpp
  src/simplify/edge_collapse.cpp
  src/simplify/boundary_distance.cpp
  src/simplify/union_samples.cpp
  src/simplify/triangle_grid.cpp
  src/embree/validate.cpp
  src/embree/enclosure.cpp
  src/embree/render.cpp
  src/embree/scenes.cpp
  src/embree/exposed_coverage.cpp
)
add_library(ballmesh::runtime ALIAS ballmesh_runtime)
set_target_properties(ballmesh_runtime PROPERTIES OUTPUT_NAME ballmesh_runtime POSITION_INDEPENDENT_CODE ON)
target_include_directories(ballmesh_runtime
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ballmesh_runtime PRIVATE CGAL::CGAL glm::glm embree TBB::tbb TBB::tbbmalloc)
# CGAL's parallel insertion (ParallelRt) needs CGAL_LINKED_WITH_TBB, but only in the files of
# the regular triangulation: the macro also changes the layout of other CGAL classes (its
# Kd_tree, under the AABB tree's distance queries), which must stay the same in every file
# that instantiates them, the tests' and the importers' included.
set_source_files_properties(src/cgal/dual_complex.cpp src/cgal/boundary_arcs.cpp src/cgal/boundary_vertices.cpp
  src/remesh/kept_triangulation_cgal.cpp src/remesh/local_repair_cgal.cpp
  PROPERTIES COMPILE_DEFINITIONS CGAL_LINKED_WITH_TBB)
target_compile_definitions(ballmesh_runtime PRIVATE BALLMESH_VERSION_STRING="${PROJECT_VERSION}")
ballmesh_set_warnings(ballmesh_runtime)
