# SPDX-License-Identifier: GPL-3.0-or-later
# The sample viewer (when it is built): its state without graphics, and a screenshot under
# Xvfb with Mesa's software OpenGL checked by pixel statistics.
add_executable(test_viewer ${PROJECT_SOURCE_DIR}/tests/main.cpp test_viewer_state.cpp)
target_link_libraries(test_viewer PRIVATE ballmesh_viewer_state ballmesh_test_support Catch2::Catch2)
target_compile_definitions(test_viewer PRIVATE BALLMESH_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}"
  BALLMESH_VIEWER_SAMPLE="${PROJECT_SOURCE_DIR}/samples/data/ubiquitin.xyzr")
catch_discover_tests(test_viewer)

add_executable(check_screenshot check_screenshot.cpp)
target_link_libraries(check_screenshot PRIVATE stb)

set(out ${CMAKE_CURRENT_BINARY_DIR})
find_program(BALLMESH_XVFB_RUN xvfb-run)
foreach(shot "mesh;sph/bunny-1500.sph;the mesh" "both;molecules/apbs-1a63.pqr;balls and mesh")
  list(GET shot 0 show)
  list(GET shot 1 file)
  list(GET shot 2 what)
  set(name "viewer screenshot under Xvfb shows ${what} of ${file}")
  if(BALLMESH_XVFB_RUN)
    add_test(NAME "${name}"
      COMMAND sh -c "${BALLMESH_XVFB_RUN} -a -s '-screen 0 1280x1024x24' $<TARGET_FILE:ballmesh_viewer> ${PROJECT_SOURCE_DIR}/../shared/data/${file} --show ${show} --no-ui --screenshot ${out}/shot-${show}.png --size 640x480 && $<TARGET_FILE:check_screenshot> ${out}/shot-${show}.png 0.05 0.8")
    set_tests_properties("${name}" PROPERTIES PASS_REGULAR_EXPRESSION "screenshot: ok" TIMEOUT 300)
  else()
    # Not skipped: scripts/install-deps.sh installs xvfb, so its absence is a failure.
    add_test(NAME "${name}" COMMAND sh -c "echo 'xvfb-run is not installed (Debian package xvfb)'; exit 1")
  endif()
endforeach()

# A rig posed in the middle of its walk: the skinned mesh and the posed balls drawn.
if(BALLMESH_XVFB_RUN)
  add_test(NAME "viewer screenshot under Xvfb shows the humanoid rig posed mid-walk"
    COMMAND sh -c "mkdir -p ${out}/rigs && $<TARGET_FILE:make_test_rigs> ${out}/rigs && ${BALLMESH_XVFB_RUN} -a -s '-screen 0 1280x1024x24' $<TARGET_FILE:ballmesh_viewer> ${out}/rigs/humanoid.glb --show both --no-ui --animation 0 --time 0.5 --screenshot ${out}/shot-walk.png --size 640x480 && $<TARGET_FILE:check_screenshot> ${out}/shot-walk.png 0.03 0.8")
  set_tests_properties("viewer screenshot under Xvfb shows the humanoid rig posed mid-walk" PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot: ok" TIMEOUT 300)
endif()

# A folder of frames shown at its second frame, remeshed; and the rig's pose remeshed.
if(BALLMESH_XVFB_RUN)
  add_test(NAME "viewer screenshot under Xvfb shows the second frame of a folder remeshed"
    COMMAND sh -c "rm -rf ${out}/frames && mkdir -p ${out}/frames && cp ${PROJECT_SOURCE_DIR}/../shared/data/sph/bunny-1500.sph ${out}/frames/a.sph && cp ${PROJECT_SOURCE_DIR}/../shared/data/sph/bunny-1500.sph ${out}/frames/b.sph && ${BALLMESH_XVFB_RUN} -a -s '-screen 0 1280x1024x24' $<TARGET_FILE:ballmesh_viewer> ${out}/frames --frame 1 --no-ui --screenshot ${out}/shot-frame.png --size 640x480 && $<TARGET_FILE:check_screenshot> ${out}/shot-frame.png 0.05 0.8")
  set_tests_properties("viewer screenshot under Xvfb shows the second frame of a folder remeshed" PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot: ok" TIMEOUT 300)
  add_test(NAME "viewer screenshot under Xvfb shows the humanoid rig's pose remeshed exactly"
    COMMAND sh -c "mkdir -p ${out}/rigs && $<TARGET_FILE:make_test_rigs> ${out}/rigs && ${BALLMESH_XVFB_RUN} -a -s '-screen 0 1280x1024x24' $<TARGET_FILE:ballmesh_viewer> ${out}/rigs/humanoid.glb --no-ui --animation 0 --time 0.5 --remesh-poses --screenshot ${out}/shot-walk-remeshed.png --size 640x480 && $<TARGET_FILE:check_screenshot> ${out}/shot-walk-remeshed.png 0.03 0.8")
  set_tests_properties("viewer screenshot under Xvfb shows the humanoid rig's pose remeshed exactly" PROPERTIES
    PASS_REGULAR_EXPRESSION "screenshot: ok" TIMEOUT 300)
endif()

# The interactive loop runs (events, panel, drawing) until stopped.
if(BALLMESH_XVFB_RUN)
  add_test(NAME "viewer window loop runs under Xvfb until stopped"
    COMMAND ${BALLMESH_XVFB_RUN} -a -s "-screen 0 1280x1024x24" sh -c "timeout 4 $<TARGET_FILE:ballmesh_viewer> ${PROJECT_SOURCE_DIR}/samples/data/ubiquitin.xyzr; test $? -eq 124 && echo still-running-when-stopped")
  set_tests_properties("viewer window loop runs under Xvfb until stopped" PROPERTIES
    PASS_REGULAR_EXPRESSION "still-running-when-stopped" TIMEOUT 120)
endif()
