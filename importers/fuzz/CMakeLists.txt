# SPDX-License-Identifier: GPL-3.0-or-later
# The importers under AddressSanitizer + UndefinedBehaviorSanitizer, and a libFuzzer target
# per parser. A project of its own (importers only, no CGAL), built with clang-14 by
# scripts/test-importers-sanitized.sh:
#   cmake -S importers/fuzz -B build-sanitize -DCMAKE_CXX_COMPILER=clang++-14 && ...
# Its ctest runs the importer tests and every fuzzer for BALLMESH_FUZZ_SECONDS seconds.
cmake_minimum_required(VERSION 3.20)
project(ballmesh_importer_checks LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the sanitizer and fuzzing build needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
endif()
set(BALLMESH_FUZZ_SECONDS 5 CACHE STRING "how long each fuzzer runs in ctest")

set(root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
find_package(TinyGLTF REQUIRED)
find_package(draco REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(glm REQUIRED)
find_package(Catch2 2 REQUIRED)
include(Catch)
enable_testing()

set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1)
file(GLOB_RECURSE importer_sources CONFIGURE_DEPENDS ${root}/importers/src/*.cpp)
# The polar-ball and surface-ball importers are geometry over CGAL and the runtime, not
# parsers of bytes. The mesh and surface readers (OBJ, PLY, OFF, glTF, Draco, point sets) are
# in, with libdraco itself uninstrumented (Debian's build).
list(FILTER importer_sources EXCLUDE REGEX "/polar/|/surface_balls/")
# Skinned glTF files are posed at rest when read as meshes: linear blend skinning, a runtime
# file with no dependencies of its own, is compiled in.
add_library(importers_checked STATIC ${importer_sources} ${root}/runtime/src/skinning/linear_blend.cpp)
target_include_directories(importers_checked PUBLIC ${root}/importers/include ${root}/runtime/include
  PRIVATE ${root}/importers/src)
target_link_libraries(importers_checked PRIVATE TinyGLTF::TinyGLTF glm::glm draco::draco meshoptimizer::meshoptimizer
  nlohmann_json::nlohmann_json)
target_compile_options(importers_checked PRIVATE ${sanitize} -fsanitize=fuzzer-no-link)

add_executable(test_importers_sanitized ${root}/tests/main.cpp ${root}/tests/importers/test_importers.cpp
  ${root}/tests/io/test_xyzr.cpp ${root}/tests/io/test_mesh_readers.cpp)
target_compile_definitions(test_importers_sanitized PRIVATE BALLMESH_TEST_DATA="${root}/tests/data")
target_compile_options(test_importers_sanitized PRIVATE ${sanitize})
target_link_options(test_importers_sanitized PRIVATE -fsanitize=address,undefined)
target_link_libraries(test_importers_sanitized PRIVATE importers_checked TinyGLTF::TinyGLTF Catch2::Catch2)
catch_discover_tests(test_importers_sanitized TEST_PREFIX "sanitized: ")

foreach(format Xyzr Csv Pqr Pdb SphereTree SofaSph MedialAxis Gltf Json Auto)
  string(TOLOWER ${format} name)
  add_executable(fuzz_${name} fuzz_import.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE BALLMESH_FUZZ_FORMAT=${format})
  target_compile_options(fuzz_${name} PRIVATE ${sanitize} -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${name} PRIVATE importers_checked TinyGLTF::TinyGLTF)
  # Seeds: the test files; libFuzzer writes what it finds into the working corpus.
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  add_test(NAME "fuzz ${name} for ${BALLMESH_FUZZ_SECONDS} s"
    COMMAND sh -c "mkdir -p ${corpus} && cp ${root}/tests/data/formats/* ${root}/tests/data/bad/* ${root}/tests/data/*.xyzr ${corpus}/ && $<TARGET_FILE:fuzz_${name}> -max_total_time=${BALLMESH_FUZZ_SECONDS} -seed=1 -rss_limit_mb=2048 -timeout=10 ${corpus}")
endforeach()

# The mesh and surface readers, one fuzzer per extension, seeded with small meshes of every
# encoding (plain, quantized, Draco and meshopt GLB, embedded .gltf, ASCII and binary PLY, OBJ, OFF)
# and a point set with normals.
foreach(extension obj ply off glb gltf xyz)
  add_executable(fuzz_mesh_${extension} fuzz_mesh.cpp)
  target_compile_definitions(fuzz_mesh_${extension} PRIVATE BALLMESH_FUZZ_EXTENSION=${extension})
  target_compile_options(fuzz_mesh_${extension} PRIVATE ${sanitize} -fsanitize=fuzzer)
  target_link_options(fuzz_mesh_${extension} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_mesh_${extension} PRIVATE importers_checked TinyGLTF::TinyGLTF draco::draco
    meshoptimizer::meshoptimizer)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/mesh-${extension})
  add_test(NAME "fuzz mesh reader .${extension} for ${BALLMESH_FUZZ_SECONDS} s"
    COMMAND sh -c "mkdir -p ${corpus} && cp ${root}/tests/data/meshes/* ${root}/tests/data/bad/gltf-truncated.glb ${corpus}/ && $<TARGET_FILE:fuzz_mesh_${extension}> -max_total_time=${BALLMESH_FUZZ_SECONDS} -seed=1 -rss_limit_mb=2048 -timeout=10 ${corpus}")
endforeach()
