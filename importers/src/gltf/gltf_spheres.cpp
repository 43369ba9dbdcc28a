// SPDX-License-Identifier: GPL-3.0-or-later
// glTF collision spheres: nodes whose collider is a sphere shape, from KHR_implicit_shapes
// (referenced by KHR_physics_rigid_bodies colliders, "geometry": {"shape": i}, or the older
// "collider": {"shape": i}) or OMI_physics_shape (referenced by OMI_physics_body colliders).
// Node transforms are applied down the scene graph; a sphere under a non-uniform scale is an
// error (it would be an ellipsoid), not a silent approximation, except for the rounding that
// exporters leave on joint scales (kUniformScaleTolerance). With skins or animations the
// balls also get their rig: each hangs on its nearest joint ancestor.
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "common/parsers.h"
#include "common/text.h"
#include "gltf/gltf_data.h"

namespace ballmesh::importers::detail {
namespace {

struct Shape {
  std::string type;   // "sphere", "box", ...
  double radius = 0;  // spheres
};

std::vector<Shape> read_shapes(const tinygltf::Model& m, const char* extension, const std::string& name) {
  std::vector<Shape> out;
  const auto it = m.extensions.find(extension);
  if (it == m.extensions.end()) return out;
  const tinygltf::Value& shapes = it->second.Get("shapes");
  if (!shapes.IsArray())
    throw ParseFailure{name + ": " + extension + ": expected a \"shapes\" array"};
  for (std::size_t i = 0; i < shapes.ArrayLen(); ++i) {
    const tinygltf::Value& s = shapes.Get(int(i));
    const std::string where = name + ": " + extension + ".shapes[" + std::to_string(i) + "]: ";
    if (!s.IsObject() || !s.Get("type").IsString()) throw ParseFailure{where + "expected an object with a \"type\""};
    Shape shape;
    shape.type = s.Get("type").Get<std::string>();
    if (shape.type == "sphere") {
      shape.radius = 0.5;  // the schema's default
      const tinygltf::Value& sphere = s.Get("sphere");
      if (sphere.IsObject() && sphere.Has("radius")) {
        if (!sphere.Get("radius").IsNumber()) throw ParseFailure{where + "sphere.radius must be a number"};
        shape.radius = sphere.Get("radius").GetNumberAsDouble();
      }
      if (!std::isfinite(shape.radius) || !(shape.radius > 0))
        throw ParseFailure{where + "expected a finite sphere radius > 0"};
    }
    out.push_back(shape);
  }
  return out;
}

// The shape index a node's collider refers to, or -1 when the node has no collider. A
// collider whose "shape" is not an index (a real number, a negative one, a string) is an
// error, not a collider left out.
int collider_shape(const tinygltf::Node& node, const char* body_extension, const std::string& where) {
  const auto it = node.extensions.find(body_extension);
  if (it == node.extensions.end()) return -1;
  const tinygltf::Value& collider = it->second.Get("collider");
  if (!collider.IsObject()) return -1;
  const tinygltf::Value& geometry = collider.Get("geometry");
  const tinygltf::Value& shape = geometry.IsObject() && geometry.Has("shape") ? geometry.Get("shape") : collider.Get("shape");
  if (shape.Type() == tinygltf::NULL_TYPE) return -1;
  // Only integers name a shape: tinygltf's GetNumberAsInt converts a real number with a
  // cast, undefined past int's range (found by the gltf fuzz target with 2.2e34).
  if (!shape.IsInt() || shape.GetNumberAsInt() < 0)
    throw ParseFailure{where + body_extension + " collider: expected a shape index (an integer >= 0)"};
  return shape.GetNumberAsInt();
}

std::string node_label(const Rig& rig, std::size_t i) {
  const std::string& n = rig.nodes[i].name;
  return "node " + std::to_string(i) + (n.empty() ? "" : " ('" + n + "')");
}

// The joints balls can hang on: every skin's joints; with no skin, the animated nodes and
// their ancestors (the bones that carry them: a limb's upper bone, still while the lower
// one bends, is a joint too).
std::vector<std::uint8_t> joint_candidates(const Rig& rig) {
  std::vector<std::uint8_t> is_joint(rig.nodes.size(), 0);
  bool any = false;
  for (const Skin& skin : rig.skins)
    for (const std::uint32_t j : skin.joints) is_joint[j] = 1, any = true;
  if (!any)
    for (const Animation& a : rig.animations)
      for (const AnimationChannel& c : a.channels)
        for (std::int64_t p = c.node; p >= 0 && !is_joint[std::size_t(p)]; p = rig.nodes[std::size_t(p)].parent)
          is_joint[std::size_t(p)] = 1;
  return is_joint;
}

// Which joints the rig's skin lists: a file skin holding every joint a ball hangs on, else
// those joints and their joint ancestors in node order.
void choose_joints(const std::vector<std::uint32_t>& ball_joint_nodes, const std::vector<std::uint8_t>& is_joint,
                   Rig& rig) {
  for (std::size_t s = 0; s < rig.skins.size(); ++s) {
    const auto& joints = rig.skins[s].joints;
    const bool holds_all = std::all_of(ball_joint_nodes.begin(), ball_joint_nodes.end(), [&](std::uint32_t n) {
      return std::find(joints.begin(), joints.end(), n) != joints.end();
    });
    if (holds_all) {
      rig.joints = joints;
      rig.skin = std::int32_t(s);
      return;
    }
  }
  std::vector<std::uint8_t> keep(rig.nodes.size(), 0);
  for (const std::uint32_t n : ball_joint_nodes)
    for (std::int64_t p = n; p >= 0; p = rig.nodes[std::size_t(p)].parent)
      if (is_joint[std::size_t(p)]) keep[std::size_t(p)] = 1;
  rig.joints.clear();
  for (std::size_t i = 0; i < keep.size(); ++i)
    if (keep[i]) rig.joints.push_back(std::uint32_t(i));
  rig.skin = -1;
}

}  // namespace

void parse_gltf_spheres(const Source& src, Balls& out, ImportReport& report) {
  Rig* rig_out = src.rig;
  tinygltf::Model model;
  load_gltf_model(src.bytes, src.name, model);
  const std::vector<Shape> khr = read_shapes(model, "KHR_implicit_shapes", src.name);
  const std::vector<Shape> omi = read_shapes(model, "OMI_physics_shape", src.name);
  Rig rig;
  read_rig_structure(model, src.name, rig);
  std::vector<double> rest;
  if (Status st = pose_nodes(rig, -1, 0.0, rest); !st.ok()) throw ParseFailure{src.name + ": " + st.message};
  const std::vector<std::uint8_t> is_joint = joint_candidates(rig);

  // Colliders in scene order (depth first, children in order), as the balls' order.
  Skips skips;
  std::vector<std::uint32_t> collider_nodes;
  std::vector<double> collider_radius;
  auto visit = [&](auto&& self, std::uint32_t index) -> void {
    const tinygltf::Node& node = model.nodes[index];
    const std::string where = src.name + ": " + node_label(rig, index) + ": ";
    for (const auto& [ext, shapes] : {std::pair<const char*, const std::vector<Shape>*>{"KHR_physics_rigid_bodies", &khr},
                                      {"OMI_physics_body", &omi}}) {
      const int s = collider_shape(node, ext, where);
      if (s < 0) continue;
      if (std::size_t(s) >= shapes->size())
        throw ParseFailure{where + "collider shape " + std::to_string(s) + " is not defined"};
      const Shape& shape = (*shapes)[std::size_t(s)];
      if (shape.type != "sphere") {
        skips.add(shape.type + " collider");
        continue;
      }
      collider_nodes.push_back(index);
      collider_radius.push_back(shape.radius);
    }
    for (const std::uint32_t child : rig.nodes[index].children) self(self, child);
  };
  for (const std::uint32_t r : rig.roots) visit(visit, r);
  if (collider_nodes.empty())
    throw ParseFailure{src.name + ": no sphere colliders (KHR_implicit_shapes or OMI_physics_shape) in the scene"};

  // Each ball's joint: its nearest joint ancestor (itself included).
  std::vector<std::int64_t> ball_joint_node(collider_nodes.size(), -1);
  std::size_t with_joint = 0;
  for (std::size_t b = 0; b < collider_nodes.size(); ++b) {
    for (std::int64_t p = collider_nodes[b]; p >= 0; p = rig.nodes[std::size_t(p)].parent)
      if (is_joint[std::size_t(p)]) {
        ball_joint_node[b] = p;
        break;
      }
    with_joint += ball_joint_node[b] >= 0;
  }
  if (with_joint && with_joint < collider_nodes.size()) {
    const std::size_t b = std::size_t(std::find(ball_joint_node.begin(), ball_joint_node.end(), -1) - ball_joint_node.begin());
    const std::size_t other = std::size_t(std::find_if(ball_joint_node.begin(), ball_joint_node.end(),
                                                       [](std::int64_t j) { return j >= 0; }) - ball_joint_node.begin());
    throw ParseFailure{src.name + ": " + node_label(rig, collider_nodes[b]) +
                       ": a sphere collider under no joint, while others hang on joints (" +
                       node_label(rig, collider_nodes[other]) + " on " + node_label(rig, std::size_t(ball_joint_node[other])) +
                       "): parent it to a joint, or remove the skin and animations for a static mesh"};
  }

  for (std::size_t b = 0; b < collider_nodes.size(); ++b) {
    const std::uint32_t index = collider_nodes[b];
    const std::string where = src.name + ": " + node_label(rig, index) + ": ";
    const glm::dmat4 world = to_mat4(&rest[16 * std::size_t(index)]);
    double s[3];
    axis_scales(world, s);
    const double big = std::max({s[0], s[1], s[2]}), small = std::min({s[0], s[1], s[2]});
    if (!(small > 0) || big - small > kUniformScaleTolerance * big) {
      // Name the ancestor that brings the non-uniform scale in.
      std::string culprit;
      for (std::int64_t p = index; p >= 0; p = rig.nodes[std::size_t(p)].parent) {
        const RigNode& n = rig.nodes[std::size_t(p)];
        const double hi = std::max({n.scale[0], n.scale[1], n.scale[2]}), lo = std::min({n.scale[0], n.scale[1], n.scale[2]});
        if (!n.has_matrix && hi - lo > kUniformScaleTolerance * hi) {
          culprit = " (" + std::string(is_joint[std::size_t(p)] ? "joint " : "") + node_label(rig, std::size_t(p)) +
                    " scales by " + std::to_string(n.scale[0]) + ", " + std::to_string(n.scale[1]) + ", " +
                    std::to_string(n.scale[2]) + ")";
          break;
        }
      }
      throw ParseFailure{where + "a sphere collider under a non-uniform scale (" + std::to_string(s[0]) + ", " +
                         std::to_string(s[1]) + ", " + std::to_string(s[2]) + ") would be an ellipsoid" + culprit +
                         "; scales within a relative 1e-4 are taken as rounding"};
    }
    const double ball[4] = {world[3][0], world[3][1], world[3][2], collider_radius[b] * mean_scale(s)};
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(ball[k])) throw ParseFailure{where + "the collider's transform is not finite"};
    out.xyzr.insert(out.xyzr.end(), ball, ball + 4);
  }
  skips.write(report);
  if (!rig_out || !with_joint) return;

  std::vector<std::uint32_t> used;
  for (const std::int64_t j : ball_joint_node) used.push_back(std::uint32_t(j));
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  choose_joints(used, is_joint, rig);
  out.joints.resize(collider_nodes.size());
  for (std::size_t b = 0; b < collider_nodes.size(); ++b) {
    out.joints[b] = std::uint32_t(std::find(rig.joints.begin(), rig.joints.end(), std::uint32_t(ball_joint_node[b])) -
                                  rig.joints.begin());
    rig.ball_nodes.push_back(collider_nodes[b]);
    rig.ball_local.insert(rig.ball_local.end(), {0.0, 0.0, 0.0, collider_radius[b]});
  }
  if (rig.skin < 0 && !rig.skins.empty())
    report.notes.push_back("the balls hang on joints of several skins: one skin is made of them");
  *rig_out = std::move(rig);
}

}  // namespace ballmesh::importers::detail
