// SPDX-License-Identifier: GPL-3.0-or-later
// Balls from surfaces that keep the surface (importers/surface_balls.h): adaptive sampling
// gives unions with the surface's Betti numbers within the distance bound on the shapes fixed
// sampling got wrong, their meshes in both modes keep both, fewer balls keep the topology,
// and what cannot be reached is reported rather than hidden.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <set>
#include <string>

#include <ballmesh/build.h>
#include <ballmesh/exporters/ball_colliders.h>
#include <ballmesh/importers/import.h>
#include <ballmesh/importers/mesh_import.h>
#include <ballmesh/importers/surface_balls.h>
#include <ballmesh/mesh_topology.h>
#include <ballmesh/parallel.h>
#include <ballmesh/surface.h>
#include <ballmesh/validate.h>

#include "surfaces.h"

using namespace ballmesh;

namespace {

importers::SurfaceInput surface_of(const Mesh& m) {
  importers::SurfaceInput s;
  s.positions = m.positions;
  s.triangles = m.triangles;
  return s;
}

Mesh mesh_of(const importers::SurfaceInput& s) {
  Mesh m;
  m.positions = s.positions;
  m.triangles = s.triangles;
  return m;
}

Balls surface_balls(const importers::SurfaceInput& s, const importers::SurfaceBallOptions& o,
                    importers::SurfaceBallReport& report) {
  TbbParallel threads{2};
  ContextHooks hooks;
  use_tbb(hooks, threads);
  Context context(hooks);
  Balls balls;
  const Status st = importers::surface_balls(context, s, o, balls, &report);
  INFO(st.message);
  REQUIRE(st.ok());
  REQUIRE(balls.size() == report.balls);
  return balls;
}

bool same(const Topology& a, const Topology& b) {
  return a.components == b.components && a.tunnels == b.tunnels && a.voids == b.voids;
}

// The union's mesh in both modes: closed, with the surface's shells and genus; in tolerance
// mode within the bound plus the mesh's own tolerance of the surface, in paper mode within
// the bound plus what the validator measures between the paper mesh and the union (the
// triangle inequality through the union). Independent of the report: fresh samples.
void check_union_meshes(const Balls& balls, const Mesh& surface, const Topology& want, double bound) {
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
    CHECK(same(stats.topology, want));
    const MeshTopologyReport topo = analyze_mesh_topology(mesh);
    CHECK(topo.closed_manifold());
    CHECK(topo.total_genus == want.tunnels);
    CHECK(topo.shells == want.components + want.voids);
    SurfaceDistanceOptions d_options;
    d_options.seed = 77;
    SurfaceDistanceReport d;
    REQUIRE(surface_distance(context, mesh, surface, d_options, d).ok());
    double mesh_error = stats.tolerance_used;
    if (mode == MeshMode::Paper) {
      ValidationOptions vo;
      vo.max_error = 1;  // measure only
      ValidationReport v;
      REQUIRE(validate_mesh(context, balls.view(), mesh, vo, v).ok());
      mesh_error = std::max({v.mesh_to_union_max, v.union_to_mesh_max, v.deviation_max});
    }
    INFO("distance " << d.max() << ", bound " << bound << ", mesh error " << mesh_error);
    CHECK(d.max() <= bound + mesh_error);
  }
}

importers::SurfaceBallReport check_keeps_surface(const Mesh& mesh, std::uint32_t genus) {
  importers::SurfaceBallReport r;
  const Balls balls = surface_balls(surface_of(mesh), importers::SurfaceBallOptions{}, r);
  INFO(r.samples << " samples, " << r.rounds.size() << " rounds, " << r.balls << " balls; first round: "
                 << r.rounds.front().topology.components << "/" << r.rounds.front().topology.tunnels << "/"
                 << r.rounds.front().topology.voids);
  for (const std::string& d : r.differences) INFO(d);
  REQUIRE(r.converged);
  CHECK(r.adaptive);
  CHECK(r.has_target);
  CHECK(same(r.surface_topology, Topology{1, genus, 0}));
  CHECK(same(r.union_topology, r.surface_topology));
  CHECK(r.distance() + r.measure_tolerance <= r.tolerance);
  CHECK(r.differences.empty());
  check_union_meshes(balls, mesh, r.surface_topology, r.tolerance);
  return r;
}

