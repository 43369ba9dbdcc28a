# SPDX-License-Identifier: GPL-3.0-or-later
# The Blender add-on as Blender installs it: build/samples/blender/ballmesh_addon.zip holding
# ballmesh_addon/ (these files) with the built Python package in ballmesh_addon/lib/ballmesh.
# Blender: Edit > Preferences > Add-ons > Install..., or bpy.ops.preferences.addon_install.
set(addon_files __init__.py module_loader.py frames.py scene_objects.py operators.py panel.py)
set(stage ${CMAKE_CURRENT_BINARY_DIR}/stage)
set(zip ${CMAKE_CURRENT_BINARY_DIR}/ballmesh_addon.zip)
set(addon_sources)
foreach(f ${addon_files})
  list(APPEND addon_sources ${CMAKE_CURRENT_SOURCE_DIR}/ballmesh_addon/${f})
endforeach()
set(package ${BALLMESH_PYTHON_DIR}/ballmesh)
add_custom_command(OUTPUT ${zip}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/ballmesh_addon/lib/ballmesh
  COMMAND ${CMAKE_COMMAND} -E copy ${addon_sources} ${stage}/ballmesh_addon/
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:ballmesh_python> ${package}/__init__.py ${package}/errors.py
          ${package}/_ballmesh.pyi ${package}/py.typed ${stage}/ballmesh_addon/lib/ballmesh/
  COMMAND ${CMAKE_COMMAND} -E rm -f ${zip}
  COMMAND ${CMAKE_COMMAND} -E chdir ${stage} ${CMAKE_COMMAND} -E tar cf ${zip} --format=zip ballmesh_addon
  DEPENDS ${addon_sources} ballmesh_python ballmesh_python_files
  COMMENT "Zipping the Blender add-on")
add_custom_target(ballmesh_blender_addon ALL DEPENDS ${zip})
set(BALLMESH_BLENDER_ADDON_ZIP ${zip} CACHE INTERNAL "the Blender add-on's zip")
