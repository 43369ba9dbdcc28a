// SPDX-License-Identifier: GPL-3.0-or-later
#include "gltf/meshopt_decode.h"

#include <meshoptimizer.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/text.h"
#include "gltf/glb_chunks.h"

namespace ballmesh::importers::detail {
namespace {

using Bytes = std::vector<unsigned char>;
constexpr char kExtension[] = "EXT_meshopt_compression";

const char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(const Bytes& in) {
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t a = in[i], b = i + 1 < in.size() ? in[i + 1] : 0, c = i + 2 < in.size() ? in[i + 2] : 0;
    const std::uint32_t w = (a << 16) | (b << 8) | c;
    out += kBase64[(w >> 18) & 63];
    out += kBase64[(w >> 12) & 63];
    out += i + 1 < in.size() ? kBase64[(w >> 6) & 63] : '=';
    out += i + 2 < in.size() ? kBase64[w & 63] : '=';
  }
  return out;
}

bool unbase64(std::string_view in, Bytes& out) {
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char ch : in) {
    if (ch == '=') break;
    const char* p = std::strchr(kBase64, ch);
    if (!p || ch == '\0') return false;
    acc = (acc << 6) | std::uint32_t(p - kBase64);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((acc >> bits) & 0xFF));
    }
  }
  return true;
}

// The bytes of buffer `index`: the GLB's BIN chunk, a data: URI or a file beside `name`.
Bytes buffer_bytes(const nlohmann::json& buffer, std::size_t index, std::string_view bin, bool glb,
                   const std::string& name) {
  const std::string where = name + ": buffer " + std::to_string(index);
  Bytes out;
  if (!buffer.contains("uri")) {
    if (!glb || index != 0) throw ParseFailure{where + ": no uri and not the GLB's BIN chunk"};
    out.assign(bin.begin(), bin.end());
    return out;
  }
  if (!buffer["uri"].is_string()) throw ParseFailure{where + ": its uri is not a string"};
  const std::string uri = buffer["uri"].get<std::string>();
  if (uri.rfind("data:", 0) == 0) {
    const auto comma = uri.find(";base64,");
    if (comma == std::string::npos || !unbase64(std::string_view(uri).substr(comma + 8), out))
      throw ParseFailure{where + ": a data: URI that is not base64"};
    return out;
  }
  if (uri.find("..") != std::string::npos || uri.find(':') != std::string::npos || uri.empty() || uri[0] == '/')
    throw ParseFailure{where + ": the uri '" + uri + "' is not a file beside the glTF"};
  const auto slash = name.find_last_of('/');
  const std::string path = (slash == std::string::npos ? std::string() : name.substr(0, slash + 1)) + uri;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseFailure{where + ": cannot read " + path};
  std::ostringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  out.assign(text.begin(), text.end());
  return out;
}

std::size_t size_field(const nlohmann::json& o, const char* key, const std::string& where, bool required) {
  if (!o.contains(key)) {
    if (required) throw ParseFailure{where + ": '" + key + "' is missing"};
    return 0;
  }
  if (!o[key].is_number_unsigned()) throw ParseFailure{where + ": '" + key + "' is not an unsigned integer"};
  return o[key].get<std::size_t>();
}

}  // namespace

