// SPDX-License-Identifier: GPL-3.0-or-later
// glTF output: every variant passes the Khronos validator with no error and no warning,
// reads back with tinygltf (meshopt: with meshoptimizer's decoders, here and not through the
// importer), decodes (Draco, meshopt) or dequantizes within its stated bound, keeps the
// volume and the orientation, and stores the mesh's own triangles in render order.
#include <catch2/catch.hpp>

#include <draco/compression/decode.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/exporters/gltf.h>
#include <ballmesh/exporters/tileset.h>
#include <ballmesh/importers/import.h>
#include <ballmesh/importers/mesh_import.h>
#include <ballmesh/mesh_topology.h>
#include <ballmesh/simplify.h>
#include <ballmesh/validate.h>

#include "configurations.h"
#include "khronos_validator.h"
#include "temp_dir.h"

using namespace ballmesh;
using exporters::Encoding;
using exporters::NormalMode;

namespace {

struct Built {
  std::string name;
  std::vector<double> xyzr;
  Mesh mesh;
  BuildStats stats;
};

Built build(const std::string& name, std::vector<double> xyzr) {
  Built b{name, std::move(xyzr), {}, {}};
  Context context;
  const Status s = build_mesh(context, BallsView::from_doubles(b.xyzr.data(), b.xyzr.size() / 4), {},
                              b.mesh, &b.stats);
  REQUIRE(s.ok());
  return b;
}

const std::vector<Built>& meshes() {
  static const std::vector<Built> all = [] {
    std::vector<Built> m;
    Balls ubq;
    REQUIRE(importers::import_balls_file(BALLMESH_SAMPLE_XYZR, {}, ubq).ok());
    m.push_back(build("ubiquitin", ubq.xyzr));
    m.push_back(build("ring", test::core_configurations()[8].xyzr));
    m.push_back(build("polar balls", test::polar_balls(300, 5)));
    m.push_back(build("blob 2000", test::random_blob(2000, 9)));
    return m;
  }();
  return all;
}

std::string temp_dir() { return test::TempDirs::make("gltf"); }

// Runs the Khronos validator; returns its summary line and messages.
std::pair<int, std::string> validate(const std::string& file) { return test::khronos_validator(file); }

std::vector<double> read_accessor(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors[index];
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  const unsigned char* base = m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset;
  const int comps = tinygltf::GetNumComponentsInType(a.type);
  const int size = tinygltf::GetComponentSizeInBytes(a.componentType);
  const int stride = v.byteStride ? int(v.byteStride) : comps * size;
  std::vector<double> out;
  for (std::size_t i = 0; i < a.count; ++i)
    for (int c = 0; c < comps; ++c) {
      const unsigned char* p = base + i * stride + c * size;
      double x = 0;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); x = f; break; }
        case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t s; std::memcpy(&s, p, 2); x = a.normalized ? std::max(s / 32767.0, -1.0) : s; break; }
        case TINYGLTF_COMPONENT_TYPE_BYTE: { std::int8_t s; std::memcpy(&s, p, 1); x = a.normalized ? std::max(s / 127.0, -1.0) : s; break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t s; std::memcpy(&s, p, 2); x = s; break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t s; std::memcpy(&s, p, 4); x = s; break; }
        default: FAIL("unexpected component type");
      }
      out.push_back(x);
    }
  return out;
}

struct Loaded {
  std::vector<double> positions;  // world
  std::vector<std::uint32_t> triangles;
  std::vector<double> balls;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The JSON chunk of a GLB.
nlohmann::json glb_json(const std::string& file) {
  const std::string bytes = slurp(file);
  std::uint32_t json_length = 0;
  REQUIRE(bytes.size() > 20);
  std::memcpy(&json_length, bytes.data() + 12, 4);
  return nlohmann::json::parse(bytes.substr(20, json_length));
}

// An EXT_meshopt_compression file read without tinygltf (which cannot load a fallback buffer
// that holds no data): every view of the primitive decoded with meshoptimizer.
Loaded load_meshopt(const std::string& file, bool binary) {
  const std::string bytes = slurp(file);
  nlohmann::json doc;
  std::string bin;
  if (binary) {
    std::uint32_t json_length = 0, bin_length = 0;
    REQUIRE(bytes.size() > 28);
    std::memcpy(&json_length, bytes.data() + 12, 4);
    doc = nlohmann::json::parse(bytes.substr(20, json_length));
    std::memcpy(&bin_length, bytes.data() + 20 + json_length, 4);
    bin = bytes.substr(28 + json_length, bin_length);
  } else {
    doc = nlohmann::json::parse(bytes);
    bin = slurp(file.substr(0, file.find_last_of('/') + 1) + doc["buffers"][0]["uri"].get<std::string>());
  }
  REQUIRE(doc["buffers"].size() == 2);
  CHECK(doc["buffers"][1]["extensions"]["EXT_meshopt_compression"]["fallback"] == true);
  CHECK(!doc["buffers"][1].contains("uri"));
  auto accessor = [&](int index) {
    const nlohmann::json& a = doc["accessors"][index];
    const nlohmann::json& v = doc["bufferViews"][a["bufferView"].get<int>()];
    REQUIRE(v["buffer"] == 1);
    const nlohmann::json& e = v["extensions"]["EXT_meshopt_compression"];
    const std::size_t count = e["count"], stride = e["byteStride"], length = e["byteLength"];
    const std::size_t offset = e.value("byteOffset", std::size_t(0));
    REQUIRE(offset + length <= bin.size());
    CHECK(count * stride == v["byteLength"].get<std::size_t>());
    std::vector<unsigned char> data(count * stride);
    const auto* stream = reinterpret_cast<const unsigned char*>(bin.data()) + offset;
    if (e["mode"] == "ATTRIBUTES") {
      REQUIRE(meshopt_decodeVertexBuffer(data.data(), count, stride, stream, length) == 0);
      const std::string filter = e.value("filter", std::string("NONE"));
      if (filter == "OCTAHEDRAL") meshopt_decodeFilterOct(data.data(), count, stride);
      if (filter == "EXPONENTIAL") meshopt_decodeFilterExp(data.data(), count, stride);
    } else {
      REQUIRE(e["mode"] == "TRIANGLES");
      REQUIRE(meshopt_decodeIndexBuffer(data.data(), count, stride, stream, length) == 0);
    }
    const int type = a["componentType"];
    const bool normalized = a.value("normalized", false);
    const int comps = a["type"] == "VEC3" ? 3 : 1;
    std::vector<double> out;
    for (std::size_t i = 0; i < a["count"].get<std::size_t>(); ++i)
      for (int c = 0; c < comps; ++c) {
        const unsigned char* p = data.data() + i * stride +
                                 std::size_t(c * tinygltf::GetComponentSizeInBytes(std::uint32_t(type)));
        double x = 0;
        switch (type) {
          case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t q; std::memcpy(&q, p, 2); x = normalized ? std::max(q / 32767.0, -1.0) : q; break; }
          case TINYGLTF_COMPONENT_TYPE_BYTE: { std::int8_t q; std::memcpy(&q, p, 1); x = normalized ? std::max(q / 127.0, -1.0) : q; break; }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t q; std::memcpy(&q, p, 2); x = q; break; }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t q; std::memcpy(&q, p, 4); x = q; break; }
          case TINYGLTF_COMPONENT_TYPE_FLOAT: { float q; std::memcpy(&q, p, 4); x = q; break; }
          default: FAIL("unexpected component type");
        }
        out.push_back(x);
      }
    return out;
  };
  REQUIRE(doc["nodes"].size() == 1);
  const nlohmann::json& node = doc["nodes"][0];
  const nlohmann::json& prim = doc["meshes"][0]["primitives"][0];
  const double s = node.contains("scale") ? node["scale"][0].get<double>() : 1.0;
  CHECK(prim["attributes"].contains("POSITION"));
  Loaded out;
  const std::vector<double> local = accessor(prim["attributes"]["POSITION"]);
  for (std::size_t i = 0; i < local.size(); ++i) out.positions.push_back(node["translation"][i % 3].get<double>() + s * local[i]);
  for (const double i : accessor(prim["indices"])) out.triangles.push_back(std::uint32_t(i));
  if (prim["attributes"].contains("_BALL")) out.balls = accessor(prim["attributes"]["_BALL"]);
  if (prim["attributes"].contains("NORMAL")) {
    // Octahedral int8 normals decode to unit vectors within about a degree.
    const std::vector<double> n = accessor(prim["attributes"]["NORMAL"]);
    for (std::size_t i = 0; i < n.size(); i += 3) CHECK(std::abs(std::hypot(n[i], n[i + 1], n[i + 2]) - 1) < 0.03);
  }
  return out;
}

