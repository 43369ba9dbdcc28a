// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/importers/skinned_mesh.h>

#include <draco/compression/decode.h>

#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <new>
#include <sstream>

#include <glm/mat4x4.hpp>

#include "common/parsers.h"
#include "common/text.h"
#include "gltf/gltf_data.h"

namespace ballmesh::importers {
namespace {

using detail::accessor_values;
using detail::ParseFailure;

struct Streams {
  std::vector<double> positions, joints, weights;  // 3, 4, 4 per point
  std::vector<std::uint32_t> triangles;
};

// A Draco primitive: the stream decoded, its attributes found by the ids the extension maps.
void read_draco(const tinygltf::Model& m, const tinygltf::Primitive& prim, const std::string& name, Streams& out) {
  const tinygltf::Value& ext = prim.extensions.at("KHR_draco_mesh_compression");
  const int view_index = ext.Get("bufferView").IsInt() ? ext.Get("bufferView").GetNumberAsInt() : -1;
  if (view_index < 0 || std::size_t(view_index) >= m.bufferViews.size())
    throw ParseFailure{name + ": a Draco primitive without a buffer view"};
  const tinygltf::BufferView& view = m.bufferViews[std::size_t(view_index)];
  const auto& buf = m.buffers.at(std::size_t(view.buffer)).data;
  if (view.byteOffset > buf.size() || view.byteLength > buf.size() - view.byteOffset)
    throw ParseFailure{name + ": a Draco stream runs past its buffer"};
  draco::DecoderBuffer in;
  in.Init(reinterpret_cast<const char*>(buf.data() + view.byteOffset), view.byteLength);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  if (!decoded.ok()) throw ParseFailure{name + ": the Draco stream does not decode"};
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  const tinygltf::Value& attributes = ext.Get("attributes");
  auto attribute = [&](const char* semantic) -> const draco::PointAttribute* {
    if (!attributes.Get(semantic).IsInt()) return nullptr;
    return mesh->GetAttributeByUniqueId(std::uint32_t(attributes.Get(semantic).GetNumberAsInt()));
  };
  const draco::PointAttribute* pos = attribute("POSITION");
  const draco::PointAttribute* jnt = attribute("JOINTS_0");
  const draco::PointAttribute* wgt = attribute("WEIGHTS_0");
  if (!pos || !jnt || !wgt) throw ParseFailure{name + ": the Draco stream lacks POSITION, JOINTS_0 or WEIGHTS_0"};
  for (draco::PointIndex p(0); p < mesh->num_points(); ++p) {
    double xyz[3] = {0, 0, 0}, j[4] = {0, 0, 0, 0}, w[4] = {0, 0, 0, 0};
    pos->ConvertValue<double>(pos->mapped_index(p), 3, xyz);
    jnt->ConvertValue<double>(jnt->mapped_index(p), 4, j);
    wgt->ConvertValue<double>(wgt->mapped_index(p), 4, w);
    out.positions.insert(out.positions.end(), xyz, xyz + 3);
    out.joints.insert(out.joints.end(), j, j + 4);
    out.weights.insert(out.weights.end(), w, w + 4);
  }
  for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f)
    for (int k = 0; k < 3; ++k) out.triangles.push_back(mesh->face(f)[k].value());
}

void read_plain(const tinygltf::Model& m, const tinygltf::Primitive& prim, const std::string& name, Streams& out) {
  auto attribute = [&](const char* semantic) {
    const auto it = prim.attributes.find(semantic);
    if (it == prim.attributes.end()) throw ParseFailure{name + ": the skinned primitive has no " + semantic};
    return accessor_values(m, it->second, name);
  };
  out.positions = attribute("POSITION");
  out.joints = attribute("JOINTS_0");
  out.weights = attribute("WEIGHTS_0");
  const std::size_t n = out.positions.size() / 3;
  if (out.joints.size() != 4 * n || out.weights.size() != 4 * n)
    throw ParseFailure{name + ": JOINTS_0 and WEIGHTS_0 must be VEC4 with a value per vertex"};
  if (prim.indices >= 0) {
    for (const double i : accessor_values(m, prim.indices, name)) {
      if (!(i >= 0 && i < double(n)) || i != std::floor(i)) throw ParseFailure{name + ": an index out of range"};
      out.triangles.push_back(std::uint32_t(i));
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) out.triangles.push_back(std::uint32_t(i));
  }
}

void parse(std::string_view bytes, const std::string& name, SkinnedMesh& out) {
  tinygltf::Model model;
  detail::load_gltf_model(bytes, name, model);
  detail::read_rig_structure(model, name, out.rig);
  for (std::size_t i = 0; i < model.nodes.size() && out.node < 0; ++i)
    if (model.nodes[i].mesh >= 0 && model.nodes[i].skin >= 0) out.node = std::int32_t(i);
  if (out.node < 0) throw ParseFailure{name + ": no node has a skinned mesh (a mesh and a skin)"};
  const tinygltf::Node& node = model.nodes[std::size_t(out.node)];
  if (std::size_t(node.mesh) >= model.meshes.size() || std::size_t(node.skin) >= model.skins.size())
    throw ParseFailure{name + ": node " + std::to_string(out.node) + ": its mesh or skin is out of range"};
  out.skin = node.skin;
  const std::size_t joints = out.rig.skins[std::size_t(node.skin)].joints.size();
  std::map<std::array<double, 3>, std::uint32_t> index;  // welding equal stored positions
  for (const tinygltf::Primitive& prim : model.meshes[std::size_t(node.mesh)].primitives) {
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;
    Streams s;
    if (prim.extensions.count("KHR_draco_mesh_compression")) read_draco(model, prim, name, s);
    else read_plain(model, prim, name, s);
    if (s.triangles.size() % 3) throw ParseFailure{name + ": a primitive's index count is not a multiple of 3"};
    const std::size_t n = s.positions.size() / 3;
    std::vector<std::uint32_t> remap(n);
    for (std::size_t v = 0; v < n; ++v) {
      const std::array<double, 3> key{s.positions[3 * v], s.positions[3 * v + 1], s.positions[3 * v + 2]};
      const auto [it, added] = index.emplace(key, std::uint32_t(out.mesh.vertex_count()));
      remap[v] = it->second;
      if (!added) continue;
      out.mesh.positions.insert(out.mesh.positions.end(), key.begin(), key.end());
      for (int k = 0; k < 4; ++k) {
        const double j = s.joints[4 * v + std::size_t(k)], w = s.weights[4 * v + std::size_t(k)];
        if (!(j >= 0 && j < double(joints)) || j != std::floor(j))
          throw ParseFailure{name + ": vertex " + std::to_string(v) + " names joint " + std::to_string(j) + " of a skin of " +
                             std::to_string(joints)};
        if (!(w >= 0) || !std::isfinite(w)) throw ParseFailure{name + ": vertex " + std::to_string(v) + " has a weight < 0"};
        out.weights.joints.push_back(std::uint16_t(j));
        out.weights.weights.push_back(float(w));
      }
    }
    for (const std::uint32_t t : s.triangles) {
      if (t >= n) throw ParseFailure{name + ": an index out of range"};
      out.mesh.triangles.push_back(remap[t]);
    }
  }
  if (out.mesh.triangle_count() == 0) throw ParseFailure{name + ": the skinned mesh has no triangles"};
}

}  // namespace

