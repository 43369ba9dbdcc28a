// SPDX-License-Identifier: GPL-3.0-or-later
// Rigged ball proxies written directly as glTF (GLB) for the skinning tests: a two-bone limb
// made of a chain of balls bending to 90 degrees, a three-joint finger curling on cubic
// splines, and a humanoid of 21 joints with balls along every bone and a walk-like cycle.
// Each ball is a KHR_implicit_shapes sphere collider on a child node of its joint.
#pragma once

#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace ballmesh::test {

struct RigJoint {
  std::string name;
  int parent = -1;
  glm::dvec3 translation{0.0};
  glm::dquat rotation{1, 0, 0, 0};
  glm::dvec3 scale{1.0};
};

struct RigBall {
  int joint = 0;
  glm::dvec3 offset{0.0};  // in the joint's frame
  double radius = 0.1;
};

struct RigChannel {
  int joint = 0;
  std::string path;           // "translation", "rotation", "scale"
  std::string interpolation;  // "LINEAR", "STEP", "CUBICSPLINE"
  std::vector<float> times, values;
};

struct RigAnimation {
  std::string name;
  std::vector<RigChannel> channels;
};

struct TestRig {
  std::vector<RigJoint> joints;
  std::vector<RigBall> balls;
  std::vector<RigAnimation> animations;
  bool with_skin = true;  // false: animated nodes only (the importer makes the skin)
  int singular_inverse_bind = -1;  // a joint whose inverse bind matrix is written as zeros
};

// Two bones along +x (upper at the origin, lower at x = 1), balls of radius 0.15 every 0.1
// from x = 0 to 2; the lower bone turns about z from 0 to `degrees` in 1 s (LINEAR, keys at
// 0, 0.5 and 1 s). No skin: the animated nodes are the joints.
TestRig two_bone_limb(double degrees = 90.0);
// Three phalanges with tapering balls; each joint curls 35 degrees about z on a CUBICSPLINE
// with zero tangents, in 1 s. With a skin.
TestRig three_joint_finger();
// 21 joints (hips, spine, chest, neck, head, and per side shoulder, upper arm, forearm,
// hand, thigh, shin, foot, toe), balls every half radius along each bone, a 1 s walk-like
// cycle (legs and arms swinging, knees bending, LINEAR keys every 0.125 s; the hips bob on
// STEP keys). Joint scales carry Blender's rounding: (1, 0.9999998, 0.99999994).
TestRig humanoid();

// The rig as a GLB.
std::string rig_glb(const TestRig& rig);

// The order in which a glTF reader walking the scene meets the balls (depth first, a joint's
// balls before its child joints): rig.balls[order[i]] is the i-th ball imported.
std::vector<std::size_t> rig_ball_order(const TestRig& rig);

// The rig's balls in world space at the rest pose, x y z r per ball, in rig_ball_order.
std::vector<double> rig_rest_balls(const TestRig& rig);

}  // namespace ballmesh::test
