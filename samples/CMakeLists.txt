# SPDX-License-Identifier: GPL-3.0-or-later
add_subdirectory(ballmesh)
add_subdirectory(minimal)
# The Blender add-on carries the Python module.
if(BALLMESH_BUILD_PYTHON)
  add_subdirectory(blender)
endif()

# The viewer, when GLFW, OpenGL and Dear ImGui (with its GLFW and OpenGL 3 backends) are
# installed; everything else builds without them.
find_package(glfw3 3.3 QUIET)
find_package(OpenGL QUIET COMPONENTS OpenGL)
find_path(BALLMESH_IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui)
find_library(BALLMESH_IMGUI_LIBRARY imgui)
if(glfw3_FOUND AND OpenGL_OpenGL_FOUND AND BALLMESH_IMGUI_INCLUDE_DIR AND BALLMESH_IMGUI_LIBRARY
   AND EXISTS ${BALLMESH_IMGUI_INCLUDE_DIR}/backends/imgui_impl_opengl3.h)
  add_subdirectory(viewer)
  set(BALLMESH_VIEWER ON PARENT_SCOPE)
else()
  message(STATUS "ballmesh_viewer not built: needs libglfw3-dev, libgl-dev and libimgui-dev")
  set(BALLMESH_VIEWER OFF PARENT_SCOPE)
endif()
