// SPDX-License-Identifier: GPL-3.0-or-later
// Every configuration of issue 2, in both modes: closed, manifold, oriented, the dual
// complex's topology, vertices on the union, and in tolerance mode within the tolerance
// both ways and free of self-intersections.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <cmath>
#include <random>

#include <ballmesh/build.h>
#include <ballmesh/mesh_topology.h>
#include <ballmesh/validate.h>

#include "configurations.h"
#include "union_checks.h"

using namespace ballmesh;

namespace {

struct Built {
  Status status;
  Mesh mesh;
  BuildStats stats;
};

Built build(const std::vector<double>& xyzr, MeshMode mode, double relative_tolerance = 1e-3) {
  Context context;
  BuildOptions o;
  o.mode = mode;
  o.relative_tolerance = relative_tolerance;
  Built b;
  b.status = build_mesh(context, BallsView::from_doubles(xyzr.data(), xyzr.size() / 4), o, b.mesh, &b.stats);
  return b;
}

void check_configuration(const test::Configuration& c, const std::vector<double>& xyzr,
                         MeshMode mode) {
  const Built b = build(xyzr, mode);
  INFO(c.name << (mode == MeshMode::Paper ? " (paper)" : " (tolerance)"));
  INFO(b.status.message);
  REQUIRE(b.status.ok());
  CHECK(b.stats.topology.components == c.components);
  CHECK(b.stats.topology.tunnels == c.tunnels);
  CHECK(b.stats.topology.voids == c.voids);
  const double tol = mode == MeshMode::Tolerance ? b.stats.tolerance_used : 0.0;
  const std::string failures =
      test::check_union_mesh(xyzr, b.mesh, b.stats, tol, mode == MeshMode::Tolerance);
  CHECK(failures == "");
}

// x y z r lines of a file in tests/data ('#' lines are comments).
std::vector<double> read_test_balls(const std::string& name) {
  std::vector<double> xyzr;
  std::FILE* f = std::fopen((std::string(BALLMESH_TEST_DATA) + "/" + name).c_str(), "r");
  REQUIRE(f);
  char line[256];
  while (std::fgets(line, sizeof line, f))
    if (line[0] != '#') {
      double b[4];
      REQUIRE(std::sscanf(line, "%lf %lf %lf %lf", &b[0], &b[1], &b[2], &b[3]) == 4);
      xyzr.insert(xyzr.end(), b, b + 4);
    }
  std::fclose(f);
  return xyzr;
}

}  // namespace

TEST_CASE("every core configuration meshes correctly in tolerance mode", "[runtime][build][configurations]") {
  for (const auto& c : test::core_configurations()) check_configuration(c, c.xyzr, MeshMode::Tolerance);
}

TEST_CASE("every core configuration meshes correctly in paper mode", "[runtime][build][configurations]") {
  for (const auto& c : test::core_configurations()) check_configuration(c, c.xyzr, MeshMode::Paper);
}

TEST_CASE("configurations scaled by 1e-3 and 1e3 mesh the same way", "[runtime][build][configurations]") {
  for (const auto& c : test::core_configurations()) {
    const Built unit = build(c.xyzr, MeshMode::Paper);
    REQUIRE(unit.status.ok());
    for (const double scale : {1e-3, 1e3}) {
      const auto xyzr = test::scaled(c.xyzr, scale, 0.0);
      check_configuration(c, xyzr, MeshMode::Tolerance);
      check_configuration(c, xyzr, MeshMode::Paper);
      const Built b = build(xyzr, MeshMode::Paper);
      INFO(c.name << " at scale " << scale);
      CHECK(b.stats.patches == unit.stats.patches);
      CHECK(b.stats.boundary_vertices == unit.stats.boundary_vertices);
    }
  }
}