// Positions and triangles of the file's primitive, in world coordinates.
Loaded load(const std::string& file, bool binary, Encoding encoding, std::string& error) {
  if (encoding == Encoding::Meshopt) return load_meshopt(file, binary);
  tinygltf::TinyGLTF reader;
  tinygltf::Model model;
  std::string warn;
  const bool ok = binary ? reader.LoadBinaryFromFile(&model, &error, &warn, file)
                         : reader.LoadASCIIFromFile(&model, &error, &warn, file);
  Loaded out;
  if (!ok) return out;
  REQUIRE(model.nodes.size() == 1);
  const tinygltf::Node& node = model.nodes[0];
  const std::vector<double> t = node.translation.empty() ? std::vector<double>{0, 0, 0} : node.translation;
  const double s = node.scale.empty() ? 1.0 : node.scale[0];
  const tinygltf::Primitive& prim = model.meshes.at(0).primitives.at(0);
  std::vector<double> local;
  if (encoding == Encoding::Draco) {
    const auto& ext = prim.extensions.at("KHR_draco_mesh_compression");
    const int view = ext.Get("bufferView").GetNumberAsInt();
    const tinygltf::BufferView& v = model.bufferViews[view];
    draco::DecoderBuffer in;
    in.Init(reinterpret_cast<const char*>(model.buffers[v.buffer].data.data() + v.byteOffset), v.byteLength);
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&in);
    REQUIRE(decoded.ok());
    const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
    const int pos_id = ext.Get("attributes").Get("POSITION").GetNumberAsInt();
    const draco::PointAttribute* pos = mesh->GetAttributeByUniqueId(pos_id);
    REQUIRE(pos != nullptr);
    for (draco::PointIndex p(0); p < mesh->num_points(); ++p) {
      float xyz[3];
      pos->GetMappedValue(p, xyz);
      local.insert(local.end(), {xyz[0], xyz[1], xyz[2]});
    }
    for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f)
      for (int k = 0; k < 3; ++k) out.triangles.push_back(mesh->face(f)[k].value());
    CHECK(model.accessors[prim.attributes.at("POSITION")].count == mesh->num_points());
    CHECK(model.accessors[prim.indices].count == 3 * mesh->num_faces());
    if (ext.Get("attributes").Has("_BALL")) {
      const draco::PointAttribute* ball =
          mesh->GetAttributeByUniqueId(ext.Get("attributes").Get("_BALL").GetNumberAsInt());
      REQUIRE(ball != nullptr);
      for (draco::PointIndex p(0); p < mesh->num_points(); ++p) {
        float b;
        ball->ConvertValue<float>(ball->mapped_index(p), 1, &b);
        out.balls.push_back(b);
      }
    }
  } else {
    local = read_accessor(model, prim.attributes.at("POSITION"));
    for (const double i : read_accessor(model, prim.indices)) out.triangles.push_back(std::uint32_t(i));
    if (prim.attributes.count("_BALL")) out.balls = read_accessor(model, prim.attributes.at("_BALL"));
  }
  for (std::size_t i = 0; i < local.size(); ++i) out.positions.push_back(t[i % 3] + s * local[i]);
  return out;
}

// The decoded triangles over their distinct positions (streams split vertices by normal).
Mesh welded(const Loaded& l) {
  std::map<std::array<double, 3>, std::uint32_t> index;
  Mesh m;
  std::vector<std::uint32_t> id(l.positions.size() / 3);
  for (std::size_t v = 0; v < id.size(); ++v) {
    const std::array<double, 3> p = {l.positions[3 * v], l.positions[3 * v + 1], l.positions[3 * v + 2]};
    const auto it = index.emplace(p, std::uint32_t(index.size())).first;
    if (it->second == m.positions.size() / 3) m.positions.insert(m.positions.end(), p.begin(), p.end());
    id[v] = it->second;
  }
  for (const std::uint32_t v : l.triangles) m.triangles.push_back(id[v]);
  return m;
}

std::size_t flat_triangles(const Loaded& l) {
  std::size_t flat = 0;
  for (std::size_t t = 0; t + 2 < l.triangles.size(); t += 3) {
    const double* a = &l.positions[3 * l.triangles[t]];
    const double* b = &l.positions[3 * l.triangles[t + 1]];
    const double* c = &l.positions[3 * l.triangles[t + 2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    flat += u[1] * w[2] - u[2] * w[1] == 0 && u[2] * w[0] - u[0] * w[2] == 0 && u[0] * w[1] - u[1] * w[0] == 0;
  }
  return flat;
}

double area_of(const Mesh& mesh) {
  double area = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const double* p = &mesh.positions[3 * mesh.triangles[3 * t]];
    const double* q = &mesh.positions[3 * mesh.triangles[3 * t + 1]];
    const double* r = &mesh.positions[3 * mesh.triangles[3 * t + 2]];
    const double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, w[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    area += 0.5 * std::hypot(u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]);
  }
  return area;
}

double volume_of(const std::vector<double>& positions, const std::vector<std::uint32_t>& triangles) {
  Mesh m;
  m.positions = positions;
  m.triangles = triangles;
  return mesh_signed_volume(m);
}

// Each stored vertex's candidates: the mesh vertices within `bound` of it, nearest first. The
// nearest alone may be the wrong one: the exporter moves a vertex of a cluster closer than a
// grid step to a free grid point, which can be nearer a neighbour than its own vertex.
// `nearest_distance`: per stored vertex, how far its nearest mesh vertex is (HUGE_VAL: none
// within the bound).
std::vector<std::vector<std::uint32_t>> mesh_vertices_near(const Loaded& l, const Mesh& mesh, double bound,
                                                           std::vector<double>& nearest_distance) {
  const double reach = bound * (1 + 1e-6) + 1e-12, cell = std::max(reach, 1e-9);
  std::map<std::array<long, 3>, std::vector<std::uint32_t>> grid;
  auto key = [&](const double* p) {
    return std::array<long, 3>{long(std::floor(p[0] / cell)), long(std::floor(p[1] / cell)), long(std::floor(p[2] / cell))};
  };
  for (std::uint32_t i = 0; i < mesh.vertex_count(); ++i) grid[key(&mesh.positions[3 * i])].push_back(i);
  const std::size_t n = l.positions.size() / 3;
  std::vector<std::vector<std::uint32_t>> near(n);
  nearest_distance.assign(n, HUGE_VAL);
  for (std::size_t p = 0; p < n; ++p) {
    const auto k = key(&l.positions[3 * p]);
    std::vector<std::pair<double, std::uint32_t>> found;
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz)
          if (const auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz}); it != grid.end())
            for (const std::uint32_t i : it->second) {
              const double d = std::hypot(l.positions[3 * p] - mesh.positions[3 * i],
                                          l.positions[3 * p + 1] - mesh.positions[3 * i + 1],
                                          l.positions[3 * p + 2] - mesh.positions[3 * i + 2]);
              if (d <= reach) found.push_back({d, i});
            }
    std::sort(found.begin(), found.end());
    for (const auto& [d, i] : found) near[p].push_back(i);
    if (!found.empty()) nearest_distance[p] = found[0].first;
  }
  return near;
}

