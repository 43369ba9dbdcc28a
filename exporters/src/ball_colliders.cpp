// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/exporters/ball_colliders.h>

#include <tiny_gltf.h>

#include <cctype>
#include <sstream>

#include <ballmesh/version.h>

#include "atomic_file.h"
#include "ball_collider_nodes.h"

namespace ballmesh::exporters {

Status write_ball_colliders_gltf(const std::string& path, const BallsView& balls) noexcept {
  return detail::guarded(path, [&]() -> Status {
    if (Status st = validate_balls(balls); !st.ok()) return {st.code, path + ": " + st.message};
    std::string ext = path.substr(path.find_last_of('.') + 1);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != "glb" && ext != "gltf") return {StatusCode::InvalidArgument, path + ": sphere colliders go to a .glb or .gltf"};
    tinygltf::Model model;
    detail::add_ball_collider_nodes(model, balls, "balls");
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