std::size_t total(const std::vector<importers::SurfaceBallRound>& rounds, std::size_t importers::SurfaceBallRound::*field) {
  std::size_t sum = 0;
  for (const importers::SurfaceBallRound& round : rounds) sum += round.*field;
  return sum;
}

Mesh shared_mesh(const std::string& file) {
  importers::SurfaceInput s;
  REQUIRE(importers::import_surface_file(std::string(BALLMESH_SHARED_DATA) + "/" + file, s).ok());
  return mesh_of(s);
}

}  // namespace

TEST_CASE("adaptive polar balls of a torus-knot tube have its genus and stay within the bound", "[surface][adaptive]") {
  check_keeps_surface(test::torus_knot_mesh(), 1);
}

TEST_CASE("adaptive polar balls of a twisted, bent torus have its genus and stay within the bound", "[surface][adaptive]") {
  check_keeps_surface(test::twisted_torus_mesh(), 1);
}

TEST_CASE("the first round of a torus knot is wrong, which is why rounds are added", "[surface][adaptive]") {
  importers::SurfaceBallOptions o;
  o.adaptive = false;
  importers::SurfaceBallReport r;
  surface_balls(surface_of(test::torus_knot_mesh()), o, r);
  CHECK(r.rounds.size() == 1);
  CHECK_FALSE(r.converged);
  CHECK_FALSE(r.differences.empty());
}

TEST_CASE("adaptive polar balls of shared meshes have their genus and stay within the bound", "[surface][adaptive][shared]") {
  // The closed ones (stanford-bunny.obj has holes); fandisk has sharp CAD edges.
  for (const auto& [file, genus] : {std::pair<const char*, std::uint32_t>{"meshes/spot.obj", 0}, {"meshes/rocker-arm.obj", 1},
                                    {"meshes/fandisk.obj", 0}}) {
    INFO(file);
    importers::SurfaceInput s;
    REQUIRE(importers::import_surface_file(std::string(BALLMESH_SHARED_DATA) + "/" + file, s).ok());
    check_keeps_surface(mesh_of(s), genus);
  }
}

TEST_CASE("an ear tip thinner than the samples' spacing is reached by a ball touching it, and bunny-1500 converges", "[surface][adaptive][shared]") {
  // The 1,500-triangle bunny's ears end in tips thinner than the bound. Samples there have
  // both poles outside: no polar ball reaches them and a sample already sits on the point
  // that is too far, so the rounds stalled 12% over the bound. A ball inside that comes
  // within half the bound of the point, joined to the nearest polar ball by a chain of inside
  // balls (alone it is a piece of its own, which the stray rule leaves out), reaches it.
  const importers::SurfaceBallReport r = check_keeps_surface(shared_mesh("sph/bunny-1500.obj"), 0);
  CHECK(r.welded);
  CHECK(total(r.rounds, &importers::SurfaceBallRound::touching) > 0);
}

TEST_CASE("a rim's corners are reached by balls in the wedge, and lamp600 converges", "[surface][adaptive][shared]") {
  // The lamp's shade ends in a rim whose faces meet at about 60 degrees. Every ball tangent to
  // a face at a corner of the rim is a point; the ball touching the surface sits in the wedge
  // instead, on the ray against the mean normal there. Without it the rounds stalled at the
  // rim 13% over the bound with the topology right.
  const importers::SurfaceBallReport r = check_keeps_surface(shared_mesh("sph/lamp600.obj"), 2);
  CHECK(total(r.rounds, &importers::SurfaceBallRound::touching) > 0);
}