std::string decode_meshopt_views(std::string_view bytes, const std::string& name) {
  const GltfParts parts = split_gltf(bytes, name);
  const bool glb = parts.glb;
  const std::string_view bin = parts.bin;
  nlohmann::json doc = nlohmann::json::parse(parts.json.begin(), parts.json.end(), nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) throw ParseFailure{name + ": the glTF JSON does not parse"};
  if (!doc.contains("bufferViews") || !doc["bufferViews"].is_array() || !doc.contains("buffers") ||
      !doc["buffers"].is_array())
    return std::string(bytes);
  auto& buffers = doc["buffers"];
  std::map<std::size_t, Bytes> sources;   // compressed streams' buffers, read once
  std::map<std::size_t, Bytes> decoded;   // the buffers the views decode into
  for (std::size_t i = 0; i < doc["bufferViews"].size(); ++i) {
    auto& view = doc["bufferViews"][i];
    if (!view.is_object() || !view.contains("extensions") || !view["extensions"].is_object() ||
        !view["extensions"].contains(kExtension))
      continue;
    const std::string where = name + ": bufferView " + std::to_string(i) + " (EXT_meshopt_compression)";
    const nlohmann::json& ext = view["extensions"][kExtension];
    if (!ext.is_object()) throw ParseFailure{where + ": not an object"};
    const std::size_t src = size_field(ext, "buffer", where, true);
    const std::size_t offset = size_field(ext, "byteOffset", where, false);
    const std::size_t length = size_field(ext, "byteLength", where, true);
    const std::size_t stride = size_field(ext, "byteStride", where, true);
    const std::size_t count = size_field(ext, "count", where, true);
    const std::string mode = ext.contains("mode") && ext["mode"].is_string() ? ext["mode"].get<std::string>() : "";
    const std::string filter =
        ext.contains("filter") && ext["filter"].is_string() ? ext["filter"].get<std::string>() : "NONE";
    const std::size_t target = size_field(view, "buffer", where, true);
    const std::size_t target_offset = size_field(view, "byteOffset", where, false);
    const std::size_t target_length = size_field(view, "byteLength", where, true);
    if (src >= buffers.size() || target >= buffers.size()) throw ParseFailure{where + ": a buffer index out of range"};
    if (stride == 0 || stride > 256 || count > (std::size_t(1) << 32) || count * stride != target_length)
      throw ParseFailure{where + ": count times byteStride is not the view's byteLength"};
    if (!sources.count(src)) sources[src] = buffer_bytes(buffers[src], src, bin, glb, name);
    const Bytes& in = sources[src];
    if (offset > in.size() || length > in.size() - offset) throw ParseFailure{where + ": the stream runs past its buffer"};
    // meshoptimizer's codecs store at least a bit per 8 bytes of output (a vertex stream's
    // 2-bit header per group of 16 bytes; an index stream's 4 bits or more per triangle): a
    // view claiming over 256 times its stream's bytes is malformed (and would have us
    // allocate what it claims).
    if (target_length / 256 > length + 256) throw ParseFailure{where + ": more bytes than its stream can hold"};
    const std::size_t declared = size_field(buffers[target], "byteLength", name + ": buffer " + std::to_string(target), true);
    if (target_offset > declared || target_length > declared - target_offset)
      throw ParseFailure{where + ": the view runs past its buffer"};
    if (!decoded.count(target)) {
      // A fallback buffer that holds data keeps its plain views; one without grows to the
      // views decoded into it (not to the size it declares).
      Bytes& fresh = decoded[target];
      if (buffers[target].contains("uri") || (glb && target == 0))
        fresh = target == src ? in : buffer_bytes(buffers[target], target, bin, glb, name);
      if (fresh.size() > declared) fresh.resize(declared);
    }
    Bytes& out = decoded[target];
    if (out.size() < target_offset + target_length) out.resize(target_offset + target_length, 0);
    unsigned char* dst = out.data() + target_offset;
    const unsigned char* stream = in.data() + offset;
    int rc = -1;
    if (mode == "ATTRIBUTES") {
      if (stride % 4) throw ParseFailure{where + ": ATTRIBUTES needs a byteStride that is a multiple of 4"};
      rc = meshopt_decodeVertexBuffer(dst, count, stride, stream, length);
    } else if (mode == "TRIANGLES" || mode == "INDICES") {
      if (stride != 2 && stride != 4) throw ParseFailure{where + ": indices need a byteStride of 2 or 4"};
      if (mode == "TRIANGLES" && count % 3) throw ParseFailure{where + ": TRIANGLES needs a count that is a multiple of 3"};
      rc = mode == "TRIANGLES" ? meshopt_decodeIndexBuffer(dst, count, stride, stream, length)
                               : meshopt_decodeIndexSequence(dst, count, stride, stream, length);
    } else {
      throw ParseFailure{where + ": unknown mode '" + mode + "'"};
    }
    if (rc != 0) throw ParseFailure{where + ": the stream does not decode (meshoptimizer error " + std::to_string(rc) + ")"};
    if (filter == "OCTAHEDRAL" && (stride == 4 || stride == 8)) meshopt_decodeFilterOct(dst, count, stride);
    else if (filter == "QUATERNION" && stride == 8) meshopt_decodeFilterQuat(dst, count, stride);
    else if (filter == "EXPONENTIAL" && stride % 4 == 0) meshopt_decodeFilterExp(dst, count, stride);
    else if (filter != "NONE") throw ParseFailure{where + ": filter '" + filter + "' does not fit a byteStride of " + std::to_string(stride)};
    view["extensions"].erase(kExtension);
    if (view["extensions"].empty()) view.erase("extensions");
  }
  if (decoded.empty()) return std::string(bytes);
  for (auto& [index, data] : decoded) {
    auto& buffer = buffers[index];
    buffer["byteLength"] = data.size();
    buffer["uri"] = "data:application/octet-stream;base64," + base64(data);
    if (buffer.contains("extensions") && buffer["extensions"].is_object()) {
      buffer["extensions"].erase(kExtension);
      if (buffer["extensions"].empty()) buffer.erase("extensions");
    }
  }
  for (const char* list : {"extensionsUsed", "extensionsRequired"})
    if (doc.contains(list) && doc[list].is_array()) {
      nlohmann::json kept = nlohmann::json::array();
      for (const auto& e : doc[list])
        if (!(e.is_string() && e.get<std::string>() == kExtension)) kept.push_back(e);
      doc[list] = kept;
    }
  return with_json(bytes, parts, doc.dump());
}

}  // namespace ballmesh::importers::detail