Status import_skinned_mesh(std::string_view bytes, const std::string& name, SkinnedMesh& out) noexcept {
  out = SkinnedMesh{};
  try {
    parse(bytes, name, out);
    return Status::success();
  } catch (const ParseFailure& f) {
    out = SkinnedMesh{};
    return Status::failure(StatusCode::ParseError, f.message);
  } catch (const std::bad_alloc&) {
    out = SkinnedMesh{};
    return Status::failure(StatusCode::OutOfMemory, name, ": out of memory");
  } catch (const std::exception& e) {
    out = SkinnedMesh{};
    return Status::failure(StatusCode::ParseError, name, ": ", e.what());
  }
}

Status import_skinned_mesh_file(const std::string& path, SkinnedMesh& out) noexcept {
  try {
    std::ifstream in(path, std::ios::binary);
    if (!in) return {StatusCode::IoError, path + ": cannot open for reading"};
    std::ostringstream s;
    s << in.rdbuf();
    return import_skinned_mesh(s.str(), path, out);
  } catch (...) {
    return Status::failure(StatusCode::IoError, path, ": cannot read");
  }
}

Status skin_joint_matrices(const SkinnedMesh& mesh, const std::vector<double>& world, std::vector<double>& out) noexcept {
  try {
    if (mesh.skin < 0 || std::size_t(mesh.skin) >= mesh.rig.skins.size())
      return {StatusCode::InvalidArgument, "the mesh has no skin"};
    if (world.size() != 16 * mesh.rig.nodes.size()) return {StatusCode::InvalidArgument, "a world matrix per node is needed"};
    const Skin& skin = mesh.rig.skins[std::size_t(mesh.skin)];
    out.assign(16 * skin.joints.size(), 0.0);
    for (std::size_t k = 0; k < skin.joints.size(); ++k)
      detail::from_mat4(detail::to_mat4(&world[16 * std::size_t(skin.joints[k])]) *
                            detail::to_mat4(&skin.inverse_bind_matrices[16 * k]),
                        &out[16 * k]);
    return Status::success();
  } catch (...) {
    return Status::failure(StatusCode::OutOfMemory, "out of memory while computing joint matrices");
  }
}

Status skinned_mesh_at(const SkinnedMesh& mesh, const std::vector<double>& world, Mesh& out) noexcept {
  std::vector<double> matrices;
  if (Status st = skin_joint_matrices(mesh, world, matrices); !st.ok()) return st;
  try {
    out.triangles = mesh.mesh.triangles;
    out.vertex_balls.clear();
    out.triangle_ball.clear();
    return skin_positions(mesh.mesh.positions, mesh.weights, matrices.data(), matrices.size() / 16, out.positions);
  } catch (...) {
    return Status::failure(StatusCode::OutOfMemory, "out of memory while skinning");
  }
}

}  // namespace ballmesh::importers
