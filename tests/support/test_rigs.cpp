// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_rigs.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>
#include <nlohmann/json.hpp>

namespace ballmesh::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

glm::dquat about(const glm::dvec3& axis, double degrees) { return glm::angleAxis(degrees * kPi / 180.0, glm::normalize(axis)); }

void push_quat(std::vector<float>& v, const glm::dquat& q) {
  v.insert(v.end(), {float(q.x), float(q.y), float(q.z), float(q.w)});
}

glm::dmat4 local(const RigJoint& j) {
  return glm::scale(glm::translate(glm::dmat4(1.0), j.translation) * glm::mat4_cast(j.rotation), j.scale);
}

std::vector<glm::dmat4> rest_world(const TestRig& rig) {
  std::vector<glm::dmat4> w(rig.joints.size());
  for (std::size_t i = 0; i < rig.joints.size(); ++i)  // parents come first in these rigs
    w[i] = (rig.joints[i].parent >= 0 ? w[std::size_t(rig.joints[i].parent)] : glm::dmat4(1.0)) * local(rig.joints[i]);
  return w;
}

// A joint at `at` (in its parent's frame), and balls along the bone to the child at `to`,
// tapering from r0 to r1, every half radius.
int bone(TestRig& rig, const std::string& name, int parent, glm::dvec3 at, glm::dvec3 to, double r0, double r1) {
  RigJoint j;
  j.name = name;
  j.parent = parent;
  j.translation = at;
  rig.joints.push_back(j);
  const int index = int(rig.joints.size() - 1);
  const double length = glm::length(to);
  double s = 0;
  while (s < length) {
    const double u = length > 0 ? s / length : 0;
    const double r = r0 + (r1 - r0) * u;
    rig.balls.push_back({index, to * u, r});
    s += 0.5 * r;
  }
  return index;
}

RigChannel swing(int joint, const glm::dvec3& axis, const std::vector<double>& degrees, double period) {
  RigChannel c;
  c.joint = joint;
  c.path = "rotation";
  c.interpolation = "LINEAR";
  for (std::size_t k = 0; k < degrees.size(); ++k) {
    c.times.push_back(float(period * double(k) / double(degrees.size() - 1)));
    push_quat(c.values, about(axis, degrees[k]));
  }
  return c;
}

void put_u32(std::string& b, std::uint32_t v) { b.append(reinterpret_cast<const char*>(&v), 4); }

}  // namespace

TestRig two_bone_limb(double degrees) {
  TestRig rig;
  rig.with_skin = false;
  rig.joints.push_back({"upper", -1, glm::dvec3(0.0), glm::dquat(1, 0, 0, 0), glm::dvec3(1.0)});
  rig.joints.push_back({"lower", 0, glm::dvec3(1, 0, 0), glm::dquat(1, 0, 0, 0), glm::dvec3(1.0)});
  for (int k = 0; k <= 20; ++k) {
    const double x = 0.1 * k;
    if (x < 1 - 1e-9) rig.balls.push_back({0, glm::dvec3(x, 0, 0), 0.15});
    else rig.balls.push_back({1, glm::dvec3(x - 1, 0, 0), 0.15});
  }
  RigAnimation bend{"bend", {}};
  RigChannel c;
  c.joint = 1;
  c.path = "rotation";
  c.interpolation = "LINEAR";
  c.times = {0.0f, 0.5f, 1.0f};
  push_quat(c.values, about({0, 0, 1}, 0));
  push_quat(c.values, about({0, 0, 1}, 0.5 * degrees));
  push_quat(c.values, about({0, 0, 1}, degrees));
  bend.channels.push_back(c);
  rig.animations.push_back(bend);
  return rig;
}