TEST_CASE("configurations offset by 1e6 mesh correctly", "[runtime][build][configurations]") {
  for (const auto& c : test::core_configurations()) {
    const auto xyzr = test::scaled(c.xyzr, 1.0, 1e6);
    check_configuration(c, xyzr, MeshMode::Tolerance);
    check_configuration(c, xyzr, MeshMode::Paper);
  }
}

TEST_CASE("radii spanning 1e-3 to 1e3 in one union", "[runtime][build][configurations]") {
  // A chain whose radii double from 1e-3 to about 1e3, each ball overlapping the next.
  std::vector<double> xyzr;
  double x = 0;
  for (double r = 1e-3; r < 1.1e3; r *= 2) {
    xyzr.insert(xyzr.end(), {x, 0, 0, r});
    x += 2.2 * r;  // the next ball (radius 2r) starts 0.2r inside this one... overlap
  }
  for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
    const Built b = build(xyzr, mode);
    INFO(b.status.message);
    REQUIRE(b.status.ok());
    const MeshTopologyReport topo = analyze_mesh_topology(b.mesh);
    CHECK(topo.closed_manifold());
    CHECK(topo.shells == 1);
    CHECK(topo.total_genus == 0);
    // Every ball is exposed, however small: each has at least one triangle.
    std::vector<int> seen(xyzr.size() / 4, 0);
    for (const auto ball : b.mesh.triangle_ball) seen[ball] = 1;
    for (std::size_t i = 0; i < seen.size(); ++i) CHECK(seen[i] == 1);
    const auto balls = test::spheres_of(xyzr);
    CHECK(test::max_vertex_offset(balls, b.mesh) <= 1e-9 * test::bounding_diagonal(balls));
  }
}

TEST_CASE("the middle ball of three in a row has one patch with two loops", "[runtime][build][configurations]") {
  const Built b = build({-1.6, 0, 0, 1, 0, 0, 0, 1, 1.6, 0, 0, 1}, MeshMode::Paper);
  REQUIRE(b.status.ok());
  CHECK(b.stats.patches == 3);
  CHECK(b.stats.loops == 4);
  CHECK(b.stats.boundary_vertices == 0);
}

TEST_CASE("a ball with its equator covered keeps two caps", "[runtime][build][configurations]") {
  for (const auto& c : test::core_configurations()) {
    if (c.name != "two separate caps") continue;
    const Built b = build(c.xyzr, MeshMode::Tolerance);
    REQUIRE(b.status.ok());
    // 12 ring balls with one patch each, and the centre ball's two caps.
    CHECK(b.stats.patches == 14);
  }
}

TEST_CASE("tangent balls do not connect", "[runtime][build][contact]") {
  // Exactly tangent, and overlapping by a contact circle of radius 1e-6 (below the rule's
  // threshold of about 4.5e-5 of the radii): two separate shells, no pinch.
  const double d = 2.0 - 1e-12;  // circle radius ~ sqrt(d_overlap) ~ 1e-6
  for (const double gap : {2.0, d}) {
    const std::vector<double> xyzr = {0, 0, 0, 1, gap, 0, 0, 1};
    const Built b = build(xyzr, MeshMode::Tolerance);
    REQUIRE(b.status.ok());
    CHECK(b.stats.topology.components == 2);
    const MeshTopologyReport topo = analyze_mesh_topology(b.mesh);
    CHECK(topo.closed_manifold());
    CHECK(topo.shells == 2);
  }
  // A clear overlap connects.
  const std::vector<double> xyzr = {0, 0, 0, 1, 1.99, 0, 0, 1};
  const Built b = build(xyzr, MeshMode::Tolerance);
  REQUIRE(b.status.ok());
  CHECK(b.stats.topology.components == 1);
  CHECK(analyze_mesh_topology(b.mesh).shells == 1);
}

