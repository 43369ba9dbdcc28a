// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>

#include <ballmesh/exporters/obj.h>
#include <ballmesh/exporters/ply.h>

#include "temp_dir.h"

using namespace ballmesh;

namespace {
Mesh tetrahedron() {
  Mesh m;
  m.positions = {0.1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1e6 + 0.125};
  m.triangles = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  m.vertex_balls = {0, 1, 2, 1, Mesh::no_ball, Mesh::no_ball, 2, Mesh::no_ball, Mesh::no_ball,
                    3, Mesh::no_ball, Mesh::no_ball};
  m.triangle_ball = {0, 1, 2, 3};
  return m;
}
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
std::string temp_dir() { return test::TempDirs::make("io"); }
}  // namespace

TEST_CASE("write_ply writes a binary PLY that reads back exactly", "[exporters][ply]") {
  const Mesh m = tetrahedron();
  const std::string path = temp_dir() + "/t.ply";
  REQUIRE(exporters::write_ply(path, m).ok());
  const std::string bytes = slurp(path);
  const std::string end = "end_header\n";
  const auto at = bytes.find(end);
  REQUIRE(at != std::string::npos);
  CHECK(bytes.find("format binary_little_endian 1.0") != std::string::npos);
  CHECK(bytes.find("element vertex 4") != std::string::npos);
  CHECK(bytes.find("element face 4") != std::string::npos);
  const char* p = bytes.data() + at + end.size();
  REQUIRE(bytes.size() == at + end.size() + 4 * 28 + 4 * 13);
  for (int v = 0; v < 4; ++v) {
    double xyz[3];
    std::uint32_t ball;
    std::memcpy(xyz, p, 24);
    std::memcpy(&ball, p + 24, 4);
    p += 28;
    for (int k = 0; k < 3; ++k) CHECK(xyz[k] == m.positions[3 * v + k]);
    CHECK(ball == m.vertex_balls[3 * v]);
  }
  for (int t = 0; t < 4; ++t) {
    CHECK(std::uint8_t(*p) == 3);
    std::uint32_t f[3];
    std::memcpy(f, p + 1, 12);
    p += 13;
    for (int k = 0; k < 3; ++k) CHECK(f[k] == m.triangles[3 * t + k]);
  }
}

TEST_CASE("write_ply writes ASCII PLY with round-trip coordinates", "[exporters][ply]") {
  const std::string path = temp_dir() + "/t.ply";
  REQUIRE(exporters::write_ply(path, tetrahedron(), {false}).ok());
  const std::string text = slurp(path);
  CHECK(text.find("format ascii 1.0") != std::string::npos);
  CHECK(text.find("\n0 0 1000000.125 3\n") != std::string::npos);
  CHECK(text.find("\n3 0 2 1\n") != std::string::npos);
}

TEST_CASE("write_obj writes 1-based faces and exact coordinates", "[exporters][obj]") {
  const std::string path = temp_dir() + "/t.obj";
  REQUIRE(exporters::write_obj(path, tetrahedron()).ok());
  const std::string text = slurp(path);
  CHECK(text.find("v 0.1 0 0\n") != std::string::npos);
  CHECK(text.find("v 0 0 1000000.125\n") != std::string::npos);
  CHECK(text.find("f 1 3 2\n") != std::string::npos);
  CHECK(text.find("f 2 3 4\n") != std::string::npos);
}