TestRig three_joint_finger() {
  TestRig rig;
  const int a = bone(rig, "proximal", -1, glm::dvec3(0.0), glm::dvec3(0.5, 0, 0), 0.12, 0.105);
  const int b = bone(rig, "middle", a, glm::dvec3(0.5, 0, 0), glm::dvec3(0.35, 0, 0), 0.105, 0.095);
  const int c = bone(rig, "distal", b, glm::dvec3(0.35, 0, 0), glm::dvec3(0.25, 0, 0), 0.095, 0.08);
  RigAnimation curl{"curl", {}};
  for (const int j : {a, b, c}) {
    RigChannel ch;
    ch.joint = j;
    ch.path = "rotation";
    ch.interpolation = "CUBICSPLINE";
    ch.times = {0.0f, 1.0f};
    for (const double deg : {0.0, 35.0}) {
      ch.values.insert(ch.values.end(), {0, 0, 0, 0});  // in-tangent
      push_quat(ch.values, about({0, 0, -1}, deg));
      ch.values.insert(ch.values.end(), {0, 0, 0, 0});  // out-tangent
    }
    curl.channels.push_back(ch);
  }
  rig.animations.push_back(curl);
  return rig;
}

TestRig humanoid() {
  TestRig rig;
  const int hips = bone(rig, "hips", -1, glm::dvec3(0, 1.0, 0), glm::dvec3(0, 0.15, 0), 0.13, 0.12);
  const int spine = bone(rig, "spine", hips, glm::dvec3(0, 0.15, 0), glm::dvec3(0, 0.2, 0), 0.12, 0.13);
  const int chest = bone(rig, "chest", spine, glm::dvec3(0, 0.2, 0), glm::dvec3(0, 0.2, 0), 0.14, 0.12);
  const int neck = bone(rig, "neck", chest, glm::dvec3(0, 0.2, 0), glm::dvec3(0, 0.1, 0), 0.05, 0.05);
  bone(rig, "head", neck, glm::dvec3(0, 0.1, 0), glm::dvec3(0, 0.12, 0), 0.1, 0.09);
  int arm[2], fore[2], thigh[2], shin[2];
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? 1.0 : -1.0;
    const std::string s = side == 0 ? ".L" : ".R";
    const int shoulder = bone(rig, "shoulder" + s, chest, glm::dvec3(0.05 * x, 0.15, 0), glm::dvec3(0.2 * x, 0, 0), 0.06, 0.06);
    arm[side] = bone(rig, "upper_arm" + s, shoulder, glm::dvec3(0.2 * x, 0, 0), glm::dvec3(0, -0.28, 0), 0.055, 0.045);
    fore[side] = bone(rig, "forearm" + s, arm[side], glm::dvec3(0, -0.28, 0), glm::dvec3(0, -0.25, 0), 0.045, 0.035);
    bone(rig, "hand" + s, fore[side], glm::dvec3(0, -0.25, 0), glm::dvec3(0, -0.08, 0), 0.04, 0.035);
    thigh[side] = bone(rig, "thigh" + s, hips, glm::dvec3(0.09 * x, 0, 0), glm::dvec3(0, -0.45, 0), 0.08, 0.06);
    shin[side] = bone(rig, "shin" + s, thigh[side], glm::dvec3(0, -0.45, 0), glm::dvec3(0, -0.45, 0), 0.06, 0.045);
    const int foot = bone(rig, "foot" + s, shin[side], glm::dvec3(0, -0.45, 0), glm::dvec3(0, -0.04, 0.12), 0.045, 0.04);
    bone(rig, "toe" + s, foot, glm::dvec3(0, -0.04, 0.12), glm::dvec3(0, 0, 0.06), 0.035, 0.03);
  }
  // Blender's exporter leaves such scales on joints.
  for (RigJoint& j : rig.joints) j.scale = glm::dvec3(1.0, 0.9999998, 0.99999994);
  RigAnimation walk{"walk", {}};
  const std::vector<double> leg = {25, 12, 0, -12, -25, -12, 0, 12, 25};
  std::vector<double> other(leg.rbegin(), leg.rend());
  walk.channels.push_back(swing(thigh[0], {1, 0, 0}, leg, 1.0));
  walk.channels.push_back(swing(thigh[1], {1, 0, 0}, other, 1.0));
  const std::vector<double> knee = {-5, -20, -45, -30, -5, -5, -5, -5, -5};
  const std::vector<double> knee2 = {-5, -5, -5, -5, -5, -20, -45, -30, -5};
  walk.channels.push_back(swing(shin[0], {1, 0, 0}, knee, 1.0));
  walk.channels.push_back(swing(shin[1], {1, 0, 0}, knee2, 1.0));
  walk.channels.push_back(swing(arm[0], {1, 0, 0}, other, 1.0));
  walk.channels.push_back(swing(arm[1], {1, 0, 0}, leg, 1.0));
  walk.channels.push_back(swing(fore[0], {1, 0, 0}, {-15, -25, -35, -25, -15, -25, -35, -25, -15}, 1.0));
  walk.channels.push_back(swing(fore[1], {1, 0, 0}, {-35, -25, -15, -25, -35, -25, -15, -25, -35}, 1.0));
  RigChannel bob;
  bob.joint = hips;
  bob.path = "translation";
  bob.interpolation = "STEP";
  bob.times = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f};
  for (const double y : {1.0, 1.02, 1.0, 1.02, 1.0}) bob.values.insert(bob.values.end(), {0.0f, float(y), 0.0f});
  walk.channels.push_back(bob);
  rig.animations.push_back(walk);
  return rig;
}