// Stored triangles against the mesh's, each stored corner standing for one of the mesh
// vertices `near` gives it: those that are no mesh triangle in the same cyclic order under any
// such choice (`missing`; where a collapse merged vertices, their stored point stands for one
// of them), and those whose stored normal points against every mesh triangle they match
// (`turned`, a fold). Where a corner has one candidate (all but clusters of vertices closer
// than the bound) the match is the triangle itself.
struct StoredTriangles {
  std::size_t missing = 0, turned = 0;
};
StoredTriangles compare_triangles(const Loaded& l, const Mesh& mesh, const std::vector<std::vector<std::uint32_t>>& near) {
  auto canonical = [](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    if (b < a && b < c) return std::array<std::uint32_t, 3>{b, c, a};
    if (c < a && c < b) return std::array<std::uint32_t, 3>{c, a, b};
    return std::array<std::uint32_t, 3>{a, b, c};
  };
  std::map<std::array<std::uint32_t, 3>, std::size_t> built;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    built[canonical(mesh.triangles[3 * t], mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2])] = t;
  auto normal = [](const double* a, const double* b, const double* c) {
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    return std::array<double, 3>{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  };
  StoredTriangles r;
  for (std::size_t t = 0; t < l.triangles.size(); t += 3) {
    const std::uint32_t a = l.triangles[t], b = l.triangles[t + 1], c = l.triangles[t + 2];
    // Any choice that is a mesh triangle facing the stored one's way is a match; a triangle
    // whose only matches face the other way is turned over.
    const auto ns = normal(&l.positions[3 * a], &l.positions[3 * b], &l.positions[3 * c]);
    bool found = false, facing = false;
    for (const std::uint32_t x : near[a])
      for (const std::uint32_t y : near[b])
        for (const std::uint32_t z : near[c])
          if (const auto it = built.find(canonical(x, y, z)); it != built.end() && !facing) {
            found = true;
            const std::uint32_t* m = &mesh.triangles[3 * it->second];
            const auto nm = normal(&mesh.positions[3 * m[0]], &mesh.positions[3 * m[1]], &mesh.positions[3 * m[2]]);
            facing = ns[0] * nm[0] + ns[1] * nm[1] + ns[2] * nm[2] > 0;
          }
    r.missing += !found;
    r.turned += found && !facing;
  }
  return r;
}

std::size_t file_size(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? std::size_t(st.st_size) : 0;
}

}  // namespace

TEST_CASE("every glTF variant passes the Khronos validator and reads back within its bound", "[exporters][gltf]") {
  const std::string dir = temp_dir();
  struct Variant {
    Encoding encoding;
    NormalMode normals;
    bool binary, ball;
    bool optimize = true;  // render order (false: the build's order, checked corner by corner)
  };
  const std::vector<Variant> variants = {
      {Encoding::Float, NormalMode::Exact, true, false},      {Encoding::Float, NormalMode::Exact, false, true},
      {Encoding::Float, NormalMode::Smooth, true, true},      {Encoding::Float, NormalMode::None, false, false},
      {Encoding::Quantized, NormalMode::Exact, true, true},   {Encoding::Quantized, NormalMode::Smooth, false, false},
      {Encoding::Quantized, NormalMode::None, true, false},   {Encoding::Draco, NormalMode::Exact, true, true},
      {Encoding::Draco, NormalMode::Smooth, false, false},    {Encoding::Draco, NormalMode::None, true, true},
      {Encoding::Meshopt, NormalMode::Exact, true, true},     {Encoding::Meshopt, NormalMode::Smooth, false, false},
      {Encoding::Meshopt, NormalMode::None, true, false},     {Encoding::Float, NormalMode::Exact, true, false, false},
      {Encoding::Meshopt, NormalMode::Exact, false, true, false},
  };
  const char* enc_name[] = {"float", "quantized", "draco", "meshopt"};
  const char* nrm_name[] = {"exact", "smooth", "none"};
  int n = 0;
  for (const Built& b : meshes()) {
    const double original_volume = mesh_signed_volume(b.mesh);
    const double original_area = area_of(b.mesh);
    for (const Variant& v : variants) {
      exporters::GltfOptions o;
      o.encoding = v.encoding;
      o.normals = v.normals;
      o.binary = v.binary;
      o.ball_attribute = v.ball;
      o.ball_count = b.stats.balls;
      o.mode = "tolerance";
      o.tolerance = b.stats.tolerance_used;
      o.max_position_error = 0.1 * b.stats.tolerance_used;
      o.optimize_order = v.optimize;
      const std::string file = dir + "/m" + std::to_string(n++) + (v.binary ? ".glb" : ".gltf");
      INFO(b.name << ": " << enc_name[int(v.encoding)] << ", normals " << nrm_name[int(v.normals)]
                  << (v.binary ? ", glb" : ", gltf+bin") << (v.ball ? ", _BALL" : "")
                  << (v.optimize ? "" : ", build order") << " -> " << file);
      exporters::GltfReport report;
      const Status s = exporters::write_gltf(file, b.mesh, BallsView::from_doubles(b.xyzr.data(), b.xyzr.size() / 4), o, &report);
      INFO(s.message);
      REQUIRE(s.ok());
      // Only int16 grids (quantized, meshopt) may leave out triangles their quantum
      // collapsed (a few, checked below).
      if (v.encoding == Encoding::Float || v.encoding == Encoding::Draco) CHECK(report.collapsed_triangles == 0);
      CHECK(report.collapsed_triangles <= b.mesh.triangle_count() / 1000);
      CHECK(report.triangles + report.collapsed_triangles == b.mesh.triangle_count());
      CHECK(report.position_error_bound <= o.max_position_error);
      // The render order: meshoptimizer's cache figures, better than the build's, or the
      // build's kept (Draco stores its own order).
      const exporters::RenderOrderReport& order = report.order;
      CHECK(order.optimized == (v.optimize && v.encoding != Encoding::Draco));
      CHECK(order.before.acmr > 0.5);
      CHECK(order.before.atvr >= 1.0);
      if (order.optimized) {
        CHECK(order.after.acmr < 0.95 * order.before.acmr);
        CHECK(order.after.atvr < 0.95 * order.before.atvr);
      } else if (v.encoding != Encoding::Draco) {
        CHECK(order.after.acmr == order.before.acmr);
      }
      if (v.encoding == Encoding::Meshopt) CHECK(report.uncompressed_bytes > report.bytes / 2);

      const auto [code, text] = validate(file);
      INFO(text);
      CHECK(code == 0);
      CHECK(text.rfind("errors 0 warnings 0", 0) == 0);

      std::string error;
      const Loaded l = load(file, v.binary, v.encoding, error);
      INFO(error);
      REQUIRE(error.empty());
      CHECK(l.triangles.size() == 3 * report.triangles);
      const double bound = report.position_error_bound * (1 + 1e-6) + 1e-12;
      {
        // What a client decodes is still the mesh: welded by position, a closed oriented
        // manifold with no flat triangle and the mesh's shells and genus.
        const MeshTopologyReport want = analyze_mesh_topology(b.mesh);
        const MeshTopologyReport got = analyze_mesh_topology(welded(l));
        CHECK(got.closed_manifold());
        CHECK(got.shells == want.shells);
        CHECK(got.total_genus == want.total_genus);
        CHECK(flat_triangles(l) == 0);
      }
      if (!v.optimize && report.collapsed_triangles == 0) {
        // Stored triangles are the mesh's, in order: compare corner by corner (meshopt's
        // index codec may start a triangle at another corner: the best of the rotations).
        double worst = 0;
        for (std::size_t t = 0; t < l.triangles.size(); t += 3) {
          double best = HUGE_VAL;
          for (int r = 0; r < (v.encoding == Encoding::Meshopt ? 3 : 1); ++r) {
            double corner_worst = 0;
            for (int c = 0; c < 3; ++c) {
              const std::uint32_t a = l.triangles[t + std::size_t((c + r) % 3)], m = b.mesh.triangles[t + std::size_t(c)];
              double d2 = 0;
              for (int k = 0; k < 3; ++k) d2 += std::pow(l.positions[3 * a + k] - b.mesh.positions[3 * m + k], 2);
              corner_worst = std::max(corner_worst, std::sqrt(d2));
            }
            best = std::min(best, corner_worst);
          }
          worst = std::max(worst, best);
        }
        CHECK(worst <= bound);
      } else {
        // Draco and the render order reorder, and int16 may leave triangles out: every
        // decoded point must lie within the bound of a mesh vertex.
        std::vector<double> nearest;
        const auto near = mesh_vertices_near(l, b.mesh, bound, nearest);
        double worst = 0;
        for (const double d : nearest) worst = std::max(worst, d);
        CHECK(worst <= bound);
        {
          // Reordered, not changed (Draco renumbers too): each stored triangle is one of the
          // mesh's, with its orientation (it may start at another corner), none turned over,
          // and all of them are there but the ones a collapse left out.
          const StoredTriangles st = compare_triangles(l, b.mesh, near);
          CHECK(st.turned == 0);
          if (report.collapsed_triangles == 0) CHECK(st.missing == 0);
        }
      }
      // Volume and orientation survive: positive, and close to the mesh's. Float and Draco
      // round each coordinate to nearest, and the changes cancel (within 1e-3 of it). int16
      // rounding pushes vertices outwards where it can (the mesh's triangles sag inside the
      // spheres): the volume grows, by at most the bound times the area (the first-order bound
      // of moving every point of a surface by at most the bound).
      const double volume = volume_of(l.positions, l.triangles);
      CHECK(volume > 0);
      const bool on_grid = v.encoding == Encoding::Quantized || v.encoding == Encoding::Meshopt;
      if (on_grid) {
        CHECK(volume > original_volume);
        CHECK(volume - original_volume <= bound * original_area);
      } else {
        CHECK(std::abs(volume - original_volume) <= 1e-3 * original_volume);
      }
      if (v.ball) {
        REQUIRE(l.balls.size() == l.positions.size() / 3);
        for (const double ball : l.balls) CHECK(ball < double(b.stats.balls));
        if (on_grid) {
          // Outwards: most stored vertices lie outside the sphere of their ball (rounding to
          // nearest would leave about half of them inside).
          std::size_t outside = 0;
          for (std::size_t i = 0; i < l.balls.size(); ++i) {
            const double* c = &b.xyzr[4 * std::size_t(l.balls[i])];
            outside += std::hypot(l.positions[3 * i] - c[0], l.positions[3 * i + 1] - c[1], l.positions[3 * i + 2] - c[2]) > c[3];
          }
          INFO("outside their sphere: " << outside << " of " << l.balls.size());
          CHECK(outside >= 0.7 * double(l.balls.size()));
        }
      }
    }
  }
}

