# SPDX-License-Identifier: GPL-3.0-or-later
# The Python module: `import ballmesh` (a package folder with the compiled _ballmesh beside
# its Python files), built against Debian's Python 3.11, the one Blender 3.4 runs.
#
# The build tree's package is ${CMAKE_BINARY_DIR}/python/ballmesh: put ${CMAKE_BINARY_DIR}/python
# on PYTHONPATH to use it without installing. `pip install --no-build-isolation .` (setup.py)
# drives this same file.

# Debian's interpreter unless told otherwise: a pyenv or conda python3 earlier on PATH has
# neither Debian's NumPy nor the ABI Blender loads.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module NumPy)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "BALLMESH_BUILD_PYTHON needs Python 3 with its headers, NumPy and pybind11 "
                      "(Debian: python3-dev python3-numpy pybind11-dev; scripts/install-deps.sh "
                      "installs them), or -DBALLMESH_BUILD_PYTHON=OFF")
endif()

# NO_EXTRAS: no link-time optimization (it would compile the whole runtime again serially).
pybind11_add_module(ballmesh_python MODULE NO_EXTRAS
  src/module.cpp src/status_error.cpp src/ball_arrays.cpp src/python_context.cpp src/mesh_object.cpp
  src/build_bindings.cpp src/validate_bindings.cpp src/io_bindings.cpp src/surface_bindings.cpp src/rig_bindings.cpp)
set(ballmesh_python_package ${CMAKE_BINARY_DIR}/python/ballmesh)
set_target_properties(ballmesh_python PROPERTIES OUTPUT_NAME _ballmesh
  LIBRARY_OUTPUT_DIRECTORY ${ballmesh_python_package})
target_compile_definitions(ballmesh_python PRIVATE BALLMESH_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(ballmesh_python PRIVATE ballmesh::runtime ballmesh::importers ballmesh::exporters
  Python3::NumPy)
ballmesh_set_warnings(ballmesh_python)

# The package's Python files beside the module, copied on every build that changes them.
set(ballmesh_python_files __init__.py errors.py _ballmesh.pyi py.typed)
foreach(f ${ballmesh_python_files})
  add_custom_command(OUTPUT ${ballmesh_python_package}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/ballmesh/${f} ${ballmesh_python_package}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ballmesh/${f})
  list(APPEND ballmesh_python_outputs ${ballmesh_python_package}/${f})
endforeach()
add_custom_target(ballmesh_python_files ALL DEPENDS ${ballmesh_python_outputs})
add_dependencies(ballmesh_python ballmesh_python_files)
set(BALLMESH_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "the folder holding the built ballmesh package")
set(BALLMESH_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the Python the module is built for")
