// SPDX-License-Identifier: GPL-3.0-or-later
// Reading balls on a skeleton: glTF skins and animations, the JSON and CSV rigs, the errors a
// rig can have, and posing as glTF defines it.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include <ballmesh/importers/rig.h>

#include "test_rigs.h"

using namespace ballmesh;
using namespace ballmesh::importers;

namespace {

Status import_rig(const std::string& bytes, const std::string& name, Balls& balls, Rig& rig) {
  return import_rigged_balls(bytes, name, ImportOptions{}, balls, rig);
}

}  // namespace

TEST_CASE("glTF colliders hang on their nearest joint, animated ancestors included when there is no skin") {
  const test::TestRig limb = test::two_bone_limb();
  Balls balls;
  Rig rig;
  REQUIRE(import_rig(test::rig_glb(limb), "limb.glb", balls, rig).ok());
  REQUIRE(balls.size() == limb.balls.size());
  // No skin: the animated lower bone and the upper bone that carries it.
  CHECK(rig.skin == -1);
  REQUIRE(rig.joints == std::vector<std::uint32_t>{0, 1});
  REQUIRE(balls.joints.size() == balls.size());
  const std::vector<std::size_t> order = test::rig_ball_order(limb);
  for (std::size_t i = 0; i < balls.size(); ++i) CHECK(balls.joints[i] == std::uint32_t(limb.balls[order[i]].joint));
  // The balls are where the rest pose puts them, as the static importer has them.
  const std::vector<double> rest = test::rig_rest_balls(limb);
  for (std::size_t i = 0; i < rest.size(); ++i) CHECK(balls.xyzr[i] == Approx(rest[i]).margin(1e-12));
  Balls plain;
  REQUIRE(import_balls(test::rig_glb(limb), "limb.glb", ImportOptions{}, plain).ok());
  CHECK(plain.xyzr == balls.xyzr);
  CHECK(plain.joints.empty());
  REQUIRE(rig.animations.size() == 1);
  CHECK(rig.animations[0].name == "bend");
  CHECK(rig.animations[0].end == 1.0);
}

TEST_CASE("a skinned glTF keeps its skin's joints; Blender's rounding on joint scales is not an ellipsoid") {
  const test::TestRig human = test::humanoid();
  Balls balls;
  Rig rig;
  const Status st = import_rig(test::rig_glb(human), "humanoid.glb", balls, rig);
  REQUIRE(st.ok());
  CHECK(rig.skin == 0);
  CHECK(rig.joints.size() == 21);
  CHECK(balls.size() == human.balls.size());
  // Scales (1, 0.9999998, 0.99999994) down a chain of up to 8 joints: the radius is the
  // mean scale's.
  const std::vector<double> rest = test::rig_rest_balls(human);
  for (std::size_t i = 0; i < balls.size(); ++i) CHECK(balls.xyzr[4 * i + 3] == Approx(rest[4 * i + 3]).epsilon(1e-5));
}

TEST_CASE("a real non-uniform scale on a joint above a sphere is an error naming the joint") {
  test::TestRig limb = test::two_bone_limb();
  limb.joints[1].scale = glm::dvec3(1.0, 1.1, 1.0);
  Balls balls;
  Rig rig;
  const Status st = import_rig(test::rig_glb(limb), "limb.glb", balls, rig);
  CHECK(st.code == StatusCode::ParseError);
  CHECK_THAT(st.message, Catch::Contains("non-uniform scale") && Catch::Contains("joint node 1 ('lower')"));
  CHECK(balls.size() == 0);
  CHECK(rig.empty());
}

TEST_CASE("a collider under no joint, while others hang on joints, is an error") {
  test::TestRig limb = test::two_bone_limb();
  limb.joints.push_back({"prop", -1, glm::dvec3(0, 2, 0), glm::dquat(1, 0, 0, 0), glm::dvec3(1.0)});
  limb.balls.push_back({2, glm::dvec3(0.0), 0.2});
  Balls balls;
  Rig rig;
  const Status st = import_rig(test::rig_glb(limb), "limb.glb", balls, rig);
  CHECK(st.code == StatusCode::ParseError);
  CHECK_THAT(st.message, Catch::Contains("'prop-ball21'") && Catch::Contains("under no joint"));
}

TEST_CASE("an inverse bind matrix that is not invertible is an error") {
  test::TestRig finger = test::three_joint_finger();
  finger.singular_inverse_bind = 1;
  Balls balls;
  Rig rig;
  const Status st = import_rig(test::rig_glb(finger), "finger.glb", balls, rig);
  CHECK(st.code == StatusCode::ParseError);
  CHECK_THAT(st.message, Catch::Contains("inverse bind matrix of joint 1") && Catch::Contains("not invertible"));
}

TEST_CASE("a JSON rig gives each ball its joint, in the joint's frame") {
  const std::string json = R"({"joints": [
      {"name": "root", "translation": [0, 1, 0]},
      {"name": "arm", "parent": 0, "translation": [1, 0, 0], "rotation": [0, 0, 0.70710678118654752, 0.70710678118654752]}],
    "balls": [[0, 1, 0, 0.5, 0], [1, 1, 0, 0.4, 1], [1, 2, 0, 0.3, 1]]})";
  Balls balls;
  Rig rig;
  REQUIRE(import_rig(json, "rig.json", balls, rig).ok());
  CHECK(balls.joints == std::vector<std::uint32_t>{0, 1, 1});
  CHECK(rig.joints == std::vector<std::uint32_t>{0, 1});
  CHECK(rig.roots == std::vector<std::uint32_t>{0});
  // The arm turns 90 degrees about z, so its local x is world y: (1, 2, 0) is local (1, 0, 0).
  CHECK(rig.ball_local[8] == Approx(1.0));
  CHECK(rig.ball_local[9] == Approx(0.0).margin(1e-12));
  // Posing the rest pose gives the balls back.
  std::vector<double> world;
  REQUIRE(pose_nodes(rig, -1, 0, world).ok());
  Balls posed;
  REQUIRE(pose_balls(rig, world, posed).ok());
  for (std::size_t i = 0; i < balls.xyzr.size(); ++i) CHECK(posed.xyzr[i] == Approx(balls.xyzr[i]).margin(1e-12));
}

