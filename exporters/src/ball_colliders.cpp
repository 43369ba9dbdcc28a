// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/exporters/ball_colliders.h>

#include <tiny_gltf.h>

#include <cctype>
#include <sstream>

#include <ballmesh/version.h>

#include "atomic_file.h"

namespace ballmesh::exporters {

Status write_ball_colliders_gltf(const std::string& path, const BallsView& balls) noexcept {
  return detail::guarded(path, [&]() -> Status {
    if (Status st = validate_balls(balls); !st.ok()) return {st.code, path + ": " + st.message};
    std::string ext = path.substr(path.find_last_of('.') + 1);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != "glb" && ext != "gltf") return {StatusCode::InvalidArgument, path + ": sphere colliders go to a .glb or .gltf"};
    tinygltf::Model model;
    tinygltf::Node root;
    root.name = "balls";
    model.nodes.push_back(root);
    tinygltf::Value::Array shapes;
    for (std::size_t i = 0; i < balls.count; ++i) {
      double b[4];
      read_ball(balls, i, b);
      tinygltf::Value::Object sphere, shape, geometry, collider, body;
      sphere["radius"] = tinygltf::Value(b[3]);
      shape["type"] = tinygltf::Value(std::string("sphere"));
      shape["sphere"] = tinygltf::Value(sphere);
      shapes.push_back(tinygltf::Value(shape));
      geometry["shape"] = tinygltf::Value(int(i));
      collider["geometry"] = tinygltf::Value(geometry);
      body["collider"] = tinygltf::Value(collider);
      tinygltf::Node node;
      node.name = "ball " + std::to_string(i);
      node.translation = {b[0], b[1], b[2]};
      node.extensions["KHR_physics_rigid_bodies"] = tinygltf::Value(body);
      model.nodes.push_back(node);
      model.nodes[0].children.push_back(int(model.nodes.size() - 1));
    }
    tinygltf::Value::Object shapes_ext;
    shapes_ext["shapes"] = tinygltf::Value(shapes);
    model.extensions["KHR_implicit_shapes"] = tinygltf::Value(shapes_ext);
    model.extensionsUsed = {"KHR_implicit_shapes", "KHR_physics_rigid_bodies"};
    tinygltf::Scene scene;
    scene.name = "balls";
    scene.nodes.push_back(0);
    model.scenes.push_back(scene);
    model.defaultScene = 0;
    model.asset.version = "2.0";
    model.asset.generator = std::string("ballmesh ") + version_string();
    tinygltf::Value::Object extras;
    extras["balls"] = tinygltf::Value(int(std::min<std::size_t>(balls.count, 2147483647)));
    model.asset.extras = tinygltf::Value(extras);
    tinygltf::TinyGLTF writer;
    std::ostringstream stream;
    if (!writer.WriteGltfSceneToStream(&model, stream, ext == "gltf", ext == "glb"))
      return {StatusCode::Internal, path + ": tinygltf could not serialise the model"};
    return detail::write_file_atomically(path, stream.str());
  });
}

}  // namespace ballmesh::exporters
