# SPDX-License-Identifier: GPL-3.0-or-later
# ballmesh_add_asset(<target> INPUT <balls file> OUTPUT <mesh file> [OPTIONS <ballmesh convert options>...])
#
# Adds a conversion step to a project's own build: <target> (added to ALL) runs
# `ballmesh convert` when the input, the options or the ballmesh tool change, and only then.
# The options are recorded in <OUTPUT>.options so that changing them rebuilds the asset.
function(ballmesh_add_asset target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "INPUT;OUTPUT" "OPTIONS")
  if(NOT arg_INPUT OR NOT arg_OUTPUT)
    message(FATAL_ERROR "ballmesh_add_asset(${target}): INPUT and OUTPUT are required")
  endif()
  get_filename_component(input "${arg_INPUT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  get_filename_component(output "${arg_OUTPUT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  set(stamp "${output}.options")
  string(REPLACE ";" " " options_text "${arg_OPTIONS}")
  # Rewritten only when its content changes, so its time stamp tracks the options.
  file(CONFIGURE OUTPUT "${stamp}" CONTENT "${options_text}\n" @ONLY)
  add_custom_command(OUTPUT "${output}"
    COMMAND ballmesh::ballmesh convert --quiet "${input}" "${output}" ${arg_OPTIONS}
    DEPENDS "${input}" "${stamp}" ballmesh::ballmesh
    COMMENT "ballmesh: ${arg_INPUT} -> ${arg_OUTPUT}"
    VERBATIM)
  add_custom_target(${target} ALL DEPENDS "${output}")
endfunction()
