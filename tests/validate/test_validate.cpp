// SPDX-License-Identifier: GPL-3.0-or-later
// The Embree validator: an oracle on every core configuration, it catches planted defects,
// and agrees with closed forms.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <string>

#include <ballmesh/build.h>
#include <ballmesh/mesh_topology.h>
#include <ballmesh/parallel.h>
#include <ballmesh/validate.h>

#include "configurations.h"

using namespace ballmesh;

namespace {
constexpr double kPi = 3.14159265358979323846;

ValidationOptions quick() {
  ValidationOptions o;
  o.rays = 4000;
  o.parity_lines = 400;
  o.inside_points = 4000;
  o.surface_samples = 4000;
  o.volume_samples = 100000;
  return o;
}

struct Built {
  std::vector<double> xyzr;
  Mesh mesh;
  BuildStats stats;
};

Built build(const std::vector<double>& xyzr) {
  Built b{xyzr, {}, {}};
  Context c;
  REQUIRE(build_mesh(c, BallsView::from_doubles(b.xyzr.data(), b.xyzr.size() / 4), {}, b.mesh, &b.stats).ok());
  return b;
}

ValidationReport check(const std::vector<double>& xyzr, const Mesh& mesh, double max_error) {
  Context c;
  ValidationOptions o = quick();
  o.max_error = max_error;
  ValidationReport r;
  const Status s = validate_mesh(c, BallsView::from_doubles(xyzr.data(), xyzr.size() / 4), mesh, o, r);
  INFO(s.message);
  REQUIRE(s.ok());
  return r;
}

const test::Configuration& config(const std::string& name) {
  static const auto all = test::core_configurations();
  for (const auto& c : all)
    if (c.name == name) return c;
  FAIL("no configuration " << name);
  return all[0];
}
}  // namespace

TEST_CASE("the validator passes every core configuration's mesh", "[validate][oracle]") {
  for (const auto& c : test::core_configurations()) {
    const Built b = build(c.xyzr);
    const ValidationReport r = check(c.xyzr, b.mesh, b.stats.tolerance_used);
    INFO(c.name << ": " << validation_report_json(r));
    CHECK(r.passed);
    CHECK(r.deviation_max <= b.stats.tolerance_used);
    CHECK(r.rays_mesh_only == 0);
    CHECK(r.rays_union_only == 0);
    CHECK(r.parity_odd == 0);
    CHECK(r.inside_disagree == 0);
    CHECK(r.mesh_shells == c.components + c.voids);
    CHECK(r.mesh_genus == c.tunnels);
    CHECK(r.union_topology.components == c.components);
    CHECK(r.rays_hit_both > r.rays / 4);
  }
  const auto blob = test::random_blob(1000, 1000);
  const Built b = build(blob);
  const ValidationReport r = check(blob, b.mesh, b.stats.tolerance_used);
  INFO(validation_report_json(r));
  CHECK(r.passed);
}