// The whole-mesh writers send the mesh to the file in chunks of 65,536 vertices or
// triangles: a mesh of several chunks, ending in a partial one, comes back whole.
TEST_CASE("write_ply and write_obj write meshes of many chunks whole", "[exporters][ply][obj]") {
  Mesh m;
  const std::size_t nv = 150001, nt = 2 * nv - 1;
  for (std::size_t v = 0; v < nv; ++v) m.positions.insert(m.positions.end(), {0.5 * double(v), -1.0 * double(v), 0.25});
  for (std::size_t t = 0; t < nt; ++t)
    m.triangles.insert(m.triangles.end(), {std::uint32_t(t % nv), std::uint32_t((t + 1) % nv), std::uint32_t((7 * t + 3) % nv)});
  m.triangle_ball.assign(nt, 0);  // no vertex_balls: PLY's ball column says none
  const std::string dir = temp_dir();
  REQUIRE(exporters::write_ply(dir + "/big.ply", m).ok());
  const std::string bytes = slurp(dir + "/big.ply");
  const std::string end = "end_header\n";
  const auto at = bytes.find(end);
  REQUIRE(at != std::string::npos);
  REQUIRE(bytes.size() == at + end.size() + nv * 28 + nt * 13);
  const char* p = bytes.data() + at + end.size();
  std::size_t wrong_vertices = 0, wrong_triangles = 0;
  for (std::size_t v = 0; v < nv; ++v, p += 28) {
    double xyz[3];
    std::uint32_t ball;
    std::memcpy(xyz, p, 24);
    std::memcpy(&ball, p + 24, 4);
    wrong_vertices += xyz[0] != m.positions[3 * v] || xyz[1] != m.positions[3 * v + 1] ||
                      xyz[2] != m.positions[3 * v + 2] || ball != Mesh::no_ball;
  }
  for (std::size_t t = 0; t < nt; ++t, p += 13) {
    std::uint32_t f[3];
    std::memcpy(f, p + 1, 12);
    wrong_triangles += std::uint8_t(*p) != 3 || f[0] != m.triangles[3 * t] || f[1] != m.triangles[3 * t + 1] ||
                       f[2] != m.triangles[3 * t + 2];
  }
  CHECK(wrong_vertices == 0);
  CHECK(wrong_triangles == 0);

  REQUIRE(exporters::write_obj(dir + "/big.obj", m).ok());
  const std::string text = slurp(dir + "/big.obj");
  std::size_t vs = 0, fs = 0;
  for (std::size_t k = 0; k + 1 < text.size(); ++k)
    if (k == 0 || text[k - 1] == '\n') {
      vs += text.compare(k, 2, "v ") == 0;
      fs += text.compare(k, 2, "f ") == 0;
    }
  CHECK(vs == nv);
  CHECK(fs == nt);
  const std::size_t last = nt - 1;  // 1-based in OBJ
  const std::string tail = "f " + std::to_string(m.triangles[3 * last] + 1) + " " +
                           std::to_string(m.triangles[3 * last + 1] + 1) + " " +
                           std::to_string(m.triangles[3 * last + 2] + 1) + "\n";
  CHECK(text.size() >= tail.size());
  CHECK(text.compare(text.size() - tail.size(), tail.size(), tail) == 0);
}

TEST_CASE("a triangle past the vertices is an error and writes no file", "[exporters][ply][obj]") {
  Mesh m = tetrahedron();
  m.triangles[5] = 4;
  const std::string dir = temp_dir();
  const Status ply = exporters::write_ply(dir + "/bad.ply", m);
  CHECK(ply.code == StatusCode::InvalidArgument);
  CHECK(ply.message.find("bad.ply") != std::string::npos);
  const Status obj = exporters::write_obj(dir + "/bad.obj", m);
  CHECK(obj.code == StatusCode::InvalidArgument);
  struct stat st {};
  CHECK(stat((dir + "/bad.ply").c_str(), &st) != 0);
  CHECK(stat((dir + "/bad.obj").c_str(), &st) != 0);
}

TEST_CASE("an unwritable path fails cleanly and leaves the old file", "[exporters][atomic]") {
  const std::string dir = temp_dir();
  const Status missing = exporters::write_ply(dir + "/no/such/dir/t.ply", tetrahedron());
  CHECK(missing.code == StatusCode::IoError);
  CHECK(missing.message.find("no/such/dir") != std::string::npos);
  // A write that fails halfway (the file size limit: root ignores permissions, not this)
  // leaves the old file as it was and no temporary file beside it.
  const std::string existing = dir + "/old.obj";
  { std::ofstream(existing) << "old"; }
  {
    const test::FileSizeLimit limit(64);
    const Status cut = exporters::write_obj(existing, tetrahedron());
    CHECK(cut.code == StatusCode::IoError);
    CHECK(cut.message.find("old.obj") != std::string::npos);
  }
  CHECK(slurp(existing) == "old");
  // Replacing works and leaves no temporary files behind.
  REQUIRE(exporters::write_obj(existing, tetrahedron()).ok());
  CHECK(slurp(existing).rfind("# written by ballmesh", 0) == 0);
  int entries = 0;
  if (FILE* ls = popen(("ls -A " + dir).c_str(), "r")) {
    char line[256];
    while (fgets(line, sizeof line, ls)) ++entries;
    pclose(ls);
  }
  CHECK(entries == 1);
}
