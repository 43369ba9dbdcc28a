// SPDX-License-Identifier: GPL-3.0-or-later
// Enclosing proxies: the mesh of the balls grown by twice the tolerance contains every ball,
// each of its points outside the union by between the margin less the tolerance and the
// margin; the union's own mesh does not enclose it, and check_enclosure says so.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/enclose.h>
#include <ballmesh/mesh_topology.h>
#include <ballmesh/validate.h>

#include "configurations.h"

using namespace ballmesh;

TEST_CASE("the mesh of the grown balls encloses the union within the margin; the union's own mesh does not", "[enclose]") {
  // Two overlapping balls, a ring (a tunnel) and a hollow shell (a void, whose inner boundary
  // the proxy must contain too).
  for (const std::size_t which : {std::size_t(2), std::size_t(8), std::size_t(9)}) {
    const test::Configuration c = test::core_configurations()[which];
    INFO(c.name);
    const BallsView balls = BallsView::from_doubles(c.xyzr.data(), c.xyzr.size() / 4);
    Context context;
    Mesh own;
    BuildStats stats;
    REQUIRE(build_mesh(context, balls, {}, own, &stats).ok());
    const double tolerance = stats.tolerance_used, margin = 2 * tolerance;
    Balls grown;
    REQUIRE(grow_balls(balls, margin, grown).ok());
    for (std::size_t i = 0; i < grown.size(); ++i) CHECK(grown.xyzr[4 * i + 3] == c.xyzr[4 * i + 3] + margin);
    BuildOptions options;
    options.tolerance = tolerance;
    Mesh proxy;
    REQUIRE(build_mesh(context, grown.view(), options, proxy).ok());
    CHECK(analyze_mesh_topology(proxy).closed_manifold());

    EnclosureOptions eo;
    eo.max_gap = margin;
    EnclosureReport r;
    REQUIRE(check_enclosure(context, balls, proxy, eo, r).ok());
    INFO(r.failures);
    CHECK(r.passed);
    CHECK(r.mesh_points_inside == 0);
    CHECK(r.gap_min >= margin - tolerance * (1 + 1e-6));
    CHECK(r.gap_max <= margin * (1 + 1e-9));
    CHECK(r.union_points > 1000);
    CHECK(r.union_points_outside == 0);
    // And it is the grown union's mesh, by the validator at the tolerance.
    ValidationOptions vo;
    vo.max_error = tolerance;
    ValidationReport v;
    REQUIRE(validate_mesh(context, grown.view(), proxy, vo, v).ok());
    CHECK(v.passed);

    // The union's own mesh cuts into the union: its chords lie inside, and its boundary
    // points off the chords are outside it.
    EnclosureReport own_report;
    REQUIRE(check_enclosure(context, balls, own, eo, own_report).ok());
    CHECK(!own_report.passed);
    CHECK(own_report.mesh_points_inside > 0);
    CHECK(own_report.union_points_outside > 0);
  }
}

TEST_CASE("grow_balls and check_enclosure refuse bad arguments", "[enclose]") {
  const std::vector<double> xyzr = {0, 0, 0, 1};
  Balls out;
  CHECK(grow_balls(BallsView::from_doubles(xyzr.data(), 1), 0, out).code == StatusCode::InvalidArgument);
  CHECK(grow_balls(BallsView::from_doubles(xyzr.data(), 1), -1, out).code == StatusCode::InvalidArgument);
  Context context;
  Mesh empty;
  EnclosureReport r;
  EnclosureOptions o;
  o.max_gap = 1;
  CHECK(check_enclosure(context, BallsView::from_doubles(xyzr.data(), 1), empty, o, r).code == StatusCode::InvalidArgument);
}
