// SPDX-License-Identifier: GPL-3.0-or-later
#include "gltf/glb_chunks.h"

#include <cstdint>
#include <cstring>

#include "common/text.h"

namespace ballmesh::importers::detail {
namespace {

std::uint32_t read_u32(std::string_view b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}
void put_u32(std::string& b, std::uint32_t v) { b.append(reinterpret_cast<const char*>(&v), 4); }

constexpr std::uint32_t kJson = 0x4E4F534Au, kBin = 0x004E4942u;

}  // namespace

GltfParts split_gltf(std::string_view bytes, const std::string& name) {
  GltfParts p;
  p.glb = bytes.size() >= 4 && bytes.substr(0, 4) == "glTF";
  p.json = bytes;
  if (!p.glb) return p;
  if (bytes.size() < 20 || read_u32(bytes, 16) != kJson) throw ParseFailure{name + ": a GLB without a JSON chunk first"};
  const std::size_t length = read_u32(bytes, 12);
  if (length > bytes.size() - 20) throw ParseFailure{name + ": the GLB's JSON chunk runs past the file"};
  p.json = bytes.substr(20, length);
  p.rest_at = 20 + length;
  if (bytes.size() - p.rest_at >= 8 && read_u32(bytes, p.rest_at + 4) == kBin) {
    const std::size_t bin_length = read_u32(bytes, p.rest_at);
    if (bin_length > bytes.size() - p.rest_at - 8) throw ParseFailure{name + ": the GLB's BIN chunk runs past the file"};
    p.bin = bytes.substr(p.rest_at + 8, bin_length);
  }
  return p;
}

std::string with_json(std::string_view bytes, const GltfParts& parts, std::string json) {
  if (!parts.glb) return json;
  while (json.size() % 4) json.push_back(' ');  // the GLB pads its JSON with spaces
  std::string out("glTF", 4);
  put_u32(out, 2);
  put_u32(out, std::uint32_t(12 + 8 + json.size() + (bytes.size() - parts.rest_at)));
  put_u32(out, std::uint32_t(json.size()));
  put_u32(out, kJson);
  out += json;
  out.append(bytes.substr(parts.rest_at));
  return out;
}

}  // namespace ballmesh::importers::detail