TEST_CASE("int16 files of a molecule whose rounding turns a triangle over keep every triangle's orientation", "[exporters][gltf][turned]") {
  // apbs-1a63: at int16's finest grid one thin triangle's corner rounds across its opposite
  // edge; the exporter moves it to another corner of its cell.
  Balls molecule;
  REQUIRE(importers::import_balls_file(std::string(BALLMESH_SHARED_DATA) + "/molecules/apbs-1a63.pqr", {}, molecule).ok());
  const Built b = build("apbs-1a63", molecule.xyzr);
  const std::string dir = temp_dir();
  for (const Encoding e : {Encoding::Quantized, Encoding::Meshopt}) {
    exporters::GltfOptions o;
    o.encoding = e;
    o.max_position_error = 0.1 * b.stats.tolerance_used;
    exporters::GltfReport report;
    const std::string file = dir + "/molecule.glb";
    const Status s = exporters::write_gltf(file, b.mesh, BallsView::from_doubles(b.xyzr.data(), b.xyzr.size() / 4), o, &report);
    INFO(int(e) << ": " << s.message);
    REQUIRE(s.ok());
    CHECK(!report.float_positions);
    std::string error;
    const Loaded l = load(file, true, e, error);
    REQUIRE(error.empty());
    // Each stored vertex to the mesh vertices it may store (within the bound).
    std::vector<double> nearest;
    const auto near = mesh_vertices_near(l, b.mesh, report.position_error_bound, nearest);
    for (const double d : nearest) CHECK(d <= report.position_error_bound * (1 + 1e-6));
    const StoredTriangles st = compare_triangles(l, b.mesh, near);
    CHECK(st.turned == 0);
    if (report.collapsed_triangles == 0) CHECK(st.missing == 0);
    CHECK(analyze_mesh_topology(welded(l)).closed_manifold());
  }
}

namespace {

// A meshopt file of `b` at `budget`, int16 with every triangle, read back: it must still be
// the mesh (closed, the mesh's shells and genus, passed by the validator at the tolerance
// plus the stated bound). Returns the grid step (the node's scale).
double meshopt_keeps_the_mesh(const Built& b, double budget) {
  const BallsView balls = BallsView::from_doubles(b.xyzr.data(), b.xyzr.size() / 4);
  const std::string dir = temp_dir();
  exporters::GltfOptions o;
  o.encoding = Encoding::Meshopt;
  o.max_position_error = budget;
  exporters::GltfReport report;
  const std::string file = dir + "/blob.glb";
  REQUIRE(exporters::write_gltf(file, b.mesh, balls, o, &report).ok());
  CHECK(!report.float_positions);
  CHECK(report.collapsed_triangles == 0);
  CHECK(report.triangles == b.mesh.triangle_count());
  CHECK(report.position_error_bound <= budget);
  Mesh read;
  REQUIRE(importers::import_mesh_file(file, read).ok());
  const MeshTopologyReport built = analyze_mesh_topology(b.mesh), stored = analyze_mesh_topology(read);
  CHECK(stored.closed_manifold());
  CHECK(stored.shells == built.shells);
  CHECK(stored.total_genus == built.total_genus);
  Context context;
  ValidationOptions vo;
  vo.max_error = b.stats.tolerance_used + report.position_error_bound;
  ValidationReport v;
  REQUIRE(validate_mesh(context, balls, read, vo, v).ok());
  INFO(v.failures);
  CHECK(v.passed);
  const nlohmann::json doc = glb_json(file);
  return doc["nodes"][0]["scale"][0].get<double>();
}

}  // namespace

TEST_CASE("vertices that round to one grid point are parted and a coarse grid keeps every triangle", "[exporters][gltf][meshopt]") {
  // A blob of 10,000 balls at a 0.00129 budget (gltfpack's 14-bit bound on it): rounding to
  // the budget's 0.00149 grid puts 23 vertices on points shared with others. Parted (moved to a
  // free point within the budget), the file keeps every triangle on a grid an eighth of a bit
  // finer (0.00136); without parting, the grid shrank to 0.00081 and 28 triangles were still
  // left out.
  const double budget = 0.00129;
  const double step = meshopt_keeps_the_mesh(build("blob 10000", test::random_blob(10000, 10000)), budget);
  // Within two eighth-bit steps of the budget's grid.
  INFO("grid step " << step);
  CHECK(step >= 0.84 * 2 * budget / std::sqrt(3.0));
}

