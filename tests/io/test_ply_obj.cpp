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
