// SPDX-License-Identifier: GPL-3.0-or-later
// The mesh and surface readers (validation and --from-surface read them): every encoding of
// one small mesh reads back as the same closed mesh, from a file and from memory, and input
// the fuzzers found overflowing a conversion is an error naming the file and line.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <ballmesh/importers/mesh_import.h>
#include <ballmesh/mesh.h>

using namespace ballmesh;

namespace {
const std::string kMeshes = std::string(BALLMESH_TEST_DATA) + "/meshes/";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("every encoding of one mesh reads back as its 14 vertices and 24 triangles", "[importers][mesh]") {
  for (const char* file : {"two-balls.glb", "two-balls-quantized.glb", "two-balls-draco.glb", "two-balls-meshopt.glb",
                           "two-balls-embedded.gltf",
                           "two-balls-ascii.ply", "two-balls-binary.ply", "two-balls.obj", "two-balls.off"}) {
    INFO(file);
    Mesh from_file;
    REQUIRE(importers::import_mesh_file(kMeshes + file, from_file).ok());
    CHECK(from_file.vertex_count() == 14);
    CHECK(from_file.triangle_count() == 24);
    // Closed: every directed edge has its opposite.
    std::multiset<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (std::size_t t = 0; t < from_file.triangle_count(); ++t)
      for (int k = 0; k < 3; ++k) edges.emplace(from_file.triangles[3 * t + k], from_file.triangles[3 * t + (k + 1) % 3]);
    for (const auto& e : edges) CHECK(edges.count({e.second, e.first}) == 1);

    const std::string name(file);
    Mesh from_memory;
    REQUIRE(importers::import_mesh_bytes(slurp(kMeshes + file), name, name.substr(name.rfind('.') + 1), from_memory).ok());
    CHECK(from_memory.positions == from_file.positions);
    CHECK(from_memory.triangles == from_file.triangles);
  }
}

TEST_CASE("a meshopt stream that does not decode is an error naming its buffer view", "[importers][mesh][meshopt]") {
  const std::string good = slurp(kMeshes + "two-balls-meshopt.glb");
  std::uint32_t json_length = 0;
  std::memcpy(&json_length, good.data() + 12, 4);
  const std::size_t bin = 28 + json_length;  // after the JSON chunk and the BIN chunk's header
  REQUIRE(good.size() > bin + 16);
  Mesh m;
  // Every stream starts with its codec's header byte: a wrong one does not decode.
  std::string bad = good;
  bad[bin] = char(0x7f);
  Status s = importers::import_mesh_bytes(bad, "bad.glb", "glb", m);
  INFO(s.message);
  CHECK(s.code == StatusCode::ParseError);
  CHECK(s.message.find("bad.glb: bufferView 0 (EXT_meshopt_compression)") != std::string::npos);
  CHECK(m.triangle_count() == 0);
  // A stream that claims more bytes than the buffer holds.
  bad = good;
  const std::size_t at = bad.find("\"byteLength\":", bad.find("EXT_meshopt_compression"));
  REQUIRE(at < json_length + 20);
  bad.replace(at, 14, "\"byteLength\":9");
  s = importers::import_mesh_bytes(bad, "long.glb", "glb", m);
  INFO(s.message);
  CHECK(s.code == StatusCode::ParseError);
  CHECK(s.message.find("long.glb: bufferView") != std::string::npos);
}

TEST_CASE("a point set with normals reads as points and outward normals", "[importers][mesh]") {
  importers::SurfaceInput s;
  REQUIRE(importers::import_surface_file(kMeshes + "octahedron-normals.xyz", s).ok());
  CHECK(s.positions.size() == 18);
  CHECK(s.normals.size() == 18);
  CHECK(s.triangles.empty());
}

TEST_CASE("face indices beyond 32 bits are a parse error and not an overflow", "[importers][mesh]") {
  Mesh m;
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 1704580000000000000000000000000000000\n";
  Status s = importers::import_mesh_bytes(obj, "big.obj", "obj", m);
  CHECK(s.code == StatusCode::ParseError);
  CHECK(s.message.find("big.obj:4") != std::string::npos);
  CHECK(m.triangle_count() == 0);

  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 8370390000\n";
  s = importers::import_mesh_bytes(ply, "big.ply", "PLY", m);
  CHECK(s.code == StatusCode::ParseError);
  CHECK(s.message.find("not a 32-bit index") != std::string::npos);

  s = importers::import_mesh_bytes(obj, "x.stl", "stl", m);
  CHECK(s.code == StatusCode::Unsupported);
}

TEST_CASE("a skinned GLB reads at its rest pose, and one whose BIN chunk runs past the file is an error", "[importers][mesh]") {
  Mesh m;
  REQUIRE(importers::import_mesh_file(kMeshes + "skinned-limb.glb", m).ok());
  CHECK(m.triangle_count() > 0);
  // The limb lies along x from -0.15 to 2.15 at rest (a skinned node's own transform is
  // ignored: the skin places it).
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    lo = std::min(lo, m.positions[3 * v]);
    hi = std::max(hi, m.positions[3 * v]);
  }
  CHECK(lo == Approx(-0.15).margin(0.01));
  CHECK(hi == Approx(2.15).margin(0.01));
  // A file cut short, its header and BIN chunk still claiming the bytes: tinygltf 2.7 can
  // read past the end of what it was given (the fuzzer found an AddressSanitizer
  // heap-buffer-overflow); the container is now checked against the bytes first.
  std::string bytes = slurp(kMeshes + "skinned-limb.glb");
  bytes.resize(bytes.size() - 3);
  Status st = importers::import_mesh_bytes(bytes, "cut.glb", "glb", m);
  CHECK(st.code == StatusCode::ParseError);
  CHECK_THAT(st.message, Catch::Contains("cut.glb: the GLB header says"));
  // The fuzzer's input itself (8 bytes short, a Draco name in its JSON): without the check,
  // AddressSanitizer stops the sanitized build's run of this test.
  const std::string found = std::string(BALLMESH_TEST_DATA) + "/bad/glb-bin-chunk-past-end.glb";
  st = importers::import_mesh_file(found, m);
  CHECK(st.code == StatusCode::ParseError);
  CHECK_THAT(st.message, Catch::Contains("glb-bin-chunk-past-end.glb: the GLB header says 12608 bytes, the file has 12600"));
}
