// SPDX-License-Identifier: GPL-3.0-or-later
// Simplification against the union (ballmesh/simplify.h): far fewer triangles, and still a
// closed manifold of the union's topology, cutting nowhere through itself, within its bound
// of the union both ways by the validator and by independent sampling.
#include <catch2/catch.hpp>

#include <ballmesh/build.h>
#include <ballmesh/importers/import.h>
#include <ballmesh/parallel.h>
#include <ballmesh/mesh_topology.h>
#include <ballmesh/simplify.h>
#include <ballmesh/validate.h>

#include <string>
#include <vector>

#include "union_checks.h"

using namespace ballmesh;

namespace {

std::vector<double> load(const std::string& path) {
  std::vector<double> xyzr;
  Balls balls;
  REQUIRE(importers::import_balls_file(path, {}, balls).ok());
  for (std::size_t i = 0; i < balls.size(); ++i) {
    double b[4];
    read_ball(balls.view(), i, b);
    xyzr.insert(xyzr.end(), b, b + 4);
  }
  return xyzr;
}

BallsView view_of(const std::vector<double>& xyzr) {
  BallsView v;
  v.data = xyzr.data();
  v.count = xyzr.size() / 4;
  return v;
}

struct Simplified {
  Mesh built, mesh;
  SimplifyReport report;
  double bound = 0;
};

// The mesh at half of `relative` (of the diagonal), simplified within `relative`.
Simplified simplify_at(const std::vector<double>& xyzr, double relative) {
  Simplified s;
  Context context;
  BuildOptions b;
  b.relative_tolerance = relative / 2;
  BuildStats stats;
  REQUIRE(build_mesh(context, view_of(xyzr), b, s.built, &stats).ok());
  s.bound = 2 * stats.tolerance_used;
  SimplifyOptions o;
  o.max_error = s.bound;
  const Status st = simplify_within_union(context, view_of(xyzr), s.built, o, s.mesh, &s.report);
  INFO(st.message);
  REQUIRE(st.ok());
  return s;
}

// What every simplified mesh must show; returns the validator's report.
ValidationReport check_simplified(const std::vector<double>& xyzr, const Simplified& s) {
  const MeshTopologyReport before = analyze_mesh_topology(s.built), after = analyze_mesh_topology(s.mesh);
  CHECK(after.closed_manifold());
  CHECK(after.shells == before.shells);
  CHECK(after.total_genus == before.total_genus);
  for (const double v : after.shell_volumes) CHECK(v != 0);
  std::uint64_t pairs = 1;
  REQUIRE(count_self_intersections(s.mesh, pairs).ok());
  CHECK(pairs == 0);
  // The validator at the bound, with its default checks (rays, parity, both distances).
  Context context;
  ValidationOptions vo;
  vo.max_error = s.bound;
  ValidationReport v;
  REQUIRE(validate_mesh(context, view_of(xyzr), s.mesh, vo, v).ok());
  INFO(v.failures);
  CHECK(v.passed);
  CHECK(v.mesh_to_union_max <= s.bound);
  CHECK(v.union_to_mesh_max <= s.bound);
  // Independently: exposed sphere points to the mesh, and what the simplifier proved.
  const auto spheres = test::spheres_of(xyzr);
  CHECK(test::sampled_union_to_mesh(spheres, s.mesh, 20000, 3) <= s.bound);
  CHECK(s.report.mesh_to_union_bound <= s.bound);
  CHECK(s.report.union_to_mesh_max <= s.bound);
  // Every vertex kept is one of the input's, on the union's boundary.
  CHECK(test::max_vertex_offset(spheres, s.mesh) <= 1e-9 * test::bounding_diagonal(spheres));
  CHECK(s.mesh.triangle_ball.size() == s.mesh.triangle_count());
  CHECK(s.mesh.vertex_balls.size() == 3 * s.mesh.vertex_count());
  return v;
}

}  // namespace

TEST_CASE("a medial axis's thousand-ball hand simplifies far below its patches, within its bound") {
  const auto xyzr = load(std::string(BALLMESH_SHARED_DATA) + "/ma/camilaceles-hand-qmat-1000.ma");
  const Simplified s = simplify_at(xyzr, 1.6e-2);
  INFO(s.built.triangle_count() << " -> " << s.mesh.triangle_count() << " triangles");
  // The mesh at the tolerance itself keeps about 11,800 triangles (its 1,453 patches need a
  // few each); gltfpack's simplifier needs 8,446 at this error.
  CHECK(s.mesh.triangle_count() < 1000);
  check_simplified(xyzr, s);
}

