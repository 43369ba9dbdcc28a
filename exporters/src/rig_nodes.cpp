// SPDX-License-Identifier: GPL-3.0-or-later
#include "rig_nodes.h"

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

namespace ballmesh::exporters::detail {
namespace {

tinygltf::Node copy_node(const importers::RigNode& n, std::size_t index) {
  tinygltf::Node out;
  out.name = n.name;
  for (const std::uint32_t c : n.children) out.children.push_back(int(c));
  if (n.has_matrix) {
    out.matrix.assign(n.matrix, n.matrix + 16);
  } else {
    if (n.translation[0] != 0 || n.translation[1] != 0 || n.translation[2] != 0)
      out.translation.assign(n.translation, n.translation + 3);
    if (n.rotation[0] != 0 || n.rotation[1] != 0 || n.rotation[2] != 0 || n.rotation[3] != 1)
      out.rotation.assign(n.rotation, n.rotation + 4);
    if (n.scale[0] != 1 || n.scale[1] != 1 || n.scale[2] != 1) out.scale.assign(n.scale, n.scale + 3);
  }
  // tinygltf writes a node with no member as null, which is not a node.
  if (out.name.empty() && out.children.empty() && out.matrix.empty() && out.translation.empty() &&
      out.rotation.empty() && out.scale.empty())
    out.name = "node " + std::to_string(index);
  return out;
}

int add_matrices(tinygltf::Model& model, BufferBuilder& buf, const std::vector<float>& m) {
  const int view = buf.add_view(m.data(), m.size() * 4, 0, 0);
  return add_accessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, m.size() / 16, false);
}

void add_animations(tinygltf::Model& model, BufferBuilder& buf, const importers::Rig& rig) {
  std::map<std::vector<float>, int> time_accessors;  // channels with the same keys share them
  for (const importers::Animation& a : rig.animations) {
    tinygltf::Animation out;
    out.name = a.name;
    for (const importers::AnimationChannel& c : a.channels) {
      auto [it, added] = time_accessors.emplace(c.times, -1);
      if (added) {
        const int view = buf.add_view(c.times.data(), c.times.size() * 4, 0, 0);
        it->second = add_accessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, c.times.size(),
                                  false, {double(c.times.front())}, {double(c.times.back())});
      }
      const bool rotation = c.property == importers::AnimatedProperty::Rotation;
      const int view = buf.add_view(c.values.data(), c.values.size() * 4, 0, 0);
      const int values = add_accessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                      rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3,
                                      c.values.size() / (rotation ? 4 : 3), false);
      tinygltf::AnimationSampler sampler;
      sampler.input = it->second;
      sampler.output = values;
      sampler.interpolation = c.interpolation == importers::Interpolation::Step          ? "STEP"
                              : c.interpolation == importers::Interpolation::CubicSpline ? "CUBICSPLINE"
                                                                                          : "LINEAR";
      out.samplers.push_back(sampler);
      tinygltf::AnimationChannel channel;
      channel.sampler = int(out.samplers.size() - 1);
      channel.target_node = int(c.node);
      channel.target_path = c.property == importers::AnimatedProperty::Translation ? "translation"
                            : rotation                                              ? "rotation"
                                                                                    : "scale";
      out.channels.push_back(channel);
    }
    if (!out.channels.empty()) model.animations.push_back(out);
  }
}

