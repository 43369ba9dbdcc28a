# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.20)
project(ballmesh VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(top_level OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(top_level ON)
endif()
option(BALLMESH_BUILD_SAMPLES "Build the ballmesh command line tool and samples" ${top_level})
option(BALLMESH_BUILD_TESTS "Build the Catch2 tests" ${top_level})
option(BALLMESH_BUILD_BENCH "Build the benchmarks" ${top_level})

find_package(CGAL 5.5 REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)  # glTF JSON and GLB container
find_package(draco REQUIRED)     # KHR_draco_mesh_compression
find_package(embree 3 REQUIRED)  # ray queries of the validator

include(cmake/warnings.cmake)

add_subdirectory(runtime)
add_subdirectory(importers)
add_subdirectory(exporters)
if(BALLMESH_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()
if(BALLMESH_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BALLMESH_BUILD_BENCH)
  add_subdirectory(bench)
endif()

message(STATUS "ballmesh ${PROJECT_VERSION}: samples=${BALLMESH_BUILD_SAMPLES} tests=${BALLMESH_BUILD_TESTS} bench=${BALLMESH_BUILD_BENCH}")
