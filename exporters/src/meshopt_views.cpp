// SPDX-License-Identifier: GPL-3.0-or-later
#include "meshopt_views.h"

#include <meshoptimizer.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace ballmesh::exporters::detail {
namespace {

constexpr char kExtension[] = "EXT_meshopt_compression";

void align4(std::vector<unsigned char>& data) {
  while (data.size() % 4) data.push_back(0);
}

// The component size of the index accessor on view `view` (2 or 4), 0 if none reads it.
int index_size(const tinygltf::Model& model, int view) {
  for (const tinygltf::Accessor& a : model.accessors)
    if (a.bufferView == view) return tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType));
  return 0;
}

std::vector<unsigned char> encode_attributes(const unsigned char* bytes, std::size_t count, std::size_t stride) {
  std::vector<unsigned char> out(meshopt_encodeVertexBufferBound(count, stride));
  out.resize(meshopt_encodeVertexBuffer(out.data(), out.size(), bytes, count, stride));
  std::vector<unsigned char> check(count * stride);
  if (out.empty() || meshopt_decodeVertexBuffer(check.data(), count, stride, out.data(), out.size()) != 0 ||
      std::memcmp(check.data(), bytes, check.size()) != 0)
    throw std::runtime_error("meshoptimizer's vertex codec did not give its input back");
  return out;
}

std::vector<unsigned char> encode_triangles(const unsigned char* bytes, std::size_t count, int size) {
  std::vector<unsigned> indices(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (size == 2) {
      std::uint16_t v;
      std::memcpy(&v, bytes + 2 * i, 2);
      indices[i] = v;
    } else {
      std::memcpy(&indices[i], bytes + 4 * i, 4);
    }
  }
  std::size_t vertices = 0;
  for (const unsigned v : indices) vertices = std::max<std::size_t>(vertices, v + 1);
  std::vector<unsigned char> out(meshopt_encodeIndexBufferBound(count, vertices));
  out.resize(meshopt_encodeIndexBuffer(out.data(), out.size(), indices.data(), count));
  // The codec may start a triangle at another corner (same winding), so the stored index
  // buffer is the decoded one: each triangle is checked to be a rotation of the input's.
  std::vector<unsigned> decoded(count);
  if (out.empty() || meshopt_decodeIndexBuffer(decoded.data(), count, 4, out.data(), out.size()) != 0)
    throw std::runtime_error("meshoptimizer's index codec could not decode its own stream");
  for (std::size_t t = 0; t < count; t += 3) {
    const unsigned* a = &indices[t];
    const unsigned* d = &decoded[t];
    const bool same = (d[0] == a[0] && d[1] == a[1] && d[2] == a[2]) ||
                      (d[0] == a[1] && d[1] == a[2] && d[2] == a[0]) || (d[0] == a[2] && d[1] == a[0] && d[2] == a[1]);
    if (!same) throw std::runtime_error("meshoptimizer's index codec did not give its triangles back");
  }
  return out;
}

}  // namespace

