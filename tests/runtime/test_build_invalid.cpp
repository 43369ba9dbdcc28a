// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include <ballmesh/build.h>

using namespace ballmesh;

namespace {
Status build(const std::vector<double>& xyzr, Mesh& mesh) {
  Context context;
  return build_mesh(context, BallsView::from_doubles(xyzr.data(), xyzr.size() / 4), {}, mesh);
}
}  // namespace

TEST_CASE("build_mesh rejects empty input", "[runtime][build][invalid]") {
  Mesh mesh;
  const Status s = build({}, mesh);
  CHECK(s.code == StatusCode::InvalidArgument);
  CHECK(mesh.triangle_count() == 0);
}

TEST_CASE("build_mesh rejects a null pointer with a nonzero count", "[runtime][build][invalid]") {
  Context context;
  Mesh mesh;
  const Status s = build_mesh(context, BallsView::from_doubles(nullptr, 3), {}, mesh);
  CHECK(s.code == StatusCode::InvalidArgument);
}

TEST_CASE("build_mesh names the first ball with a bad value", "[runtime][build][invalid]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    double x, r;
    const char* expect;
  };
  for (const Case c : {Case{nan, 1, "ball 2 has a coordinate"}, Case{inf, 1, "ball 2 has a coordinate"},
                       Case{0, 0, "ball 2 has radius"}, Case{0, -1, "ball 2 has radius"},
                       Case{0, nan, "ball 2 has a radius that is not finite"}}) {
    Mesh mesh;
    mesh.positions = {1, 2, 3};  // must be cleared on failure
    const std::vector<double> balls = {0, 0, 0, 1, 1, 0, 0, 1, c.x, 5, 0, c.r, 9, 9, 9, c.r};
    const Status s = build(balls, mesh);
    INFO(s.message);
    CHECK(s.code == StatusCode::InvalidArgument);
    CHECK(s.message.find(c.expect) != std::string::npos);
    CHECK(mesh.positions.empty());
  }
}

TEST_CASE("build_mesh rejects a stride shorter than a ball", "[runtime][build][invalid]") {
  const std::vector<double> balls = {0, 0, 0, 1, 1, 0, 0, 1};
  Context context;
  Mesh mesh;
  const Status s = build_mesh(context, BallsView::from_doubles(balls.data(), 2, 16), {}, mesh);
  CHECK(s.code == StatusCode::InvalidArgument);
}

TEST_CASE("build_mesh rejects a bad tolerance", "[runtime][build][invalid]") {
  const std::vector<double> balls = {0, 0, 0, 1};
  Context context;
  Mesh mesh;
  BuildOptions o;
  o.tolerance = -1;
  CHECK(build_mesh(context, BallsView::from_doubles(balls.data(), 1), o, mesh).code ==
        StatusCode::InvalidArgument);
  o.tolerance = 0;
  o.relative_tolerance = 0;
  CHECK(build_mesh(context, BallsView::from_doubles(balls.data(), 1), o, mesh).code ==
        StatusCode::InvalidArgument);
}

TEST_CASE("build_mesh refuses a tolerance that exceeds max_triangles", "[runtime][build][invalid]") {
  const std::vector<double> balls = {0, 0, 0, 1, 1, 0, 0, 1};
  Context context;
  Mesh mesh;
  BuildOptions o;
  o.relative_tolerance = 1e-6;
  o.max_triangles = 1000;
  const Status s = build_mesh(context, BallsView::from_doubles(balls.data(), 2), o, mesh);
  CHECK(s.code == StatusCode::InvalidArgument);
  CHECK(mesh.triangle_count() == 0);
}
