// SPDX-License-Identifier: GPL-3.0-or-later
#include "gltf/gltf_data.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>

#include <nlohmann/json.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "common/parsers.h"
#include "common/text.h"
#include "gltf/glb_chunks.h"
#include "gltf/meshopt_decode.h"

namespace ballmesh::importers::detail {
namespace {

double component(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : v; }
    case TINYGLTF_COMPONENT_TYPE_BYTE: { std::int8_t v; std::memcpy(&v, p, 1); return normalized ? std::max(v / 127.0, -1.0) : v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: { std::uint8_t v; std::memcpy(&v, p, 1); return normalized ? v / 255.0 : v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
    default: return 0;
  }
}

std::string node_label(const tinygltf::Model& m, std::size_t i) {
  const std::string& n = m.nodes[i].name;
  return "node " + std::to_string(i) + (n.empty() ? "" : " ('" + n + "')");
}

}  // namespace

namespace {

std::uint32_t read_u32(std::string_view b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

// tinygltf 2.7 refuses a primitive whose indices accessor has no buffer view, which is how
// KHR_draco_mesh_compression stores them (the data is in the Draco stream). Those "indices"
// are taken out of the JSON before tinygltf reads it, and given back after.
std::string without_draco_indices(std::string_view bytes, const std::string& name,
                                  std::vector<std::vector<int>>& indices) {
  const GltfParts parts = split_gltf(bytes, name);
  nlohmann::json doc = nlohmann::json::parse(parts.json.begin(), parts.json.end(), nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) throw ParseFailure{name + ": the glTF JSON does not parse"};
  if (doc.contains("meshes") && doc["meshes"].is_array())
    for (auto& mesh : doc["meshes"]) {
      indices.emplace_back();
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
      for (auto& prim : mesh["primitives"]) {
        int idx = -1;
        if (prim.is_object() && prim.contains("extensions") && prim["extensions"].is_object() &&
            prim["extensions"].contains("KHR_draco_mesh_compression") && prim.contains("indices") &&
            prim["indices"].is_number_integer()) {
          idx = prim["indices"].get<int>();
          prim.erase("indices");
        }
        indices.back().push_back(idx);
      }
    }
  return with_json(bytes, parts, doc.dump());
}

// tinygltf 2.7 trusts a GLB's chunk lengths (a BIN chunk that claims more bytes than the file
// holds is read past its end): the container is checked first.
void check_glb(std::string_view bytes, const std::string& name) {
  if (bytes.size() < 12) throw ParseFailure{name + ": a GLB shorter than its 12-byte header"};
  const std::size_t length = read_u32(bytes, 8);
  if (length > bytes.size())
    throw ParseFailure{name + ": the GLB header says " + std::to_string(length) + " bytes, the file has " +
                       std::to_string(bytes.size())};
  for (std::size_t at = 12; at < length;) {
    if (length - at < 8) throw ParseFailure{name + ": a GLB chunk header runs past the end"};
    const std::size_t chunk = read_u32(bytes, at);
    if (chunk > length - at - 8) throw ParseFailure{name + ": a GLB chunk runs past the end"};
    at += 8 + chunk;
  }
}

}  // namespace

void load_gltf_model(std::string_view bytes, const std::string& name, tinygltf::Model& model) {
  if (bytes.size() >= 4 && bytes.substr(0, 4) == "glTF") {
    check_glb(bytes, name);
    bytes = bytes.substr(0, read_u32(bytes, 8));
  }
  std::string decoded;
  if (bytes.find("EXT_meshopt_compression") != std::string_view::npos) {
    decoded = decode_meshopt_views(bytes, name);
    bytes = decoded;
  }
  std::string patched;
  std::vector<std::vector<int>> draco_indices;
  if (bytes.find("KHR_draco_mesh_compression") != std::string_view::npos) {
    patched = without_draco_indices(bytes, name, draco_indices);
    bytes = patched;
  }
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const auto slash = name.find_last_of('/');
  const std::string base = slash == std::string::npos ? "." : name.substr(0, slash);
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool glb = bytes.size() >= 4 && bytes.substr(0, 4) == "glTF";
  const bool ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, p, unsigned(bytes.size()), base)
                      : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base);
  // tinygltf catches what its JSON parser throws, an allocation failure too, and reports its
  // message: that one is out of memory, not a bad file.
  if (!ok && err.find("bad_alloc") != std::string::npos) throw std::bad_alloc();
  if (!ok) throw ParseFailure{name + ": not a readable glTF file: " + err};
  for (std::size_t m = 0; m < draco_indices.size() && m < model.meshes.size(); ++m)
    for (std::size_t k = 0; k < draco_indices[m].size() && k < model.meshes[m].primitives.size(); ++k)
      if (draco_indices[m][k] >= 0) model.meshes[m].primitives[k].indices = draco_indices[m][k];
}

