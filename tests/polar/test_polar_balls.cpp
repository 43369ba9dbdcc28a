// SPDX-License-Identifier: GPL-3.0-or-later
// The union of inner polar balls of a surface (importers/polar_balls.h): its meshes keep the
// surface's genus with each inside test, stay closed on the most degenerate samples, and the
// importer says clearly what it cannot do.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>

#include <ballmesh/build.h>
#include <ballmesh/importers/polar_balls.h>
#include <ballmesh/mesh_topology.h>
#include <ballmesh/surface.h>

#include "surfaces.h"
#include "union_checks.h"

using namespace ballmesh;
using importers::InsideTest;

namespace {

importers::SurfaceInput surface_of(const Mesh& m) {
  importers::SurfaceInput s;
  s.positions = m.positions;
  s.triangles = m.triangles;
  return s;
}

Balls polar(const importers::SurfaceInput& s, InsideTest test, std::uint32_t samples = 4000,
            importers::PolarBallReport* report = nullptr) {
  importers::PolarBallOptions o;
  o.inside = test;
  o.samples = samples;
  Balls balls;
  const Status st = importers::polar_balls(s, o, balls, report);
  INFO(st.message);
  REQUIRE(st.ok());
  return balls;
}

// Meshes the balls in both modes and checks what issue 1 guarantees plus the genus.
// `tolerance_distance` and `paper_distance` bound the sampled two-sided distance to the
// surface in each mode (paper mode's flat faces cut deep into big balls).
void check_meshes(const Balls& balls, std::uint32_t genus, const Mesh& surface, double tolerance_distance,
                  double paper_distance) {
  for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
    INFO((mode == MeshMode::Paper ? "paper" : "tolerance") << " mode, " << balls.size() << " balls");
    Context context;
    BuildOptions o;
    o.mode = mode;
    Mesh mesh;
    BuildStats stats;
    const Status st = build_mesh(context, balls.view(), o, mesh, &stats);
    INFO(st.message);
    REQUIRE(st.ok());
    const MeshTopologyReport topo = analyze_mesh_topology(mesh);
    CHECK(topo.closed_manifold());
    CHECK(topo.degenerate_triangles == 0);
    CHECK(test::min_vertex_distance(mesh) > 1e-9 * stats.diagonal);  // no zero-length edge
    CHECK(topo.shells == 1);
    CHECK(topo.total_genus == genus);
    CHECK(stats.topology.components == 1);
    CHECK(stats.topology.tunnels == genus);
    CHECK(stats.topology.voids == 0);
    SurfaceDistanceReport d;
    REQUIRE(surface_distance(context, mesh, surface, SurfaceDistanceOptions{}, d).ok());
    CHECK(d.max() < (mode == MeshMode::Paper ? paper_distance : tolerance_distance));
  }
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = std::string(BALLMESH_TEST_OUTPUT) + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

}  // namespace

TEST_CASE("the polar balls of a torus mesh to genus 1 with every inside test", "[polar][genus]") {
  const Mesh torus = test::torus_mesh();
  for (const InsideTest test : {InsideTest::Mesh, InsideTest::Normals, InsideTest::PowerCrust}) {
    INFO("inside test " << importers::inside_test_name(test));
    importers::PolarBallReport report;
    const Balls balls = polar(surface_of(torus), test, 4000, &report);
    CHECK(report.inside == test);
    CHECK(report.samples == 4000);
    CHECK(balls.size() > 3000);
    // The tube is 0.8 thick, the diagonal about 3.
    check_meshes(balls, 1, torus, 0.03, 0.3);
  }
}

TEST_CASE("the polar balls of a two-holed torus mesh to genus 2 with every inside test", "[polar][genus]") {
  const Mesh surface = test::two_holed_torus_mesh();
  REQUIRE(analyze_mesh_topology(surface).total_genus == 2);
  for (const InsideTest test : {InsideTest::Mesh, InsideTest::Normals, InsideTest::PowerCrust}) {
    INFO("inside test " << importers::inside_test_name(test));
    const Balls balls = polar(surface_of(surface), test, 6000);
    check_meshes(balls, 2, surface, 0.1, 0.3);
  }
}