TEST_CASE("int16 holds a 100k blob whose smallest voids round to one grid point", "[exporters][gltf][meshopt]") {
  // Among the 3,843 voids of this blob, a few are tetrahedra of four triangles smaller than
  // int16's finest step: all four corners round to one point, and no single vertex can leave
  // it (each of its triangles keeps two corners together). Moved together, each to a corner
  // of its own cell, they make the void again, and the whole mesh fits int16; before, the
  // file fell back to float32 positions (4.6 MB instead of 3.1 MB).
  const Built b = build("blob 100000", test::random_blob(100000, 100000));
  meshopt_keeps_the_mesh(b, 0.1 * b.stats.tolerance_used);
}

TEST_CASE("meshopt stores a mesh that int16 cannot hold as exponent-filtered float32, still the mesh", "[exporters][gltf][meshopt]") {
  // Two small balls 1,000 units from a third: int16's finest step (0.015) is coarser than the
  // spacing of their vertices along the arc where they meet, at a tolerance of 1e-3.
  std::vector<double> xyzr = {0, 0, 0, 1, 1, 0, 0, 1, 1000, 0, 0, 1};
  Built b{"far apart", xyzr, {}, {}};
  {
    Context context;
    BuildOptions options;
    options.tolerance = 1e-3;
    REQUIRE(build_mesh(context, BallsView::from_doubles(b.xyzr.data(), 3), options, b.mesh, &b.stats).ok());
  }
  const std::string dir = temp_dir();
  const BallsView balls = BallsView::from_doubles(b.xyzr.data(), 3);
  exporters::GltfOptions quantized;
  quantized.encoding = Encoding::Quantized;
  CHECK(exporters::write_gltf(dir + "/q.glb", b.mesh, balls, quantized).code == StatusCode::Unsupported);
  exporters::GltfOptions o;
  o.encoding = Encoding::Meshopt;
  o.max_position_error = 1e-3;
  exporters::GltfReport report;
  const Status s = exporters::write_gltf(dir + "/m.glb", b.mesh, balls, o, &report);
  INFO(s.message);
  REQUIRE(s.ok());
  CHECK(report.float_positions);
  CHECK(report.position_error_bound <= o.max_position_error);
  CHECK(report.bytes < report.uncompressed_bytes);
  CHECK(slurp(dir + "/m.glb").find("\"filter\":\"EXPONENTIAL\"") != std::string::npos);
  const auto [code, text] = validate(dir + "/m.glb");
  INFO(text);
  CHECK(code == 0);
  const Loaded l = load_meshopt(dir + "/m.glb", true);
  const MeshTopologyReport want = analyze_mesh_topology(b.mesh), got = analyze_mesh_topology(welded(l));
  CHECK(got.closed_manifold());
  CHECK(got.shells == want.shells);
  CHECK(got.total_genus == want.total_genus);
  CHECK(flat_triangles(l) == 0);
  CHECK(std::abs(volume_of(l.positions, l.triangles) - mesh_signed_volume(b.mesh)) <= 1e-4 * mesh_signed_volume(b.mesh));
  // The importer decodes the filter too.
  Mesh read;
  REQUIRE(importers::import_mesh_file(dir + "/m.glb", read).ok());
  CHECK(read.triangle_count() == report.triangles);
}

TEST_CASE("colliders in the file read back: the balls as the same balls, the mesh as the same mesh", "[exporters][gltf][colliders]") {
  const Built& b = meshes()[0];
  const BallsView balls = BallsView::from_doubles(b.xyzr.data(), b.xyzr.size() / 4);
  const std::string dir = temp_dir();
  for (const Encoding e : {Encoding::Float, Encoding::Meshopt}) {
    INFO(int(e));
    exporters::GltfOptions o;
    o.encoding = e;
    o.colliders = exporters::Colliders::Balls;
    REQUIRE(exporters::write_gltf(dir + "/balls.glb", b.mesh, balls, o).ok());
    const auto [code, text] = validate(dir + "/balls.glb");
    INFO(text);
    CHECK(code == 0);
    // The glTF sphere importer reads the colliders: every ball, exactly.
    Balls back;
    REQUIRE(importers::import_balls_file(dir + "/balls.glb", {}, back).ok());
    CHECK(back.xyzr == b.xyzr);
    // The mesh importer reads the mesh and not the spheres (they have no mesh).
    Mesh mesh;
    REQUIRE(importers::import_mesh_file(dir + "/balls.glb", mesh).ok());
    CHECK(mesh.triangle_count() + (e == Encoding::Meshopt ? 10 : 0) >= b.mesh.triangle_count());
    CHECK(mesh.triangle_count() <= b.mesh.triangle_count());

    o.colliders = exporters::Colliders::Mesh;
    REQUIRE(exporters::write_gltf(dir + "/mesh.glb", b.mesh, balls, o).ok());
    const auto [code2, text2] = validate(dir + "/mesh.glb");
    INFO(text2);
    CHECK(code2 == 0);
    const nlohmann::json doc = glb_json(dir + "/mesh.glb");
    REQUIRE(doc["nodes"].size() == 1);
    CHECK(doc["nodes"][0]["mesh"] == 0);
    CHECK(doc["nodes"][0]["extensions"]["KHR_physics_rigid_bodies"]["collider"]["geometry"]["node"] == 0);
    Mesh collider;
    REQUIRE(importers::import_mesh_file(dir + "/mesh.glb", collider).ok());
    CHECK(analyze_mesh_topology(collider).closed_manifold());
    CHECK(collider.triangle_count() == mesh.triangle_count());
    Balls none;
    CHECK(importers::import_balls_file(dir + "/mesh.glb", {}, none).code == StatusCode::ParseError);
  }
  // A skinned file keeps the balls on their joints instead; a skinned mesh as its own
  // collider is refused.
  exporters::GltfOptions o;
  o.colliders = exporters::Colliders::Balls;
  CHECK(exporters::write_gltf(dir + "/x.glb", b.mesh, BallsView{}, o).code == StatusCode::InvalidArgument);
}