TEST_CASE("the validator catches planted defects", "[validate][defects]") {
  const auto& ring = config("ring of balls");
  const Built b = build(ring.xyzr);
  const double tol = b.stats.tolerance_used;
  REQUIRE(check(ring.xyzr, b.mesh, tol).passed);

  SECTION("a vertex pushed off by 1% of the diagonal") {
    Mesh m = b.mesh;
    const double diag = b.stats.diagonal;
    // Push the vertex with the largest x outward along x.
    std::size_t v = 0;
    for (std::size_t i = 0; i < m.vertex_count(); ++i)
      if (m.positions[3 * i] > m.positions[3 * v]) v = i;
    m.positions[3 * v] += 0.01 * diag;
    const ValidationReport r = check(ring.xyzr, m, tol);
    CHECK_FALSE(r.passed);
    CHECK(r.mesh_to_union_max > tol);
    CHECK(r.mesh_to_union_max + r.deviation_max > 0.005 * diag);
  }
  SECTION("a vertex moved 1e-7 of the diagonal along its sphere's normal is reported, not failed") {
    // build_mesh's vertices are within 1e-9 of the diagonal of the boundary; the report says
    // how far a mesh's are (a float file is about 1e-7 off), the verdict stays the threshold's.
    const ValidationReport before = check(ring.xyzr, b.mesh, tol);
    CHECK(before.vertex_offset_max <= 1e-9 * b.stats.diagonal);
    Mesh m = b.mesh;
    const double diag = b.stats.diagonal;
    std::size_t v = 0;
    for (std::size_t i = 0; i < m.vertex_count(); ++i)
      if (m.positions[3 * i] > m.positions[3 * v]) v = i;
    m.positions[3 * v] += 1e-7 * diag;  // the largest x: the sphere's normal there is +x
    const ValidationReport r = check(ring.xyzr, m, tol);
    CHECK(r.passed);
    CHECK(r.vertex_offset_max > 0.9e-7 * diag);
    CHECK(r.vertex_offset_max < 1.1e-7 * diag);
  }
  SECTION("a removed triangle") {
    Mesh m = b.mesh;
    m.triangles.erase(m.triangles.begin(), m.triangles.begin() + 3);
    m.triangle_ball.erase(m.triangle_ball.begin());
    const ValidationReport r = check(ring.xyzr, m, tol);
    CHECK_FALSE(r.passed);
    CHECK_FALSE(r.closed_manifold);
  }
  SECTION("a flipped triangle") {
    Mesh m = b.mesh;
    std::swap(m.triangles[0], m.triangles[1]);
    const ValidationReport r = check(ring.xyzr, m, tol);
    CHECK_FALSE(r.passed);
    CHECK_FALSE(r.closed_manifold);
  }
  SECTION("a mesh of the wrong union") {
    std::vector<double> moved = ring.xyzr;
    moved[0] += 1.5;  // one ball of the ring moved outwards
    const ValidationReport r = check(moved, b.mesh, tol);
    CHECK_FALSE(r.passed);
    CHECK(r.rays_union_only + r.rays_mesh_only > 0);
  }
}

TEST_CASE("the validator notices a shell of the union left out", "[validate][defects]") {
  const auto& shell = config("hollow shell of balls");
  const Built b = build(shell.xyzr);
  // Drop the inward shell (the void's), keeping the outer one.
  const MeshTopologyReport topo = analyze_mesh_topology(b.mesh);
  REQUIRE(topo.shells == 2);
  Mesh outer = b.mesh;
  outer.triangles.clear();
  outer.triangle_ball.clear();
  // Triangles connected to the first triangle form one shell; find it by flood over edges.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> by_edge;
  const std::size_t nt = b.mesh.triangle_count();
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = b.mesh.triangles[3 * t + k], c = b.mesh.triangles[3 * t + (k + 1) % 3];
      by_edge[{std::min(a, c), std::max(a, c)}].push_back(t);
    }
  std::vector<int> shell_of(nt, -1);
  int shells = 0;
  for (std::size_t s = 0; s < nt; ++s) {
    if (shell_of[s] >= 0) continue;
    std::vector<std::size_t> stack{s};
    shell_of[s] = shells;
    while (!stack.empty()) {
      const std::size_t t = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = b.mesh.triangles[3 * t + k], c = b.mesh.triangles[3 * t + (k + 1) % 3];
        for (const std::size_t n : by_edge[{std::min(a, c), std::max(a, c)}])
          if (shell_of[n] < 0) {
            shell_of[n] = shells;
            stack.push_back(n);
          }
      }
    }
    ++shells;
  }
  REQUIRE(shells == 2);
  const int keep = topo.shell_volumes[0] > 0 ? 0 : 1;
  for (std::size_t t = 0; t < nt; ++t)
    if (shell_of[t] == keep) {
      outer.triangles.insert(outer.triangles.end(), b.mesh.triangles.begin() + long(3 * t), b.mesh.triangles.begin() + long(3 * t + 3));
      outer.triangle_ball.push_back(b.mesh.triangle_ball[t]);
    }
  const ValidationReport r = check(shell.xyzr, outer, b.stats.tolerance_used);
  INFO(validation_report_json(r));
  CHECK_FALSE(r.passed);
  CHECK(r.inside_disagree > 0);  // points in the void are inside the outer shell
  CHECK(r.mesh_shells == 1);
  CHECK(r.union_topology.voids == 1);
}