void add_colliders(tinygltf::Model& model, const importers::Rig& rig) {
  tinygltf::Value::Array shapes;
  std::vector<std::uint8_t> has_collider(model.nodes.size(), 0);
  for (std::size_t i = 0; i < rig.ball_nodes.size(); ++i) {
    const double* l = &rig.ball_local[4 * i];
    tinygltf::Value::Object sphere, shape;
    sphere["radius"] = tinygltf::Value(l[3]);
    shape["type"] = tinygltf::Value(std::string("sphere"));
    shape["sphere"] = tinygltf::Value(sphere);
    shapes.push_back(tinygltf::Value(shape));
    tinygltf::Value::Object geometry, collider, body;
    geometry["shape"] = tinygltf::Value(int(shapes.size() - 1));
    collider["geometry"] = tinygltf::Value(geometry);
    body["collider"] = tinygltf::Value(collider);
    std::size_t node = rig.ball_nodes[i];
    if (l[0] != 0 || l[1] != 0 || l[2] != 0 || has_collider[node]) {
      tinygltf::Node child;
      child.name = "ball " + std::to_string(i);
      if (l[0] != 0 || l[1] != 0 || l[2] != 0) child.translation = {l[0], l[1], l[2]};
      model.nodes.push_back(child);
      model.nodes[node].children.push_back(int(model.nodes.size() - 1));
      has_collider.push_back(0);
      node = model.nodes.size() - 1;
    }
    has_collider[node] = 1;
    model.nodes[node].extensions["KHR_physics_rigid_bodies"] = tinygltf::Value(body);
  }
  tinygltf::Value::Object ext;
  ext["shapes"] = tinygltf::Value(shapes);
  model.extensions["KHR_implicit_shapes"] = tinygltf::Value(ext);
  model.extensionsUsed.push_back("KHR_implicit_shapes");
  model.extensionsUsed.push_back("KHR_physics_rigid_bodies");
}

}  // namespace

int add_rig(tinygltf::Model& model, BufferBuilder& buf, const importers::Rig& rig, const double origin[3], double scale,
            bool keep_colliders) {
  for (std::size_t i = 0; i < rig.nodes.size(); ++i) model.nodes.push_back(copy_node(rig.nodes[i], i));
  for (const importers::Skin& s : rig.skins) {
    tinygltf::Skin skin;
    skin.name = s.name;
    skin.skeleton = s.skeleton;
    for (const std::uint32_t j : s.joints) skin.joints.push_back(int(j));
    const std::vector<float> m(s.inverse_bind_matrices.begin(), s.inverse_bind_matrices.end());
    if (!m.empty()) skin.inverseBindMatrices = add_matrices(model, buf, m);
    model.skins.push_back(skin);
  }
  // The mesh's skin: its positions are stored as (world - origin) / scale at the rest pose.
  std::vector<double> rest;
  if (Status st = importers::pose_nodes(rig, -1, 0.0, rest); !st.ok()) throw std::runtime_error(st.message);
  const glm::dmat4 stored_to_world =
      glm::scale(glm::translate(glm::dmat4(1.0), glm::dvec3(origin[0], origin[1], origin[2])), glm::dvec3(scale));
  std::vector<float> ibm(16 * rig.joints.size());
  tinygltf::Skin skin;
  skin.name = "ballmesh";
  for (std::size_t k = 0; k < rig.joints.size(); ++k) {
    const glm::dmat4 m = glm::inverse(glm::make_mat4(&rest[16 * std::size_t(rig.joints[k])])) * stored_to_world;
    const double* p = glm::value_ptr(m);
    for (int e = 0; e < 16; ++e) ibm[16 * k + std::size_t(e)] = float(p[e]);
    // The last row is exactly (0, 0, 0, 1), as the specification requires.
    ibm[16 * k + 3] = ibm[16 * k + 7] = ibm[16 * k + 11] = 0.0f;
    ibm[16 * k + 15] = 1.0f;
    skin.joints.push_back(int(rig.joints[k]));
  }
  skin.inverseBindMatrices = add_matrices(model, buf, ibm);
  if (rig.skin >= 0) skin.skeleton = rig.skins[std::size_t(rig.skin)].skeleton;
  model.skins.push_back(skin);
  add_animations(model, buf, rig);
  if (keep_colliders) add_colliders(model, rig);

  tinygltf::Node node;
  node.name = "ballmesh";
  node.mesh = 0;
  node.skin = int(model.skins.size() - 1);
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.name = "ballmesh";
  for (const std::uint32_t r : rig.roots) scene.nodes.push_back(int(r));
  scene.nodes.push_back(int(model.nodes.size() - 1));
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  return int(model.nodes.size() - 1);
}

}  // namespace ballmesh::exporters::detail