TEST_CASE("levels of detail go to one file with MSFT_lod, each level its own mesh of the union", "[exporters][gltf][lod]") {
  Balls ubq;
  REQUIRE(importers::import_balls_file(BALLMESH_SAMPLE_XYZR, {}, ubq).ok());
  const BallsView balls = ubq.view();
  std::vector<Mesh> meshes(3);
  std::vector<double> errors;
  Context context;
  for (std::size_t i = 0; i < 3; ++i) {
    BuildOptions b;
    if (i < 2) b.relative_tolerance = i == 0 ? 1e-3 : 4e-3;
    else b.mode = MeshMode::Paper;
    BuildStats stats;
    REQUIRE(build_mesh(context, balls, b, meshes[i], &stats).ok());
    errors.push_back(i < 2 ? stats.tolerance_used : 1.0);
  }
  CHECK(meshes[1].triangle_count() < meshes[0].triangle_count() / 2);
  const std::string dir = temp_dir();
  for (const Encoding e : {Encoding::Float, Encoding::Meshopt}) {
    INFO(int(e));
    std::vector<exporters::GltfLevel> levels;
    for (std::size_t i = 0; i < 3; ++i) levels.push_back({&meshes[i], balls, errors[i], 0.1 * errors[i]});
    exporters::GltfOptions o;
    o.encoding = e;
    exporters::GltfLodReport report;
    const std::string file = dir + "/lod.glb";
    REQUIRE(exporters::write_gltf_lods(file, levels, o, &report).ok());
    REQUIRE(report.levels.size() == 3);
    std::size_t sum = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      CHECK(report.levels[i].triangles + report.levels[i].collapsed_triangles == meshes[i].triangle_count());
      CHECK(report.levels[i].position_error_bound <= 0.1 * errors[i] * (1 + 1e-9));
      sum += report.levels[i].bytes;
    }
    CHECK(sum < report.bytes);
    const auto [code, text] = validate(file);
    INFO(text);
    CHECK(code == 0);
    // The JSON: MSFT_lod on the scene's one node, naming the coarser nodes, and the
    // coverage hint from the documented rule.
    const nlohmann::json doc = glb_json(file);
    CHECK(doc["scenes"][0]["nodes"] == nlohmann::json::array({0}));
    CHECK(doc["nodes"][0]["extensions"]["MSFT_lod"]["ids"] == nlohmann::json::array({1, 2}));
    const nlohmann::json coverage = doc["nodes"][0]["extras"]["MSFT_screencoverage"];
    REQUIRE(coverage.size() == 3);
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (std::size_t v = 0; v < meshes[0].vertex_count(); ++v)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], meshes[0].positions[3 * v + std::size_t(k)]);
        hi[k] = std::max(hi[k], meshes[0].positions[3 * v + std::size_t(k)]);
      }
    const double size = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    const double e1 = errors[1] + report.levels[1].position_error_bound;
    CHECK(coverage[0].get<double>() == Approx(std::min(1.0, size / (e1 * 1080))));
    CHECK(coverage[1].get<double>() <= coverage[0].get<double>());
    CHECK(coverage[2].get<double>() == Approx(1.0 / 1080));
    CHECK(report.screen_coverage.size() == 3);
    for (std::size_t i = 1; i < 3; ++i) {
      CHECK(doc["nodes"][i]["mesh"] == i);
      CHECK(doc["nodes"][i]["extras"]["error"].get<double>() ==
            Approx(errors[i] + report.levels[i].position_error_bound));
    }
    // A client without MSFT_lod draws the scene: the finest level (ballmesh's importer too).
    Mesh read;
    REQUIRE(importers::import_mesh_file(file, read).ok());
    CHECK(read.triangle_count() == report.levels[0].triangles);
    CHECK(analyze_mesh_topology(read).closed_manifold());
  }
  CHECK(exporters::write_gltf_lods(dir + "/none.glb", {}, exporters::GltfOptions{}).code == StatusCode::InvalidArgument);
}

// What three.js's GLTFLoader (with MeshoptDecoder and DRACOLoader, tests/gltf/threejs_mesh.mjs)
// makes of a file: triangles, closed, normals, volume, bounds.
nlohmann::json threejs_load(const std::string& file) {
  const std::string cmd =
      std::string(BALLMESH_NODE) + " " + BALLMESH_THREEJS_MESH_SCRIPT + " " + BALLMESH_NPM_PREFIX + " '" + file + "' 2>&1";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  char line[4096];
  while (fgets(line, sizeof line, p)) out += line;
  const int status = pclose(p);
  INFO(file << ": " << out);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  return nlohmann::json::parse(out);
}

TEST_CASE("three.js's GLTFLoader reads every encoding as the closed mesh", "[exporters][gltf][threejs]") {
  const std::string dir = temp_dir();
  struct Variant {
    Encoding encoding;
    bool binary;
  };
  // The last two: a meshopt file with ball colliders, and one of two levels of detail
  // (MSFT_lod, which three.js ignores: it draws the scene's finest level).
  const std::vector<Variant> variants = {{Encoding::Float, true},   {Encoding::Quantized, false}, {Encoding::Draco, true},
                                         {Encoding::Meshopt, true}, {Encoding::Meshopt, false}, {Encoding::Meshopt, true},
                                         {Encoding::Meshopt, true}};
  int n = 0;
  for (std::size_t which : {std::size_t(0), std::size_t(1)}) {
    const Built& b = meshes()[which];
    const double volume = mesh_signed_volume(b.mesh), area = area_of(b.mesh);
    const BallsView balls = BallsView::from_doubles(b.xyzr.data(), b.xyzr.size() / 4);
    Mesh coarse;
    {
      Context context;
      BuildOptions coarser;
      coarser.tolerance = 4 * b.stats.tolerance_used;
      REQUIRE(build_mesh(context, balls, coarser, coarse).ok());
    }
    for (std::size_t k = 0; k < variants.size(); ++k) {
      const Variant& v = variants[k];
      exporters::GltfOptions o;
      o.encoding = v.encoding;
      o.binary = v.binary;
      o.max_position_error = 0.1 * b.stats.tolerance_used;
      const std::string file = dir + "/t" + std::to_string(n++) + (v.binary ? ".glb" : ".gltf");
      exporters::GltfReport report;
      if (k == variants.size() - 1) {
        exporters::GltfLodReport lod;
        REQUIRE(exporters::write_gltf_lods(file, {{&b.mesh, balls, b.stats.tolerance_used, 0},
                                                  {&coarse, balls, 4 * b.stats.tolerance_used, 0}},
                                           o, &lod).ok());
        report = lod.levels[0];
      } else {
        if (k == variants.size() - 2) o.colliders = exporters::Colliders::Balls;
        REQUIRE(exporters::write_gltf(file, b.mesh, balls, o, &report).ok());
      }
      INFO(b.name << ", encoding " << int(v.encoding) << ", " << file);
      const nlohmann::json got = threejs_load(file);
      CHECK(got["triangles"] == report.triangles);
      CHECK(got["closed"] == true);
      CHECK(got["normals"] == true);
      // three.js decodes what ballmesh's reader decodes (float32 arithmetic aside), and that is
      // the mesh within the encoding's bound (int16 grows it, as the variant test says why).
      Mesh mine;
      REQUIRE(importers::import_mesh_file(file, mine).ok());
      const double stored = mesh_signed_volume(mine);
      CHECK(std::abs(got["volume"].get<double>() - stored) <= 1e-6 * stored);
      if (v.encoding == Encoding::Quantized || v.encoding == Encoding::Meshopt) {
        CHECK(stored > volume);
        CHECK(stored - volume <= report.position_error_bound * area);
      } else {
        CHECK(std::abs(stored - volume) <= 1e-3 * volume);
      }
      // The bounds three.js computes are the mesh's within the encoding's bound.
      for (int k = 0; k < 3; ++k) {
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (std::size_t i = std::size_t(k); i < b.mesh.positions.size(); i += 3) {
          lo = std::min(lo, b.mesh.positions[i]);
          hi = std::max(hi, b.mesh.positions[i]);
        }
        const double slack = report.position_error_bound * (1 + 1e-6) + 1e-6 * (hi - lo);
        CHECK(std::abs(got["min"][k].get<double>() - lo) <= slack);
        CHECK(std::abs(got["max"][k].get<double>() - hi) <= slack);
      }
    }
  }
}

TEST_CASE("glTF output is deterministic", "[exporters][gltf][determinism]") {
  const Built& b = meshes()[0];
  const std::string dir = temp_dir();
  for (const Encoding e : {Encoding::Float, Encoding::Quantized, Encoding::Draco, Encoding::Meshopt}) {
    exporters::GltfOptions o;
    o.encoding = e;
    o.ball_attribute = true;
    const BallsView balls = BallsView::from_doubles(b.xyzr.data(), b.xyzr.size() / 4);
    REQUIRE(exporters::write_gltf(dir + "/a.glb", b.mesh, balls, o).ok());
    REQUIRE(exporters::write_gltf(dir + "/b.glb", b.mesh, balls, o).ok());
    std::ifstream fa(dir + "/a.glb", std::ios::binary), fb(dir + "/b.glb", std::ios::binary);
    std::stringstream sa, sb;
    sa << fa.rdbuf();
    sb << fb.rdbuf();
    CHECK(sa.str() == sb.str());
    CHECK(!sa.str().empty());
  }
}