TEST_CASE("a point set with normals and one without give the torus's genus", "[polar][genus][points]") {
  const Mesh torus = test::torus_mesh();
  SurfaceSamples samples;
  REQUIRE(sample_surface(torus, 4000, 3, samples).ok());
  importers::SurfaceInput points;
  points.positions = samples.positions;
  const Balls crust = polar(points, InsideTest::Auto);  // no normals: the power crust
  check_meshes(crust, 1, torus, 0.03, 0.3);
  for (const std::uint32_t t : samples.triangle) {  // the triangles' outward normals
    const std::uint32_t* v = &torus.triangles[3 * t];
    const double* a = &torus.positions[3 * v[0]];
    const double* b = &torus.positions[3 * v[1]];
    const double* c = &torus.positions[3 * v[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    points.normals.insert(points.normals.end(), {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]});
  }
  importers::PolarBallReport report;
  const Balls oriented = polar(points, InsideTest::Auto, 0, &report);
  CHECK(report.inside == InsideTest::Normals);
  check_meshes(oriented, 1, torus, 0.03, 0.3);
}

TEST_CASE("the power crust's labels agree with the mesh's inside test", "[polar][powercrust]") {
  const Mesh torus = test::torus_mesh();
  const Balls by_mesh = polar(surface_of(torus), InsideTest::Mesh);
  const Balls by_crust = polar(surface_of(torus), InsideTest::PowerCrust);
  std::set<std::vector<double>> a, b;
  for (std::size_t i = 0; i < by_mesh.size(); ++i) a.insert({by_mesh.xyzr.begin() + 4 * i, by_mesh.xyzr.begin() + 4 * i + 4});
  for (std::size_t i = 0; i < by_crust.size(); ++i) b.insert({by_crust.xyzr.begin() + 4 * i, by_crust.xyzr.begin() + 4 * i + 4});
  std::size_t common = 0;
  for (const auto& x : a) common += b.count(x);
  INFO(common << " common of " << a.size() << " and " << b.size());
  CHECK(double(common) >= 0.98 * double(a.size()));
  CHECK(double(common) >= 0.98 * double(b.size()));
}

TEST_CASE("vertex samples of a regular grid, many cospherical, still mesh closed with genus 1", "[polar][degenerate]") {
  // The torus's grid is symmetric: every quad's corners are cocircular, so many Delaunay
  // cells share a circumsphere and thousands of spheres pass through the same points.
  const Mesh torus = test::torus_mesh(96, 40);
  importers::PolarBallReport report;
  const Balls balls = polar(surface_of(torus), InsideTest::Mesh, 0, &report);
  CHECK(report.samples == torus.vertex_count());
  check_meshes(balls, 1, torus, 0.03, 0.3);
}

TEST_CASE("the same surface and seed give the same balls; another seed other balls", "[polar][determinism]") {
  const Mesh torus = test::torus_mesh();
  importers::PolarBallOptions o;
  Balls a, b, c;
  REQUIRE(importers::polar_balls(surface_of(torus), o, a).ok());
  REQUIRE(importers::polar_balls(surface_of(torus), o, b).ok());
  o.seed = 2;
  REQUIRE(importers::polar_balls(surface_of(torus), o, c).ok());
  CHECK(a.xyzr == b.xyzr);
  CHECK(a.xyzr != c.xyzr);
}

TEST_CASE("small polar balls are dropped below the minimum radius", "[polar][options]") {
  const Mesh torus = test::torus_mesh();
  importers::PolarBallOptions o;
  importers::PolarBallReport all, some;
  Balls a, b;
  REQUIRE(importers::polar_balls(surface_of(torus), o, a, &all).ok());
  o.min_radius = 0.095;  // of the diagonal (about 4.1): most of the tube's balls are 0.39 to 0.4
  REQUIRE(importers::polar_balls(surface_of(torus), o, b, &some).ok());
  CHECK(all.dropped_small == 0);
  CHECK(some.dropped_small > 0);
  CHECK(b.size() + some.dropped_small == a.size());
  for (std::size_t i = 0; i < b.size(); ++i) CHECK(b.xyzr[4 * i + 3] >= 0.095 * some.diagonal);
}

TEST_CASE("polar_balls refuses what it cannot do, saying why", "[polar][invalid]") {
  const Mesh torus = test::torus_mesh(24, 12);
  importers::SurfaceInput points;
  points.positions = torus.positions;
  importers::PolarBallOptions o;
  Balls out;
  o.inside = InsideTest::Mesh;
  Status st = importers::polar_balls(points, o, out);
  CHECK(st.code == StatusCode::InvalidArgument);
  CHECK(st.message.find("point set") != std::string::npos);
  o.inside = InsideTest::Normals;
  st = importers::polar_balls(points, o, out);
  CHECK(st.code == StatusCode::InvalidArgument);
  CHECK(st.message.find("normals") != std::string::npos);

  importers::SurfaceInput open = surface_of(torus);
  open.triangles.resize(open.triangles.size() - 3);  // one triangle missing: a hole
  o.inside = InsideTest::Mesh;
  st = importers::polar_balls(open, o, out);
  CHECK(st.code == StatusCode::InvalidArgument);
  CHECK(st.message.find("closed") != std::string::npos);
  importers::PolarBallReport report;
  o.inside = InsideTest::Auto;
  REQUIRE(importers::polar_balls(open, o, out, &report).ok());
  CHECK(report.inside == InsideTest::Normals);  // auto falls back to the triangles' normals

  importers::SurfaceInput flat;
  for (int i = 0; i < 50; ++i) flat.positions.insert(flat.positions.end(), {double(i % 7), double(i / 7), 0.0});
  o.inside = InsideTest::Auto;
  st = importers::polar_balls(flat, o, out);
  CHECK(st.code == StatusCode::DegenerateInput);
  CHECK(out.xyzr.empty());

  importers::SurfaceInput bad = points;
  bad.positions[7] = std::nan("");
  st = importers::polar_balls(bad, o, out);
  CHECK(st.code == StatusCode::InvalidArgument);
  CHECK(st.message.find("point 2") != std::string::npos);

  o.min_radius = 1.5;
  st = importers::polar_balls(points, o, out);
  CHECK(st.code == StatusCode::InvalidArgument);
}

TEST_CASE("surface files: point sets with and without normals, meshes, and bad lines", "[polar][io]") {
  importers::SurfaceInput s;
  REQUIRE(importers::import_surface_file(write_temp("six.xyz", "# x y z nx ny nz\n0 0 0 0 0 1\n1,0,0, 0,0,1\n0 1 0 0 0 1\n"), s).ok());
  CHECK(s.positions.size() == 9);
  CHECK(s.normals == std::vector<double>{0, 0, 1, 0, 0, 1, 0, 0, 1});
  REQUIRE(importers::import_surface_file(write_temp("three.pts", "0 0 0\n1 0 0\n"), s).ok());
  CHECK(s.normals.empty());
  Status st = importers::import_surface_file(write_temp("mixed.xyz", "0 0 0\n1 0 0 0 0 1\n"), s);
  CHECK(st.code == StatusCode::ParseError);
  CHECK(st.message.find("mixed.xyz:2: expected 3 values") != std::string::npos);
  st = importers::import_surface_file(write_temp("word.xyz", "0 0 0\n1 zero 0\n"), s);
  CHECK(st.message.find("word.xyz:2: expected a finite number") != std::string::npos);
  CHECK(s.positions.empty());

  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                          "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n"
                          "0 0 0 0 0 1\n1 2 3 0 1 0\n";
  REQUIRE(importers::import_surface_file(write_temp("normals.ply", ply), s).ok());
  CHECK(s.positions == std::vector<double>{0, 0, 0, 1, 2, 3});
  CHECK(s.normals == std::vector<double>{0, 0, 1, 0, 1, 0});
  REQUIRE(importers::import_surface_file(write_temp("cloud.obj", "v 0 0 0\nvn 1 0 0\nv 1 1 1\nvn 0 1 0\n"), s).ok());
  CHECK(s.normals == std::vector<double>{1, 0, 0, 0, 1, 0});
  REQUIRE(importers::import_surface_file(write_temp("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n"), s).ok());
  CHECK(s.triangles == std::vector<std::uint32_t>{0, 1, 2});
  CHECK(s.normals.empty());  // a mesh's own faces say where outside is
  REQUIRE(importers::import_surface_file(write_temp("n.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n"), s).ok());
  CHECK(s.triangles.size() == 3);
  st = importers::import_surface_file(write_temp("x.stl", "solid\n"), s);
  CHECK(st.code == StatusCode::Unsupported);
  st = importers::import_surface_file(std::string(BALLMESH_TEST_OUTPUT) + "/missing.ply", s);
  CHECK(st.code == StatusCode::IoError);
}
