# SPDX-License-Identifier: GPL-3.0-or-later
include(Catch)

add_library(ballmesh_test_support STATIC support/union_checks.cpp support/configurations.cpp support/surfaces.cpp
  support/test_rigs.cpp)
target_include_directories(ballmesh_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(ballmesh_test_support PUBLIC ballmesh::runtime CGAL::CGAL glm::glm)

# The rigs of the skinning tests as files (for the command-line and JavaScript tests).
add_executable(make_test_rigs rigs/make_test_rigs.cpp)
target_link_libraries(make_test_rigs PRIVATE ballmesh_test_support)

add_executable(test_runtime
  main.cpp
  runtime/test_build_invalid.cpp
  runtime/test_build_configurations.cpp
  runtime/test_build_blobs.cpp
  runtime/test_build_contract.cpp
  runtime/test_parallel_sort.cpp
  runtime/test_build_self_check.cpp
  runtime/test_mesh_cleanup.cpp
  runtime/test_union_oracle.cpp
  runtime/test_ball_grid.cpp
  runtime/test_mesh_topology.cpp)
find_package(Threads REQUIRED)
target_link_libraries(test_runtime PRIVATE ballmesh_test_support Catch2::Catch2 Threads::Threads glm::glm)
# The self-check test plants defects in the check's own input (runtime/src/detail).
target_include_directories(test_runtime PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
target_compile_definitions(test_runtime PRIVATE BALLMESH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
catch_discover_tests(test_runtime PROPERTIES TIMEOUT 600)

add_executable(test_io main.cpp io/test_xyzr.cpp io/test_ply_obj.cpp io/test_mesh_readers.cpp importers/test_importers.cpp importers/test_xyzr_stream.cpp)
target_link_libraries(test_io PRIVATE ballmesh::importers ballmesh::exporters Catch2::Catch2)
target_compile_definitions(test_io PRIVATE BALLMESH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_include_directories(test_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
catch_discover_tests(test_io)

add_executable(test_validate main.cpp validate/test_validate.cpp validate/test_enclosure.cpp render/test_render.cpp)
target_link_libraries(test_validate PRIVATE ballmesh_test_support ballmesh::exporters Catch2::Catch2)
catch_discover_tests(test_validate PROPERTIES TIMEOUT 900)

# Unions of polar balls from surfaces (issue 8).
add_executable(test_polar main.cpp polar/test_polar_balls.cpp polar/test_surface_balls.cpp)
target_link_libraries(test_polar PRIVATE ballmesh_test_support ballmesh::importers ballmesh::exporters Catch2::Catch2)
target_compile_definitions(test_polar PRIVATE BALLMESH_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}"
  BALLMESH_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
catch_discover_tests(test_polar PROPERTIES TIMEOUT 600)

# Simplification against the union (issue 17's far levels of detail).
add_executable(test_simplify main.cpp runtime/test_simplify.cpp)
target_link_libraries(test_simplify PRIVATE ballmesh_test_support ballmesh::importers Catch2::Catch2)
target_compile_definitions(test_simplify PRIVATE BALLMESH_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  BALLMESH_SAMPLE_XYZR="${PROJECT_SOURCE_DIR}/samples/data/ubiquitin.xyzr")
catch_discover_tests(test_simplify PROPERTIES TIMEOUT 600)

# Tiled builds (issue 18): the untiled mesh, array for array.
add_executable(test_tiles main.cpp runtime/test_tiles.cpp runtime/test_tiles_streaming.cpp runtime/test_tiles_streamed_plan.cpp)
target_link_libraries(test_tiles PRIVATE ballmesh_test_support ballmesh::importers ballmesh::exporters Catch2::Catch2)
# The streaming join's test damages built tiles through the tile files' own reader and writer.
target_include_directories(test_tiles PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
target_compile_definitions(test_tiles PRIVATE BALLMESH_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
catch_discover_tests(test_tiles PROPERTIES TIMEOUT 600)

# Remeshing moving balls (issue 19): build_mesh's mesh on every frame.
add_executable(test_remesh main.cpp runtime/test_remesh.cpp runtime/test_remesh_groups.cpp runtime/test_kept_triangulation.cpp)
target_link_libraries(test_remesh PRIVATE ballmesh_test_support Catch2::Catch2)
# The kept triangulation's test reads runtime/src/remesh/ and, like the library's regular
# triangulation files, needs CGAL_LINKED_WITH_TBB for the same class layouts.
target_include_directories(test_remesh PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
set_source_files_properties(runtime/test_kept_triangulation.cpp PROPERTIES COMPILE_DEFINITIONS CGAL_LINKED_WITH_TBB)
target_link_libraries(test_remesh PRIVATE TBB::tbb)
catch_discover_tests(test_remesh PROPERTIES TIMEOUT 600)

# Real data: ../shared/data beside the checkout.
add_executable(test_data main.cpp importers/test_real_data.cpp)
target_link_libraries(test_data PRIVATE ballmesh::importers ballmesh::runtime Catch2::Catch2)
target_compile_definitions(test_data PRIVATE BALLMESH_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
catch_discover_tests(test_data PROPERTIES TIMEOUT 900)


# glTF: validated with the Khronos validator (npm, installed into build/npm by
# scripts/install-npm.sh; a missing validator fails these tests, it does not skip them).
find_program(BALLMESH_NODE_EXECUTABLE node REQUIRED)
add_subdirectory(cli)
add_subdirectory(tiles)
add_executable(test_gltf main.cpp gltf/test_gltf.cpp gltf/tinygltf_with_draco.cpp)
target_link_libraries(test_gltf PRIVATE ballmesh_test_support ballmesh::importers ballmesh::exporters
  TinyGLTF::TinyGLTF draco::draco meshoptimizer::meshoptimizer Catch2::Catch2)
target_compile_definitions(test_gltf PRIVATE
  BALLMESH_NODE="${BALLMESH_NODE_EXECUTABLE}"
  BALLMESH_VALIDATE_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/gltf/validate.cjs"
  BALLMESH_THREEJS_MESH_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/gltf/threejs_mesh.mjs"
  BALLMESH_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
  BALLMESH_NPM_PREFIX="${CMAKE_BINARY_DIR}/npm"
  BALLMESH_SAMPLE_XYZR="${PROJECT_SOURCE_DIR}/samples/data/ubiquitin.xyzr")
catch_discover_tests(test_gltf PROPERTIES TIMEOUT 900)

# Balls on a skeleton (issue 15): rigs, skin weights, skinned glTF, posing.
add_executable(test_skinning main.cpp skinning/test_rig_import.cpp skinning/test_skin_weights.cpp
  skinning/test_skinned_gltf.cpp)
target_link_libraries(test_skinning PRIVATE ballmesh_test_support ballmesh::importers ballmesh::exporters
  TinyGLTF::TinyGLTF Catch2::Catch2)
target_compile_definitions(test_skinning PRIVATE
  BALLMESH_NODE="${BALLMESH_NODE_EXECUTABLE}"
  BALLMESH_VALIDATE_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/gltf/validate.cjs"
  BALLMESH_NPM_PREFIX="${CMAKE_BINARY_DIR}/npm")
catch_discover_tests(test_skinning PROPERTIES TIMEOUT 600)

# A character made by Blender itself, skinned by ballmesh and imported back by Blender
# (Debian's blender, installed by scripts/install-blender.sh, which scripts/test.sh runs).
find_program(BALLMESH_BLENDER blender)
if(BALLMESH_BLENDER)
  add_test(NAME "a character made by Blender becomes a skinned glTF that Blender imports back"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender/run.sh $<TARGET_FILE:ballmesh>
            "${BALLMESH_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gltf/validate.cjs ${CMAKE_BINARY_DIR}/npm"
            ${CMAKE_CURRENT_BINARY_DIR}/blender)
  set(v "validated.*errors 0 warnings 0 .*bind pose 1 of 1 within the threshold; 'walk' worst")
  set_tests_properties("a character made by Blender becomes a skinned glTF that Blender imports back" PROPERTIES
    PASS_REGULAR_EXPRESSION "convert float: ${v}.*import_check: armature with 11 bones, skinned mesh .* 1 action.*convert quantize: ${v}.*import_check: armature with 11 bones, skinned mesh .* 1 action.*convert draco: ${v}.*import_check: "
    FAIL_REGULAR_EXPRESSION "FAILED|Traceback"
    TIMEOUT 600)
  # The add-on (issue 20): installed from the zip the build makes, headless.
  if(BALLMESH_BUILD_PYTHON)
    add_test(NAME "the Blender add-on imports meshes poses remeshes and exports"
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender/test_addon.sh ${BALLMESH_BLENDER_ADDON_ZIP} $<TARGET_FILE:ballmesh>
              ${PROJECT_SOURCE_DIR}/../shared/data
              "${BALLMESH_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gltf/validate.cjs ${CMAKE_BINARY_DIR}/npm"
              ${CMAKE_CURRENT_BINARY_DIR}/blender-addon)
    set(k "errors 0 warnings 0")
    set_tests_properties("the Blender add-on imports meshes poses remeshes and exports" PROPERTIES
      PASS_REGULAR_EXPRESSION "test_addon: all passed.*khronos bunny-1500.sph.glb: .*${k}.*khronos apbs-1UBQ.pdb.glb: .*${k}.*khronos character-posed.glb: .*${k}.*check_mismatch: problem: the ballmesh module in .* was compiled as _ballmesh.cpython-310-x86_64-linux-gnu.so, but this Blender runs Python 3.11.*check_mismatch: import refused: .*compiled as _ballmesh.cpython-310"
      FAIL_REGULAR_EXPRESSION "FAILED|Traceback"
      TIMEOUT 600)
  endif()
else()
  add_test(NAME "a character made by Blender becomes a skinned glTF that Blender imports back"
    COMMAND sh -c "echo 'blender is missing: run scripts/install-blender.sh (scripts/test.sh does)'; exit 1")
endif()

# Fault injection: this binary's operator new fails on demand (no other test shares it).
add_executable(test_fault_injection main.cpp runtime/test_fault_injection.cpp)
target_link_libraries(test_fault_injection PRIVATE ballmesh_test_support ballmesh::importers ballmesh::exporters
  Catch2::Catch2 Threads::Threads)
catch_discover_tests(test_fault_injection PROPERTIES TIMEOUT 600)

# find_package(ballmesh) from an installed tree, and ballmesh_add_asset() in a user project.
add_test(NAME "installed ballmesh works with find_package and ballmesh_add_asset"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${PROJECT_SOURCE_DIR}/samples/data/ubiquitin.xyzr)
set_tests_properties("installed ballmesh works with find_package and ballmesh_add_asset" PROPERTIES
  PASS_REGULAR_EXPRESSION "ballmesh_add_tiled_asset: 5 tile actions, convert.s bytes.*install, find_package and ballmesh_add_asset: ok" TIMEOUT 600)

# The sample viewer, when its dependencies let it be built.
if(BALLMESH_VIEWER)
  add_subdirectory(viewer)
endif()

# The corpus of real and random unions (issue 14): every shared ball file, polar balls of the
# shared surfaces, large random unions; both modes, each checked by the validator.
add_executable(ballmesh_corpus corpus/corpus_main.cpp corpus/corpus_cases.cpp)
target_link_libraries(ballmesh_corpus PRIVATE ballmesh::importers ballmesh::runtime)
target_compile_definitions(ballmesh_corpus PRIVATE BALLMESH_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")

# Small adversarial configurations from a seed (issue 14): 10,000 of them in CI.
add_executable(ballmesh_stress corpus/stress_main.cpp)
target_link_libraries(ballmesh_stress PRIVATE ballmesh_test_support)

# The corpus and the stress cases through ctest. Known failures (open defects, listed with
# the reason) are run and reported but do not fail; any other failure does.
set(corpus_known ${CMAKE_CURRENT_SOURCE_DIR}/corpus/corpus_known_failures.txt)
# Four parts of about equal time, so that ctest -j runs them side by side.
# The files and random parts are built in 2 and 7 tiles too, which must give the untiled
# mesh array for array (issue 18); not the interpolated medial axis of 144k heavily
# overlapping balls, whose three-ring halos would add a minute (test_tiles has 100k).
set(tiled "--tiles 2,7 --tiles-max-balls 100000")
set(corpus_parts "files ${tiled}" "random ${tiled}" "polar --skip 32k" "polar --only 32k")
foreach(part IN LISTS corpus_parts)
  separate_arguments(args UNIX_COMMAND "--suite ${part}")
  string(REPLACE " ${tiled}" "" label "${part}")
  set(name "corpus: ${label} pass the validator, topology, orientation and sliver checks in both modes")
  if(part MATCHES "--tiles")
    set(name "${name}, and in 2 and 7 tiles are the untiled mesh")
  endif()
  add_test(NAME "${name}" COMMAND ballmesh_corpus ${args} --known ${corpus_known})
  set_tests_properties("${name}" PROPERTIES TIMEOUT 1500)
endforeach()
set(stress_known ${CMAKE_CURRENT_SOURCE_DIR}/corpus/stress_known_failures.txt)
add_test(NAME "stress: seeds 1-5000 of small adversarial unions mesh correctly in both modes"
  COMMAND ballmesh_stress --seed 1 --cases 5000 --known ${stress_known})
add_test(NAME "stress: seeds 5001-10000 of small adversarial unions mesh correctly in both modes"
  COMMAND ballmesh_stress --seed 5001 --cases 5000 --known ${stress_known})

# The Python module (issue 20): pytest through ctest, one test per file, on the built package.
if(BALLMESH_BUILD_PYTHON AND BALLMESH_BUILD_SAMPLES)  # the tests compare with the ballmesh tool
  add_executable(dump_mesh python/dump_mesh.cpp)
  target_link_libraries(dump_mesh PRIVATE ballmesh::runtime ballmesh::importers)
  foreach(suite build_mesh validate io threads_and_cancel surface pipeline_sample install)
    add_test(NAME python_${suite}
      COMMAND ${BALLMESH_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${suite}.py)
    set_tests_properties(python_${suite} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${BALLMESH_PYTHON_DIR};BALLMESH_SOURCE_DIR=${PROJECT_SOURCE_DIR};BALLMESH_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data;BALLMESH_CLI=$<TARGET_FILE:ballmesh>;BALLMESH_DUMP_MESH=$<TARGET_FILE:dump_mesh>;BALLMESH_BUILD_DIR=${CMAKE_BINARY_DIR}")
  endforeach()
endif()