std::vector<std::size_t> rig_ball_order(const TestRig& rig) {
  std::vector<std::size_t> order;
  auto visit = [&](auto&& self, int joint) -> void {
    for (std::size_t b = 0; b < rig.balls.size(); ++b)
      if (rig.balls[b].joint == joint) order.push_back(b);
    for (std::size_t j = 0; j < rig.joints.size(); ++j)
      if (rig.joints[j].parent == joint) self(self, int(j));
  };
  for (std::size_t j = 0; j < rig.joints.size(); ++j)
    if (rig.joints[j].parent < 0) visit(visit, int(j));
  return order;
}

std::vector<double> rig_rest_balls(const TestRig& rig) {
  const std::vector<glm::dmat4> w = rest_world(rig);
  std::vector<double> out;
  for (const std::size_t i : rig_ball_order(rig)) {
    const RigBall& b = rig.balls[i];
    const glm::dvec4 c = w[std::size_t(b.joint)] * glm::dvec4(b.offset, 1.0);
    out.insert(out.end(), {c.x, c.y, c.z, b.radius});
  }
  return out;
}

std::string rig_glb(const TestRig& rig) {
  using nlohmann::json;
  std::string bin;
  json accessors = json::array(), views = json::array();
  auto add = [&](const std::vector<float>& v, const char* type, bool minmax) {
    while (bin.size() % 4) bin.push_back('\0');
    views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", v.size() * 4}});
    bin.append(reinterpret_cast<const char*>(v.data()), v.size() * 4);
    const std::size_t comps = std::string(type) == "SCALAR" ? 1 : std::string(type) == "VEC3" ? 3 : std::string(type) == "VEC4" ? 4 : 16;
    json a = {{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", v.size() / comps}, {"type", type}};
    if (minmax) a["min"] = {v.front()}, a["max"] = {v.back()};
    accessors.push_back(a);
    return accessors.size() - 1;
  };
  json nodes = json::array(), roots = json::array();
  std::vector<json> children(rig.joints.size(), json::array());
  for (std::size_t i = 0; i < rig.joints.size(); ++i) {
    const RigJoint& j = rig.joints[i];
    json n = {{"name", j.name}};
    if (j.translation != glm::dvec3(0.0)) n["translation"] = {j.translation.x, j.translation.y, j.translation.z};
    if (j.rotation != glm::dquat(1, 0, 0, 0)) n["rotation"] = {j.rotation.x, j.rotation.y, j.rotation.z, j.rotation.w};
    if (j.scale != glm::dvec3(1.0)) n["scale"] = {j.scale.x, j.scale.y, j.scale.z};
    nodes.push_back(n);
    if (j.parent < 0) roots.push_back(i);
  }
  json shapes = json::array();
  for (const std::size_t b : rig_ball_order(rig)) {
    const RigBall& ball = rig.balls[b];
    shapes.push_back({{"type", "sphere"}, {"sphere", {{"radius", ball.radius}}}});
    json n = {{"name", rig.joints[std::size_t(ball.joint)].name + "-ball" + std::to_string(b)},
              {"extensions", {{"KHR_physics_rigid_bodies", {{"collider", {{"geometry", {{"shape", shapes.size() - 1}}}}}}}}}};
    if (ball.offset != glm::dvec3(0.0)) n["translation"] = {ball.offset.x, ball.offset.y, ball.offset.z};
    nodes.push_back(n);
    children[std::size_t(ball.joint)].push_back(nodes.size() - 1);
  }
  // A joint's balls first, then its child joints: the order rig_ball_order gives.
  for (std::size_t i = 0; i < rig.joints.size(); ++i)
    if (rig.joints[i].parent >= 0) children[std::size_t(rig.joints[i].parent)].push_back(i);
  for (std::size_t i = 0; i < rig.joints.size(); ++i)
    if (!children[i].empty()) nodes[i]["children"] = children[i];
  json doc = {{"asset", {{"version", "2.0"}, {"generator", "ballmesh tests: test_rigs.cpp"}}},
              {"scene", 0},
              {"scenes", {{{"nodes", roots}}}},
              {"extensionsUsed", {"KHR_implicit_shapes", "KHR_physics_rigid_bodies"}},
              {"extensions", {{"KHR_implicit_shapes", {{"shapes", shapes}}}}}};
  if (rig.with_skin) {
    const std::vector<glm::dmat4> w = rest_world(rig);
    std::vector<float> ibm;
    json joints = json::array();
    for (std::size_t i = 0; i < w.size(); ++i) {
      const glm::dmat4 inv = glm::inverse(w[i]);
      const double* p = glm::value_ptr(inv);
      for (int e = 0; e < 16; ++e) ibm.push_back(float(p[e]));
      ibm[16 * i + 3] = ibm[16 * i + 7] = ibm[16 * i + 11] = 0.0f;
      ibm[16 * i + 15] = 1.0f;
      if (int(i) == rig.singular_inverse_bind) std::fill(ibm.end() - 16, ibm.end(), 0.0f);
      joints.push_back(i);
    }
    doc["skins"] = {{{"name", "armature"}, {"joints", joints}, {"inverseBindMatrices", add(ibm, "MAT4", false)}}};
  }
  json animations = json::array();
  for (const RigAnimation& a : rig.animations) {
    json samplers = json::array(), channels = json::array();
    for (const RigChannel& c : a.channels) {
      const std::size_t in = add(c.times, "SCALAR", true);
      const std::size_t out = add(c.values, c.path == "rotation" ? "VEC4" : "VEC3", false);
      samplers.push_back({{"input", in}, {"output", out}, {"interpolation", c.interpolation}});
      channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", c.joint}, {"path", c.path}}}});
    }
    animations.push_back({{"name", a.name}, {"samplers", samplers}, {"channels", channels}});
  }
  if (!animations.empty()) doc["animations"] = animations;
  doc["nodes"] = nodes;
  while (bin.size() % 4) bin.push_back('\0');
  if (!bin.empty()) {
    doc["accessors"] = accessors;
    doc["bufferViews"] = views;
    doc["buffers"] = {{{"byteLength", bin.size()}}};
  }
  std::string text = doc.dump();
  while (text.size() % 4) text.push_back(' ');
  std::string glb("glTF", 4);
  put_u32(glb, 2);
  put_u32(glb, std::uint32_t(12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size())));
  put_u32(glb, std::uint32_t(text.size()));
  put_u32(glb, 0x4E4F534Au);
  glb += text;
  if (!bin.empty()) {
    put_u32(glb, std::uint32_t(bin.size()));
    put_u32(glb, 0x004E4942u);
    glb += bin;
  }
  return glb;
}

}  // namespace ballmesh::test