TEST_CASE("JSON rig errors name the ball or joint") {
  Balls balls;
  Rig rig;
  Status st = import_rig(R"({"joints": [{"name": "a"}], "balls": [[0, 0, 0, 1, 3]]})", "r.json", balls, rig);
  CHECK_THAT(st.message, Catch::Contains("balls[0]: joint 3 is out of range (1 joints)"));
  st = import_rig(R"({"joints": [{"name": "a"}], "balls": [[0, 0, 0, 1, 0], [1, 0, 0, 1]]})", "r.json", balls, rig);
  CHECK_THAT(st.message, Catch::Contains("balls[1]: no joint, while the balls before have one"));
  st = import_rig(R"({"balls": [[0, 0, 0, 1, 0]]})", "r.json", balls, rig);
  CHECK_THAT(st.message, Catch::Contains("no \"joints\" array"));
  st = import_rig(R"({"joints": [{"name": "a", "parent": 5}], "balls": [[0, 0, 0, 1, 0]]})", "r.json", balls, rig);
  CHECK_THAT(st.message, Catch::Contains("joints[0]: parent 5 is out of range"));
  st = import_rig(R"({"joints": [{"scale": [1, 2, 1]}], "balls": [[0, 0, 0, 1, 0]]})", "r.json", balls, rig);
  CHECK_THAT(st.message, Catch::Contains("non-uniformly"));
  CHECK(st.code == StatusCode::ParseError);
}

TEST_CASE("a CSV joint column makes a flat skeleton") {
  Balls balls;
  Rig rig;
  REQUIRE(import_rig("x,y,z,r,joint\n0,0,0,1,0\n1,0,0,1,2\n", "b.csv", balls, rig).ok());
  CHECK(balls.joints == std::vector<std::uint32_t>{0, 2});
  CHECK(rig.joints.size() == 3);
  const Status st = import_rig("x,y,z,r,joint\n0,0,0,1,-1\n", "b.csv", balls, rig);
  CHECK_THAT(st.message, Catch::Contains("b.csv:2") && Catch::Contains("joint index"));
}

TEST_CASE("animation sampling follows glTF: LINEAR slerps, STEP holds, CUBICSPLINE is Hermite, times clamp") {
  Rig rig;
  rig.nodes.resize(1);
  rig.roots = {0};
  Animation a;
  AnimationChannel rot;
  rot.node = 0;
  rot.property = AnimatedProperty::Rotation;
  rot.times = {0.0f, 1.0f};
  const float s = float(std::sqrt(0.5));
  rot.values = {0, 0, 0, 1, 0, 0, s, s};  // identity to 90 degrees about z
  AnimationChannel step;
  step.node = 0;
  step.property = AnimatedProperty::Translation;
  step.interpolation = Interpolation::Step;
  step.times = {0.0f, 0.5f};
  step.values = {0, 0, 0, 5, 0, 0};
  a.channels = {rot, step};
  rig.animations.push_back(a);
  std::vector<double> w;
  REQUIRE(pose_nodes(rig, 0, 0.5, w).ok());
  // Halfway: 45 degrees about z (slerp, not a normalised lerp of the matrices).
  CHECK(w[0] == Approx(std::cos(M_PI / 4)));
  CHECK(w[1] == Approx(std::sin(M_PI / 4)));
  CHECK(w[12] == 5.0);  // the STEP key at 0.5 is reached
  REQUIRE(pose_nodes(rig, 0, 0.49, w).ok());
  CHECK(w[12] == 0.0);  // held until then
  REQUIRE(pose_nodes(rig, 0, 7.0, w).ok());
  CHECK(w[0] == Approx(0.0).margin(1e-7));  // clamped to the last key
  // CUBICSPLINE: value v0 = 0, out-tangent 2, v1 = 1, in-tangent 0, keys 2 s apart:
  // p(u) = h10·td·b0 + h01·v1 with td = 2.
  AnimationChannel cubic;
  cubic.node = 0;
  cubic.property = AnimatedProperty::Scale;
  cubic.interpolation = Interpolation::CubicSpline;
  cubic.times = {0.0f, 2.0f};
  cubic.values = {0, 0, 0, 1, 1, 1, 2, 2, 2, /* key 1 */ 0, 0, 0, 2, 2, 2, 0, 0, 0};
  rig.animations[0].channels = {cubic};
  REQUIRE(pose_nodes(rig, 0, 1.0, w).ok());
  const double u = 0.5, h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u, h01 = -2 * u * u * u + 3 * u * u;
  CHECK(w[0] == Approx(h00 * 1 + h10 * 2 * 2 + h01 * 2));
  CHECK(animation_check_times(rig.animations[0], 3) == std::vector<double>{0, 0.5, 1, 1.5, 2});
}
