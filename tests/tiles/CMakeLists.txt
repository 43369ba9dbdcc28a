# SPDX-License-Identifier: GPL-3.0-or-later
# The out-of-core tiled build end to end (issue 18): `ballmesh tiles plan | build | join | slurm`,
# each tile in a process of its own, through ctest. Same convention as tests/cli: the script's
# last status is printed as "exit=N" and must be `exit_code`.
set(out ${CMAKE_CURRENT_BINARY_DIR})
set(bm $<TARGET_FILE:ballmesh>)
set(ubq ${PROJECT_SOURCE_DIR}/samples/data/ubiquitin.xyzr)
set(actin ${PROJECT_SOURCE_DIR}/../shared/data/molecules/apbs-actin-dimer-complex.pqr)
set(script ${CMAKE_CURRENT_SOURCE_DIR}/tiles_cli.sh)
function(ballmesh_tiles_test name exit_code regex)
  list(JOIN ARGN " " args)
  add_test(NAME "${name}" COMMAND sh -c "bash ${script} ${args}; echo \"exit=$?\"")
  set_tests_properties("${name}" PROPERTIES PASS_REGULAR_EXPRESSION "${regex}.*exit=${exit_code}[^0-9]" TIMEOUT 600)
endfunction()
set(env "${bm} ${out}")

# One process per tile, two at a time; the joined files are convert's bytes (.glb with
# --single-mesh; without, a node per tile whose seams weld into the closed mesh).
ballmesh_tiles_test("tiles in separate processes join to the bytes ballmesh convert writes" 0
  "ubiquitin 7 tiles: ply same, obj same, glb same, validation: passed, streamed ply same, ascii same.*node per tile: 7 tile nodes, validate exit 0, closed manifold, result: passed.*ubiquitin paper 64 tiles: ply same, reruns [1-9].*actin 5 tiles: ply same, validation: passed"
  same ${env} ${ubq} ${actin})

# Balls stream to the plan (from an .xyzr file, or from memory): the plan made in memory, and
# a bad line is named by file and line with nothing left behind.
ballmesh_tiles_test("tiles plan streams an xyzr file to the plan it makes of the balls in memory" 0
  "streamed plan: tiles.bin same, input.bin same, files input.bin tiles.bin *\nfrom memory: tiles.bin same, input.bin same.*bad line: ballmesh: error: bad.xyzr:41: expected a number for r \\(lines are 'x y z r'\\).*exit 2.*bad plan left: 0 files.*too many streamed: .*: 5000 tiles asked for [0-9]+ balls \\(at most one tile per ball\\).*exit 1"
  stream ${env} ${ubq})

# The tileset streams into 3d-tiles-renderer (TilesRenderer under Node), and every tile's
# GLB passes the Khronos validator.
ballmesh_tiles_test("tiles join writes a 3D Tiles tileset that 3d-tiles-renderer loads" 0
  "tileset: 7 tiles with content.*\"tiles\":7,\"wanted\":7,\"triangles\":[0-9]+,\"failures\":\\[\\].*validator: 7 of 7 tiles errors 0"
  tileset ${env} ${ubq} ${BALLMESH_NODE_EXECUTABLE} ${CMAKE_BINARY_DIR}/npm
  ${PROJECT_SOURCE_DIR}/tests/tiles/tileset_client.mjs ${PROJECT_SOURCE_DIR}/tests/gltf/validate.cjs)

# The Slurm scripts, run as their array tasks and the join would be.
ballmesh_tiles_test("tiles slurm scripts run as array tasks then join" 0
  "array=0-6, mem [0-9]+M.*syntax ok.*slurm join: ply same"
  slurm ${env} ${ubq})

# And submitted to a single-node Slurm cluster this test starts (tests/tiles/slurm_cluster.sh).
add_test(NAME "tiles slurm scripts run on a single-node Slurm cluster"
  COMMAND sh -c "bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster.sh ${out}/slurm-cluster bash ${script} slurm-cluster ${env} ${ubq}; echo \"exit=$?\"")
set_tests_properties("tiles slurm scripts run on a single-node Slurm cluster" PROPERTIES
  PASS_REGULAR_EXPRESSION "node .* up.*tiles: job [0-9]+, join: job [0-9]+.*slurm tasks: 7 of 7 tile logs.*\"tiles\": 7.*slurm cluster join: ply same.*exit=0[^0-9]"
  TIMEOUT 600)

ballmesh_tiles_test("tiles commands refuse bad plans and missing tiles with clear errors" 0
  "missing: .*2 of 7 tiles are not built \\(tile 2, 5\\).*exit 2.*no output.*range: .*tile 9 is not in the plan.*exit 1.*truncated: .*tiles.bin: at byte [0-9]+, expected.*exit 2.*other plan: .*tile-0.bin: built for another plan.*exit 2.*no plan: .*tiles.bin: cannot be opened.*exit 2.*too many: .*at most one tile per ball.*exit 1.*single mesh: .*--single-mesh writes .glb or .gltf.*exit 1.*unwritable: .*notdir/b3.ply: cannot create a file there.*exit 4.*bad cases done"
  bad ${env} ${ubq})
