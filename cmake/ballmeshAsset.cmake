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

# ballmesh_add_tiled_asset(<target> INPUT <balls file> OUTPUT <mesh file or tileset .json>
#                          TILES <count> [THREADS <per tile, default 1>]
#                          [OPTIONS <ballmesh tiles plan options>...] [JOIN_OPTIONS <tiles join options>...])
#
# The same mesh as ballmesh_add_asset, built in tiles, one build action per tile (DESIGN.md
# §8): `ballmesh tiles plan` writes <OUTPUT>.tiles/, then each `ballmesh tiles build <plan> K`
# is a command of its own that Ninja or make -j runs on every core (and a distributed
# executor across machines: each reads only its tile's balls from the plan), then
# `ballmesh tiles join` writes <OUTPUT>. .ply and .obj outputs are the bytes
# `ballmesh convert` writes; a .glb holds a mesh and node per tile (JOIN_OPTIONS --single-mesh:
# convert's bytes). The tile count is fixed at configure time, since it sets the
# build actions; THREADS keeps each action from taking every core when they run side by side.
function(ballmesh_add_tiled_asset target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "INPUT;OUTPUT;TILES;THREADS" "OPTIONS;JOIN_OPTIONS")
  if(NOT arg_INPUT OR NOT arg_OUTPUT OR NOT arg_TILES)
    message(FATAL_ERROR "ballmesh_add_tiled_asset(${target}): INPUT, OUTPUT and TILES are required")
  endif()
  if(NOT arg_TILES MATCHES "^[1-9][0-9]*$")
    message(FATAL_ERROR "ballmesh_add_tiled_asset(${target}): TILES must be a count >= 1, not '${arg_TILES}'")
  endif()
  if(NOT arg_THREADS)
    set(arg_THREADS 1)
  endif()
  get_filename_component(input "${arg_INPUT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  get_filename_component(output "${arg_OUTPUT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  set(plan "${output}.tiles")
  set(stamp "${output}.options")
  string(REPLACE ";" " " options_text "${arg_TILES} ${arg_OPTIONS} | ${arg_JOIN_OPTIONS}")
  file(CONFIGURE OUTPUT "${stamp}" CONTENT "${options_text}\n" @ONLY)
  add_custom_command(OUTPUT "${plan}/tiles.bin" "${plan}/input.bin"
    COMMAND ballmesh::ballmesh tiles plan --quiet "${input}" -o "${plan}" --tiles ${arg_TILES} ${arg_OPTIONS}
    DEPENDS "${input}" "${stamp}" ballmesh::ballmesh
    COMMENT "ballmesh: ${arg_INPUT} -> ${arg_TILES} tiles"
    VERBATIM)
  math(EXPR last "${arg_TILES} - 1")
  set(tile_files "")
  foreach(k RANGE ${last})
    add_custom_command(OUTPUT "${plan}/tile-${k}.bin"
      COMMAND ballmesh::ballmesh tiles build --quiet "${plan}" ${k} --threads ${arg_THREADS}
      DEPENDS "${plan}/tiles.bin" ballmesh::ballmesh
      COMMENT "ballmesh: ${arg_OUTPUT} tile ${k}"
      VERBATIM)
    list(APPEND tile_files "${plan}/tile-${k}.bin")
  endforeach()
  add_custom_command(OUTPUT "${output}"
    COMMAND ballmesh::ballmesh tiles join --quiet "${plan}" "${output}" ${arg_JOIN_OPTIONS}
    DEPENDS ${tile_files} "${plan}/input.bin" ballmesh::ballmesh
    COMMENT "ballmesh: ${arg_TILES} tiles -> ${arg_OUTPUT}"
    VERBATIM)
  add_custom_target(${target} ALL DEPENDS "${output}")
endfunction()