TEST_CASE("glTF output to an unwritable place fails and leaves the old file", "[exporters][gltf][atomic]") {
  const Built& b = meshes()[1];
  const std::string dir = temp_dir();
  const BallsView balls = BallsView::from_doubles(b.xyzr.data(), b.xyzr.size() / 4);
  const Status missing = exporters::write_gltf(dir + "/no/such/dir/x.glb", b.mesh, balls, {});
  CHECK(missing.code == StatusCode::IoError);
  exporters::GltfOptions text;
  text.binary = false;
  CHECK(exporters::write_gltf(dir + "/no/such/dir/x.gltf", b.mesh, balls, text).code == StatusCode::IoError);
  // A write that fails halfway (the file size limit) leaves the old file, .glb or .gltf with
  // its .bin, as it was and nothing else beside it.
  const std::string existing = dir + "/old.glb";
  { std::ofstream(existing) << "old"; }
  { std::ofstream(dir + "/old.gltf") << "old"; }
  { std::ofstream(dir + "/old.bin") << "old"; }
  {
    const test::FileSizeLimit limit(64);
    CHECK(exporters::write_gltf(existing, b.mesh, balls, {}).code == StatusCode::IoError);
    CHECK(exporters::write_gltf(dir + "/old.gltf", b.mesh, balls, text).code == StatusCode::IoError);
  }
  for (const char* name : {"/old.glb", "/old.gltf", "/old.bin"}) {
    std::ifstream in(dir + name);
    std::string content;
    in >> content;
    CHECK(content == "old");
  }
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  CHECK(entries == 3);
  // Sizes as reported.
  exporters::GltfReport report;
  REQUIRE(exporters::write_gltf(dir + "/t.gltf", b.mesh, balls, text, &report).ok());
  CHECK(report.bytes == file_size(dir + "/t.gltf") + file_size(dir + "/t.bin"));
}

TEST_CASE("write_gltf rejects bad options and meshes", "[exporters][gltf][invalid]") {
  const Built& b = meshes()[1];
  const BallsView balls = BallsView::from_doubles(b.xyzr.data(), b.xyzr.size() / 4);
  exporters::GltfOptions o;
  o.draco_speed = 11;
  CHECK(exporters::write_gltf("/tmp/x.glb", b.mesh, balls, o).code == StatusCode::InvalidArgument);
  CHECK(exporters::write_gltf("/tmp/x.glb", Mesh{}, balls, {}).code == StatusCode::InvalidArgument);
  // Sphere normals need the balls.
  CHECK(exporters::write_gltf("/tmp/x.glb", b.mesh, BallsView{}, {}).code == StatusCode::InvalidArgument);
}

TEST_CASE("_BALL above 65,535 balls is stored as FLOAT and names the ball each vertex lies on", "[exporters][gltf][ball]") {
  // The ring's mesh, its balls moved to indices from 70,000 on behind far-away unused ones.
  const Built& ring = meshes()[1];
  constexpr std::uint32_t kOffset = 70000;
  std::vector<double> xyzr;
  for (std::uint32_t i = 0; i < kOffset; ++i) xyzr.insert(xyzr.end(), {1e6 + i, 0, 0, 0.1});
  xyzr.insert(xyzr.end(), ring.xyzr.begin(), ring.xyzr.end());
  Mesh mesh = ring.mesh;
  for (std::uint32_t& b : mesh.triangle_ball) b += kOffset;
  for (std::uint32_t& b : mesh.vertex_balls)
    if (b != Mesh::no_ball) b += kOffset;
  const BallsView balls = BallsView::from_doubles(xyzr.data(), xyzr.size() / 4);
  const std::string dir = temp_dir();
  for (const Encoding e : {Encoding::Float, Encoding::Quantized, Encoding::Draco, Encoding::Meshopt}) {
    exporters::GltfOptions o;
    o.encoding = e;
    o.ball_attribute = true;
    exporters::GltfReport report;
    REQUIRE(exporters::write_gltf(dir + "/ball.glb", mesh, balls, o, &report).ok());
    std::string error;
    const Loaded l = load(dir + "/ball.glb", true, e, error);
    INFO(int(e) << ": " << error);
    REQUIRE(l.balls.size() == l.positions.size() / 3);
    for (std::size_t v = 0; v < l.balls.size(); ++v) {
      const double b = l.balls[v];
      REQUIRE(b == std::floor(b));
      REQUIRE(b >= kOffset);
      REQUIRE(b < double(xyzr.size() / 4));
      const double* c = &xyzr[4 * std::size_t(b)];
      const double* p = &l.positions[3 * v];
      const double d = std::sqrt((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2]));
      CHECK(std::fabs(d - c[3]) <= report.position_error_bound + 1e-6 * c[3]);
    }
  }
  // The accessor is FLOAT (glTF keeps UNSIGNED_INT for indices).
  tinygltf::TinyGLTF reader;
  tinygltf::Model model;
  std::string err, warn;
  exporters::GltfOptions o;
  o.ball_attribute = true;
  REQUIRE(exporters::write_gltf(dir + "/ball.glb", mesh, balls, o).ok());
  REQUIRE(reader.LoadBinaryFromFile(&model, &err, &warn, dir + "/ball.glb"));
  const auto& prim = model.meshes.at(0).primitives.at(0);
  CHECK(model.accessors.at(prim.attributes.at("_BALL")).componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
}

TEST_CASE("a simplified mesh's stored vertices take their normals from spheres they lie on", "[exporters][gltf][simplify]") {
  // Simplified triangles span several spheres; a corner's exact normal must come from one its
  // vertex lies on (the _BALL a copy names), not from a sphere the triangle merely leans on.
  std::vector<double> xyzr;
  {
    Balls balls;
    REQUIRE(importers::import_balls_file(std::string(BALLMESH_SHARED_DATA) + "/ma/camilaceles-hand-qmat-1000.ma", {}, balls).ok());
    for (std::size_t i = 0; i < balls.size(); ++i) {
      double b[4];
      read_ball(balls.view(), i, b);
      xyzr.insert(xyzr.end(), b, b + 4);
    }
  }
  const BallsView balls = BallsView::from_doubles(xyzr.data(), xyzr.size() / 4);
  Context context;
  BuildOptions bo;
  bo.relative_tolerance = 8e-3;
  Mesh built, simplified;
  BuildStats stats;
  REQUIRE(build_mesh(context, balls, bo, built, &stats).ok());
  SimplifyOptions so;
  so.max_error = 2 * stats.tolerance_used;
  REQUIRE(simplify_within_union(context, balls, built, so, simplified).ok());
  std::size_t spanning = 0;  // triangles whose corners do not all lie on the triangle's ball
  for (std::size_t t = 0; t < simplified.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t* vb = &simplified.vertex_balls[3 * simplified.triangles[3 * t + std::size_t(k)]];
      const std::uint32_t b = simplified.triangle_ball[t];
      if (vb[0] != b && vb[1] != b && vb[2] != b) {
        ++spanning;
        break;
      }
    }
  INFO(spanning << " of " << simplified.triangle_count() << " triangles span spheres");
  REQUIRE(spanning > 0);  // else this test would not see the rule
  const std::string dir = temp_dir();
  exporters::GltfOptions o;
  o.ball_attribute = true;
  REQUIRE(exporters::write_gltf(dir + "/simplified.glb", simplified, balls, o).ok());
  std::string error;
  const Loaded l = load(dir + "/simplified.glb", true, Encoding::Float, error);
  REQUIRE(l.balls.size() == l.positions.size() / 3);
  std::size_t off = 0;
  for (std::size_t v = 0; v < l.balls.size(); ++v) {
    const double* c = &xyzr[4 * std::size_t(l.balls[v])];
    const double* p = &l.positions[3 * v];
    const double d = std::sqrt((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2]));
    off += std::fabs(d - c[3]) > 1e-6 * c[3];
  }
  CHECK(off == 0);
  CHECK(validate(dir + "/simplified.glb").first == 0);
  // As --lod writes a far level: meshopt, which three.js reads as the same closed mesh.
  o.encoding = Encoding::Meshopt;
  o.ball_attribute = false;
  o.max_position_error = 0.1 * so.max_error;
  exporters::GltfReport report;
  REQUIRE(exporters::write_gltf(dir + "/simplified-meshopt.glb", simplified, balls, o, &report).ok());
  CHECK(validate(dir + "/simplified-meshopt.glb").first == 0);
  const nlohmann::json got = threejs_load(dir + "/simplified-meshopt.glb");
  CHECK(got["triangles"] == simplified.triangle_count());
  CHECK(got["closed"] == true);
  CHECK(got["normals"] == true);
}