TEST_CASE("simplified ubiquitin keeps its four shells and 187 tunnels") {
  const auto xyzr = load(BALLMESH_SAMPLE_XYZR);
  const Simplified s = simplify_at(xyzr, 1.6e-2);
  INFO(s.built.triangle_count() << " -> " << s.mesh.triangle_count() << " triangles");
  CHECK(s.mesh.triangle_count() < s.built.triangle_count() / 3);
  const ValidationReport v = check_simplified(xyzr, s);
  CHECK(v.mesh_shells == 4);
  CHECK(v.mesh_genus == 187);
}

TEST_CASE("a sphere tree's bunny simplifies within its bound at a fine tolerance too") {
  const auto xyzr = load(std::string(BALLMESH_SHARED_DATA) + "/sph/bunny-1500.sph");
  const Simplified s = simplify_at(xyzr, 4e-3);
  INFO(s.built.triangle_count() << " -> " << s.mesh.triangle_count() << " triangles");
  CHECK(s.mesh.triangle_count() < s.built.triangle_count() / 3);
  check_simplified(xyzr, s);
}

TEST_CASE("simplification gives the same mesh with and without threads and when run again") {
  const auto xyzr = load(std::string(BALLMESH_SHARED_DATA) + "/sph/bunny-1500.sph");
  TbbParallel tbb{2};
  ContextHooks hooks;
  use_tbb(hooks, tbb);
  Context serial, parallel(hooks);
  BuildOptions b;
  b.relative_tolerance = 2e-3;
  Mesh built;
  BuildStats stats;
  REQUIRE(build_mesh(serial, view_of(xyzr), b, built, &stats).ok());
  SimplifyOptions o;
  o.max_error = 2 * stats.tolerance_used;
  Mesh a, c, d;
  REQUIRE(simplify_within_union(serial, view_of(xyzr), built, o, a).ok());
  REQUIRE(simplify_within_union(parallel, view_of(xyzr), built, o, c).ok());
  REQUIRE(simplify_within_union(serial, view_of(xyzr), built, o, d).ok());
  CHECK(a.positions == c.positions);
  CHECK(a.triangles == c.triangles);
  CHECK(a.triangle_ball == c.triangle_ball);
  CHECK(a.triangles == d.triangles);
}

TEST_CASE("min_triangles stops the simplification there") {
  const auto xyzr = load(std::string(BALLMESH_SHARED_DATA) + "/sph/bunny-1500.sph");
  const Simplified all = simplify_at(xyzr, 1.6e-2);
  Context context;
  SimplifyOptions o;
  o.max_error = all.bound;
  o.min_triangles = 2 * all.mesh.triangle_count();
  Mesh some;
  REQUIRE(simplify_within_union(context, view_of(xyzr), all.built, o, some).ok());
  CHECK(some.triangle_count() <= o.min_triangles);
  CHECK(some.triangle_count() >= o.min_triangles - 2);
}

TEST_CASE("simplification refuses an open mesh and a bound that is not positive") {
  const std::vector<double> xyzr = {0, 0, 0, 1, 1.2, 0, 0, 1};
  Context context;
  Mesh built;
  REQUIRE(build_mesh(context, view_of(xyzr), {}, built).ok());
  Mesh out;
  SimplifyOptions o;
  o.max_error = 0;
  CHECK(simplify_within_union(context, view_of(xyzr), built, o, out).code == StatusCode::InvalidArgument);
  o.max_error = 0.1;
  o.sample_spacing = 0.2;
  CHECK(simplify_within_union(context, view_of(xyzr), built, o, out).code == StatusCode::InvalidArgument);
  o.sample_spacing = 0;
  Mesh open = built;
  open.triangles.resize(open.triangles.size() - 3);
  open.triangle_ball.pop_back();
  const Status st = simplify_within_union(context, view_of(xyzr), open, o, out);
  CHECK(st.code == StatusCode::InvalidArgument);
  CHECK(out.triangle_count() == 0);
}