std::vector<double> accessor_values(const tinygltf::Model& m, int index, const std::string& name) {
  if (index < 0 || std::size_t(index) >= m.accessors.size())
    throw ParseFailure{name + ": accessor " + std::to_string(index) + " is out of range"};
  const tinygltf::Accessor& a = m.accessors[std::size_t(index)];
  const std::string where = name + ": accessor " + std::to_string(index) + ": ";
  if (a.sparse.isSparse) throw ParseFailure{where + "sparse accessors are not read"};
  if (a.bufferView < 0 || std::size_t(a.bufferView) >= m.bufferViews.size()) throw ParseFailure{where + "no data"};
  const tinygltf::BufferView& v = m.bufferViews[std::size_t(a.bufferView)];
  if (v.buffer < 0 || std::size_t(v.buffer) >= m.buffers.size()) throw ParseFailure{where + "its buffer view has no buffer"};
  const auto& buf = m.buffers[std::size_t(v.buffer)].data;
  const int comps = tinygltf::GetNumComponentsInType(std::uint32_t(a.type));
  const int size = tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType));
  if (comps <= 0 || size <= 0) throw ParseFailure{where + "unsupported accessor type"};
  const std::size_t stride = v.byteStride ? v.byteStride : std::size_t(comps * size);
  const std::size_t start = v.byteOffset + a.byteOffset;
  if (a.count && (start > buf.size() || (a.count - 1) > (buf.size() - start) / stride ||
                  start + (a.count - 1) * stride + std::size_t(comps * size) > buf.size()))
    throw ParseFailure{where + "it runs outside its buffer"};
  std::vector<double> out;
  out.reserve(a.count * std::size_t(comps));
  for (std::size_t i = 0; i < a.count; ++i)
    for (int c = 0; c < comps; ++c)
      out.push_back(component(buf.data() + start + i * stride + std::size_t(c * size), a.componentType, a.normalized));
  return out;
}

glm::dmat4 to_mat4(const double* m) { return glm::make_mat4(m); }

void from_mat4(const glm::dmat4& m, double* out) {
  const double* p = glm::value_ptr(m);
  std::copy(p, p + 16, out);
}

