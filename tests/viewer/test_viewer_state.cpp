// SPDX-License-Identifier: GPL-3.0-or-later
// The viewer's state without graphics: open, remesh with other settings, validation with
// per-triangle deviations, GLB export, and errors kept for the window to show.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include <filesystem>

#include <ballmesh/importers/mesh_import.h>

#include "random_blob.h"
#include "same_mesh.h"
#include "test_rigs.h"
#include "viewer_state.h"

using namespace ballmesh;

TEST_CASE("the viewer opens a ball file, meshes and validates it with per-triangle deviations", "[viewer]") {
  viewer::ViewerState state;
  REQUIRE(state.open(BALLMESH_VIEWER_SAMPLE));
  CHECK_FALSE(state.message_is_error());
  CHECK(state.balls().size() == 1231);
  CHECK(state.mesh().triangle_count() > 1000);
  REQUIRE(state.validated());
  CHECK(state.report().passed);
  CHECK(state.report().triangle_deviation.size() == state.mesh().triangle_count());
  float worst = 0;
  for (const float d : state.report().triangle_deviation) worst = std::max(worst, d);
  CHECK(worst > 0);
  CHECK(worst <= 1.5 * state.stats().tolerance_used);  // centroids: a sample of the deviation
  const int before = state.generation();
  const std::size_t fine = state.mesh().triangle_count();
  state.build.mode = MeshMode::Paper;
  REQUIRE(state.rebuild());
  CHECK(state.generation() > before);
  CHECK(state.mesh().triangle_count() < fine);
}

TEST_CASE("the viewer exports GLB with the exporter's options and reports failures", "[viewer]") {
  viewer::ViewerState state;
  CHECK_FALSE(state.export_glb(std::string(BALLMESH_TEST_OUTPUT) + "/empty.glb"));
  CHECK(state.message_is_error());
  CHECK(state.message().find("open a file") != std::string::npos);
  REQUIRE(state.open(BALLMESH_VIEWER_SAMPLE));
  state.gltf.encoding = exporters::Encoding::Draco;
  const std::string path = std::string(BALLMESH_TEST_OUTPUT) + "/viewer.glb";
  std::remove(path.c_str());
  REQUIRE(state.export_glb(path));
  std::ifstream in(path, std::ios::binary);
  std::string head(4, '\0');
  in.read(head.data(), 4);
  CHECK(head == "glTF");
  std::string rest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(rest.find("KHR_draco_mesh_compression") != std::string::npos);
  CHECK_FALSE(state.export_glb(std::string(BALLMESH_TEST_OUTPUT) + "/no-such-folder/x.glb"));
  CHECK(state.message_is_error());
  CHECK_FALSE(state.open(std::string(BALLMESH_TEST_OUTPUT) + "/missing.xyzr"));
  CHECK(state.message_is_error());
  CHECK(state.balls().size() == 1231);  // the scene stays
}

