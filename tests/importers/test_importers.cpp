// SPDX-License-Identifier: GPL-3.0-or-later
// Each format on small files with known content, format detection, and the malformed-input
// corpus (tests/data/bad): every file gives a clean ParseError naming the file.
#include <catch2/catch.hpp>

#include <dirent.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <cmath>
#include <string>
#include <vector>

#include <ballmesh/importers/import.h>

using namespace ballmesh;
using importers::Format;

namespace {
const std::string kData = BALLMESH_TEST_DATA;

struct Read {
  Status status;
  Balls balls;
  importers::ImportReport report;
};

Read read(const std::string& file, importers::ImportOptions o = {}) {
  Read r;
  r.status = importers::import_balls_file(file, o, r.balls, &r.report);
  return r;
}

std::size_t skipped(const importers::ImportReport& r, const std::string& reason) {
  for (const auto& s : r.skip_reasons)
    if (s.first == reason) return s.second;
  return 0;
}

bool near(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::fabs(a[i] - b[i]) > 1e-9 * (1 + std::fabs(b[i]))) return false;
  return true;
}
}  // namespace

TEST_CASE("every malformed file gets a clean error naming it", "[importers][invalid]") {
  const std::string dir = kData + "/bad";
  DIR* d = opendir(dir.c_str());
  REQUIRE(d != nullptr);
  std::vector<std::string> files;
  while (dirent* e = readdir(d))
    if (e->d_name[0] != '.') files.push_back(e->d_name);
  closedir(d);
  std::sort(files.begin(), files.end());
  CHECK(files.size() >= 40);
  for (const std::string& f : files) {
    const Read r = read(dir + "/" + f);
    INFO(f << ": " << r.status.message);
    CHECK(r.status.code == StatusCode::ParseError);
    CHECK(r.status.message.rfind(dir + "/" + f + ":", 0) == 0);
    CHECK(r.balls.size() == 0);
  }
}

TEST_CASE("line-based errors name the line and what was expected", "[importers][invalid]") {
  struct Case {
    const char* file;
    const char* expect;
  };
  for (const Case c : {Case{"xyzr-short-line.xyzr", ":2: expected a number for r"},
                       Case{"csv-wrong-columns.csv", ":3: expected 4 fields"},
                       Case{"csv-missing-radius.csv", ":1: the header has no 'r'"},
                       Case{"pqr-negative-radius.pqr", ":1: expected a finite radius > 0"},
                       Case{"pdb-short-record.pdb", ":1: ATOM/HETATM record shorter than 54 columns"},
                       Case{"sph-truncated.sph", ":3: the file ends after 2 of 9 nodes"},
                       Case{"sph-huge-tree.sph", ":1: a tree of 40 levels of degree 8 has more nodes"},
                       Case{"ma-absurd-counts.ma", ":1: the header counts more records"},
                       Case{"ma-edge-out-of-range.ma", ":4: expected vertex indices below 2"},
                       Case{"json-short-ball.json", ": balls[0]: expected [x, y, z, r]"},
                       Case{"json-not-json.json", ": parse error at line 2"},
                       Case{"gltf-nonuniform-scale.gltf", ": node 0: a sphere collider under a non-uniform scale"},
                       // The gltf fuzz target's input: 2.2e34 was cast to int (undefined), then
                       // left out as a collider without a shape.
                       Case{"gltf-shape-index-not-integer.gltf",
                            ": node 1 ('b'): OMI_physics_body collider: expected a shape index (an integer >= 0)"},
                       Case{"unknown-format.dat", ": unknown ball format"}}) {
    const Read r = read(kData + "/bad/" + c.file);
    INFO(r.status.message);
    CHECK(r.status.message.find(c.expect) != std::string::npos);
  }
}

TEST_CASE("a line longer than the limit is an error, not an allocation", "[importers][invalid]") {
  std::string text = "0 0 0 1\n" + std::string(2 << 20, '7') + "\n";
  Balls b;
  importers::ImportOptions o;
  const Status s = importers::import_balls(text, "long.xyzr", o, b);
  CHECK(s.code == StatusCode::ParseError);
  CHECK(s.message.find("long.xyzr:2: line longer than") != std::string::npos);
  o.max_bytes = 100;
  CHECK(importers::import_balls(text, "big.xyzr", o, b).message.find("byte limit") != std::string::npos);
}

