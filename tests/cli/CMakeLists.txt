# SPDX-License-Identifier: GPL-3.0-or-later
# The ballmesh tool end to end, through ctest.
set(sample ${PROJECT_SOURCE_DIR}/samples/data/ubiquitin.xyzr)
set(out ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME "cli convert writes a PLY and prints counts"
  COMMAND ballmesh convert ${sample} ${out}/ubq.ply)
set_tests_properties("cli convert writes a PLY and prints counts" PROPERTIES
  PASS_REGULAR_EXPRESSION "balls: +1231 .*patches: +[0-9]+.*vertices: +[0-9]+.*triangles: +[0-9]+.*build time")

add_test(NAME "cli convert in paper mode writes an OBJ"
  COMMAND ballmesh convert ${sample} ${out}/ubq.obj --paper)
set_tests_properties("cli convert in paper mode writes an OBJ" PROPERTIES
  PASS_REGULAR_EXPRESSION "mode: +paper")

add_test(NAME "cli convert takes an absolute tolerance"
  COMMAND ballmesh convert ${sample} ${out}/ubq-tol.ply --tolerance 0.01 --ascii)
set_tests_properties("cli convert takes an absolute tolerance" PROPERTIES
  PASS_REGULAR_EXPRESSION "mode: +tolerance 0.01")

add_test(NAME "cli convert reports a bad input line"
  COMMAND ballmesh convert ${CMAKE_CURRENT_SOURCE_DIR}/bad.xyzr ${out}/bad.ply)
set_tests_properties("cli convert reports a bad input line" PROPERTIES
  PASS_REGULAR_EXPRESSION "ballmesh: error: .*bad.xyzr:3: expected a finite radius > 0")

add_test(NAME "cli convert fails with exit code 2 on a missing file"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert ${out}/does-not-exist.xyzr ${out}/x.ply; test $? -eq 2")

add_test(NAME "cli convert rejects an unknown output format"
  COMMAND ballmesh convert ${sample} ${out}/x.stl)
set_tests_properties("cli convert rejects an unknown output format" PROPERTIES
  PASS_REGULAR_EXPRESSION "unknown output format")

add_test(NAME "cli rejects an unknown option with exit code 1"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert ${sample} ${out}/x.ply --no-such-option; test $? -eq 1")

add_test(NAME "cli convert help shows examples"
  COMMAND ballmesh convert --help)
set_tests_properties("cli convert help shows examples" PROPERTIES
  PASS_REGULAR_EXPRESSION "Examples:.*ballmesh convert balls.xyzr mesh.ply")

add_test(NAME "minimal sample writes a GLB" COMMAND ballmesh_minimal ${out}/minimal.glb)
set_tests_properties("minimal sample writes a GLB" PROPERTIES
  PASS_REGULAR_EXPRESSION "[0-9]+ vertices, [0-9]+ triangles, 3 patches")

add_test(NAME "cli convert writes the same bytes twice"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert -q ${sample} ${out}/det-a.ply && $<TARGET_FILE:ballmesh> convert -q ${sample} ${out}/det-b.ply && cmp ${out}/det-a.ply ${out}/det-b.ply")

add_test(NAME "cli convert leaves no output when the input is bad"
  COMMAND sh -c "rm -f ${out}/never.ply; ! $<TARGET_FILE:ballmesh> convert ${CMAKE_CURRENT_SOURCE_DIR}/bad.xyzr ${out}/never.ply && test ! -e ${out}/never.ply")

add_test(NAME "cli convert exits 4 when the output cannot be written"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert -q ${sample} ${out}/no-such-dir/x.ply; test $? -eq 4")

foreach(variant "default" "--quantize" "--draco;--ball-attribute" "--normals;smooth" "--normals;none;--quantize")
  string(REPLACE ";" " " label "${variant}")
  string(MAKE_C_IDENTIFIER "${label}" id)
  add_test(NAME "cli convert writes a valid GLB (${label})"
    COMMAND sh -c "$<TARGET_FILE:ballmesh> convert -q ${sample} ${out}/cli-${id}.glb $<$<NOT:$<STREQUAL:${variant},default>>:${label}> && ${BALLMESH_NODE_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/gltf/validate.cjs ${CMAKE_BINARY_DIR}/npm ${out}/cli-${id}.glb")
  set_tests_properties("cli convert writes a valid GLB (${label})" PROPERTIES
    PASS_REGULAR_EXPRESSION "errors 0 warnings 0")
endforeach()

add_test(NAME "cli convert writes .gltf with its .bin"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert -q ${sample} ${out}/cli.gltf && test -s ${out}/cli.bin && ${BALLMESH_NODE_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/gltf/validate.cjs ${CMAKE_BINARY_DIR}/npm ${out}/cli.gltf")
set_tests_properties("cli convert writes .gltf with its .bin" PROPERTIES PASS_REGULAR_EXPRESSION "errors 0 warnings 0")

add_test(NAME "cli render writes a three-panel PNG"
  COMMAND ballmesh render ${sample} ${out}/preview.png)
set_tests_properties("cli render writes a three-panel PNG" PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*preview.png \\(1510x400\\)")