TEST_CASE("a void too small for the mesh is placed and filled, and cow-5000 converges", "[surface][adaptive][shared]") {
  // Where several polar balls nearly pass through one sample they close a void far below the
  // mesh's resolution, which build_mesh fills (BuildStats::filled_void_boxes): the union had a
  // void no shell of its mesh showed, so nothing placed it, and the rounds stalled at 1/0/1.
  // The filled void's box places it, and a ball over it closes it.
  const importers::SurfaceBallReport r = check_keeps_surface(shared_mesh("sph/cow-5000.obj"), 0);
  CHECK(total(r.rounds, &importers::SurfaceBallRound::void_fills) > 0);
}

TEST_CASE("a tunnel the surface lacks is named in a box of its own, and snakie's rounds converge", "[surface][adaptive][shared]") {
  // The second round of the snake's union has a tunnel the surface lacks. Its genus alone could
  // not place it (the whole shell was refined, and the rounds stalled at 2 tunnels with 16,000
  // balls); cut into cubes, the union's genus and the surface's differ in one cube, which the
  // report names. The rounds then reach the surface's topology within the bound.
  importers::SurfaceInput s;
  REQUIRE(importers::import_surface_file(std::string(BALLMESH_SHARED_DATA) + "/sph/snakie.obj", s).ok());
  importers::SurfaceBallOptions stop;
  stop.max_samples = 2000;  // the second round
  importers::SurfaceBallReport early;
  surface_balls(s, stop, early);
  REQUIRE_FALSE(early.converged);
  CHECK(same(early.union_topology, Topology{1, 1, 0}));
  bool boxed = false;
  for (const std::string& d : early.differences) boxed = boxed || d.find(": a tunnel the surface does not have around (") != std::string::npos;
  CHECK(boxed);

  importers::SurfaceBallReport r;
  const Balls balls = surface_balls(s, importers::SurfaceBallOptions{}, r);
  for (const std::string& d : r.differences) INFO(d);
  REQUIRE(r.converged);
  CHECK(same(r.surface_topology, Topology{1, 0, 0}));
  CHECK(same(r.union_topology, r.surface_topology));
  CHECK(r.distance() + r.measure_tolerance <= r.tolerance);
  check_union_meshes(balls, mesh_of(s), r.surface_topology, r.tolerance);
}

TEST_CASE("adaptive polar balls of a drilled block have its genus and stay within the bound", "[surface][adaptive]") {
  // Sharp edges and corners. Near them a sample can have both poles outside, and a ball that
  // is the pole of several samples was shrunk towards one: the rounds stalled at the corners
  // (this test was at a 1e-2 bound). Samples around such a sample, and a shrunk copy of the
  // ball towards each of its samples, bring it within the default bound; the surface's
  // vertices among the check points make the rounds see the corners (without them the
  // independent distance check below found a corner 1.26 times the bound away).
  importers::SurfaceBallOptions o;
  importers::SurfaceBallReport r;
  const Mesh block = test::drilled_block_mesh();
  const Balls balls = surface_balls(surface_of(block), o, r);
  for (const std::string& d : r.differences) INFO(d);
  REQUIRE(r.converged);
  CHECK(same(r.surface_topology, Topology{1, 2, 0}));
  CHECK(same(r.union_topology, r.surface_topology));
  CHECK(r.clipped_balls > 0);  // the sharp edges' balls were shrunk to the surface
  check_union_meshes(balls, block, r.surface_topology, r.tolerance);
}

TEST_CASE("a triangle soup is welded before it is sampled", "[surface][io]") {
  // Two triangles per face of a cube, every corner repeated: welded, a closed genus-0 mesh.
  importers::SurfaceInput s;
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces)
    for (const int k : {0, 1, 2, 0, 2, 3}) {
      const int c = f[k];
      s.triangles.push_back(std::uint32_t(s.positions.size() / 3));
      s.positions.insert(s.positions.end(), {double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)});
    }
  importers::SurfaceBallOptions o;
  o.surface_tolerance = 2e-2;
  importers::SurfaceBallReport r;
  surface_balls(s, o, r);
  CHECK(r.welded);
  CHECK(r.target_from_mesh);
  CHECK(same(r.surface_topology, Topology{1, 0, 0}));
}