TEST_CASE("the volume of one ball is within the tolerance bound", "[runtime][build][volume]") {
  const double r = 2.0;
  const std::vector<double> xyzr = {0.5, -1, 3, r};
  const Built b = build(xyzr, MeshMode::Tolerance);
  REQUIRE(b.status.ok());
  const double tau = b.stats.tolerance_used;
  const double pi = 3.14159265358979323846;
  const double v = mesh_signed_volume(b.mesh);
  CHECK(v <= 4.0 / 3.0 * pi * r * r * r);
  CHECK(v >= 4.0 / 3.0 * pi * std::pow(r - tau, 3));
}

TEST_CASE("the volume of two overlapping balls is within the tolerance bound", "[runtime][build][volume]") {
  const double r1 = 1.0, r2 = 0.8, d = 1.2;
  const std::vector<double> xyzr = {0, 0, 0, r1, d, 0, 0, r2};
  const double pi = 3.14159265358979323846;
  // Lens of two spheres: π (r1 + r2 - d)² (d² + 2d(r1 + r2) - 3(r1 - r2)²) / (12 d).
  const double lens = pi * std::pow(r1 + r2 - d, 2) *
                      (d * d + 2 * d * (r1 + r2) - 3 * (r1 - r2) * (r1 - r2)) / (12 * d);
  const double exact = 4.0 / 3.0 * pi * (r1 * r1 * r1 + r2 * r2 * r2) - lens;
  for (const double rel : {1e-2, 1e-3, 1e-4}) {
    const Built b = build(xyzr, MeshMode::Tolerance, rel);
    REQUIRE(b.status.ok());
    const double tau = b.stats.tolerance_used;
    // The mesh lies inside the union and within τ of its boundary: the missing volume is
    // at most the boundary area times τ. Area < that of the two whole spheres.
    const double area_bound = 4 * pi * (r1 * r1 + r2 * r2);
    const double v = mesh_signed_volume(b.mesh);
    INFO("relative tolerance " << rel << ": mesh " << v << ", exact " << exact);
    CHECK(v <= exact);
    CHECK(exact - v <= area_bound * tau);
  }
}

TEST_CASE("a void of slivers is filled and counted, a larger one is kept", "[runtime][build][degenerate]") {
  // Four balls on a regular tetrahedron, radius just below the circumradius R: they close a
  // void around the centre about (R - r) across. At 1e-7·R every triangle of it is a sliver:
  // it is filled, counted in filled_voids, and the check expects one inner shell fewer. At
  // 1e-2·R it is meshed. Either way the complex reports the void.
  const double R = 1.0;
  const double a = R / std::sqrt(3.0);
  struct Size {
    double gap;
    std::uint32_t filled, shells;
  };
  for (const Size size : {Size{1e-7, 1, 1}, Size{1e-2, 0, 2}}) {
    const double r = R * (1.0 - size.gap);
    const std::vector<double> xyzr = {a, a, a, r, a, -a, -a, r, -a, a, -a, r, -a, -a, a, r};
    for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
      const Built b = build(xyzr, mode);
      INFO("gap " << size.gap << ": " << b.status.message);
      REQUIRE(b.status.ok());
      CHECK(b.stats.topology.components == 1);
      CHECK(b.stats.topology.voids == 1);
      CHECK(b.stats.filled_voids == size.filled);
      // Where: a box around the centre, about the void's width across.
      REQUIRE(b.stats.filled_void_boxes.size() == 6 * size.filled);
      for (std::size_t k = 0; k < b.stats.filled_void_boxes.size(); k += 6)
        for (std::size_t a = 0; a < 3; ++a) {
          CHECK(b.stats.filled_void_boxes[k + a] <= 0);
          CHECK(b.stats.filled_void_boxes[k + 3 + a] >= 0);
          CHECK(b.stats.filled_void_boxes[k + 3 + a] - b.stats.filled_void_boxes[k + a] <= 8 * R * size.gap);
        }
      const MeshTopologyReport topo = analyze_mesh_topology(b.mesh);
      CHECK(topo.closed_manifold());
      CHECK(topo.shells == size.shells);
      CHECK(topo.total_genus == 0);
    }
  }
}