glm::dmat4 local_matrix(const RigNode& n) {
  if (n.has_matrix) return to_mat4(n.matrix);
  glm::dmat4 m = glm::translate(glm::dmat4(1.0), glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
  m *= glm::mat4_cast(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
  return glm::scale(m, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
}

glm::dmat4 local_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) return glm::make_mat4(n.matrix.data());  // column-major, as glTF
  glm::dmat4 m(1.0);
  if (n.translation.size() == 3) m = glm::translate(m, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4) m *= glm::mat4_cast(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
  if (n.scale.size() == 3) m = glm::scale(m, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
  return m;
}

void read_rig_structure(const tinygltf::Model& model, const std::string& name, Rig& rig) {
  const std::size_t nn = model.nodes.size();
  rig.nodes.assign(nn, RigNode{});
  for (std::size_t i = 0; i < nn; ++i) {
    const tinygltf::Node& src = model.nodes[i];
    RigNode& n = rig.nodes[i];
    n.name = src.name;
    if (src.matrix.size() == 16) {
      n.has_matrix = true;
      std::copy(src.matrix.begin(), src.matrix.end(), n.matrix);
    }
    if (src.translation.size() == 3) std::copy(src.translation.begin(), src.translation.end(), n.translation);
    if (src.rotation.size() == 4) std::copy(src.rotation.begin(), src.rotation.end(), n.rotation);
    if (src.scale.size() == 3) std::copy(src.scale.begin(), src.scale.end(), n.scale);
    for (const int c : src.children) {
      if (c < 0 || std::size_t(c) >= nn)
        throw ParseFailure{name + ": " + node_label(model, i) + ": child " + std::to_string(c) + " is out of range"};
      if (rig.nodes[std::size_t(c)].parent >= 0)
        throw ParseFailure{name + ": " + node_label(model, std::size_t(c)) + " has two parents (nodes " +
                           std::to_string(rig.nodes[std::size_t(c)].parent) + " and " + std::to_string(i) + ")"};
      rig.nodes[std::size_t(c)].parent = std::int32_t(i);
      n.children.push_back(std::uint32_t(c));
    }
  }
  // No cycles: every chain of parents ends within nn steps.
  for (std::size_t i = 0; i < nn; ++i) {
    std::size_t steps = 0;
    for (std::int32_t p = rig.nodes[i].parent; p >= 0; p = rig.nodes[std::size_t(p)].parent)
      if (++steps > nn) throw ParseFailure{name + ": " + node_label(model, i) + " is its own ancestor"};
  }
  std::vector<int> roots;
  if (model.defaultScene >= 0 && std::size_t(model.defaultScene) < model.scenes.size()) {
    roots = model.scenes[std::size_t(model.defaultScene)].nodes;
  } else if (!model.scenes.empty()) {
    for (const auto& scene : model.scenes) roots.insert(roots.end(), scene.nodes.begin(), scene.nodes.end());
  } else {
    for (std::size_t i = 0; i < nn; ++i)
      if (rig.nodes[i].parent < 0) roots.push_back(int(i));
  }
  for (const int r : roots) {
    if (r < 0 || std::size_t(r) >= nn) throw ParseFailure{name + ": a scene's node index out of range (" + std::to_string(r) + ")"};
    if (rig.nodes[std::size_t(r)].parent >= 0)
      throw ParseFailure{name + ": " + node_label(model, std::size_t(r)) + " is a scene root and a child"};
    rig.roots.push_back(std::uint32_t(r));
  }

  for (std::size_t s = 0; s < model.skins.size(); ++s) {
    const tinygltf::Skin& src = model.skins[s];
    const std::string where = name + ": skin " + std::to_string(s) + ": ";
    Skin skin;
    skin.name = src.name;
    skin.skeleton = src.skeleton;
    for (const int j : src.joints) {
      if (j < 0 || std::size_t(j) >= nn) throw ParseFailure{where + "joint " + std::to_string(j) + " is not a node"};
      skin.joints.push_back(std::uint32_t(j));
    }
    if (src.inverseBindMatrices >= 0) {
      skin.inverse_bind_matrices = accessor_values(model, src.inverseBindMatrices, name);
      if (model.accessors[std::size_t(src.inverseBindMatrices)].type != TINYGLTF_TYPE_MAT4 ||
          skin.inverse_bind_matrices.size() < 16 * skin.joints.size())
        throw ParseFailure{where + "inverseBindMatrices must be a MAT4 accessor with a matrix per joint"};
      skin.inverse_bind_matrices.resize(16 * skin.joints.size());
      for (std::size_t k = 0; k < skin.joints.size(); ++k) {
        const glm::dmat4 m = to_mat4(&skin.inverse_bind_matrices[16 * k]);
        const double det = glm::determinant(m);
        if (!std::isfinite(det) || std::fabs(det) < 1e-12)
          throw ParseFailure{where + "the inverse bind matrix of joint " + std::to_string(k) + " (" +
                             node_label(model, skin.joints[k]) + ") is not invertible"};
      }
    } else {
      skin.inverse_bind_matrices.assign(16 * skin.joints.size(), 0.0);
      for (std::size_t k = 0; k < skin.joints.size(); ++k)
        for (int d = 0; d < 4; ++d) skin.inverse_bind_matrices[16 * k + 5 * std::size_t(d)] = 1.0;
    }
    rig.skins.push_back(std::move(skin));
  }

  for (std::size_t a = 0; a < model.animations.size(); ++a) {
    const tinygltf::Animation& src = model.animations[a];
    Animation anim;
    anim.name = src.name;
    anim.start = HUGE_VAL;
    anim.end = -HUGE_VAL;
    for (std::size_t c = 0; c < src.channels.size(); ++c) {
      const tinygltf::AnimationChannel& ch = src.channels[c];
      const std::string where = name + ": animation " + std::to_string(a) + " channel " + std::to_string(c) + ": ";
      AnimationChannel out;
      int width = 3;
      if (ch.target_path == "translation") out.property = AnimatedProperty::Translation;
      else if (ch.target_path == "rotation") out.property = AnimatedProperty::Rotation, width = 4;
      else if (ch.target_path == "scale") out.property = AnimatedProperty::Scale;
      else {
        ++anim.ignored_channels;  // "weights" (morph targets), or an extension's path
        continue;
      }
      if (ch.target_node < 0 || std::size_t(ch.target_node) >= nn)
        throw ParseFailure{where + "target node " + std::to_string(ch.target_node) + " is out of range"};
      if (rig.nodes[std::size_t(ch.target_node)].has_matrix)
        throw ParseFailure{where + "it animates " + node_label(model, std::size_t(ch.target_node)) +
                           ", which has a matrix (glTF allows animating TRS nodes only)"};
      out.node = std::uint32_t(ch.target_node);
      if (ch.sampler < 0 || std::size_t(ch.sampler) >= src.samplers.size())
        throw ParseFailure{where + "sampler " + std::to_string(ch.sampler) + " is out of range"};
      const tinygltf::AnimationSampler& sm = src.samplers[std::size_t(ch.sampler)];
      if (sm.interpolation == "STEP") out.interpolation = Interpolation::Step;
      else if (sm.interpolation == "CUBICSPLINE") out.interpolation = Interpolation::CubicSpline;
      else if (sm.interpolation.empty() || sm.interpolation == "LINEAR") out.interpolation = Interpolation::Linear;
      else throw ParseFailure{where + "unknown interpolation '" + sm.interpolation + "'"};
      const std::vector<double> times = accessor_values(model, sm.input, name);
      const std::vector<double> values = accessor_values(model, sm.output, name);
      if (times.empty()) throw ParseFailure{where + "the sampler has no key times"};
      for (std::size_t k = 0; k < times.size(); ++k) {
        if (!std::isfinite(times[k]) || (k && !(times[k] > times[k - 1])))
          throw ParseFailure{where + "key times must be finite and strictly increasing (key " + std::to_string(k) + ")"};
        out.times.push_back(float(times[k]));
      }
      const std::size_t per_key = std::size_t(width) * (out.interpolation == Interpolation::CubicSpline ? 3 : 1);
      if (values.size() != per_key * times.size())
        throw ParseFailure{where + "expected " + std::to_string(per_key * times.size()) + " output values for " +
                           std::to_string(times.size()) + " keys, found " + std::to_string(values.size())};
      for (const double v : values) {
        if (!std::isfinite(v)) throw ParseFailure{where + "an output value is not finite"};
        out.values.push_back(float(v));
      }
      anim.start = std::min(anim.start, times.front());
      anim.end = std::max(anim.end, times.back());
      anim.channels.push_back(std::move(out));
    }
    if (anim.channels.empty()) anim.start = anim.end = 0;
    rig.animations.push_back(std::move(anim));
  }
}

}  // namespace ballmesh::importers::detail
