# SPDX-License-Identifier: GPL-3.0-or-later
# The ballmesh tool end to end, through ctest.
set(sample ${PROJECT_SOURCE_DIR}/samples/data/ubiquitin.xyzr)
set(out ${CMAKE_CURRENT_BINARY_DIR})

# A CLI test that checks both what the commands print and how they end: ctest's
# PASS_REGULAR_EXPRESSION alone ignores the exit code, so the script's last status is
# printed as "exit=N" and must be `exit_code`. `regex` is matched against the whole output
# (CMake regex; '.' spans lines). Scripts read back the files they write.
function(ballmesh_cli_test name exit_code regex script)
  add_test(NAME "${name}" COMMAND sh -c "${script}; echo \"exit=$?\"")
  set_tests_properties("${name}" PROPERTIES PASS_REGULAR_EXPRESSION "${regex}.*exit=${exit_code}[^0-9]")
endfunction()
set(bm $<TARGET_FILE:ballmesh>)
set(gltf_validator "${BALLMESH_NODE_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/gltf/validate.cjs ${CMAKE_BINARY_DIR}/npm")
# A PNG starts with the bytes 0x89 'P' 'N' 'G'.
set(is_png "head -c 4 FILE | tail -c 3 | grep -q PNG")

# The union of ubiquitin's 1231 atoms has 4 shells (3 voids) and 187 tunnels.
set(ubq_topology "closed manifold, 4 shell\\(s\\), genus 187")

ballmesh_cli_test("cli convert writes a PLY and prints counts" 0
  "balls: +1231 .*patches: +[0-9]+.*vertices: +[0-9]+.*triangles: +[0-9]+.*build time.*mesh: +[0-9]+ vertices, [0-9]+ triangles, ${ubq_topology}.*result: +passed"
  "rm -f ${out}/ubq.ply; ${bm} convert ${sample} ${out}/ubq.ply && ${bm} validate ${sample} ${out}/ubq.ply")

# A paper-mode mesh is inscribed in the union (chords of its spheres), so the validator's
# distance and parity checks fail it by design: read back for its topology only.
ballmesh_cli_test("cli convert in paper mode writes an OBJ" 5
  "mode: +paper.*convert=0.*mesh: +[0-9]+ vertices, [0-9]+ triangles, ${ubq_topology}"
  "rm -f ${out}/ubq.obj; ${bm} convert ${sample} ${out}/ubq.obj --paper; echo convert=$?; ${bm} validate ${sample} ${out}/ubq.obj")

ballmesh_cli_test("cli convert takes an absolute tolerance" 0
  "mode: +tolerance 0.01.*ascii-ok.*threshold 0.01\\).*result: +passed"
  "rm -f ${out}/ubq-tol.ply; ${bm} convert ${sample} ${out}/ubq-tol.ply --tolerance 0.01 --ascii && head -2 ${out}/ubq-tol.ply | grep -q 'format ascii' && echo ascii-ok && ${bm} validate ${sample} ${out}/ubq-tol.ply --max-error 0.01")

ballmesh_cli_test("cli convert reports a bad input line" 2
  "ballmesh: error: .*bad.xyzr:3: expected a finite radius > 0"
  "${bm} convert ${CMAKE_CURRENT_SOURCE_DIR}/bad.xyzr ${out}/bad.ply 2>&1")