TEST_CASE("a void among unit balls that a tiny ball cuts is filled and the mesh passes the validator", "[runtime][build][degenerate]") {
  // Stress seed 5641: eleven balls of r = 0.99982 with centres on the unit sphere close a void
  // about 6e-4 across at the centre, and a ball of r = 3.2e-4 sits in it. The unit balls'
  // patches on the void are slivers for their radius. The fill width was taken from the
  // void's smallest ball (3.2e-6) and the void was kept: the build's check failed on a
  // sliver. A shell that small is sub-resolution for the unit balls: it is filled.
  const double r = 0.99982331292724391;
  const std::vector<double> xyzr = {
      0.53788740872857399,   -0.78727106862057528, 0.30146542097606721,  r,
      -0.61964414371339527,  -0.07801194513681535, 0.78099633262753776,  r,
      0.88432973203594945,   -0.26095211061814405, -0.3871239091055495,  r,
      -0.76878944612868394,  0.30552848414137873,  0.56179634468321571,  r,
      -0.070950081137417062, -0.7257678602731692,  0.68427121741389896,  r,
      -0.72747809414664533,  0.67230774807761828,  -0.13703253048662023, r,
      0.26754410718477611,   0.92309805979583148,  0.27624286906972384,  r,
      -0.53341718696173224,  -0.84476674002819241, 0.042839929924925579, r,
      0.41046855936158932,   -0.90247961208814365, -0.13056075804335354, r,
      0.40392534310631845,   -0.5994083986699007,  0.69105273952168678,  r,
      -0.47419743438213696,  0.076033802864607022, -0.87712921171703373, r,
      0,                     0,                    0,                    0.00032318960472567013};
  for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
    const Built b = build(xyzr, mode);
    INFO((mode == MeshMode::Paper ? "paper: " : "tolerance: ") << b.status.message);
    REQUIRE(b.status.ok());
    CHECK(b.stats.filled_voids >= 1);
    const double tol = mode == MeshMode::Tolerance ? b.stats.tolerance_used : 0.0;
    CHECK(test::check_union_mesh(xyzr, b.mesh, b.stats, tol, mode == MeshMode::Tolerance) == "");
    Context context;
    ValidationOptions vo;
    if (mode == MeshMode::Paper) vo.max_error = r;  // the paper bound: the largest radius
    ValidationReport report;
    REQUIRE(validate_mesh(context, BallsView::from_doubles(xyzr.data(), xyzr.size() / 4), b.mesh, vo, report).ok());
    INFO(report.failures);
    CHECK(report.passed);
  }
}

namespace {

// A cut of bench_tiles' 20M-ball packing in its working frame, built at tolerance 0.2 and in
// paper mode: it has `voids` voids, exactly one of them filled, between `min_across` and
// `max_across` wide; the mesh passes the independent checks and, in tolerance mode, the
// validator, which allows `fillable` voids: the pieces of the boundary small enough to be
// filled (count_tiny_pieces), the filled one among them.
void check_one_filled_void(const std::vector<double>& xyzr, std::uint32_t components, std::uint32_t voids,
                           double min_across, double max_across, std::uint32_t fillable = 1) {
  for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
    Context context;
    BuildOptions o;
    o.mode = mode;
    o.tolerance = 0.2;
    Built b;
    b.status = build_mesh(context, BallsView::from_doubles(xyzr.data(), xyzr.size() / 4), o, b.mesh, &b.stats);
    INFO((mode == MeshMode::Paper ? "paper: " : "tolerance: ") << b.status.message);
    REQUIRE(b.status.ok());
    CHECK(b.stats.topology.components == components);
    CHECK(b.stats.topology.voids == voids);
    CHECK(b.stats.filled_voids == 1);
    REQUIRE(b.stats.filled_void_boxes.size() == 6);
    const double* box = b.stats.filled_void_boxes.data();
    const double across = std::hypot(box[3] - box[0], box[4] - box[1], box[5] - box[2]);
    CHECK(across > min_across);
    CHECK(across < max_across);
    // The independent checks without their sampled distances, whose ball grid crawls over the
    // packing's empty box (the six balls that set the frame are 350 units apart); the
    // validator measures the distance below.
    CHECK(test::check_union_mesh(xyzr, b.mesh, b.stats, 0.0, mode == MeshMode::Tolerance) == "");
    if (mode == MeshMode::Tolerance) {
      ValidationOptions vo;
      vo.max_error = 0.2;
      ValidationReport report;
      REQUIRE(validate_mesh(context, BallsView::from_doubles(xyzr.data(), xyzr.size() / 4), b.mesh, vo, report).ok());
      INFO(report.failures);
      CHECK(report.passed);
      CHECK(report.fillable_voids == fillable);
    }
  }
}

}  // namespace