TEST_CASE("the scale axis transform keeps the topology with an order of magnitude fewer balls", "[surface][simplify]") {
  importers::SurfaceInput s;
  REQUIRE(importers::import_surface_file(std::string(BALLMESH_SHARED_DATA) + "/meshes/spot.obj", s).ok());
  importers::SurfaceBallOptions o;
  o.simplify = 1.1;
  importers::SurfaceBallReport r;
  const Balls balls = surface_balls(s, o, r);
  INFO(r.polar_balls << " -> " << r.balls << " balls, distance " << r.distance());
  CHECK(r.converged);
  CHECK(r.balls * 10 <= r.polar_balls);
  CHECK(same(r.union_topology, r.surface_topology));
  for (std::size_t b = 1; b < balls.size(); ++b) CHECK(balls.xyzr[4 * b + 3] <= balls.xyzr[4 * b - 1]);  // largest first
  // The distance reported is the union's: measured again here, independently.
  Context context;
  Mesh mesh;
  BuildOptions bo;
  bo.tolerance = r.measure_tolerance;
  REQUIRE(build_mesh(context, balls.view(), bo, mesh).ok());
  SurfaceDistanceReport d;
  REQUIRE(surface_distance(context, mesh, mesh_of(s), SurfaceDistanceOptions{}, d).ok());
  CHECK(d.max() <= r.distance() + 2 * r.measure_tolerance);
  CHECK(d.max() >= 0.5 * r.distance());
}

TEST_CASE("max_balls gives at most that many balls with the surface's topology", "[surface][simplify]") {
  importers::SurfaceInput s;
  REQUIRE(importers::import_surface_file(std::string(BALLMESH_SHARED_DATA) + "/meshes/spot.obj", s).ok());
  for (const std::uint32_t n : {400u, 1000u}) {
    importers::SurfaceBallOptions o;
    o.max_balls = n;
    importers::SurfaceBallReport r;
    const Balls balls = surface_balls(s, o, r);
    INFO(n << " balls asked, " << r.balls << " given, distance " << r.distance() << ", bound " << r.tolerance);
    CHECK(balls.size() <= n);
    CHECK(r.converged);
    CHECK(same(r.union_topology, r.surface_topology));
    // Within the bound, or the limit binds (a larger cover slack, or all n balls used).
    CHECK((r.within_tolerance || r.cover_slack > r.tolerance - r.measure_tolerance || r.balls == n));
  }
}

TEST_CASE("max_balls at sphere-tree counts keeps the topology: the cover's pieces are bridged", "[surface][simplify]") {
  // Sixty balls chosen to cover spot or the rocker arm fall into pieces (a leg, the ring),
  // which the polar balls join: the bridges must join them again within the sixty.
  for (const char* file : {"meshes/spot.obj", "meshes/rocker-arm.obj"}) {
    INFO(file);
    importers::SurfaceInput s;
    REQUIRE(importers::import_surface_file(std::string(BALLMESH_SHARED_DATA) + "/" + file, s).ok());
    importers::SurfaceBallOptions o;
    o.max_balls = 60;
    importers::SurfaceBallReport r;
    const Balls balls = surface_balls(s, o, r);
    INFO(r.cover_balls << " cover, " << r.bridging_balls << " bridging, " << r.added_back_balls << " added back");
    for (const std::string& d : r.differences) INFO(d);
    CHECK(balls.size() <= 60);
    CHECK(r.converged);
    CHECK(same(r.union_topology, r.surface_topology));
    CHECK(r.cover_balls + r.bridging_balls + r.added_back_balls >= r.balls);
    // The balls given out are polar balls: each one of the unsimplified set's.
    importers::SurfaceBallOptions plain;
    importers::SurfaceBallReport pr;
    const Balls polar = surface_balls(s, plain, pr);
    std::set<std::array<double, 4>> all;
    for (std::size_t b = 0; b < polar.size(); ++b)
      all.insert({polar.xyzr[4 * b], polar.xyzr[4 * b + 1], polar.xyzr[4 * b + 2], polar.xyzr[4 * b + 3]});
    for (std::size_t b = 0; b < balls.size(); ++b)
      CHECK(all.count({balls.xyzr[4 * b], balls.xyzr[4 * b + 1], balls.xyzr[4 * b + 2], balls.xyzr[4 * b + 3]}) == 1);
    // Independently of the report: both mesh modes keep the topology (no distance bound: sixty
    // balls are far from it, and the report says how far).
    check_union_meshes(balls, mesh_of(s), r.surface_topology, r.distance() + r.measure_tolerance);
  }
}

