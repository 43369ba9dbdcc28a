# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmarks: not part of ctest. Run: build/bench/bench_build [sizes...]
add_executable(bench_build bench_build.cpp)
target_link_libraries(bench_build PRIVATE ballmesh::runtime)
target_include_directories(bench_build PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
ballmesh_set_warnings(bench_build)

add_executable(bench_gltf bench_gltf.cpp)
target_link_libraries(bench_gltf PRIVATE ballmesh::runtime ballmesh::importers ballmesh::exporters)
target_include_directories(bench_gltf PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
ballmesh_set_warnings(bench_gltf)

# ballmesh's --meshopt against npm's gltfpack on the same meshes (scripts/bench-gltfpack.sh).
add_executable(bench_gltfpack bench_gltfpack.cpp)
target_link_libraries(bench_gltfpack PRIVATE ballmesh::runtime ballmesh::importers ballmesh::exporters)
target_include_directories(bench_gltfpack PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(bench_gltfpack PRIVATE BALLMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ballmesh_set_warnings(bench_gltfpack)

add_executable(bench_validate bench_validate.cpp)
target_link_libraries(bench_validate PRIVATE ballmesh::runtime)
target_include_directories(bench_validate PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
ballmesh_set_warnings(bench_validate)

# ballmesh against its peers (bench_peers.cpp says what and how). OpenVDB is optional: without
# it that peer is reported as skipped (by bench_peers and bench_remesh). CGAL's parallel
# insertion needs TBB and tbbmalloc.
include(CGAL_TBB_support)
# Debian ships FindOpenVDB.cmake in its own folder; it needs Boost.Iostreams as well
# (scripts/install-bench-deps.sh installs both).
set(openvdb_module_dir /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(boost_iostreams QUIET CONFIG)
if(EXISTS ${openvdb_module_dir}/FindOpenVDB.cmake AND boost_iostreams_FOUND)
  list(APPEND CMAKE_MODULE_PATH ${openvdb_module_dir})
  find_package(OpenVDB QUIET)
endif()
# The voxel peer in a library of its own, compiled once for both benchmarks (its OpenVDB
# headers are slow to compile).
if(OpenVDB_FOUND)
  add_library(bench_openvdb_peer STATIC peers/openvdb_particles.cpp)
  target_link_libraries(bench_openvdb_peer PUBLIC ballmesh::runtime PRIVATE OpenVDB::openvdb)
else()
  message(STATUS "OpenVDB not found: bench_peers and bench_remesh will skip it (install libopenvdb-dev)")
  add_library(bench_openvdb_peer STATIC peers/openvdb_missing.cpp)
  target_link_libraries(bench_openvdb_peer PUBLIC ballmesh::runtime)
endif()
ballmesh_set_warnings(bench_openvdb_peer)
add_executable(bench_peers bench_peers.cpp peers/cgal_floor.cpp peers/cgal_union_of_balls.cpp)
target_link_libraries(bench_peers PRIVATE ballmesh::runtime ballmesh::importers bench_openvdb_peer CGAL::CGAL
                      CGAL::TBB_support TBB::tbb TBB::tbbmalloc)
target_include_directories(bench_peers PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(bench_peers PRIVATE BALLMESH_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
ballmesh_set_warnings(bench_peers)

# The seed's Table 1 redone on unions of polar balls (bench_polar.cpp says what).
add_executable(bench_polar bench_polar.cpp ${PROJECT_SOURCE_DIR}/tests/support/surfaces.cpp)
target_link_libraries(bench_polar PRIVATE ballmesh::runtime ballmesh::importers ballmesh::exporters TBB::tbb)
target_include_directories(bench_polar PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(bench_polar PRIVATE BALLMESH_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
ballmesh_set_warnings(bench_polar)

# Skinned proxies: weights against the build, validation per animation frame.
add_executable(bench_skinning bench_skinning.cpp ${PROJECT_SOURCE_DIR}/tests/support/test_rigs.cpp)
target_link_libraries(bench_skinning PRIVATE ballmesh::runtime ballmesh::importers glm::glm)
target_include_directories(bench_skinning PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
ballmesh_set_warnings(bench_skinning)

# Surface balls against Bradshaw and O'Sullivan's sphere trees (bench_sphere_trees.cpp says what).
add_executable(bench_sphere_trees bench_sphere_trees.cpp)
target_link_libraries(bench_sphere_trees PRIVATE ballmesh::runtime ballmesh::importers TBB::tbb)
target_compile_definitions(bench_sphere_trees PRIVATE BALLMESH_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
ballmesh_set_warnings(bench_sphere_trees)

# The out-of-core tiled build at scale: one `ballmesh tiles build` process per tile, each
# one's peak memory (bench_tiles.cpp says what and how).
add_executable(bench_tiles bench_tiles.cpp)
target_include_directories(bench_tiles PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(bench_tiles PRIVATE ballmesh::runtime ballmesh::exporters)
target_compile_definitions(bench_tiles PRIVATE BALLMESH_TOOL="$<TARGET_FILE:ballmesh>")
add_dependencies(bench_tiles ballmesh)
ballmesh_set_warnings(bench_tiles)

# Remeshing moving balls (issue 19): the Remesher against fresh builds, frame after frame.
add_executable(bench_remesh bench_remesh.cpp)
target_link_libraries(bench_remesh PRIVATE ballmesh::runtime bench_openvdb_peer TBB::tbb)
target_include_directories(bench_remesh PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${CMAKE_CURRENT_SOURCE_DIR})
ballmesh_set_warnings(bench_remesh)