Status pack_meshopt_views(tinygltf::Model& model, std::vector<unsigned char>& buffer,
                          const std::map<int, std::string>& filters, std::size_t& fallback_bytes) {
  // Index codec version 1, which the extension's decoders all read (set each time: it is a
  // process-wide setting of the library).
  meshopt_encodeIndexVersion(1);
  std::vector<unsigned char> packed;
  fallback_bytes = 0;
  for (std::size_t i = 0; i < model.bufferViews.size(); ++i) {
    tinygltf::BufferView& view = model.bufferViews[i];
    if (view.buffer != 0 || view.byteOffset + view.byteLength > buffer.size())
      return {StatusCode::Internal, "meshopt: a buffer view outside buffer 0"};
    const unsigned char* bytes = buffer.data() + view.byteOffset;
    std::vector<unsigned char> encoded;
    tinygltf::Value::Object ext;
    if (view.target == TINYGLTF_TARGET_ARRAY_BUFFER && view.byteStride >= 4 && view.byteStride % 4 == 0 &&
        view.byteStride <= 256 && view.byteLength % view.byteStride == 0) {
      const std::size_t count = view.byteLength / view.byteStride;
      encoded = encode_attributes(bytes, count, view.byteStride);
      ext["byteStride"] = tinygltf::Value(int(view.byteStride));
      ext["count"] = tinygltf::Value(int(count));
      ext["mode"] = tinygltf::Value(std::string("ATTRIBUTES"));
      if (const auto f = filters.find(int(i)); f != filters.end()) ext["filter"] = tinygltf::Value(f->second);
    } else if (const int size = index_size(model, int(i));
               view.target == TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER && (size == 2 || size == 4) &&
               view.byteLength % std::size_t(3 * size) == 0) {
      const std::size_t count = view.byteLength / std::size_t(size);
      encoded = encode_triangles(bytes, count, size);
      ext["byteStride"] = tinygltf::Value(size);
      ext["count"] = tinygltf::Value(int(count));
      ext["mode"] = tinygltf::Value(std::string("TRIANGLES"));
    } else {
      // Animation and skin data stay as they are, in buffer 0.
      align4(packed);
      view.byteOffset = packed.size();
      packed.insert(packed.end(), bytes, bytes + view.byteLength);
      continue;
    }
    align4(packed);
    ext["buffer"] = tinygltf::Value(0);
    ext["byteOffset"] = tinygltf::Value(int(packed.size()));
    ext["byteLength"] = tinygltf::Value(int(encoded.size()));
    packed.insert(packed.end(), encoded.begin(), encoded.end());
    // The decoded view's place in the fallback buffer, 4-byte aligned.
    fallback_bytes = (fallback_bytes + 3) / 4 * 4;
    view.buffer = 1;
    view.byteOffset = fallback_bytes;
    fallback_bytes += view.byteLength;
    tinygltf::Value::Object extras;
    extras[kExtension] = tinygltf::Value(ext);
    view.extras = tinygltf::Value(extras);
  }
  align4(packed);
  buffer = std::move(packed);
  return Status::success();
}

void finish_meshopt_json(nlohmann::json& doc, std::size_t fallback_bytes) {
  for (auto& view : doc["bufferViews"]) {
    if (!view.contains("extras") || !view["extras"].contains(kExtension)) continue;
    view["extensions"][kExtension] = view["extras"][kExtension];
    view.erase("extras");
  }
  nlohmann::json fallback;
  fallback["byteLength"] = fallback_bytes;
  fallback["extensions"][kExtension]["fallback"] = true;
  doc["buffers"].push_back(fallback);
}

std::string finish_meshopt_glb(const std::string& glb, std::size_t fallback_bytes) {
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, glb.data() + at, 4);
    return std::size_t(v);
  };
  auto put = [](std::string& out, std::size_t v) {
    const auto w = std::uint32_t(v);
    out.append(reinterpret_cast<const char*>(&w), 4);
  };
  if (glb.size() < 20 || glb.compare(0, 4, "glTF") != 0 || u32(16) != 0x4E4F534Au || 20 + u32(12) > glb.size())
    throw std::runtime_error("tinygltf wrote a GLB without a JSON chunk first");
  const std::size_t json_length = u32(12);
  nlohmann::json doc = nlohmann::json::parse(glb.begin() + 20, glb.begin() + std::ptrdiff_t(20 + json_length));
  finish_meshopt_json(doc, fallback_bytes);
  std::string text = doc.dump();
  while (text.size() % 4) text.push_back(' ');  // the GLB pads its JSON with spaces
  const std::string rest = glb.substr(20 + json_length);
  std::string out("glTF", 4);
  put(out, 2);
  put(out, 12 + 8 + text.size() + rest.size());
  put(out, text.size());
  put(out, 0x4E4F534Au);
  out += text;
  out += rest;
  return out;
}

}  // namespace ballmesh::exporters::detail