TEST_CASE("max_balls too few for the topology is reported, not hidden", "[surface][simplify]") {
  // Two balls have no tunnel: a torus cannot be kept.
  importers::SurfaceBallOptions o;
  o.max_balls = 2;
  importers::SurfaceBallReport r;
  const Balls balls = surface_balls(surface_of(test::torus_mesh(64, 24)), o, r);
  CHECK(balls.size() <= 2);
  CHECK_FALSE(r.converged);
  CHECK_FALSE(r.topology_matches);
  REQUIRE_FALSE(r.differences.empty());
  CHECK(r.differences.front().find("topology") == 0);
}

TEST_CASE("fewer_surface_balls on surface_balls' polar balls gives surface_balls' fewer balls", "[surface][simplify]") {
  importers::SurfaceInput s;
  REQUIRE(importers::import_surface_file(std::string(BALLMESH_SHARED_DATA) + "/meshes/spot.obj", s).ok());
  importers::SurfaceBallReport pr;
  const Balls polar = surface_balls(s, importers::SurfaceBallOptions{}, pr);
  // Bit for bit only where the rounds kept their check points (surface_balls.h).
  REQUIRE(pr.check_points == importers::SurfaceBallOptions{}.check_points);
  for (const auto& [simplify, max_balls] : std::vector<std::pair<double, std::uint32_t>>{{0, 60}, {0, 400}, {1.1, 0}}) {
    INFO("simplify " << simplify << ", max_balls " << max_balls);
    importers::SurfaceBallOptions o;
    o.simplify = simplify;
    o.max_balls = max_balls;
    importers::SurfaceBallReport direct, staged;
    const Balls one = surface_balls(s, o, direct);
    Context context;
    Balls two;
    REQUIRE(importers::fewer_surface_balls(context, s, polar, o, two, &staged).ok());
    CHECK(one.xyzr == two.xyzr);
    CHECK(staged.converged == direct.converged);
    CHECK(staged.distance() == direct.distance());
    CHECK(staged.polar_balls == polar.size());
    CHECK(staged.rounds.empty());
  }
  // It is the fewer-balls stage only.
  Context context;
  Balls out;
  const Status st = importers::fewer_surface_balls(context, s, polar, importers::SurfaceBallOptions{}, out);
  CHECK(st.code == StatusCode::InvalidArgument);
  CHECK(out.size() == 0);
  importers::SurfaceBallOptions o;
  o.max_balls = 10;
  Balls bad = polar;
  bad.xyzr[3] = -1;
  CHECK(importers::fewer_surface_balls(context, s, bad, o, out).code == StatusCode::InvalidArgument);
}

TEST_CASE("a point set reports the union's topology, and expect_genus makes it a target", "[surface][points]") {
  const Mesh torus = test::torus_mesh(64, 24);
  importers::SurfaceInput points;
  points.positions = torus.positions;
  importers::SurfaceBallReport r;
  surface_balls(points, importers::SurfaceBallOptions{}, r);
  CHECK_FALSE(r.has_target);
  CHECK_FALSE(r.adaptive);
  CHECK(r.rounds.size() == 1);
  importers::SurfaceBallOptions o;
  o.expect_genus = 1;
  importers::SurfaceBallReport with;
  surface_balls(points, o, with);
  CHECK(with.has_target);
  CHECK_FALSE(with.target_from_mesh);
  CHECK(same(with.surface_topology, Topology{1, 1, 0}));
  CHECK(with.topology_matches == same(with.union_topology, Topology{1, 1, 0}));
  o.expect_genus = 3;
  importers::SurfaceBallReport wrong;
  surface_balls(points, o, wrong);
  CHECK_FALSE(wrong.topology_matches);
  CHECK_FALSE(wrong.converged);
  REQUIRE_FALSE(wrong.differences.empty());
  CHECK(wrong.differences.front().find("topology") != std::string::npos);
}