TEST_CASE("CSV reads named columns in any order and case", "[importers][csv]") {
  const Read r = read(kData + "/formats/balls.csv");
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  CHECK(r.report.format == Format::Csv);
  CHECK(r.balls.xyzr == std::vector<double>{0, 0, 0, 1, 1.5, 0, 0, 0.75, 0.5, 1.25, 0.25, 0.5});
  const Read s = read(kData + "/formats/semicolon.csv");
  REQUIRE(s.status.ok());
  CHECK(s.balls.xyzr == std::vector<double>{0, 0, 0, 1, 1, 1, 1, 0.5});
}

TEST_CASE("JSON reads the balls array", "[importers][json]") {
  const Read r = read(kData + "/formats/balls.json");
  REQUIRE(r.status.ok());
  CHECK(r.report.format == Format::Json);
  CHECK(r.balls.xyzr == std::vector<double>{0, 0, 0, 1, 1.5, 0, 0, 0.75, 0.5, 1.25, 0.25, 0.5});
}

TEST_CASE("glTF sphere colliders come with their node transforms", "[importers][gltf]") {
  const Read r = read(kData + "/formats/colliders.gltf");
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  CHECK(r.report.format == Format::Gltf);
  // head: (10,0,0) + 2·(0,1,0), radius 2·0.5; tip: rotated 90° about z, scaled by 2.
  CHECK(near(r.balls.xyzr, {10, 2, 0, 1.0, 10, 4, 0, 1.0}));
  CHECK(skipped(r.report, "box collider") == 1);
  const Read o = read(kData + "/formats/omi.gltf");
  INFO(o.status.message);
  REQUIRE(o.status.ok());
  CHECK(near(o.balls.xyzr, {1, 2, 3, 0.25, 0, 0, 0, 0.25}));
}

TEST_CASE("PDB radii by element, altloc, waters, models and hydrogens", "[importers][pdb]") {
  const Read r = read(kData + "/formats/small.pdb");
  INFO(r.status.message);
  REQUIRE(r.status.ok());
  CHECK(r.report.format == Format::Pdb);
  REQUIRE(r.balls.size() == 5);
  const std::vector<double> radii = {r.balls.xyzr[3], r.balls.xyzr[7], r.balls.xyzr[11], r.balls.xyzr[15], r.balls.xyzr[19]};
  CHECK(radii == std::vector<double>{1.55, 1.70, 1.20, 1.20, 2.0});  // N, C (altloc A), H, H (from HG21), Fe
  CHECK(skipped(r.report, "alternate location") == 1);
  CHECK(skipped(r.report, "water") == 1);
  CHECK(skipped(r.report, "later model") == 1);
  REQUIRE(r.report.notes.size() == 1);
  CHECK(r.report.notes[0].find("(FE)") != std::string::npos);
  importers::ImportOptions o;
  o.pdb.drop_hydrogens = true;
  o.pdb.drop_waters = false;
  o.pdb.first_model_only = false;
  const Read h = read(kData + "/formats/small.pdb", o);
  REQUIRE(h.status.ok());
  CHECK(h.balls.size() == 5);  // N, C, Fe, water O, second model's N
  CHECK(skipped(h.report, "hydrogen") == 2);
}

TEST_CASE("sphere trees read the deepest level, a chosen level, or every level", "[importers][sph]") {
  const std::string file = kData + "/formats/tree.sph";
  const Read deepest = read(file);
  INFO(deepest.status.message);
  REQUIRE(deepest.status.ok());
  CHECK(deepest.report.format == Format::SphereTree);
  CHECK(deepest.balls.xyzr == std::vector<double>{-1.5, 0, 0, 0.5, -0.5, 0, 0, 0.5, 1.5, 0, 0, 0.5});
  CHECK(skipped(deepest.report, "unused node (r <= 0)") == 1);
  importers::ImportOptions o;
  o.sphere_tree.level = 1;
  CHECK(read(file, o).balls.xyzr == std::vector<double>{-1, 0, 0, 1, 1, 0, 0, 1});
  o.sphere_tree.level = -1;
  o.sphere_tree.inner_nodes = true;
  CHECK(read(file, o).balls.size() == 6);
  o.sphere_tree.level = 3;
  CHECK(read(file, o).status.message.find("level 3 requested; the tree has levels 0 to 2") != std::string::npos);
}