TEST_CASE("a rebuild on the worker thread replaces a running one and gives the newest settings' mesh", "[viewer][threads]") {
  viewer::ViewerState state;
  REQUIRE(state.open(BALLMESH_VIEWER_SAMPLE));
  state.build.mode = MeshMode::Paper;
  REQUIRE(state.rebuild());
  const std::size_t paper = state.mesh().triangle_count();
  state.build.mode = MeshMode::Tolerance;
  state.build.relative_tolerance = 1e-4;  // slow: cancelled by the next request
  state.start_rebuild();
  state.build.mode = MeshMode::Paper;
  state.start_rebuild();  // stops the first: its build must end Cancelled, not run to its end
  CHECK(state.cancelled_rebuilds() == 1);
  CHECK(state.busy());
  const int before = state.generation();
  while (!state.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  CHECK_FALSE(state.busy());
  CHECK_FALSE(state.message_is_error());
  CHECK(state.generation() > before);
  CHECK(state.mesh().triangle_count() == paper);
  CHECK(state.validated());
}

TEST_CASE("the viewer poses an animated rig: posed balls, the skinned mesh and its deviation at that frame", "[viewer]") {
  const std::string path = std::string(BALLMESH_TEST_OUTPUT) + "/viewer-limb.glb";
  {
    std::ofstream out(path, std::ios::binary);
    out << test::rig_glb(test::two_bone_limb(90));
  }
  viewer::ViewerState state;
  REQUIRE(state.open(path));
  REQUIRE(state.animated());
  CHECK(state.shown_mesh().positions == state.mesh().positions);  // the rest pose until posed
  REQUIRE(state.set_pose(0, 1.0));
  CHECK(state.animation() == 0);
  const Balls& posed = state.shown_balls();
  REQUIRE(posed.size() == state.balls().size());
  // The last ball of the lower bone, 1 along x from the elbow at rest, is 1 along y at 90 degrees.
  const std::size_t last = posed.size() - 1;
  CHECK(posed.xyzr[4 * last] == Approx(1.0).margin(1e-6));
  CHECK(posed.xyzr[4 * last + 1] == Approx(1.0).margin(1e-6));
  CHECK(state.shown_mesh().triangle_count() == state.mesh().triangle_count());
  CHECK(state.shown_mesh().positions != state.mesh().positions);
  REQUIRE(state.shown_deviation().size() == state.mesh().triangle_count());
  float worst = 0;
  for (const float d : state.shown_deviation()) worst = std::max(worst, d);
  CHECK(worst > state.stats().tolerance_used);  // the bent elbow is where skinning departs
  // Export writes the skinned file with its animation.
  const std::string glb = std::string(BALLMESH_TEST_OUTPUT) + "/viewer-limb-skinned.glb";
  REQUIRE(state.export_glb(glb));
  std::ifstream in(glb, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(bytes.find("JOINTS_0") != std::string::npos);
  CHECK(bytes.find("\"bend\"") != std::string::npos);
  CHECK_FALSE(state.set_pose(3, 0.0));
}

namespace {

float worst_of(const std::vector<float>& v) {
  float worst = 0;
  for (const float d : v) worst = std::max(worst, d);
  return worst;
}

}  // namespace

TEST_CASE("the viewer plays a folder of frames each remeshed to build_mesh's mesh of that frame", "[viewer][remesh]") {
  const std::filesystem::path folder = std::filesystem::path(BALLMESH_TEST_OUTPUT) / "viewer-frames";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  // Three frames of a blob drifting and swelling; their names sort in frame order.
  std::vector<std::vector<double>> frames;
  std::vector<double> balls = test::random_blob(600, 3);
  for (int f = 0; f < 3; ++f) {
    std::ofstream out(folder / ("frame-" + std::to_string(f) + ".xyzr"));
    out.precision(17);
    for (std::size_t i = 0; i < balls.size(); i += 4)
      out << balls[i] << ' ' << balls[i + 1] << ' ' << balls[i + 2] << ' ' << balls[i + 3] << '\n';
    frames.push_back(balls);
    for (std::size_t i = 0; i < balls.size(); i += 4) {
      balls[i] += 0.05 * std::sin(double(i));
      balls[i + 3] *= 1.01;
    }
  }
  viewer::ViewerState state;
  REQUIRE(state.open(folder.string()));
  REQUIRE(state.frame_count() == 3);
  CHECK(state.frame_name(2) == "frame-2.xyzr");
  CHECK(state.balls().size() == 600);
  CHECK(state.validated());  // frame 0 as opened, validated as any file
  for (const int k : {2, 1, 2}) {
    INFO("frame " << k);
    REQUIRE(state.set_frame(k));
    CHECK(state.frame() == k);
    CHECK(state.posed());
    Context context;
    Mesh fresh;
    REQUIRE(build_mesh(context, BallsView::from_doubles(frames[std::size_t(k)].data(), 600), state.build, fresh).ok());
    CHECK(test::same_mesh(state.shown_mesh(), fresh));
    CHECK(state.shown_balls().xyzr == frames[std::size_t(k)]);
    REQUIRE(state.shown_deviation().size() == fresh.triangle_count());
    CHECK(worst_of(state.shown_deviation()) <= 1.5 * state.stats().tolerance_used);
    CHECK(state.pose_seconds() >= state.remesh_seconds());
  }
  // The export writes the frame shown (frame 2 here), not frame 0.
  {
    const std::string glb = (folder.parent_path() / "viewer-frame-2.glb").string();
    REQUIRE(state.export_glb(glb));
    Mesh back;
    REQUIRE(importers::import_mesh_file(glb, back).ok());
    CHECK(back.triangle_count() == state.shown_mesh().triangle_count());
    // Its box is the frame's, within the encoding's error, and not frame 0's.
    auto box = [](const Mesh& m) {
      std::vector<double> b{HUGE_VAL, HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
      for (std::size_t v = 0; v < m.positions.size(); v += 3)
        for (int k = 0; k < 3; ++k) {
          b[std::size_t(k)] = std::min(b[std::size_t(k)], m.positions[v + std::size_t(k)]);
          b[std::size_t(k) + 3] = std::max(b[std::size_t(k) + 3], m.positions[v + std::size_t(k)]);
        }
      return b;
    };
    const std::vector<double> got = box(back), shown = box(state.shown_mesh()), first = box(state.mesh());
    double off_shown = 0, off_first = 0;
    for (int k = 0; k < 6; ++k) {
      off_shown = std::max(off_shown, std::fabs(got[std::size_t(k)] - shown[std::size_t(k)]));
      off_first = std::max(off_first, std::fabs(got[std::size_t(k)] - first[std::size_t(k)]));
    }
    CHECK(off_shown <= 1e-4 * state.stats().diagonal);
    CHECK(off_first > 1e-3 * state.stats().diagonal);
  }
  CHECK_FALSE(state.set_frame(3));
  CHECK(state.message_is_error());
  // A rebuild (other settings) shows frame 0 again.
  state.build.mode = MeshMode::Paper;
  REQUIRE(state.rebuild());
  CHECK(state.frame() == -1);
  CHECK_FALSE(state.posed());

  // A frame that cannot be read names its file and keeps the scene; so does an empty folder.
  {
    std::ofstream bad(folder / "frame-3.xyzr");
    bad << "1 2 3\n";
  }
  CHECK_FALSE(state.open(folder.string()));
  CHECK(state.message().find("frame-3.xyzr") != std::string::npos);
  CHECK(state.frame_count() == 3);
  const std::filesystem::path empty = std::filesystem::path(BALLMESH_TEST_OUTPUT) / "viewer-no-frames";
  std::filesystem::create_directories(empty);
  CHECK_FALSE(state.open(empty.string()));
  CHECK(state.message().find("no frames") != std::string::npos);
}

TEST_CASE("the viewer remeshes a posed rig exactly where skinning departs from the union", "[viewer][remesh]") {
  const std::string path = std::string(BALLMESH_TEST_OUTPUT) + "/viewer-limb-remesh.glb";
  {
    std::ofstream out(path, std::ios::binary);
    out << test::rig_glb(test::two_bone_limb(90));
  }
  viewer::ViewerState state;
  REQUIRE(state.open(path));
  REQUIRE(state.animated());
  state.remesh_poses = true;
  REQUIRE(state.set_pose(0, 1.0));
  Context context;
  Mesh fresh;
  REQUIRE(build_mesh(context, state.shown_balls().view(), state.build, fresh).ok());
  CHECK(test::same_mesh(state.shown_mesh(), fresh));
  REQUIRE(state.shown_deviation().size() == fresh.triangle_count());
  // The skinned mesh's bent elbow departs by more than the tolerance (the test above); the
  // remeshed one is the posed union's.
  CHECK(worst_of(state.shown_deviation()) <= 1.5 * state.stats().tolerance_used);
  REQUIRE(state.set_pose(0, 0.5));
  REQUIRE(build_mesh(context, state.shown_balls().view(), state.build, fresh).ok());
  CHECK(test::same_mesh(state.shown_mesh(), fresh));
}