namespace {

// Each triangle's part by its ball's centre: x below -0.25 of the balls' half extent, above
// 0.25 (part 3: part 2 is left empty), or between.
std::vector<std::uint32_t> parts_by_x(const Built& b, std::vector<std::uint32_t>* ball_part = nullptr) {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (std::size_t i = 0; i < b.xyzr.size(); i += 4) {
    lo = std::min(lo, b.xyzr[i]);
    hi = std::max(hi, b.xyzr[i]);
  }
  const double mid = 0.5 * (lo + hi), cut = 0.25 * (hi - lo) * 0.5;
  std::vector<std::uint32_t> of_ball;
  for (std::size_t i = 0; i < b.xyzr.size(); i += 4)
    of_ball.push_back(b.xyzr[i] < mid - cut ? 0u : b.xyzr[i] > mid + cut ? 3u : 1u);
  std::vector<std::uint32_t> of_triangle;
  for (const std::uint32_t ball : b.mesh.triangle_ball) of_triangle.push_back(of_ball[ball]);
  if (ball_part) *ball_part = of_ball;
  return of_triangle;
}

// The meshes of several files (or one file's nodes) put together, vertices at the same world
// position merged: only parts whose seam vertices were stored with the same bits close.
void append_welded(const Mesh& part, std::map<std::array<double, 3>, std::uint32_t>& index, Mesh& out) {
  std::vector<std::uint32_t> remap(part.vertex_count());
  for (std::size_t v = 0; v < part.vertex_count(); ++v) {
    const std::array<double, 3> p{part.positions[3 * v], part.positions[3 * v + 1], part.positions[3 * v + 2]};
    const auto [it, added] = index.emplace(p, std::uint32_t(out.vertex_count()));
    if (added) out.positions.insert(out.positions.end(), p.begin(), p.end());
    remap[v] = it->second;
  }
  for (const std::uint32_t v : part.triangles) out.triangles.push_back(remap[v]);
}

}  // namespace

TEST_CASE("write_gltf_parts stores a node per part and its seams close bit for bit", "[exporters][gltf][parts]") {
  const Built& b = meshes()[3];  // blob 2000
  const BallsView balls = BallsView::from_doubles(b.xyzr.data(), b.xyzr.size() / 4);
  const std::vector<std::uint32_t> part = parts_by_x(b);
  const std::vector<std::string> names{"tile 0", "tile 1", "tile 2", "tile 3"};
  std::size_t counts[4] = {0, 0, 0, 0};
  for (const std::uint32_t p : part) ++counts[p];
  REQUIRE(counts[0] > 0);
  REQUIRE(counts[1] > 0);
  REQUIRE(counts[2] == 0);
  REQUIRE(counts[3] > 0);
  const std::string dir = temp_dir();
  for (const NormalMode normals : {NormalMode::Exact, NormalMode::None}) {
    INFO(int(normals));
    exporters::GltfOptions o;
    o.normals = normals;
    exporters::GltfReport report;
    const std::string file = dir + "/parts.glb";
    REQUIRE(exporters::write_gltf_parts(file, b.mesh, balls, part, names, o, &report).ok());
    CHECK(report.triangles == b.mesh.triangle_count());
    const auto [code, text] = validate(file);
    INFO(text);
    CHECK(code == 0);
    // One root node in the scene, a child per part with triangles, all on one translation.
    const nlohmann::json doc = glb_json(file);
    CHECK(doc["scenes"][0]["nodes"] == nlohmann::json::array({0}));
    REQUIRE(doc["nodes"][0]["children"] == nlohmann::json::array({1, 2, 3}));
    CHECK(doc["nodes"][1]["name"] == "tile 0");
    CHECK(doc["nodes"][2]["name"] == "tile 1");
    CHECK(doc["nodes"][3]["name"] == "tile 3");
    CHECK(doc["meshes"].size() == 3);
    CHECK(doc["nodes"][1]["translation"] == doc["nodes"][2]["translation"]);
    CHECK(doc["nodes"][1]["translation"] == doc["nodes"][3]["translation"]);
    // Read back and welded at equal positions: the mesh itself, every seam vertex one vertex.
    Mesh read;
    REQUIRE(importers::import_mesh_file(file, read).ok());
    CHECK(read.triangle_count() == b.mesh.triangle_count());
    CHECK(read.vertex_count() == b.mesh.vertex_count());
    const MeshTopologyReport t = analyze_mesh_topology(read), want = analyze_mesh_topology(b.mesh);
    CHECK(t.closed_manifold());
    CHECK(t.shells == want.shells);
    CHECK(t.total_genus == want.total_genus);
  }
  const std::string bad = dir + "/bad.glb";
  exporters::GltfOptions q;
  q.encoding = Encoding::Quantized;
  CHECK(exporters::write_gltf_parts(bad, b.mesh, balls, part, names, q).code == StatusCode::Unsupported);
  CHECK(exporters::write_gltf_parts(bad, b.mesh, balls, std::vector<std::uint32_t>(3, 0), names, {}).code ==
        StatusCode::InvalidArgument);
  CHECK(exporters::write_gltf_parts(bad, b.mesh, balls, part, {"a", "b"}, {}).code == StatusCode::InvalidArgument);
  struct stat st {};
  CHECK(::stat(bad.c_str(), &st) != 0);
}

TEST_CASE("a tileset's tiles store each seam vertex with the same bits in both tiles", "[exporters][gltf][tileset]") {
  const Built& b = meshes()[3];  // blob 2000
  const BallsView balls = BallsView::from_doubles(b.xyzr.data(), b.xyzr.size() / 4);
  std::vector<std::uint32_t> ball_tile;
  parts_by_x(b, &ball_tile);
  const std::string dir = temp_dir();
  exporters::TilesetOptions o;
  o.error = b.stats.tolerance_used;
  exporters::TilesetReport report;
  REQUIRE(exporters::write_tileset(dir + "/set/tileset.json", b.mesh, balls, ball_tile, 4, o, &report).ok());
  REQUIRE(report.tiles == 3);
  Mesh joined;
  std::map<std::array<double, 3>, std::uint32_t> index;
  for (const std::uint32_t k : {0u, 1u, 3u}) {
    Mesh tile;
    REQUIRE(importers::import_mesh_file(dir + "/set/tiles/tile-" + std::to_string(k) + ".glb", tile).ok());
    append_welded(tile, index, joined);
  }
  CHECK(joined.triangle_count() == b.mesh.triangle_count());
  CHECK(joined.vertex_count() == b.mesh.vertex_count());
  CHECK(analyze_mesh_topology(joined).closed_manifold());
}