TEST_CASE("a void pinched at two corners closer than the merge floor is filled and counted", "[runtime][build][degenerate]") {
  // A tetrahedral void 0.025 across (1.7e-2 of its largest radius, above the 1e-2 other
  // voids are filled under) whose corners come in a pair 1.28e-5 apart. Merging them would
  // flatten the void, and no triangle on them clears the sliver bound: the build failed its
  // own check (a sliver on ball 23), at any tolerance and in paper mode.
  const std::vector<double> xyzr = read_test_balls("pinched-void.xyzr");
  REQUIRE(xyzr.size() == 4 * 123);
  check_one_filled_void(xyzr, 7, 2, 0.02, 0.03);
}

TEST_CASE("a tiny void its corners' chords turn over is filled and counted", "[runtime][build][degenerate]") {
  // A void 0.0018 across (1.3e-3 of its radius) with four corners and no sliver, whose chord
  // tetrahedron encloses +1.2e-15: the mesh had one outer shell more than the union has
  // components, and the build failed its own check. A shell that small can only be a void;
  // turned over, it is filled like one with a sliver.
  const std::vector<double> xyzr = read_test_balls("turned-void.xyzr");
  REQUIRE(xyzr.size() == 4 * 118);
  check_one_filled_void(xyzr, 7, 1, 0.0, 0.003);
}

TEST_CASE("a void its chords turn over is filled up to a tenth of its radius", "[runtime][build][degenerate]") {
  // A void 0.025 across (1.8e-2 of its largest radius, above the 1e-2 other voids are filled
  // under) with four corners and no sliver, two of them 1.27e-5 apart (1.4e-5 of their
  // ball's radius, just above the pinch the pinched rule looks for): its chord tetrahedron
  // encloses +1.5e-12. bench_tiles' 4M-ball packing found it; the build failed its own check
  // (8 outer shells for 7 components), tiled and untiled, in either mode. A turned-over void
  // is not resolved by its chords at any width, so it is filled under the pinched void's width.
  const std::vector<double> xyzr = read_test_balls("turned-void-wide.xyzr");
  REQUIRE(xyzr.size() == 4 * 73);
  // The validator allows one more: the file's other small void, which its chords do not turn
  // over, is narrow enough that they might.
  check_one_filled_void(xyzr, 7, 3, 0.02, 0.03, 2);
}

TEST_CASE("a near-tangent pair is not meshed as mirror images across its contact circle", "[runtime][build][degenerate]") {
  // Stress seed 2759: two balls overlapping by 2.6e-9, whose contact circle (radius 1e-5
  // after the contact rule's shrink) is each one's only cap. Both projections were centred
  // on it and both patches refined in the same rings round it, so vertices of the two
  // spheres lay 6.2e-10 apart where the sheets meet at 1.6e-5 rad: a welder by distance
  // joins them, and Draco at 30 bits merged 18. One pole is now tilted within the cap.
  const std::vector<double> xyzr = {0, 0, 0, 1.2313963979318165, 2.4890940663149932, 0, 0, 1.2576976709499343};
  for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
    const Built b = build(xyzr, mode);
    INFO((mode == MeshMode::Paper ? "paper: " : "tolerance: ") << b.status.message);
    REQUIRE(b.status.ok());
    CHECK(b.stats.topology.components == 1);
    CHECK(test::min_vertex_distance(b.mesh) >= 1e-9 * b.stats.diagonal);
    const double tol = mode == MeshMode::Tolerance ? b.stats.tolerance_used : 0.0;
    CHECK(test::check_union_mesh(xyzr, b.mesh, b.stats, tol, mode == MeshMode::Tolerance) == "");
  }
}