TEST_CASE("the format is detected from content, and can be forced", "[importers][detect]") {
  CHECK(importers::detect_format("a.txt", "sph 1.0\nsphe 1 0 0 0 1\n") == Format::SofaSph);
  CHECK(importers::detect_format("a.sph", "2 8\n0 0 0 1\n") == Format::SphereTree);
  CHECK(importers::detect_format("a.sph", "sph 1.0\n") == Format::SofaSph);
  CHECK(importers::detect_format("a", "3 2 1\nv 0 0 0 1\n") == Format::MedialAxis);
  CHECK(importers::detect_format("a", "# c\n1 2 3 4 CA\n") == Format::Xyzr);
  CHECK(importers::detect_format("a", "x,y,z,r\n1,2,3,4\n") == Format::Csv);
  CHECK(importers::detect_format("a", "{\"balls\": []}") == Format::Json);
  CHECK(importers::detect_format("a", "{\"asset\": {\"version\": \"2.0\"}}") == Format::Gltf);
  CHECK(importers::detect_format("a", "glTF\x02") == Format::Gltf);
  CHECK(importers::detect_format("m.pqr", "ATOM 1 N MET 1 0 0 0 0.1 1.8\n") == Format::Pqr);
  CHECK(importers::detect_format("m.pdb", "ATOM      1  N   MET A   1      27.340  24.430   2.614  1.00  9.67           N\n") == Format::Pdb);
  CHECK(importers::detect_format("m", "HEADER x\nATOM      1  N   MET A   1      27.340  24.430   2.614  1.00  9.67           N\n") == Format::Pdb);
  CHECK(importers::detect_format("m.txt", "hello\n") == Format::Auto);
  // Forcing a format reads the bytes as that format.
  Balls b;
  importers::ImportOptions o;
  o.format = Format::Xyzr;
  CHECK(importers::import_balls("2 8\n0 0 0 1\n", "t", o, b).message.find("t:1: expected a number for z") != std::string::npos);
  Format f;
  CHECK(importers::parse_format_name("sofa-sph", f));
  CHECK(f == Format::SofaSph);
  CHECK_FALSE(importers::parse_format_name("stl", f));
}

TEST_CASE("medial axis interpolation fills edges and faces", "[importers][ma]") {
  const std::string text = "3 2 1\nv 0 0 0 1\nv 4 0 0 1\nv 0 4 0 1\ne 0 1\ne 1 2\nf 0 1 2\n";
  Balls vertices, filled;
  importers::ImportOptions o;
  REQUIRE(importers::import_balls(text, "t.ma", o, vertices).ok());
  CHECK(vertices.size() == 3);
  o.medial_axis.spacing = 1.0;
  importers::ImportReport report;
  REQUIRE(importers::import_balls(text, "t.ma", o, filled, &report).ok());
  // Edge 0-1 (length 4): 3 interior balls; edge 1-2 (length 5.66): 5; the face: its grid.
  CHECK(filled.size() > 3 + 3 + 5);
  for (std::size_t i = 0; i < filled.size(); ++i) {
    CHECK(filled.xyzr[4 * i + 3] == Approx(1.0));
    CHECK(filled.xyzr[4 * i + 2] == Approx(0.0));
    CHECK(filled.xyzr[4 * i] + filled.xyzr[4 * i + 1] <= 4.0 + 1e-12);  // inside the triangle
  }
  o.medial_axis.max_balls = 5;
  CHECK(importers::import_balls(text, "t.ma", o, filled).message.find("would exceed 5 balls") != std::string::npos);
}

TEST_CASE("glTF colliders read from a GLB container too", "[importers][gltf]") {
  std::ifstream in(kData + "/formats/colliders.gltf", std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  std::string json = text.str();
  while (json.size() % 4) json += ' ';
  auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string glb = "glTF" + u32(2) + u32(std::uint32_t(12 + 8 + json.size())) +
                          u32(std::uint32_t(json.size())) + "JSON" + json;
  Balls balls;
  importers::ImportReport report;
  const Status s = importers::import_balls(glb, "colliders.glb", {}, balls, &report);
  INFO(s.message);
  REQUIRE(s.ok());
  CHECK(report.format == Format::Gltf);
  CHECK(near(balls.xyzr, {10, 2, 0, 1.0, 10, 4, 0, 1.0}));
}
