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
# The Python module (python/): needs Debian's python3-dev, pybind11-dev and python3-numpy.
option(BALLMESH_BUILD_PYTHON "Build the Python module (import ballmesh)" ${top_level})

find_package(CGAL 5.5 REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)  # glTF JSON and GLB container
find_package(draco REQUIRED)     # KHR_draco_mesh_compression
find_package(meshoptimizer REQUIRED)  # render order and EXT_meshopt_compression
find_package(embree 3 REQUIRED)  # ray queries of the validator
find_package(TBB REQUIRED)       # ballmesh::tbb_parallel_for (both cores for patches and validation)

include(cmake/warnings.cmake)

add_subdirectory(runtime)
add_subdirectory(importers)
add_subdirectory(exporters)
if(BALLMESH_BUILD_PYTHON)
  add_subdirectory(python)
endif()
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

# Install and export: find_package(ballmesh) for engine tools.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(ballmesh_runtime PROPERTIES EXPORT_NAME runtime)
set_target_properties(ballmesh_importers PROPERTIES EXPORT_NAME importers)
set_target_properties(ballmesh_exporters PROPERTIES EXPORT_NAME exporters)
set(ballmesh_installed ballmesh_runtime ballmesh_importers ballmesh_exporters)
if(BALLMESH_BUILD_SAMPLES)
  set_target_properties(ballmesh PROPERTIES EXPORT_NAME ballmesh)
  list(APPEND ballmesh_installed ballmesh)
  add_executable(ballmesh::ballmesh ALIAS ballmesh)
endif()
install(TARGETS ${ballmesh_installed} EXPORT ballmeshTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY runtime/include/ importers/include/ exporters/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(ballmesh_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/ballmesh)
install(EXPORT ballmeshTargets NAMESPACE ballmesh:: DESTINATION ${ballmesh_cmake_dir})
configure_package_config_file(cmake/ballmeshConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ballmeshConfig.cmake INSTALL_DESTINATION ${ballmesh_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ballmeshConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ballmeshConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/ballmeshConfigVersion.cmake cmake/ballmeshAsset.cmake
  DESTINATION ${ballmesh_cmake_dir})

message(STATUS "ballmesh ${PROJECT_VERSION}: samples=${BALLMESH_BUILD_SAMPLES} tests=${BALLMESH_BUILD_TESTS} bench=${BALLMESH_BUILD_BENCH} python=${BALLMESH_BUILD_PYTHON}")
