// SPDX-License-Identifier: GPL-3.0-or-later
#include "ball_collider_nodes.h"

#include <algorithm>

namespace ballmesh::exporters::detail {

int add_ball_collider_nodes(tinygltf::Model& model, const BallsView& balls, const std::string& root_name) {
  tinygltf::Node root;
  root.name = root_name;
  model.nodes.push_back(root);
  const int root_index = int(model.nodes.size() - 1);
  tinygltf::Value::Array shapes;
  if (const auto it = model.extensions.find("KHR_implicit_shapes");
      it != model.extensions.end() && it->second.Has("shapes"))
    shapes = it->second.Get("shapes").Get<tinygltf::Value::Array>();
  for (std::size_t i = 0; i < balls.count; ++i) {
    double b[4];
    read_ball(balls, i, b);
    tinygltf::Value::Object sphere, shape, geometry, collider, body;
    sphere["radius"] = tinygltf::Value(b[3]);
    shape["type"] = tinygltf::Value(std::string("sphere"));
    shape["sphere"] = tinygltf::Value(sphere);
    geometry["shape"] = tinygltf::Value(int(shapes.size()));
    shapes.push_back(tinygltf::Value(shape));
    collider["geometry"] = tinygltf::Value(geometry);
    body["collider"] = tinygltf::Value(collider);
    tinygltf::Node node;
    node.name = "ball " + std::to_string(i);
    node.translation = {b[0], b[1], b[2]};
    node.extensions["KHR_physics_rigid_bodies"] = tinygltf::Value(body);
    model.nodes.push_back(node);
    model.nodes[std::size_t(root_index)].children.push_back(int(model.nodes.size() - 1));
  }
  tinygltf::Value::Object shapes_ext;
  shapes_ext["shapes"] = tinygltf::Value(shapes);
  model.extensions["KHR_implicit_shapes"] = tinygltf::Value(shapes_ext);
  for (const char* e : {"KHR_implicit_shapes", "KHR_physics_rigid_bodies"})
    if (std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(), e) == model.extensionsUsed.end())
      model.extensionsUsed.push_back(e);
  return root_index;
}

}  // namespace ballmesh::exporters::detail