TEST_CASE("a small ball barely touching a big one keeps its far side when its pole is tilted", "[runtime][build][degenerate]") {
  // The soak's random union of 20,000 balls, log-uniform radii, seed 7039 (as the corpus makes
  // it): ball 16210 (r = 0.145) has one cap, from ball 13379, with a sine of 0.0073, so its
  // pole is tilted. Tilted by half the cap's angle, the origin of its projection fell outside
  // the polygon of its few arc points' images and the far side of the ball was left out:
  // "union point 0.277 from the mesh (on ball 16210)", the build successful. The tilt is now
  // a twentieth of the cap's angle, and the image of the circle stays round the origin.
  std::mt19937_64 rng(7039);
  const double side = 30.0;
  std::uniform_real_distribution<double> pos(0, side), log_radius(std::log(0.05), std::log(2.0));
  std::vector<double> xyzr;
  for (int i = 0; i < 20000; ++i) {
    const double x = pos(rng), y = pos(rng), z = pos(rng);
    xyzr.insert(xyzr.end(), {x, y, z, std::exp(log_radius(rng))});
  }
  const Built b = build(xyzr, MeshMode::Tolerance);
  INFO(b.status.message);
  REQUIRE(b.status.ok());
  Context context;
  ValidationReport report;
  REQUIRE(validate_mesh(context, BallsView::from_doubles(xyzr.data(), xyzr.size() / 4), b.mesh, {}, report).ok());
  INFO(report.failures);
  CHECK(report.passed);
}

TEST_CASE("a ball not much bigger than the tolerance is within it over all of its exposed sphere", "[runtime][build][configurations]") {
  // Stress seed 6229: four equal balls through cospherical points and a small ball at their
  // centre (r = 0.056, 1.6 tau at 1e-2), exposed all round but for four tiny caps. Its patch
  // was 24 faces between its loops whose planes pass near its centre: within the sagitta,
  // the probes missed what they stood for, and a union point was 0.054 from the mesh.
  const std::vector<double> xyzr = {
      0.78933051259883713, 0.23959906402779646, 0.56528721053767095, 0.94456134928829449,
      -0.9377903598214512, 0.30651257361568185, -0.16309286692386149, 0.94456134928829449,
      0.95295407360068052, -0.035091418186183082, 0.30107661147546971, 0.94456134928829449,
      0.62885963659402766, 0.75600114852682554, -0.18165302334106115, 0.94456134928829449,
      0, 0, 0, 0.055738253530193529};
  const Built b = build(xyzr, MeshMode::Tolerance, 1e-2);
  INFO(b.status.message);
  REQUIRE(b.status.ok());
  REQUIRE(b.stats.tolerance_used > 0.9 * xyzr[19]);
  const std::vector<test::Sphere> balls = test::spheres_of(xyzr);
  // Exposed points sampled by area: some hundreds land on the small ball.
  double worst = 0;
  for (std::uint32_t seed = 1; seed <= 8; ++seed)
    worst = std::max(worst, test::sampled_union_to_mesh(balls, b.mesh, 20000, seed));
  CHECK(worst <= b.stats.tolerance_used);
  CHECK(test::check_union_mesh(xyzr, b.mesh, b.stats, b.stats.tolerance_used, true) == "");
}