TEST_CASE("sampling that runs out says what still differs and where", "[surface][adaptive]") {
  importers::SurfaceBallOptions o;
  o.max_samples = 1500;
  o.surface_tolerance = 1e-3;
  importers::SurfaceBallReport r;
  surface_balls(surface_of(test::torus_knot_mesh()), o, r);
  CHECK_FALSE(r.converged);
  CHECK(r.samples <= 1500);
  REQUIRE_FALSE(r.differences.empty());
  bool located = false;
  for (const std::string& d : r.differences) located = located || d.find(" at (") != std::string::npos || d.find(" around (") != std::string::npos;
  CHECK(located);
}

TEST_CASE("surface balls are the same bit for bit with one thread and with two", "[surface][determinism]") {
  const importers::SurfaceInput s = surface_of(test::torus_mesh(64, 24));
  importers::SurfaceBallOptions o;
  o.max_balls = 40;
  Balls one, two;
  importers::SurfaceBallReport r1, r2;
  {
    Context context;
    REQUIRE(importers::surface_balls(context, s, o, one, &r1).ok());
  }
  two = surface_balls(s, o, r2);
  CHECK(one.xyzr == two.xyzr);
  CHECK(r1.samples == r2.samples);
}

TEST_CASE("surface_balls refuses bad options, saying which", "[surface][invalid]") {
  const importers::SurfaceInput s = surface_of(test::torus_mesh(32, 12));
  Context context;
  Balls balls;
  for (const auto& [name, change] : std::vector<std::pair<std::string, void (*)(importers::SurfaceBallOptions&)>>{
           {"surface_tolerance", [](importers::SurfaceBallOptions& o) { o.surface_tolerance = 0; }},
           {"surface_tolerance_abs", [](importers::SurfaceBallOptions& o) { o.surface_tolerance_abs = -1; }},
           {"simplify", [](importers::SurfaceBallOptions& o) { o.simplify = 0.5; }},
           {"epsilon", [](importers::SurfaceBallOptions& o) { o.epsilon = 0; }},
           {"max_samples", [](importers::SurfaceBallOptions& o) { o.max_samples = 2; }},
           {"expect_genus", [](importers::SurfaceBallOptions& o) { o.expect_genus = -2; }}}) {
    importers::SurfaceBallOptions o;
    change(o);
    const Status st = importers::surface_balls(context, s, o, balls);
    INFO(st.message);
    CHECK(st.code == StatusCode::InvalidArgument);
    CHECK(st.message.find(name) != std::string::npos);
    CHECK(balls.size() == 0);
  }
}

TEST_CASE("balls written as glTF sphere colliders read back as the same balls", "[surface][io]") {
  Balls balls;
  balls.xyzr = {0, 0, 0, 1, 1.5, 0.25, -3.125, 0.1, 1e-3, 2e5, 7.7, 0.3333333333333333};
  for (const char* ext : {"glb", "gltf"}) {
    const std::string path = std::string(BALLMESH_TEST_OUTPUT) + "/colliders." + ext;
    std::remove(path.c_str());
    REQUIRE(exporters::write_ball_colliders_gltf(path, balls.view()).ok());
    Balls back;
    const Status st = importers::import_balls_file(path, importers::ImportOptions{}, back);
    INFO(st.message);
    REQUIRE(st.ok());
    CHECK(back.xyzr == balls.xyzr);
  }
  Balls bad;
  bad.xyzr = {0, 0, 0, -1};
  CHECK(exporters::write_ball_colliders_gltf(std::string(BALLMESH_TEST_OUTPUT) + "/bad.glb", bad.view()).code ==
        StatusCode::InvalidArgument);
}