add_test(NAME "cli convert fails with exit code 2 on a missing file"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert ${out}/does-not-exist.xyzr ${out}/x.ply; test $? -eq 2")

ballmesh_cli_test("cli convert rejects an unknown output format" 1 "unknown output format.*no-file"
  "rm -f ${out}/x.stl; ${bm} convert ${sample} ${out}/x.stl 2>&1; code=$?; test ! -e ${out}/x.stl && echo no-file; (exit $code)")

add_test(NAME "cli rejects an unknown option with exit code 1"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert ${sample} ${out}/x.ply --no-such-option; test $? -eq 1")

ballmesh_cli_test("cli convert help shows examples" 0 "Examples:.*ballmesh convert balls.xyzr mesh.glb"
  "${bm} convert --help")

ballmesh_cli_test("minimal sample writes a GLB" 0 "[0-9]+ vertices, [0-9]+ triangles, 3 patches.*errors 0 warnings 0"
  "rm -f ${out}/minimal.glb; $<TARGET_FILE:ballmesh_minimal> ${out}/minimal.glb && ${gltf_validator} ${out}/minimal.glb")

add_test(NAME "cli convert writes the same bytes twice"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert -q ${sample} ${out}/det-a.ply && $<TARGET_FILE:ballmesh> convert -q ${sample} ${out}/det-b.ply && cmp ${out}/det-a.ply ${out}/det-b.ply")

add_test(NAME "cli convert writes the same bytes with one thread and with all cores"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert -q --threads 1 ${sample} ${out}/thr-1.glb && $<TARGET_FILE:ballmesh> convert -q --threads 0 ${sample} ${out}/thr-all.glb && $<TARGET_FILE:ballmesh> convert -q --threads 3 --paper ${sample} ${out}/thr-3p.ply && $<TARGET_FILE:ballmesh> convert -q --threads 1 --paper ${sample} ${out}/thr-1p.ply && cmp ${out}/thr-1.glb ${out}/thr-all.glb && cmp ${out}/thr-1p.ply ${out}/thr-3p.ply")
add_test(NAME "cli convert leaves no output when the input is bad"
  COMMAND sh -c "rm -f ${out}/never.ply; ! $<TARGET_FILE:ballmesh> convert ${CMAKE_CURRENT_SOURCE_DIR}/bad.xyzr ${out}/never.ply && test ! -e ${out}/never.ply")

add_test(NAME "cli convert exits 4 when the output cannot be written"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert -q ${sample} ${out}/no-such-dir/x.ply; test $? -eq 4")

foreach(variant "default" "--quantize" "--draco;--ball-attribute" "--normals;smooth" "--normals;none;--quantize"
        "--meshopt;--ball-attribute" "--meshopt;--no-optimize")
  string(REPLACE ";" " " label "${variant}")
  string(MAKE_C_IDENTIFIER "${label}" id)
  ballmesh_cli_test("cli convert writes a valid GLB (${label})" 0 "errors 0 warnings 0"
    "rm -f ${out}/cli-${id}.glb; ${bm} convert -q ${sample} ${out}/cli-${id}.glb $<$<NOT:$<STREQUAL:${variant},default>>:${label}> && ${gltf_validator} ${out}/cli-${id}.glb")
endforeach()

ballmesh_cli_test("cli convert --enclose writes a meshopt GLB that contains every ball, checked" 0
  "enclosing: +every mesh point 0[.][0-9]+ to 0[.][0-9]+ outside the union \\(balls grown by [0-9.]+\\), [0-9]+ union points tested, 0 outside the mesh.*errors 0 warnings 0"
  "rm -f ${out}/enclose.glb; ${bm} convert ${sample} ${out}/enclose.glb --enclose --meshopt --colliders mesh && ${gltf_validator} ${out}/enclose.glb")
ballmesh_cli_test("cli convert --lod writes one meshopt GLB of four levels, the far ones closed, valid" 0
  "LOD 0: +1e-3, 74966 triangles.*LOD 1: +4e-3 \\(balls grown by 0.5\\), [0-9]+ triangles.*1 shell\\(s\\).*LOD 3: +paper.*errors 0 warnings 0"
  "rm -f ${out}/lod.glb; ${bm} convert ${sample} ${out}/lod.glb --lod 1e-3,4e-3,1.6e-2,paper --lod-close 0.5 --meshopt && ${gltf_validator} ${out}/lod.glb")
# The coarser tolerance levels are simplified against the union (ballmesh/simplify.h); the
# file records its tolerance, at which `validate` checks it again.
ballmesh_cli_test("cli convert --lod-files writes one file per level, the coarser simplified within its bound" 0
  "LOD 1: +4e-3, [0-9]+ triangles \\(simplified from [0-9]+\\).*LOD 2: +paper.*lodf-lod2.glb.*files-ok.*result: +passed"
  "rm -f ${out}/lodf-lod*.glb; ${bm} convert ${sample} ${out}/lodf.glb --lod 1e-3,4e-3,paper --lod-files && test -s ${out}/lodf-lod0.glb && test -s ${out}/lodf-lod1.glb && test -s ${out}/lodf-lod2.glb && test ! -e ${out}/lodf.glb && echo files-ok && ${bm} validate ${sample} ${out}/lodf-lod1.glb")
# Tiles (issue 18): the same file in 7 tiles as untiled, GLB and paper-mode PLY, and the
# report says how the build was split.
ballmesh_cli_test("cli convert --tiles writes the untiled build's bytes" 0
  "tiles: +7 .*\"tiles\": 7.*same-glb.*same-ply"
  "rm -f ${out}/tl-*; ${bm} convert ${sample} ${out}/tl-7.glb --tiles 7 --report ${out}/tl-7.json && cat ${out}/tl-7.json && ${bm} convert -q ${sample} ${out}/tl-1.glb --tiles 1 && cmp ${out}/tl-1.glb ${out}/tl-7.glb && echo same-glb && ${bm} convert -q ${sample} ${out}/tl-p7.ply --paper --tiles 7 && ${bm} convert -q ${sample} ${out}/tl-p1.ply --paper --tiles 1 && cmp ${out}/tl-p1.ply ${out}/tl-p7.ply && echo same-ply")

ballmesh_cli_test("cli convert --lod-no-simplify keeps each level the mesh at its tolerance" 0
  "LOD 1: +4e-3, 21488 triangles, [0-9]+ bytes"
  "rm -f ${out}/lodn.glb; ${bm} convert ${sample} ${out}/lodn.glb --lod 1e-3,4e-3 --lod-no-simplify")
ballmesh_cli_test("cli convert --lod refuses a level that is neither paper nor a tolerance" 1 "--lod: 'coarse' is neither paper"
  "${bm} convert ${sample} ${out}/lodbad.glb --lod 1e-3,coarse")
ballmesh_cli_test("cli convert --enclose refuses paper mode" 1 "--enclose takes static balls in tolerance mode"
  "${bm} convert ${sample} ${out}/enclose-paper.glb --enclose --paper")

ballmesh_cli_test("cli convert writes .gltf with its .bin" 0 "errors 0 warnings 0.*result: +passed"
  "rm -f ${out}/cli.gltf ${out}/cli.bin; ${bm} convert -q ${sample} ${out}/cli.gltf && test -s ${out}/cli.bin && ${gltf_validator} ${out}/cli.gltf && ${bm} validate ${sample} ${out}/cli.gltf")

string(REPLACE FILE ${out}/preview.png png_check "${is_png}")
ballmesh_cli_test("cli render writes a three-panel PNG" 0 "wrote .*preview.png \\(1510x400\\)"
  "rm -f ${out}/preview.png; ${bm} render ${sample} ${out}/preview.png && ${png_check}")

# End to end on real files from ../shared/data, checked with the validator.
set(data ${PROJECT_SOURCE_DIR}/../shared/data)
foreach(file sph/bunny-1500.sph molecules/apbs-fkbp-1d7h-dmso-complex.pqr ma/chuyiyao-dolphin250.ma sofa-sph/floor.sph molecules/apbs-1UBQ.pdb)
  string(MAKE_C_IDENTIFIER "${file}" id)
  ballmesh_cli_test("cli converts and validates ${file}" 0 "result: +passed"
    "rm -f ${out}/${id}.glb ${out}/${id}.json; ${bm} convert ${data}/${file} ${out}/${id}.glb --validate --report ${out}/${id}.json && grep -q '\"passed\": true' ${out}/${id}.json && ${bm} validate ${data}/${file} ${out}/${id}.glb")
endforeach()

ballmesh_cli_test("cli validate reads OBJ, PLY and .gltf meshes" 0 "all-valid"
  "for f in v.obj v.ply v.gltf; do rm -f ${out}/$f; ${bm} convert -q ${sample} ${out}/$f && ${bm} validate ${sample} ${out}/$f | grep -q 'result: *passed' || exit 1; done; echo all-valid")

add_test(NAME "cli validate fails with exit code 5 on the wrong mesh"
  COMMAND sh -c "${bm} convert -q ${data}/sph/bunny-1500.sph ${out}/bunny.glb && ${bm} validate ${sample} ${out}/bunny.glb; test $? -eq 5")

# The dolphin's own surface is not the union of its 250 medial balls: read, measured, failed.
ballmesh_cli_test("cli validate reads a foreign mesh and reports its topology" 5
  "mesh: +[0-9]+ vertices, 30196 triangles, closed manifold, 1 shell\\(s\\), genus 0.*result: +FAILED"
  "${bm} validate ${data}/ma/chuyiyao-dolphin250.ma ${data}/ma/chuyiyao-dolphin.off")

add_test(NAME "cli converts a folder, reports the broken file and exits with the failure count"
  COMMAND sh -c "rm -rf ${out}/batch-in ${out}/batch-out && mkdir -p ${out}/batch-in && cp ${data}/sph/cup.sph ${data}/sofa-sph/liver.sph ${out}/batch-in/ && cp ${CMAKE_CURRENT_SOURCE_DIR}/bad.xyzr ${out}/batch-in/broken.xyzr && ${bm} convert ${out}/batch-in ${out}/batch-out -j 2; code=$?; test -s ${out}/batch-out/cup.glb && test -s ${out}/batch-out/liver.glb && test ! -e ${out}/batch-out/broken.glb && test $code -eq 1 && echo batch-ok")
set_tests_properties("cli converts a folder, reports the broken file and exits with the failure count" PROPERTIES
  PASS_REGULAR_EXPRESSION "2 converted, 1 failed.*batch-ok")

ballmesh_cli_test("cli info describes a ball file" 0
  "balls: +1231 .*union: +1 component\\(s\\), 3 void\\(s\\), 187 tunnel\\(s\\)"
  "${bm} info ${data}/molecules/apbs-ubq.pqr")

# Each JSON document is parsed (Node's JSON.parse) and its numbers read back.
set(json_read "${BALLMESH_NODE_EXECUTABLE} -e \"const j = JSON.parse(require('fs').readFileSync(process.argv[1], 'utf8')); console.log(process.argv[2] + '=' + j[process.argv[2]])\"")
ballmesh_cli_test("cli info and convert speak JSON" 0 "tunnels=187.*triangles=[1-9][0-9]*"
  "rm -f ${out}/j.glb; ${bm} info --json ${sample} > ${out}/info.json && ${json_read} ${out}/info.json tunnels && ${bm} convert --json ${sample} ${out}/j.glb > ${out}/convert.json && ${json_read} ${out}/convert.json triangles && test -s ${out}/j.glb")

ballmesh_cli_test("cli convert turns Z-up data to Y-up and scales it" 0 "up-ok"
  "printf '0 0 5 1\\n' > ${out}/zup.xyzr && rm -f ${out}/zup.obj && ${bm} convert -q --up z --scale 0.5 ${out}/zup.xyzr ${out}/zup.obj && awk '/^v / { n++; if ($3 < 1.99 || $3 > 3.01 || $2 < -0.51 || $2 > 0.51 || $4 < -0.51 || $4 > 0.51) bad++ } END { if (n > 0 && !bad) print \"up-ok\"; else exit 1 }' ${out}/zup.obj")

string(REPLACE FILE ${out}/r.png png_check "${is_png}")
ballmesh_cli_test("cli render draws a given mesh" 0 "wrote .*r.png \\(1510x400\\)"
  "rm -f ${out}/r.png; ${bm} convert -q ${sample} ${out}/r.glb && ${bm} render ${sample} ${out}/r.glb ${out}/r.png && ${png_check}")

ballmesh_cli_test("cli validate reads a Draco GLB" 0
  "mesh: +[0-9]+ vertices, [0-9]+ triangles, ${ubq_topology}.*rays: +20000.*result: +passed"
  "rm -f ${out}/draco.glb; ${bm} convert -q ${sample} ${out}/draco.glb --draco && ${bm} validate ${sample} ${out}/draco.glb")

# --from-surface: a mesh from ../shared/data to its polar balls and their mesh.
set(spot ${PROJECT_SOURCE_DIR}/../shared/data/meshes/spot.obj)
ballmesh_cli_test("cli convert --from-surface meshes the polar balls and measures the distance to the surface" 0
  "[0-9]+ samples in [0-9]+ rounds \\(adaptive\\), [0-9]+ inner polar balls \\(inside test: mesh.*topology:   union 1/0/0 \\(components/tunnels/voids\\), as the surface.*validation: passed.*distance to the input surface: mesh to surface max [0-9.e-]+.*balls: +[0-9]+ .*result: +passed"
  "rm -f ${out}/spot.glb ${out}/spot.xyzr; ${bm} convert ${spot} ${out}/spot.glb --from-surface --validate --balls-out ${out}/spot.xyzr && ${bm} info ${out}/spot.xyzr && ${bm} validate ${out}/spot.xyzr ${out}/spot.glb")
add_test(NAME "cli convert --from-surface writes the same bytes twice"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert -q ${spot} ${out}/spot-a.ply --from-surface --inside powercrust --samples 3000 && $<TARGET_FILE:ballmesh> convert -q ${spot} ${out}/spot-b.ply --from-surface --inside powercrust --samples 3000 && cmp ${out}/spot-a.ply ${out}/spot-b.ply")
ballmesh_cli_test("cli convert --from-surface fails saying what differs when adaptive sampling runs out" 0
  "does not keep the surface:.*distance: a (surface|union) point [0-9.e-]+ from the (union|surface) at \\(.*exit-3-no-output"
  "rm -f ${out}/short.glb; ${bm} convert ${spot} ${out}/short.glb --from-surface --max-samples 1100 --surface-tolerance 1e-3 2>&1; test $? -eq 3 && test ! -e ${out}/short.glb && echo exit-3-no-output")
ballmesh_cli_test("cli convert --from-surface --json says what differs when adaptive sampling runs out" 0
  "\"exit_code\": 3.*\"converged\": false, \"differences\": \\[.*\"distance: a (surface|union) point .*exit-3-no-output"
  "rm -f ${out}/short-j.glb; ${bm} convert ${spot} ${out}/short-j.glb --from-surface --max-samples 1100 --surface-tolerance 1e-3 --json 2>/dev/null; test $? -eq 3 && test ! -e ${out}/short-j.glb && echo exit-3-no-output")
ballmesh_cli_test("cli convert --from-surface --max-balls writes sphere colliders that read back" 0
  "\"balls\": 400, \"cover_balls\": [0-9]+, \"bridging_balls\": [0-9]+, \"added_back_balls\": [0-9]+, \"surface_topology\": \\{\"components\": 1, \"tunnels\": 0, \"voids\": 0\\}.*\"converged\": true.*file: .*colliders.glb \\(gltf\\).*balls: +400 "
  "rm -f ${out}/colliders.glb; ${bm} convert ${spot} ${out}/few.glb --from-surface --max-balls 400 --balls-out ${out}/colliders.glb --json && ${bm} info ${out}/colliders.glb && ${gltf_validator} ${out}/colliders.glb")
add_test(NAME "cli convert --from-surface with fewer balls writes the same bytes twice"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert -q ${spot} ${out}/few-a.ply --from-surface --simplify 1.1 && $<TARGET_FILE:ballmesh> convert -q ${spot} ${out}/few-b.ply --from-surface --simplify 1.1 && cmp ${out}/few-a.ply ${out}/few-b.ply")
add_test(NAME "cli surface options without --from-surface are a usage error"
  COMMAND sh -c "$<TARGET_FILE:ballmesh> convert ${sample} ${out}/x.ply --samples 100; test $? -eq 1")
ballmesh_cli_test("cli convert --from-surface names a bad point line" 0
  "bad.xyz:2: expected a finite number, got 'zero'.*exit-2-no-output"
  "rm -f ${out}/never.ply; printf '0 0 0\\n1 0 zero\\n' > ${out}/bad.xyz; ${bm} convert ${out}/bad.xyz ${out}/never.ply --from-surface 2>&1; test $? -eq 2 && test ! -e ${out}/never.ply && echo exit-2-no-output")

# Balls on a skeleton (issue 15): the test rigs (tests/support/test_rigs.h) through the tool.
# Each test writes the rigs into its own folder: ctest runs them at once.
function(ballmesh_rig_test name exit_code regex script)
  string(MAKE_C_IDENTIFIER "${name}" id)
  set(dir ${out}/rigs-${id})
  string(REPLACE "RIGS" "${dir}" script "${script}")
  ballmesh_cli_test("${name}" ${exit_code} "${regex}" "mkdir -p ${dir} && $<TARGET_FILE:make_test_rigs> ${dir} && ${script}")
endfunction()
set(threejs "${BALLMESH_NODE_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/gltf/threejs_load.mjs ${CMAKE_BINARY_DIR}/npm")
foreach(rig limb finger humanoid)
  ballmesh_rig_test("cli convert writes a skinned GLB of the ${rig} rig in every encoding, valid and loaded by three.js" 0
    "skin: +[0-9]+ joints, 1 animation.*validation: passed.*errors 0 warnings 0 .*three.js: SkinnedMesh with [0-9]+ bones.*quantize.*errors 0 warnings 0 .*three.js: SkinnedMesh.*draco.*errors 0 warnings 0 .*three.js: SkinnedMesh.*meshopt.*errors 0 warnings 0 .*three.js: SkinnedMesh"
    "rm -f RIGS/${rig}-*.glb && ${bm} convert RIGS/${rig}.glb RIGS/${rig}-float.glb --validate && ${gltf_validator} RIGS/${rig}-float.glb | head -1 && ${threejs} RIGS/${rig}-float.glb && echo quantize && ${bm} convert -q RIGS/${rig}.glb RIGS/${rig}-quantize.glb --quantize --normals smooth && ${gltf_validator} RIGS/${rig}-quantize.glb | head -1 && ${threejs} RIGS/${rig}-quantize.glb && echo draco && ${bm} convert -q RIGS/${rig}.glb RIGS/${rig}-draco.glb --draco --keep-colliders && ${gltf_validator} RIGS/${rig}-draco.glb | head -1 && ${threejs} RIGS/${rig}-draco.glb && echo meshopt && ${bm} convert -q RIGS/${rig}.glb RIGS/${rig}-meshopt.glb --meshopt && ${gltf_validator} RIGS/${rig}-meshopt.glb | head -1 && ${threejs} RIGS/${rig}-meshopt.glb")
endforeach()

ballmesh_rig_test("cli validate --animations reports every animation frame by frame" 0
  "\"name\": \"bind pose\", \"bind_pose\": true, \"frames\": 1, \"frames_within_threshold\": 1.*\"name\": \"walk\", \"bind_pose\": false, \"frames\": 17, .*\"worst_deviation\": [0-9.e-]+.*\"self_intersections_at_worst\": [0-9]+.*\"exact_triangles_at_worst\": [1-9][0-9]*"
  "${bm} convert -q RIGS/humanoid.glb RIGS/h.glb && ${bm} validate RIGS/humanoid.glb RIGS/h.glb --animations --samples 1 --json")

ballmesh_rig_test("cli convert --static writes the bind-pose mesh alone, the same mesh" 0
  "static-ok.*same-positions"
  "${bm} convert -q RIGS/limb.glb RIGS/limb-static.glb --static && ! grep -q JOINTS_0 RIGS/limb-static.glb && echo static-ok && ${bm} convert -q RIGS/limb.glb RIGS/limb-static.ply --static && ${bm} convert -q RIGS/limb.glb RIGS/limb-plain.ply && cmp RIGS/limb-static.ply RIGS/limb-plain.ply && echo same-positions")

ballmesh_rig_test("cli convert refuses --up and --scale on a rig, and --keep-colliders without one" 0
  "would move the balls off their skeleton.*exit-1.*writes the balls on their joints.*exit-1-again"
  "${bm} convert RIGS/limb.glb RIGS/x.glb --up z 2>&1; test $? -eq 1 && echo exit-1; ${bm} convert ${sample} RIGS/x.glb --keep-colliders 2>&1; test $? -eq 1 && echo exit-1-again")

string(REPLACE FILE RIGS/worst.png worst_png "${is_png}")
ballmesh_rig_test("cli render --animations draws the worst frame with its deviation" 0
  "worst frame: 'bend' at [0-9.]+ s, deviation [0-9.e-]+.*wrote .*worst.png \\(1510x400\\)"
  "${bm} convert -q RIGS/limb.glb RIGS/l.glb && ${bm} render RIGS/limb.glb RIGS/l.glb RIGS/worst.png --animations --samples 1 && ${worst_png}")
