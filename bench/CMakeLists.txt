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

add_executable(bench_validate bench_validate.cpp)
target_link_libraries(bench_validate PRIVATE ballmesh::runtime)
target_include_directories(bench_validate PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
ballmesh_set_warnings(bench_validate)
