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
  PASS_REGULAR_EXPRESSION "Examples:.*ballmesh convert balls.xyzr mesh.glb")

add_test(NAME "minimal sample writes a GLB" COMMAND ballmesh_minimal ${out}/minimal.glb)
set_tests_properties("minimal sample writes a GLB" PROPERTIES
  PASS_REGULAR_EXPRESSION "[0-9]+ vertices, [0-9]+ triangles, 3 patches")

add_test(NAME "cli convert writes the same bytes twice"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert -q ${sample} ${out}/det-a.ply && $<TARGET_FILE:ballmesh> convert -q ${sample} ${out}/det-b.ply && cmp ${out}/det-a.ply ${out}/det-b.ply")

add_test(NAME "cli convert writes the same bytes with one thread and with all cores"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert -q --threads 1 ${sample} ${out}/thr-1.glb && $<TARGET_FILE:ballmesh> convert -q --threads 0 ${sample} ${out}/thr-all.glb && $<TARGET_FILE:ballmesh> convert -q --threads 3 --paper ${sample} ${out}/thr-3p.ply && $<TARGET_FILE:ballmesh> convert -q --threads 1 --paper ${sample} ${out}/thr-1p.ply && cmp ${out}/thr-1.glb ${out}/thr-all.glb && cmp ${out}/thr-1p.ply ${out}/thr-3p.ply")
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

# End to end on real files from ../shared/data, checked with the validator.
set(data ${PROJECT_SOURCE_DIR}/../shared/data)
set(bm $<TARGET_FILE:ballmesh>)
foreach(file sph/bunny-1500.sph molecules/apbs-fkbp-1d7h-dmso-complex.pqr ma/chuyiyao-dolphin250.ma sofa-sph/floor.sph molecules/apbs-1UBQ.pdb)
  string(MAKE_C_IDENTIFIER "${file}" id)
  add_test(NAME "cli converts and validates ${file}"
    COMMAND sh -c "${bm} convert ${data}/${file} ${out}/${id}.glb --validate --report ${out}/${id}.json && grep -q '\"passed\": true' ${out}/${id}.json && ${bm} validate ${data}/${file} ${out}/${id}.glb")
  set_tests_properties("cli converts and validates ${file}" PROPERTIES PASS_REGULAR_EXPRESSION "result: +passed")
endforeach()

add_test(NAME "cli validate reads OBJ, PLY and .gltf meshes"
  COMMAND sh -c "for f in v.obj v.ply v.gltf; do ${bm} convert -q ${sample} ${out}/$f && ${bm} validate ${sample} ${out}/$f | grep -q 'result: *passed' || exit 1; done; echo all-valid")
set_tests_properties("cli validate reads OBJ, PLY and .gltf meshes" PROPERTIES PASS_REGULAR_EXPRESSION "all-valid")

add_test(NAME "cli validate fails with exit code 5 on the wrong mesh"
  COMMAND sh -c "${bm} convert -q ${data}/sph/bunny-1500.sph ${out}/bunny.glb && ${bm} validate ${sample} ${out}/bunny.glb; test $? -eq 5")

add_test(NAME "cli validate reads a foreign mesh and reports its topology"
  COMMAND ${bm} validate ${data}/ma/chuyiyao-dolphin250.ma ${data}/ma/chuyiyao-dolphin.off)
set_tests_properties("cli validate reads a foreign mesh and reports its topology" PROPERTIES
  PASS_REGULAR_EXPRESSION "mesh: +[0-9]+ vertices, 30196 triangles, closed manifold" WILL_FAIL FALSE)

add_test(NAME "cli converts a folder, reports the broken file and exits with the failure count"
  COMMAND sh -c "rm -rf ${out}/batch-in ${out}/batch-out && mkdir -p ${out}/batch-in && cp ${data}/sph/cup.sph ${data}/sofa-sph/liver.sph ${out}/batch-in/ && cp ${CMAKE_CURRENT_SOURCE_DIR}/bad.xyzr ${out}/batch-in/broken.xyzr && ${bm} convert ${out}/batch-in ${out}/batch-out -j 2; code=$?; test -s ${out}/batch-out/cup.glb && test -s ${out}/batch-out/liver.glb && test ! -e ${out}/batch-out/broken.glb && test $code -eq 1 && echo batch-ok")
set_tests_properties("cli converts a folder, reports the broken file and exits with the failure count" PROPERTIES
  PASS_REGULAR_EXPRESSION "2 converted, 1 failed.*batch-ok")

add_test(NAME "cli info describes a ball file"
  COMMAND ${bm} info ${data}/molecules/apbs-ubq.pqr)
set_tests_properties("cli info describes a ball file" PROPERTIES
  PASS_REGULAR_EXPRESSION "balls: +1231 .*union: +1 component\\(s\\), 3 void\\(s\\), 187 tunnel\\(s\\)")

add_test(NAME "cli info and convert speak JSON"
  COMMAND sh -c "${bm} info --json ${sample} && ${bm} convert --json ${sample} ${out}/j.glb")
set_tests_properties("cli info and convert speak JSON" PROPERTIES
  PASS_REGULAR_EXPRESSION "\"tunnels\": 187.*\"triangles\": [0-9]+")

add_test(NAME "cli convert turns Z-up data to Y-up and scales it"
  COMMAND sh -c "printf '0 0 5 1\\n' > ${out}/zup.xyzr && ${bm} convert -q --up z --scale 0.5 ${out}/zup.xyzr ${out}/zup.obj && awk '/^v / { n++; if ($3 < 1.99 || $3 > 3.01 || $2 < -0.51 || $2 > 0.51 || $4 < -0.51 || $4 > 0.51) bad++ } END { if (n > 0 && !bad) print \"up-ok\" }' ${out}/zup.obj")
set_tests_properties("cli convert turns Z-up data to Y-up and scales it" PROPERTIES PASS_REGULAR_EXPRESSION "up-ok")

add_test(NAME "cli render draws a given mesh"
  COMMAND sh -c "${bm} convert -q ${sample} ${out}/r.glb && ${bm} render ${sample} ${out}/r.glb ${out}/r.png")
set_tests_properties("cli render draws a given mesh" PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*r.png \\(1510x400\\)")

add_test(NAME "cli validate reads a Draco GLB"
  COMMAND sh -c "${bm} convert -q ${sample} ${out}/draco.glb --draco && ${bm} validate ${sample} ${out}/draco.glb; echo code=$?")
set_tests_properties("cli validate reads a Draco GLB" PROPERTIES
  PASS_REGULAR_EXPRESSION "mesh: +[0-9]+ vertices, [0-9]+ triangles, closed manifold.*rays: +20000.*result: +passed.*code=0")

# --from-surface: a mesh from ../shared/data to its polar balls and their mesh.
set(spot ${PROJECT_SOURCE_DIR}/../shared/data/meshes/spot.obj)
add_test(NAME "cli convert --from-surface meshes the polar balls and measures the distance to the surface"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert ${spot} ${out}/spot.glb --from-surface --validate --balls-out ${out}/spot.xyzr && $<TARGET_FILE:ballmesh> info ${out}/spot.xyzr")
set_tests_properties("cli convert --from-surface meshes the polar balls and measures the distance to the surface" PROPERTIES
  PASS_REGULAR_EXPRESSION "4000 samples, [0-9]+ inner polar balls \\(inside test: mesh\\).*validation: passed.*distance to the input surface: mesh to surface max [0-9.e-]+.*balls: +[0-9]+ ")
add_test(NAME "cli convert --from-surface writes the same bytes twice"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert -q ${spot} ${out}/spot-a.ply --from-surface --inside powercrust --samples 3000 && $<TARGET_FILE:ballmesh> convert -q ${spot} ${out}/spot-b.ply --from-surface --inside powercrust --samples 3000 && cmp ${out}/spot-a.ply ${out}/spot-b.ply")
add_test(NAME "cli surface options without --from-surface are a usage error"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert ${sample} ${out}/x.ply --samples 100; test $? -eq 1")
add_test(NAME "cli convert --from-surface names a bad point line"
  COMMAND sh -c "rm -f ${out}/never.ply; printf '0 0 0\\n1 0 zero\\n' > ${out}/bad.xyz; $<TARGET_FILE:ballmesh> convert ${out}/bad.xyz ${out}/never.ply --from-surface 2>&1; test $? -eq 2 && test ! -e ${out}/never.ply && echo exit-2-no-output")
set_tests_properties("cli convert --from-surface names a bad point line" PROPERTIES
  PASS_REGULAR_EXPRESSION "bad.xyz:2: expected a finite number, got 'zero'.*exit-2-no-output")