TEST_CASE("the validator measures an icosphere's known chord error", "[validate][closed-form]") {
  // A unit ball and an icosahedron subdivided twice, projected onto the sphere: its largest
  // gap to the sphere is 1 minus the smallest distance of a face from the centre.
  const double r = 1.0;
  Mesh m;
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<std::array<double, 3>> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::uint32_t> f = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
                                  3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  for (auto& q : p) {
    const double l = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    for (auto& c : q) c /= l;
  }
  for (int level = 0; level < 2; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      std::array<double, 3> q{p[a][0] + p[b][0], p[a][1] + p[b][1], p[a][2] + p[b][2]};
      const double l = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
      for (auto& c : q) c /= l;
      p.push_back(q);
      return mid[key] = std::uint32_t(p.size() - 1);
    };
    std::vector<std::uint32_t> g;
    for (std::size_t k = 0; k < f.size(); k += 3) {
      const std::uint32_t a = f[k], b = f[k + 1], c = f[k + 2], ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      g.insert(g.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    f = g;
  }
  double gap = 0;
  for (std::size_t k = 0; k < f.size(); k += 3) {
    const auto &a = p[f[k]], &b = p[f[k + 1]], &c = p[f[k + 2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    gap = std::max(gap, r - std::fabs(n[0] * a[0] + n[1] * a[1] + n[2] * a[2]) / l);
  }
  for (const auto& q : p) m.positions.insert(m.positions.end(), {q[0], q[1], q[2]});
  m.triangles = f;
  m.triangle_ball.assign(f.size() / 3, 0);
  const std::vector<double> ball = {0, 0, 0, r};
  ValidationReport rep;
  {
    Context c;
    ValidationOptions o = quick();
    o.rays = 20000;
    o.surface_samples = 20000;
    REQUIRE(validate_mesh(c, BallsView::from_doubles(ball.data(), 1), m, o, rep).ok());
  }
  INFO(validation_report_json(rep) << " known gap " << gap);
  CHECK(rep.union_to_mesh_max <= gap * (1 + 1e-6));
  CHECK(rep.union_to_mesh_max >= 0.7 * gap);
  CHECK(rep.deviation_max <= gap * (1 + 1e-3));
  CHECK(rep.deviation_max >= 0.5 * gap);
  CHECK(std::fabs(rep.union_volume - 4.0 / 3.0 * kPi) <= 4 * rep.union_volume_stderr);
  CHECK(std::fabs(rep.union_area - 4 * kPi) <= 4 * rep.union_area_stderr + 1e-12);
  CHECK(rep.mesh_volume < 4.0 / 3.0 * kPi);
}

TEST_CASE("the validator's volume and area of two overlapping balls match the closed form", "[validate][closed-form]") {
  const double r1 = 1.0, r2 = 0.8, d = 1.2;
  const std::vector<double> xyzr = {0, 0, 0, r1, d, 0, 0, r2};
  const Built b = build(xyzr);
  const ValidationReport r = check(xyzr, b.mesh, b.stats.tolerance_used);
  const double lens = kPi * std::pow(r1 + r2 - d, 2) * (d * d + 2 * d * (r1 + r2) - 3 * (r1 - r2) * (r1 - r2)) / (12 * d);
  const double volume = 4.0 / 3.0 * kPi * (r1 * r1 * r1 + r2 * r2 * r2) - lens;
  // Caps of heights h1, h2 inside the other ball: area 2π r h each.
  const double x = (d * d + r1 * r1 - r2 * r2) / (2 * d);
  const double h1 = r1 - x, h2 = r2 - (d - x);
  const double area = 4 * kPi * (r1 * r1 + r2 * r2) - 2 * kPi * (r1 * h1 + r2 * h2);
  INFO(validation_report_json(r) << " exact volume " << volume << " area " << area);
  CHECK(r.passed);
  CHECK(std::fabs(r.union_volume - volume) <= 4 * r.union_volume_stderr);
  CHECK(std::fabs(r.union_area - area) <= 4 * r.union_area_stderr);
  CHECK(std::fabs(r.mesh_volume - volume) <= 4 * r.mesh_area * b.stats.tolerance_used);
}

TEST_CASE("the validator is deterministic and reports JSON", "[validate]") {
  const auto& c = config("two separate caps");
  const Built b = build(c.xyzr);
  const ValidationReport r1 = check(c.xyzr, b.mesh, 0), r2 = check(c.xyzr, b.mesh, 0);
  CHECK(validation_report_json(r1) == validation_report_json(r2));
  const std::string json = validation_report_json(r1);
  for (const char* key : {"\"passed\": true", "\"deviation_p99\"", "\"parity_odd\": 0", "\"union_volume_stderr\"", "\"union_tunnels\""})
    CHECK(json.find(key) != std::string::npos);
}

TEST_CASE("the validation report does not depend on the thread count", "[validate][threads]") {
  const auto xyzr = test::random_blob(2000, 4);
  const Built b = build(xyzr);
  const BallsView view = BallsView::from_doubles(xyzr.data(), xyzr.size() / 4);
  ValidationOptions o;
  o.max_error = b.stats.tolerance_used;
  Context serial;
  ValidationReport reference;
  REQUIRE(validate_mesh(serial, view, b.mesh, o, reference).ok());
  CHECK(reference.passed);
  for (const int threads : {2, 4}) {
    TbbParallel tbb{threads};
    ContextHooks hooks;
    hooks.parallel_for = tbb_parallel_for;
    hooks.parallel_user = &tbb;
    Context context(hooks);
    ValidationReport r;
    REQUIRE(validate_mesh(context, view, b.mesh, o, r).ok());
    CHECK(validation_report_json(r) == validation_report_json(reference));
  }
}

TEST_CASE("validate_mesh rejects bad input", "[validate][invalid]") {
  Context c;
  ValidationReport r;
  const std::vector<double> ball = {0, 0, 0, 1};
  CHECK(validate_mesh(c, BallsView::from_doubles(ball.data(), 1), Mesh{}, {}, r).code == StatusCode::InvalidArgument);
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  m.triangles = {0, 1, 7};
  CHECK(validate_mesh(c, BallsView::from_doubles(ball.data(), 1), m, {}, r).code == StatusCode::InvalidArgument);
  CHECK(validate_mesh(c, BallsView{}, m, {}, r).code == StatusCode::InvalidArgument);
}

TEST_CASE("the validator finds one exposed ball left out of a 20,000-ball union, where random samples do not", "[validate][defects][per-ball]") {
  // A blob of 20,000 balls, meshed; then a small ball that pokes out of one boundary point
  // is added to the balls but not to the mesh. The union -> mesh distance it leaves is its
  // height over the surface.
  std::vector<double> xyzr = test::random_blob(20000, 3);
  Context context;
  Mesh mesh;
  BuildStats stats;
  REQUIRE(build_mesh(context, BallsView::from_doubles(xyzr.data(), 20000), {}, mesh, &stats).ok());
  // The mesh vertex farthest along +x lies on the union's boundary: a ball of radius 0.05
  // centred 0.04 beyond it sticks out by 0.09 (the threshold is 1e-3 of the diagonal, 0.047).
  std::size_t far = 0;
  for (std::size_t v = 1; v < mesh.vertex_count(); ++v)
    if (mesh.positions[3 * v] > mesh.positions[3 * far]) far = v;
  xyzr.insert(xyzr.end(), {mesh.positions[3 * far] + 0.1, mesh.positions[3 * far + 1], mesh.positions[3 * far + 2], 0.05});
  const BallsView with_extra = BallsView::from_doubles(xyzr.data(), 20001);
  ValidationOptions random_only;
  random_only.probes_per_ball = 0;
  ValidationReport before, after;
  REQUIRE(validate_mesh(context, with_extra, mesh, random_only, before).ok());
  REQUIRE(validate_mesh(context, with_extra, mesh, {}, after).ok());
  INFO("random samples: " << before.failures << "; per ball: " << after.failures);
  // One ball of 0.05 among 20,000: the random union samples (about 60,000 attempts over
  // 270,000 of sphere area) land on its 0.03 of area less than once in a hundred runs.
  CHECK(before.union_to_mesh_max < before.threshold);
  CHECK_FALSE(after.passed);
  CHECK(after.union_to_mesh_max > 0.06);
  CHECK(after.union_to_mesh_worst_ball == 20000);
  CHECK(after.failures.find("ball 20000") != std::string::npos);
}
