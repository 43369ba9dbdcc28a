// SPDX-License-Identifier: GPL-3.0-or-later
// build_mesh's check of its own output (detail/mesh_self_check.h) catches planted defects:
// a dropped patch, a flipped void, a patch missing with its hole closed, a sliver, a
// duplicated triangle. And it passes the unchanged mesh.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include <ballmesh/build.h>
#include <ballmesh/mesh_topology.h>

#include "configurations.h"
#include "detail/mesh_self_check.h"
#include "detail/union_find.h"

using namespace ballmesh;

namespace {

// A built mesh in the self-check's terms.
struct Planted {
  std::vector<double> xyzr;
  Mesh mesh;
  BuildStats stats;
  std::vector<detail::Vec3> positions;
  std::vector<detail::Ball> balls;
  std::vector<std::uint8_t> exposed;

  detail::SelfCheckResult check() {
    positions.clear();
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
      positions.emplace_back(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]);
    detail::SelfCheckInput in;
    in.positions = &positions;
    in.triangles = &mesh.triangles;
    in.triangle_ball = &mesh.triangle_ball;
    in.balls = &balls;
    in.topology = stats.topology;
    in.topology.voids -= stats.filled_voids;
    in.diagonal = stats.diagonal;
    return detail::check_built_mesh(in, ContextHooks{});
  }
};

// The hollow shell of the core configurations: one component, one void.
Planted hollow_shell() {
  Planted p;
  for (const test::Configuration& c : test::core_configurations())
    if (c.name == "hollow shell of balls") p.xyzr = c.xyzr;
  REQUIRE(!p.xyzr.empty());
  Context context;
  REQUIRE(build_mesh(context, BallsView::from_doubles(p.xyzr.data(), p.xyzr.size() / 4), {}, p.mesh, &p.stats).ok());
  REQUIRE(p.stats.topology.voids == 1);
  for (std::size_t i = 0; i < p.xyzr.size() / 4; ++i)
    p.balls.push_back({detail::Vec3(p.xyzr[4 * i], p.xyzr[4 * i + 1], p.xyzr[4 * i + 2]), p.xyzr[4 * i + 3]});
  p.exposed.assign(p.balls.size(), 0);
  for (const std::uint32_t b : p.mesh.triangle_ball) p.exposed[b] = 1;
  return p;
}

void drop_triangles(Mesh& mesh, const std::vector<std::uint8_t>& drop) {
  std::size_t w = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (drop[t]) continue;
    for (int k = 0; k < 3; ++k) mesh.triangles[3 * w + k] = mesh.triangles[3 * t + k];
    mesh.triangle_ball[w++] = mesh.triangle_ball[t];
  }
  mesh.triangles.resize(3 * w);
  mesh.triangle_ball.resize(w);
}

}  // namespace

TEST_CASE("the build's own check passes a correct mesh and catches planted defects", "[runtime][build][check]") {
  Planted p = hollow_shell();
  {
    const detail::SelfCheckResult r = p.check();
    INFO(r.message);
    CHECK(r.ok);
    CHECK(r.outer_shells == 1);
    CHECK(r.inner_shells == 1);
  }
  SECTION("a dropped patch leaves a hole, named by a ball") {
    const std::uint32_t ball = p.mesh.triangle_ball[0];
    std::vector<std::uint8_t> drop(p.mesh.triangle_count());
    for (std::size_t t = 0; t < drop.size(); ++t) drop[t] = p.mesh.triangle_ball[t] == ball;
    drop_triangles(p.mesh, drop);
    const detail::SelfCheckResult r = p.check();
    CHECK_FALSE(r.ok);
    CHECK(r.message.find("hole") != std::string::npos);
    CHECK(r.message.find("ball ") != std::string::npos);
  }
  SECTION("a void shell turned outwards is found by its orientation") {
    // The inner shell: the component of triangles with negative volume.
    const MeshTopologyReport topo = analyze_mesh_topology(p.mesh);
    REQUIRE(topo.shells == 2);
    detail::UnionFind uf(p.mesh.vertex_count());
    for (std::size_t t = 0; t < p.mesh.triangle_count(); ++t) {
      uf.unite(p.mesh.triangles[3 * t], p.mesh.triangles[3 * t + 1]);
      uf.unite(p.mesh.triangles[3 * t], p.mesh.triangles[3 * t + 2]);
    }
    const std::uint32_t outer = uf.find(p.mesh.triangles[0]);
    std::uint32_t flipped = 0;
    for (std::size_t t = 0; t < p.mesh.triangle_count(); ++t)
      if (uf.find(p.mesh.triangles[3 * t]) != outer) {
        std::swap(p.mesh.triangles[3 * t + 1], p.mesh.triangles[3 * t + 2]);
        ++flipped;
      }
    REQUIRE(flipped > 0);
    // Which shell is which does not matter: one of them now faces the wrong way.
    const detail::SelfCheckResult r = p.check();
    CHECK_FALSE(r.ok);
    CHECK(r.message.find("outer shells") != std::string::npos);
  }
  SECTION("a ball that must carry a triangle and carries none is named") {
    const std::uint32_t ball = p.mesh.triangle_ball[0];
    std::vector<std::uint8_t> drop(p.mesh.triangle_count());
    for (std::size_t t = 0; t < drop.size(); ++t) drop[t] = p.mesh.triangle_ball[t] == ball;
    drop_triangles(p.mesh, drop);
    const std::uint32_t lost = detail::exposed_ball_without_triangle(p.exposed, p.mesh.triangle_ball);
    CHECK(lost == ball);
  }
  SECTION("a sliver is found") {
    // Move one vertex of a triangle onto the midpoint of its opposite edge's end: the
    // triangle is flattened to nothing.
    const std::uint32_t* f = &p.mesh.triangles[0];
    for (int k = 0; k < 3; ++k)
      p.mesh.positions[3 * f[0] + k] = 0.5 * (p.mesh.positions[3 * f[1] + k] + p.mesh.positions[3 * f[2] + k]);
    const detail::SelfCheckResult r = p.check();
    CHECK_FALSE(r.ok);
    CHECK(r.message.find("sliver") != std::string::npos);
  }
  SECTION("a duplicated triangle breaks the manifold") {
    p.mesh.triangles.insert(p.mesh.triangles.end(), p.mesh.triangles.begin(), p.mesh.triangles.begin() + 3);
    p.mesh.triangle_ball.push_back(p.mesh.triangle_ball[0]);
    const detail::SelfCheckResult r = p.check();
    CHECK_FALSE(r.ok);
    CHECK(r.message.find("closed oriented manifold") != std::string::npos);
  }
  SECTION("a wrong count of tunnels is found") {
    p.stats.topology.tunnels += 1;
    const detail::SelfCheckResult r = p.check();
    CHECK_FALSE(r.ok);
    CHECK(r.message.find("tunnels") != std::string::npos);
  }
}
