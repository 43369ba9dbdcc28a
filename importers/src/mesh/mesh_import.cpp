// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/importers/mesh_import.h>
#include <ballmesh/importers/skinned_mesh.h>

#include <draco/compression/decode.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <array>
#include <functional>
#include <map>
#include <new>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#include "common/text.h"
#include "common/weld.h"
#include "gltf/gltf_data.h"

namespace ballmesh::importers {
namespace {

using detail::Lines;
using detail::ParseFailure;
using detail::accessor_values;
using detail::local_matrix;
using detail::split;
using detail::to_double;
using detail::to_size;

constexpr std::size_t kMaxLine = 1 << 20;

void add_polygon(Mesh& out, const std::vector<std::uint32_t>& poly, const Lines& lines) {
  if (poly.size() < 3) lines.fail("a face needs at least 3 vertices");
  for (std::size_t k = 1; k + 1 < poly.size(); ++k)
    out.triangles.insert(out.triangles.end(), {poly[0], poly[k], poly[k + 1]});
}

void check_indices(const Mesh& m, const std::string& name) {
  for (const std::uint32_t v : m.triangles)
    if (v >= m.vertex_count()) throw ParseFailure{name + ": a face refers to vertex " + std::to_string(v) + " of " + std::to_string(m.vertex_count())};
}

// `normals`, when given, receives the "vn" records in file order (paired with vertices by the
// caller, for point sets).
void parse_obj(std::string_view text, const std::string& name, Mesh& out, std::vector<double>* normals = nullptr) {
  Lines lines(text, name, kMaxLine);
  std::string_view line;
  std::vector<std::uint32_t> poly;
  while (lines.next(line)) {
    const auto f = split(line);
    if (f.empty() || f[0][0] == '#') continue;
    if (f[0] == "vn" && normals) {
      double n[3];
      if (f.size() < 4 || !to_double(f[1], n[0]) || !to_double(f[2], n[1]) || !to_double(f[3], n[2]))
        lines.fail("expected 'vn x y z'");
      normals->insert(normals->end(), n, n + 3);
    } else if (f[0] == "v") {
      double p[3];
      if (f.size() < 4 || !to_double(f[1], p[0]) || !to_double(f[2], p[1]) || !to_double(f[3], p[2]))
        lines.fail("expected 'v x y z'");
      out.positions.insert(out.positions.end(), p, p + 3);
    } else if (f[0] == "f") {
      poly.clear();
      for (std::size_t k = 1; k < f.size(); ++k) {
        const std::string_view idx = f[k].substr(0, f[k].find('/'));
        long long i;
        double d;
        if (!to_double(idx, d) || d != std::floor(d)) lines.fail("expected vertex indices in 'f'");
        // Beyond any vertex count: rejected before the conversion, which would overflow.
        if (std::fabs(d) > 4294967295.0) lines.fail("face index " + std::string(idx) + " out of range");
        i = (long long)d;
        const long long n = (long long)out.vertex_count();
        if (i < 0) i = n + i + 1;  // relative indices
        if (i < 1 || i > n) lines.fail("face index " + std::string(idx) + " out of range");
        poly.push_back(std::uint32_t(i - 1));
      }
      add_polygon(out, poly, lines);
    }
  }
}

// NOFF files carry a normal after each vertex: `normals`, when given, receives them.
void parse_off(std::string_view text, const std::string& name, Mesh& out, std::vector<double>* normals = nullptr) {
  Lines lines(text, name, kMaxLine);
  std::string_view line;
  auto next = [&]() {
    while (lines.next(line)) {
      const auto t = detail::trim(line);
      if (!t.empty() && t[0] != '#') return split(t);
    }
    lines.fail("unexpected end of file");
  };
  auto f = next();
  bool with_normals = false;
  if (!f.empty() && (f[0] == "OFF" || f[0] == "COFF" || f[0] == "NOFF")) {
    with_normals = f[0] == "NOFF";
    f.erase(f.begin());
    if (f.empty()) f = next();
  }
  std::size_t nv, nf;
  if (f.size() < 2 || !to_size(f[0], nv) || !to_size(f[1], nf)) lines.fail("expected 'vertices faces edges'");
  if (nv > text.size() / 4 + 1 || nf > text.size() / 6 + 1) lines.fail("the header counts more than the file can hold");
  for (std::size_t i = 0; i < nv; ++i) {
    const auto v = next();
    double p[3];
    if (v.size() < 3 || !to_double(v[0], p[0]) || !to_double(v[1], p[1]) || !to_double(v[2], p[2])) lines.fail("expected 'x y z'");
    out.positions.insert(out.positions.end(), p, p + 3);
    if (with_normals && normals) {
      double n[3];
      if (v.size() < 6 || !to_double(v[3], n[0]) || !to_double(v[4], n[1]) || !to_double(v[5], n[2]))
        lines.fail("expected 'x y z nx ny nz' (NOFF)");
      normals->insert(normals->end(), n, n + 3);
    }
  }
  std::vector<std::uint32_t> poly;
  for (std::size_t i = 0; i < nf; ++i) {
    const auto v = next();
    std::size_t k;
    if (v.empty() || !to_size(v[0], k) || v.size() < k + 1) lines.fail("expected 'n i1 ... in'");
    poly.clear();
    for (std::size_t j = 0; j < k; ++j) {
      std::size_t idx;
      if (!to_size(v[j + 1], idx) || idx >= nv) lines.fail("face index out of range");
      poly.push_back(std::uint32_t(idx));
    }
    add_polygon(out, poly, lines);
  }
}

// `normals`, when given, receives the vertices' nx, ny, nz (when the file has all three).
void parse_ply(std::string_view bytes, const std::string& name, Mesh& out, std::vector<double>* normals = nullptr) {
  // Header.
  const auto end = bytes.find("end_header");
  if (bytes.substr(0, 3) != "ply" || end == std::string_view::npos) throw ParseFailure{name + ": not a PLY file (no 'ply' ... 'end_header')"};
  std::size_t body = bytes.find('\n', end);
  if (body == std::string_view::npos) throw ParseFailure{name + ": no data after end_header"};
  ++body;
  Lines header(bytes.substr(0, body), name, kMaxLine);
  std::string_view line;
  enum Fmt { Ascii, Binary } fmt = Ascii;
  struct Prop {
    std::string name, type, count_type;
    bool list = false;
  };
  struct Element {
    std::string name;
    std::size_t count = 0;
    std::vector<Prop> props;
  };
  std::vector<Element> elements;
  while (header.next(line)) {
    const auto f = split(line);
    if (f.empty()) continue;
    if (f[0] == "format") {
      if (f.size() < 2) header.fail("expected 'format ascii|binary_little_endian 1.0'");
      if (f[1] == "ascii") fmt = Ascii;
      else if (f[1] == "binary_little_endian") fmt = Binary;
      else header.fail("unsupported PLY format '" + std::string(f[1]) + "' (ascii and binary_little_endian are read)");
    } else if (f[0] == "element") {
      Element e;
      if (f.size() < 3 || !to_size(f[2], e.count)) header.fail("expected 'element name count'");
      if (e.count > bytes.size()) header.fail("element count larger than the file");
      e.name = std::string(f[1]);
      elements.push_back(e);
    } else if (f[0] == "property") {
      if (elements.empty()) header.fail("property before any element");
      Prop p;
      if (f.size() >= 5 && f[1] == "list") {
        p.list = true;
        p.count_type = std::string(f[2]);
        p.type = std::string(f[3]);
        p.name = std::string(f[4]);
      } else if (f.size() >= 3) {
        p.type = std::string(f[1]);
        p.name = std::string(f[2]);
      } else {
        header.fail("expected 'property type name'");
      }
      elements.back().props.push_back(p);
    }
  }
  bool has_normals = false;
  for (const Element& e : elements)
    if (e.name == "vertex") {
      int found = 0;
      for (const Prop& p : e.props) found += !p.list && (p.name == "nx" || p.name == "ny" || p.name == "nz");
      has_normals = found == 3;
    }
  auto size_of = [&](const std::string& t) -> std::size_t {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    throw ParseFailure{name + ": unknown PLY property type '" + t + "'"};
  };
  std::size_t pos = body;
  auto read_binary = [&](const std::string& t) -> double {
    const std::size_t n = size_of(t);
    if (pos + n > bytes.size()) throw ParseFailure{name + ": the binary data ends early"};
    const char* p = bytes.data() + pos;
    pos += n;
    if (t == "char" || t == "int8") { std::int8_t v; std::memcpy(&v, p, 1); return v; }
    if (t == "uchar" || t == "uint8") { std::uint8_t v; std::memcpy(&v, p, 1); return v; }
    if (t == "short" || t == "int16") { std::int16_t v; std::memcpy(&v, p, 2); return v; }
    if (t == "ushort" || t == "uint16") { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
    if (t == "int" || t == "int32") { std::int32_t v; std::memcpy(&v, p, 4); return v; }
    if (t == "uint" || t == "uint32") { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
    if (t == "float" || t == "float32") { float v; std::memcpy(&v, p, 4); return v; }
    double v;
    std::memcpy(&v, p, 8);
    return v;
  };
  Lines data(bytes.substr(body), name, kMaxLine);
  std::vector<std::string_view> fields;
  std::size_t field = 0;
  auto read_ascii = [&]() -> double {
    while (field >= fields.size()) {
      if (!data.next(line)) throw ParseFailure{name + ": the data ends early"};
      fields = split(line);
      field = 0;
    }
    double v;
    if (!to_double(fields[field++], v)) data.fail("expected a number");
    return v;
  };
  auto read = [&](const std::string& t) { return fmt == Binary ? read_binary(t) : read_ascii(); };
  std::vector<std::uint32_t> poly;
  for (const Element& e : elements) {
    for (std::size_t i = 0; i < e.count; ++i) {
      double xyz[3] = {0, 0, 0}, nxyz[3] = {0, 0, 0};
      for (const Prop& p : e.props) {
        if (p.list) {
          const double n = read(p.count_type);
          if (n < 0 || n > 1e6) throw ParseFailure{name + ": a list of " + std::to_string(n) + " items"};
          poly.clear();
          for (std::size_t k = 0; k < std::size_t(n); ++k) {
            const double v = read(p.type);
            if (e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index")) {
              if (v < 0) throw ParseFailure{name + ": a negative vertex index"};
              if (v > 4294967295.0 || v != std::floor(v))
                throw ParseFailure{name + ": vertex index " + std::to_string(v) + " is not a 32-bit index"};
              poly.push_back(std::uint32_t(v));
            }
          }
          if (e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index")) {
            if (poly.size() < 3) throw ParseFailure{name + ": a face with fewer than 3 vertices"};
            for (std::size_t k = 1; k + 1 < poly.size(); ++k) out.triangles.insert(out.triangles.end(), {poly[0], poly[k], poly[k + 1]});
          }
        } else {
          const double v = read(p.type);
          if (e.name == "vertex") {
            if (p.name == "x") xyz[0] = v;
            if (p.name == "y") xyz[1] = v;
            if (p.name == "z") xyz[2] = v;
            if (p.name == "nx") nxyz[0] = v;
            if (p.name == "ny") nxyz[1] = v;
            if (p.name == "nz") nxyz[2] = v;
          }
        }
      }
      if (e.name == "vertex") {
        out.positions.insert(out.positions.end(), xyz, xyz + 3);
        if (normals && has_normals) normals->insert(normals->end(), nxyz, nxyz + 3);
      }
    }
  }
}

// A point set as text: "x y z" or "x y z nx ny nz" per line (blanks or commas between), '#'
// comments. Every line has the same number of values.
void parse_xyz(std::string_view text, const std::string& name, Mesh& out, std::vector<double>& normals) {
  Lines lines(text, name, kMaxLine);
  std::string_view line;
  std::size_t columns = 0;
  while (lines.next(line)) {
    const std::string_view t = detail::trim(line);
    if (t.empty() || t[0] == '#') continue;
    auto f = split(t, t.find(',') != std::string_view::npos ? ',' : ' ');
    for (auto& v : f) v = detail::trim(v);
    if (f.size() != 3 && f.size() != 6) lines.fail("expected 'x y z' or 'x y z nx ny nz'");
    if (columns == 0) columns = f.size();
    if (f.size() != columns) lines.fail("expected " + std::to_string(columns) + " values, as on the first line");
    double v[6];
    for (std::size_t k = 0; k < f.size(); ++k)
      if (!to_double(f[k], v[k]) || !std::isfinite(v[k])) lines.fail("expected a finite number, got '" + std::string(f[k]) + "'");
    out.positions.insert(out.positions.end(), v, v + 3);
    if (columns == 6) normals.insert(normals.end(), v + 3, v + 6);
  }
}


// glTF whose primitives are KHR_draco_mesh_compression: the container and JSON by hand
// (nlohmann/json), each primitive's Draco stream decoded with libdraco, node transforms
// applied down the default scene.
void parse_draco_gltf(std::string_view bytes, const std::string& name, Mesh& out) {
  std::string_view json_text, bin;
  std::string external;  // a .gltf's .bin
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  if (bytes.size() >= 12 && bytes.substr(0, 4) == "glTF") {
    std::size_t at = 12;
    while (at + 8 <= bytes.size()) {
      const std::uint32_t length = u32(at), type = u32(at + 4);
      if (at + 8 + length > bytes.size()) throw ParseFailure{name + ": a GLB chunk runs past the end"};
      const std::string_view chunk = bytes.substr(at + 8, length);
      if (type == 0x4E4F534Au) json_text = chunk;       // "JSON"
      else if (type == 0x004E4942u) bin = chunk;        // "BIN\0"
      at += 8 + length;
    }
  } else {
    json_text = bytes;
  }
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json_text.begin(), json_text.end());
  } catch (const nlohmann::json::exception& e) {
    throw ParseFailure{name + ": " + e.what()};
  }
  try {
    if (bin.empty() && doc.contains("buffers") && !doc["buffers"].empty() && doc["buffers"][0].contains("uri")) {
      const auto slash = name.find_last_of('/');
      const std::string dir = slash == std::string::npos ? "." : name.substr(0, slash);
      std::ifstream in(dir + "/" + doc["buffers"][0]["uri"].get<std::string>(), std::ios::binary);
      if (!in) throw ParseFailure{name + ": cannot read its .bin"};
      std::ostringstream s;
      s << in.rdbuf();
      external = s.str();
      bin = external;
    }
    auto local = [&](const nlohmann::json& n) {
      glm::dmat4 m(1.0);
      if (n.contains("matrix")) {
        double v[16];
        for (int k = 0; k < 16; ++k) v[k] = n["matrix"].at(std::size_t(k)).get<double>();
        return glm::dmat4(glm::make_mat4(v));
      }
      if (n.contains("translation"))
        m = glm::translate(m, glm::dvec3(n["translation"][0].get<double>(), n["translation"][1].get<double>(), n["translation"][2].get<double>()));
      if (n.contains("rotation"))
        m *= glm::mat4_cast(glm::dquat(n["rotation"][3].get<double>(), n["rotation"][0].get<double>(),
                                       n["rotation"][1].get<double>(), n["rotation"][2].get<double>()));
      if (n.contains("scale"))
        m = glm::scale(m, glm::dvec3(n["scale"][0].get<double>(), n["scale"][1].get<double>(), n["scale"][2].get<double>()));
      return m;
    };
    const nlohmann::json& nodes = doc.at("nodes");
    // Split vertices (several normals at one position) need welding; without normals Draco
    // keeps the mesh's own vertices, which welding could wrongly merge where quantization
    // put two of them on one grid point.
    bool split = false;
    std::function<void(std::size_t, const glm::dmat4&, int)> visit = [&](std::size_t index, const glm::dmat4& parent, int depth) {
      if (index >= nodes.size() || depth > 1000) throw ParseFailure{name + ": bad node hierarchy"};
      const nlohmann::json& node = nodes[index];
      const glm::dmat4 world = parent * local(node);
      if (node.contains("mesh")) {
        for (const auto& prim : doc.at("meshes").at(node["mesh"].get<std::size_t>()).at("primitives")) {
          if (!prim.contains("extensions") || !prim["extensions"].contains("KHR_draco_mesh_compression"))
            throw ParseFailure{name + ": a glTF mixing Draco and plain primitives is not read"};
          const auto& ext = prim["extensions"]["KHR_draco_mesh_compression"];
          split = split || ext.at("attributes").contains("NORMAL");
          const auto& view = doc.at("bufferViews").at(ext.at("bufferView").get<std::size_t>());
          const std::size_t offset = view.value("byteOffset", std::size_t(0)), length = view.at("byteLength").get<std::size_t>();
          if (offset > bin.size() || length > bin.size() - offset)
            throw ParseFailure{name + ": a Draco stream runs past its buffer"};
          draco::DecoderBuffer in;
          in.Init(bin.data() + offset, length);
          draco::Decoder decoder;
          auto decoded = decoder.DecodeMeshFromBuffer(&in);
          if (!decoded.ok()) throw ParseFailure{name + ": the Draco stream does not decode"};
          const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
          const draco::PointAttribute* pos = mesh->GetAttributeByUniqueId(ext.at("attributes").at("POSITION").get<int>());
          if (!pos) throw ParseFailure{name + ": the Draco stream has no POSITION attribute"};
          const auto base = std::uint32_t(out.vertex_count());
          for (draco::PointIndex p(0); p < mesh->num_points(); ++p) {
            float xyz[3] = {0, 0, 0};
            pos->ConvertValue<float>(pos->mapped_index(p), 3, xyz);
            const glm::dvec4 w = world * glm::dvec4(xyz[0], xyz[1], xyz[2], 1.0);
            out.positions.insert(out.positions.end(), {w.x, w.y, w.z});
          }
          const std::size_t first = out.triangles.size();
          for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f)
            for (int k = 0; k < 3; ++k) out.triangles.push_back(base + mesh->face(f)[k].value());
          if (glm::determinant(glm::dmat3(world)) < 0)
            for (std::size_t t = first; t + 2 < out.triangles.size(); t += 3) std::swap(out.triangles[t + 1], out.triangles[t + 2]);
        }
      }
      if (node.contains("children"))
        for (const auto& c : node["children"]) visit(c.get<std::size_t>(), world, depth + 1);
    };
    std::vector<std::size_t> roots;
    const std::size_t scene = doc.value("scene", std::size_t(0));
    if (doc.contains("scenes") && scene < doc["scenes"].size() && doc["scenes"][scene].contains("nodes"))
      for (const auto& r : doc["scenes"][scene]["nodes"]) roots.push_back(r.get<std::size_t>());
    for (const std::size_t r : roots) visit(r, glm::dmat4(1.0), 0);
    if (split) detail::weld_equal_positions(out);  // glTF splits vertices to give them several normals
  } catch (const nlohmann::json::exception& e) {
    throw ParseFailure{name + ": unexpected glTF structure (" + std::string(e.what()) + ")"};
  }
}

// A skinned mesh is placed by its skin, not by its node: at the rest pose, as a glTF viewer
// shows a file without playing its animations.
bool parse_skinned_gltf(std::string_view bytes, const std::string& name, Mesh& out) {
  if (bytes.find("\"skin\"") == std::string_view::npos) return false;
  SkinnedMesh skinned;
  if (Status st = import_skinned_mesh(bytes, name, skinned); !st.ok()) {
    if (st.message.find("no node has a skinned mesh") != std::string::npos) return false;
    throw ParseFailure{st.message};
  }
  std::vector<double> rest;
  if (Status st = pose_nodes(skinned.rig, -1, 0.0, rest); !st.ok()) throw ParseFailure{name + ": " + st.message};
  if (Status st = skinned_mesh_at(skinned, rest, out); !st.ok()) throw ParseFailure{name + ": " + st.message};
  return true;
}

void parse_gltf(std::string_view bytes, const std::string& name, Mesh& out) {
  if (parse_skinned_gltf(bytes, name, out)) return;
  if (bytes.find("KHR_draco_mesh_compression") != std::string_view::npos) {
    // Debian's tinygltf cannot load Draco primitives at all: read those files ourselves.
    parse_draco_gltf(bytes, name, out);
    return;
  }
  tinygltf::Model model;
  detail::load_gltf_model(bytes, name, model);  // the GLB container checked first
  std::function<void(int, const glm::dmat4&, int)> visit = [&](int index, const glm::dmat4& parent, int depth) {
    if (index < 0 || std::size_t(index) >= model.nodes.size() || depth > 1000) throw ParseFailure{name + ": bad node hierarchy"};
    const tinygltf::Node& node = model.nodes[std::size_t(index)];
    const glm::dmat4 world = parent * local_matrix(node);
    if (node.mesh >= 0 && std::size_t(node.mesh) < model.meshes.size()) {
      for (const tinygltf::Primitive& prim : model.meshes[std::size_t(node.mesh)].primitives) {
        if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;
        const auto pos = prim.attributes.find("POSITION");
        if (pos == prim.attributes.end()) continue;
        const std::vector<double> p = accessor_values(model, pos->second, name);
        const auto base_vertex = std::uint32_t(out.vertex_count());
        for (std::size_t i = 0; i + 2 < p.size(); i += 3) {
          const glm::dvec4 w = world * glm::dvec4(p[i], p[i + 1], p[i + 2], 1.0);
          out.positions.insert(out.positions.end(), {w.x, w.y, w.z});
        }
        const std::size_t n = p.size() / 3;
        const std::size_t first_index = out.triangles.size();
        if (prim.indices >= 0) {
          for (const double i : accessor_values(model, prim.indices, name)) {
            if (!(i >= 0 && i < double(n)) || i != std::floor(i)) throw ParseFailure{name + ": an index out of range"};
            out.triangles.push_back(base_vertex + std::uint32_t(i));
          }
        } else {
          for (std::size_t i = 0; i < n; ++i) out.triangles.push_back(base_vertex + std::uint32_t(i));
        }
        if (out.triangles.size() % 3) throw ParseFailure{name + ": a primitive's index count is not a multiple of 3"};
        // A mirroring transform turns the winding over: turn it back.
        if (glm::determinant(glm::dmat3(world)) < 0)
          for (std::size_t t = first_index; t + 2 < out.triangles.size(); t += 3) std::swap(out.triangles[t + 1], out.triangles[t + 2]);
      }
    }
    for (const int c : node.children) visit(c, world, depth + 1);
  };
  std::vector<int> roots;
  if (model.defaultScene >= 0 && std::size_t(model.defaultScene) < model.scenes.size()) roots = model.scenes[std::size_t(model.defaultScene)].nodes;
  else for (const auto& s : model.scenes) roots.insert(roots.end(), s.nodes.begin(), s.nodes.end());
  for (const int r : roots) visit(r, glm::dmat4(1.0), 0);
  detail::weld_equal_positions(out);
}


std::string read_whole_file(const std::string& path, bool& ok) {
  std::ifstream in(path, std::ios::binary);
  ok = bool(in);
  std::ostringstream s;
  if (ok) s << in.rdbuf();
  return s.str();
}

std::string lowercase(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Reads the file at `path` whole and hands its bytes and extension to `from_bytes` (one of
// the import_*_bytes below).
template <typename Out, typename FromBytes>
Status import_from_file(const std::string& path, Out& out, FromBytes from_bytes) noexcept {
  try {
    bool opened = false;
    const std::string bytes = read_whole_file(path, opened);
    if (!opened) return {StatusCode::IoError, path + ": cannot open for reading"};
    return from_bytes(bytes, path, detail::lower_extension(path), out);
  } catch (const std::bad_alloc&) {
    return Status::failure(StatusCode::OutOfMemory, path, ": out of memory");
  } catch (const std::exception& e) {
    return Status::failure(StatusCode::IoError, path, ": ", e.what());
  }
}

}  // namespace

Status import_surface_bytes(std::string_view bytes, const std::string& path, const std::string& extension,
                            SurfaceInput& out) noexcept {
  out = {};
  try {
    const std::string ext = lowercase(extension);
    Mesh mesh;
    std::vector<double> normals;
    if (ext == "obj") parse_obj(bytes, path, mesh, &normals);
    else if (ext == "off") parse_off(bytes, path, mesh, &normals);
    else if (ext == "ply") parse_ply(bytes, path, mesh, &normals);
    else if (ext == "gltf" || ext == "glb") parse_gltf(bytes, path, mesh);
    else if (ext == "xyz" || ext == "pts" || ext == "txt") parse_xyz(bytes, path, mesh, normals);
    else return {StatusCode::Unsupported, path + ": unknown surface format (use .ply, .obj, .off, .xyz, .pts, .gltf or .glb)"};
    check_indices(mesh, path);
    for (const double v : mesh.positions)
      if (!std::isfinite(v)) throw ParseFailure{path + ": a vertex has a non-finite coordinate"};
    if (mesh.vertex_count() == 0) throw ParseFailure{path + ": no points in the file"};
    // OBJ normals pair with vertices only in a point set with one normal per point; a mesh's
    // own faces say where outside is.
    if (normals.size() != mesh.positions.size() || !mesh.triangles.empty()) normals.clear();
    out.positions = std::move(mesh.positions);
    out.triangles = std::move(mesh.triangles);
    out.normals = std::move(normals);
    return Status::success();
  } catch (const ParseFailure& f) {
    out = {};
    return Status::failure(StatusCode::ParseError, f.message);
  } catch (const std::bad_alloc&) {
    out = {};
    return Status::failure(StatusCode::OutOfMemory, path, ": out of memory");
  } catch (const std::exception& e) {
    out = {};
    return Status::failure(StatusCode::ParseError, path, ": ", e.what());
  }
}

Status import_surface_file(const std::string& path, SurfaceInput& out) noexcept {
  out = {};
  return import_from_file(path, out, import_surface_bytes);
}

Status import_mesh_bytes(std::string_view bytes, const std::string& path, const std::string& extension,
                         Mesh& out) noexcept {
  out.clear();
  try {
    const std::string ext = lowercase(extension);
    if (ext == "obj") parse_obj(bytes, path, out);
    else if (ext == "off") parse_off(bytes, path, out);
    else if (ext == "ply") parse_ply(bytes, path, out);
    else if (ext == "gltf" || ext == "glb") parse_gltf(bytes, path, out);
    else return {StatusCode::Unsupported, path + ": unknown mesh format (use .obj, .ply, .off, .gltf or .glb)"};
    check_indices(out, path);
    if (out.triangle_count() == 0) {
      out.clear();
      return {StatusCode::ParseError, path + ": no triangles in the file"};
    }
    return Status::success();
  } catch (const ParseFailure& f) {
    out.clear();
    return Status::failure(StatusCode::ParseError, f.message);
  } catch (const std::bad_alloc&) {
    out.clear();
    return Status::failure(StatusCode::OutOfMemory, path, ": out of memory");
  } catch (const std::exception& e) {
    out.clear();
    return Status::failure(StatusCode::ParseError, path, ": ", e.what());
  }
}

Status import_mesh_file(const std::string& path, Mesh& out) noexcept {
  out.clear();
  return import_from_file(path, out, import_mesh_bytes);
}

}  // namespace ballmesh::importers
