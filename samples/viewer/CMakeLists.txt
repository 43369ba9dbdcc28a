# SPDX-License-Identifier: GPL-3.0-or-later
# The sample viewer: GLFW, OpenGL 3.3 core and Dear ImGui (Debian: libglfw3-dev,
# libimgui-dev with its GLFW and OpenGL 3 backends, libgl-dev). Built only when all are
# present; samples/CMakeLists.txt checks.
find_package(CLI11 REQUIRED)
# What the viewer does, without graphics: testable on its own (tests/viewer).
add_library(ballmesh_viewer_state STATIC viewer_state.cpp)
target_include_directories(ballmesh_viewer_state PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ballmesh_viewer_state PUBLIC ballmesh::runtime ballmesh::importers ballmesh::exporters)
ballmesh_set_warnings(ballmesh_viewer_state)

add_executable(ballmesh_viewer main.cpp gl_renderer.cpp)
target_include_directories(ballmesh_viewer PRIVATE ${BALLMESH_IMGUI_INCLUDE_DIR})
target_link_libraries(ballmesh_viewer PRIVATE ballmesh_viewer_state glfw OpenGL::GL ${BALLMESH_IMGUI_LIBRARY} glm::glm
  CLI11::CLI11 TBB::tbb)
ballmesh_set_warnings(ballmesh_viewer)
