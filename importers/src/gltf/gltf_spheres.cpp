// SPDX-License-Identifier: GPL-3.0-or-later
// glTF collision spheres: nodes whose collider is a sphere shape, from KHR_implicit_shapes
// (referenced by KHR_physics_rigid_bodies colliders, "geometry": {"shape": i}, or the older
// "collider": {"shape": i}) or OMI_physics_shape (referenced by OMI_physics_body colliders).
// Node transforms are applied down the scene graph; a sphere under a non-uniform scale is an
// error (it would be an ellipsoid), not a silent approximation.
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#include "common/parsers.h"
#include "common/text.h"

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

// The shape index a node's collider refers to, or -1.
int collider_shape(const tinygltf::Node& node, const char* body_extension) {
  const auto it = node.extensions.find(body_extension);
  if (it == node.extensions.end()) return -1;
  const tinygltf::Value& collider = it->second.Get("collider");
  if (!collider.IsObject()) return -1;
  const tinygltf::Value& geometry = collider.Get("geometry");
  if (geometry.IsObject() && geometry.Get("shape").IsNumber()) return geometry.Get("shape").GetNumberAsInt();
  if (collider.Get("shape").IsNumber()) return collider.Get("shape").GetNumberAsInt();
  return -1;
}

glm::dmat4 local_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) return glm::make_mat4(n.matrix.data());  // column-major, as glTF
  glm::dmat4 m(1.0);
  if (n.translation.size() == 3) m = glm::translate(m, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4)
    m *= glm::mat4_cast(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
  if (n.scale.size() == 3) m = glm::scale(m, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
  return m;
}

}  // namespace

void parse_gltf_spheres(const Source& src, Balls& out, ImportReport& report) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const auto slash = src.name.find_last_of('/');
  const std::string base = slash == std::string::npos ? "." : src.name.substr(0, slash);
  const auto* bytes = reinterpret_cast<const unsigned char*>(src.bytes.data());
  const bool glb = src.bytes.size() >= 4 && src.bytes.substr(0, 4) == "glTF";
  const bool ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes, unsigned(src.bytes.size()), base)
                      : loader.LoadASCIIFromString(&model, &err, &warn, src.bytes.data(),
                                                   unsigned(src.bytes.size()), base);
  if (!ok) throw ParseFailure{src.name + ": not a readable glTF file: " + err};
  const std::vector<Shape> khr = read_shapes(model, "KHR_implicit_shapes", src.name);
  const std::vector<Shape> omi = read_shapes(model, "OMI_physics_shape", src.name);

  Skips skips;
  std::vector<std::uint8_t> visiting(model.nodes.size(), 0);
  std::size_t visited = 0;
  auto visit = [&](auto&& self, int index, const glm::dmat4& parent) -> void {
    if (index < 0 || std::size_t(index) >= model.nodes.size())
      throw ParseFailure{src.name + ": a node index out of range (" + std::to_string(index) + ")"};
    if (visiting[std::size_t(index)])
      throw ParseFailure{src.name + ": node " + std::to_string(index) + " is its own ancestor"};
    if (++visited > 4 * model.nodes.size() + 16)
      throw ParseFailure{src.name + ": the node hierarchy is not a tree"};
    visiting[std::size_t(index)] = 1;
    const tinygltf::Node& node = model.nodes[std::size_t(index)];
    const glm::dmat4 world = parent * local_matrix(node);
    const std::string where = src.name + ": node " + std::to_string(index) +
                              (node.name.empty() ? "" : " ('" + node.name + "')") + ": ";
    for (const auto& [ext, shapes] : {std::pair<const char*, const std::vector<Shape>*>{"KHR_physics_rigid_bodies", &khr},
                                      {"OMI_physics_body", &omi}}) {
      const int s = collider_shape(node, ext);
      if (s < 0) continue;
      if (std::size_t(s) >= shapes->size())
        throw ParseFailure{where + "collider shape " + std::to_string(s) + " is not defined"};
      const Shape& shape = (*shapes)[std::size_t(s)];
      if (shape.type != "sphere") {
        skips.add(shape.type + " collider");
        continue;
      }
      const double sx = glm::length(glm::dvec3(world[0])), sy = glm::length(glm::dvec3(world[1])),
                   sz = glm::length(glm::dvec3(world[2]));
      const double big = std::max({sx, sy, sz});
      if (!(big > 0) || std::fabs(sx - sy) > 1e-6 * big || std::fabs(sx - sz) > 1e-6 * big)
        throw ParseFailure{where + "a sphere collider under a non-uniform scale (" + std::to_string(sx) + ", " +
                           std::to_string(sy) + ", " + std::to_string(sz) + ") would be an ellipsoid"};
      const double b[4] = {world[3][0], world[3][1], world[3][2], shape.radius * sx};
      for (int k = 0; k < 4; ++k)
        if (!std::isfinite(b[k])) throw ParseFailure{where + "the collider's transform is not finite"};
      out.xyzr.insert(out.xyzr.end(), b, b + 4);
    }
    for (const int child : node.children) self(self, child, world);
    visiting[std::size_t(index)] = 0;
  };
  std::vector<int> roots;
  if (model.defaultScene >= 0 && std::size_t(model.defaultScene) < model.scenes.size()) {
    roots = model.scenes[std::size_t(model.defaultScene)].nodes;
  } else if (!model.scenes.empty()) {
    for (const auto& scene : model.scenes) roots.insert(roots.end(), scene.nodes.begin(), scene.nodes.end());
  } else {
    std::vector<std::uint8_t> is_child(model.nodes.size(), 0);
    for (const auto& n : model.nodes)
      for (const int c : n.children)
        if (c >= 0 && std::size_t(c) < is_child.size()) is_child[std::size_t(c)] = 1;
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
      if (!is_child[i]) roots.push_back(int(i));
  }
  for (const int r : roots) visit(visit, r, glm::dmat4(1.0));
  if (out.size() == 0)
    throw ParseFailure{src.name + ": no sphere colliders (KHR_implicit_shapes or OMI_physics_shape) in the scene"};
  skips.write(report);
}

}  // namespace ballmesh::importers::detail
