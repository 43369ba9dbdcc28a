// SPDX-License-Identifier: GPL-3.0-or-later
// Remesher (issue 19), its groups: balls that no ball of another group meets are meshed as a
// group; a group built in one frame whose balls then move rigidly keeps its triangles, moved
// by that motion; every other group is built, and its triangles are build_mesh's.
#include <catch2/catch.hpp>

#include <ballmesh/build.h>
#include <ballmesh/parallel.h>
#include <ballmesh/remesh.h>
#include <ballmesh/validate.h>

#include <cmath>
#include <string>
#include <vector>

#include "random_blob.h"
#include "remesh/ball_groups.h"
#include "same_mesh.h"

using namespace ballmesh;

namespace {

constexpr int kCopies = 6;
constexpr std::size_t kPerCopy = 150;

// Where copy k is in frame f: turned about z by `angle` about its own centre, then moved by
// `shift` (x, y, z).
struct Pose {
  double angle = 0;
  double shift[3] = {0, 0, 0};
};

// A crowd of copies of one blob in a row, each turning and drifting on its own; copy 1 swings
// into copy 0 in frames 3 and 4 (they touch: one group) and back out from frame 5.
struct Crowd {
  std::vector<double> proxy = test::random_blob(kPerCopy, 33);  // one component, 5 tunnels, a void
  double centre[3] = {0, 0, 0};
  double reach = 0;

  Crowd() {
    for (std::size_t i = 0; i < proxy.size(); i += 4)
      for (int k = 0; k < 3; ++k) centre[k] += proxy[i + std::size_t(k)] / double(kPerCopy);
    for (std::size_t i = 0; i < proxy.size(); i += 4) {
      const double dx = proxy[i] - centre[0], dy = proxy[i + 1] - centre[1], dz = proxy[i + 2] - centre[2];
      reach = std::max(reach, std::sqrt(dx * dx + dy * dy + dz * dz) + proxy[i + 3]);
    }
  }

  Pose pose(int copy, int frame) const {
    Pose p;
    p.angle = 0.11 * frame * (copy % 2 ? 1.0 : -1.0) * (1 + 0.3 * copy);
    p.shift[0] = 3.0 * reach * copy + 0.013 * frame * copy;
    p.shift[1] = 0.021 * frame;
    p.shift[2] = -0.007 * frame * copy;
    if (copy == 1 && (frame == 3 || frame == 4)) p.shift[0] -= 1.6 * reach;
    return p;
  }

  // x -> turn(x - centre) + shift.
  void place(const Pose& p, const double in[3], double out[3]) const {
    const double c = std::cos(p.angle), s = std::sin(p.angle);
    const double x = in[0] - centre[0], y = in[1] - centre[1], z = in[2] - centre[2];
    out[0] = c * x - s * y + p.shift[0];
    out[1] = s * x + c * y + p.shift[1];
    out[2] = z + p.shift[2];
  }

  // The inverse of place.
  void unplace(const Pose& p, const double in[3], double out[3]) const {
    const double c = std::cos(p.angle), s = std::sin(p.angle);
    const double x = in[0] - p.shift[0], y = in[1] - p.shift[1], z = in[2] - p.shift[2];
    out[0] = c * x + s * y + centre[0];
    out[1] = -s * x + c * y + centre[1];
    out[2] = z + centre[2];
  }

  std::vector<double> frame(int f) const {
    std::vector<double> balls;
    for (int copy = 0; copy < kCopies; ++copy) {
      const Pose p = pose(copy, f);
      for (std::size_t i = 0; i < proxy.size(); i += 4) {
        double q[3];
        place(p, &proxy[i], q);
        balls.insert(balls.end(), {q[0], q[1], q[2], proxy[i + 3]});
      }
    }
    return balls;
  }
};

// The triangles of the balls [first, last) of `m`, vertices numbered by first use.
Mesh part_of(const Mesh& m, std::uint32_t first, std::uint32_t last) {
  Mesh out;
  std::vector<std::uint32_t> index(m.positions.size() / 3, Mesh::no_ball);
  for (std::size_t t = 0; t < m.triangle_ball.size(); ++t) {
    if (m.triangle_ball[t] < first || m.triangle_ball[t] >= last) continue;
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = m.triangles[3 * t + std::size_t(c)];
      if (index[v] == Mesh::no_ball) {
        index[v] = std::uint32_t(out.positions.size() / 3);
        for (int k = 0; k < 3; ++k) {
          out.positions.push_back(m.positions[3 * std::size_t(v) + std::size_t(k)]);
          out.vertex_balls.push_back(m.vertex_balls[3 * std::size_t(v) + std::size_t(k)]);
        }
      }
      out.triangles.push_back(index[v]);
    }
    out.triangle_ball.push_back(m.triangle_ball[t]);
  }
  return out;
}

}  // namespace

TEST_CASE("A remesher moves the mesh of groups that move rigidly and builds the others as build_mesh does",
          "[remesh][groups]") {
  const Crowd crowd;
  TbbParallel parallel;
  ContextHooks hooks;
  use_tbb(hooks, parallel);
  Context context(hooks), fresh_context(hooks);
  Remesher remesher(context);
  BuildOptions options;  // the default tolerance, which validate_mesh's default threshold is
  Mesh last;
  for (int f = 0; f < 8; ++f) {
    INFO("frame " << f);
    const std::vector<double> balls = crowd.frame(f);
    const BallsView view = BallsView::from_doubles(balls.data(), balls.size() / 4);
    Mesh mesh, fresh;
    BuildStats stats, fresh_stats;
    RemeshStats rs;
    REQUIRE(remesher.update(view, options, mesh, &stats, &rs).ok());
    REQUIRE(build_mesh(fresh_context, view, options, fresh, &fresh_stats).ok());
    // The union's topology and build_mesh's counts, whatever was moved.
    CHECK(stats.topology.components == fresh_stats.topology.components);
    CHECK(stats.topology.tunnels == fresh_stats.topology.tunnels);
    CHECK(stats.topology.voids == fresh_stats.topology.voids);
    CHECK(stats.hidden_balls == fresh_stats.hidden_balls);
    CHECK(stats.patches == fresh_stats.patches);
    CHECK(stats.arcs == fresh_stats.arcs);
    CHECK(stats.boundary_vertices == fresh_stats.boundary_vertices);
    CHECK(stats.tolerance_used == fresh_stats.tolerance_used);
    // Checked against the union at the validator's default threshold.
    ValidationReport report;
    REQUIRE(validate_mesh(fresh_context, view, mesh, {}, report).ok());
    INFO(report.failures);
    CHECK(report.passed);
    CHECK(report.closed_manifold);
    CHECK(rs.groups == rs.moved_groups + rs.built_groups);
    if (rs.moved_groups == 0) CHECK(test::same_mesh(mesh, fresh));
    // Each copy: build_mesh's triangles of its balls, or last frame's moved by the copy's motion.
    int moved_copies = 0;
    for (int copy = 0; copy < kCopies; ++copy) {
      INFO("copy " << copy);
      const std::uint32_t first = std::uint32_t(copy * kPerCopy), end = first + std::uint32_t(kPerCopy);
      const Mesh now = part_of(mesh, first, end);
      if (test::same_mesh(now, part_of(fresh, first, end))) continue;
      REQUIRE(f > 0);
      const Mesh before = part_of(last, first, end);
      INFO("groups " << rs.groups << " moved " << rs.moved_groups << " built " << rs.built_groups << " triangles "
                     << now.triangle_ball.size() << " before " << before.triangle_ball.size() << " fresh "
                     << part_of(fresh, first, end).triangle_ball.size());
      REQUIRE(now.triangles == before.triangles);
      REQUIRE(now.triangle_ball == before.triangle_ball);
      REQUIRE(now.vertex_balls == before.vertex_balls);
      double offset = 0;
      for (std::size_t v = 0; v < now.positions.size(); v += 3) {
        double rest[3], expected[3];
        crowd.unplace(crowd.pose(copy, f - 1), &before.positions[v], rest);
        crowd.place(crowd.pose(copy, f), rest, expected);
        for (int k = 0; k < 3; ++k) offset = std::max(offset, std::fabs(expected[k] - now.positions[v + std::size_t(k)]));
      }
      CHECK(offset <= 1e-9 * stats.diagonal);
      ++moved_copies;
    }
    // Frame 0 builds all; then every copy moves but where copies 0 and 1 meet or part.
    if (f == 0) CHECK(rs.moved_groups == 0);
    if (f == 1 || f == 2) CHECK(rs.built_groups == 0);
    if (f == 3 || f == 4 || f == 5) {
      CHECK(rs.built_groups == 1);  // copies 0 and 1: together, moving apart, then parting
      CHECK(moved_copies == kCopies - 2);
    }
    if (f == 1 || f == 2 || f == 7) CHECK(moved_copies == kCopies);
    last = mesh;
  }
}

TEST_CASE("A remesher builds a group whose balls moved more than the rigid tolerance", "[remesh][groups]") {
  const Crowd crowd;
  std::vector<double> a = crowd.frame(0), b = crowd.frame(1);
  BuildStats built;
  {
    Context context;
    Mesh mesh;
    REQUIRE(build_mesh(context, BallsView::from_doubles(b.data(), b.size() / 4), BuildOptions{}, mesh, &built).ok());
  }
  // One ball of copy 2 off its copy's motion by 1e-6 of the diagonal.
  b[4 * (2 * kPerCopy + 17)] += 1e-6 * built.diagonal;
  for (const double rigid_tolerance : {1e-9, 1e-4}) {
    INFO("rigid tolerance " << rigid_tolerance);
    Context context;
    RemeshOptions ro;
    ro.rigid_tolerance = rigid_tolerance;
    Remesher remesher(context, ro);
    Mesh mesh;
    RemeshStats rs;
    BuildOptions options;
    REQUIRE(remesher.update(BallsView::from_doubles(a.data(), a.size() / 4), options, mesh, nullptr, &rs).ok());
    REQUIRE(remesher.update(BallsView::from_doubles(b.data(), b.size() / 4), options, mesh, nullptr, &rs).ok());
    if (rigid_tolerance < 1e-6) CHECK(rs.built_groups == 1);
    else CHECK(rs.built_groups == 0);
    CHECK(rs.moved_groups + rs.built_groups == rs.groups);
    ValidationReport report;
    REQUIRE(validate_mesh(context, BallsView::from_doubles(b.data(), b.size() / 4), mesh, {}, report).ok());
    CHECK(report.passed);
  }
}

TEST_CASE("A remesher that does not move groups gives build_mesh's bytes on every frame", "[remesh][groups]") {
  const Crowd crowd;
  Context context, fresh_context;
  RemeshOptions ro;
  ro.move_rigid_groups = false;
  Remesher remesher(context, ro);
  for (const MeshMode mode : {MeshMode::Paper, MeshMode::Tolerance}) {
    BuildOptions options;
    options.mode = mode;
    for (int f = 0; f < 5; ++f) {
      const std::vector<double> balls = crowd.frame(f);
      const BallsView view = BallsView::from_doubles(balls.data(), balls.size() / 4);
      Mesh mesh, fresh;
      RemeshStats rs;
      REQUIRE(remesher.update(view, options, mesh, nullptr, &rs).ok());
      REQUIRE(build_mesh(fresh_context, view, options, fresh).ok());
      CHECK(test::same_mesh(mesh, fresh));
      CHECK(rs.moved_groups == 0);
    }
  }
}

TEST_CASE("A remesher's groups give the same bytes with one thread and with two", "[remesh][groups]") {
  const Crowd crowd;
  TbbParallel parallel;
  ContextHooks hooks;
  use_tbb(hooks, parallel);
  Context one, two(hooks);
  Remesher r1(one), r2(two);
  BuildOptions options;
  options.mode = MeshMode::Paper;
  for (int f = 0; f < 6; ++f) {
    const std::vector<double> balls = crowd.frame(f);
    const BallsView view = BallsView::from_doubles(balls.data(), balls.size() / 4);
    Mesh m1, m2;
    REQUIRE(r1.update(view, options, m1).ok());
    REQUIRE(r2.update(view, options, m2).ok());
    CHECK(test::same_mesh(m1, m2));
  }
}

TEST_CASE("A remesher builds a moved group again when the tolerance becomes finer than its own", "[remesh][groups]") {
  const Crowd crowd;
  Context context;
  Remesher remesher(context);
  const std::vector<double> a = crowd.frame(0), b = crowd.frame(1);
  BuildOptions options;
  options.tolerance = 0.02;
  Mesh mesh;
  RemeshStats rs;
  REQUIRE(remesher.update(BallsView::from_doubles(a.data(), a.size() / 4), options, mesh, nullptr, &rs).ok());
  options.tolerance = 0.04;  // coarser: the finer meshes still do
  REQUIRE(remesher.update(BallsView::from_doubles(b.data(), b.size() / 4), options, mesh, nullptr, &rs).ok());
  CHECK(rs.built_groups == 0);
  options.tolerance = 0.01;  // finer: built again
  REQUIRE(remesher.update(BallsView::from_doubles(a.data(), a.size() / 4), options, mesh, nullptr, &rs).ok());
  CHECK(rs.moved_groups == 0);
  options.mode = MeshMode::Paper;  // another mode: built again
  REQUIRE(remesher.update(BallsView::from_doubles(b.data(), b.size() / 4), options, mesh, nullptr, &rs).ok());
  CHECK(rs.moved_groups == 0);
}

TEST_CASE("A remesher refuses a rigid tolerance that is not a finite number >= 0", "[remesh][groups]") {
  const Crowd crowd;
  const std::vector<double> a = crowd.frame(0);
  for (const double bad : {-1.0, std::nan(""), HUGE_VAL}) {
    Context context;
    RemeshOptions ro;
    ro.rigid_tolerance = bad;
    Remesher remesher(context, ro);
    Mesh mesh;
    const Status st = remesher.update(BallsView::from_doubles(a.data(), a.size() / 4), BuildOptions{}, mesh);
    CHECK(st.code == StatusCode::InvalidArgument);
    CHECK(st.message.find("rigid_tolerance") != std::string::npos);
    CHECK(mesh.triangle_count() == 0);
  }
}

TEST_CASE("A remesher cancelled while building its groups returns Cancelled and starts afresh after",
          "[remesh][groups]") {
  const Crowd crowd;
  const std::vector<double> a = crowd.frame(0), b = crowd.frame(1);
  struct Stop {
    int calls = 0, stop_at = -1;
  } stop;
  ContextHooks hooks;
  hooks.progress = [](void* user, const char* stage, double) {
    Stop& s = *static_cast<Stop*>(user);
    return !(std::string(stage) == "groups" && s.calls++ == s.stop_at);
  };
  hooks.progress_user = &stop;
  Context context(hooks), fresh_context;
  Remesher remesher(context);
  Mesh mesh, fresh;
  RemeshStats rs;
  const BallsView va = BallsView::from_doubles(a.data(), a.size() / 4), vb = BallsView::from_doubles(b.data(), b.size() / 4);
  REQUIRE(remesher.update(va, BuildOptions{}, mesh, nullptr, &rs).ok());
  // Cancelled at the next report of the groups (every copy moved: none to build).
  stop.stop_at = stop.calls;
  const Status st = remesher.update(vb, BuildOptions{}, mesh, nullptr, &rs);
  CHECK(st.code == StatusCode::Cancelled);
  CHECK(mesh.triangle_count() == 0);
  stop.stop_at = -1;
  REQUIRE(remesher.update(vb, BuildOptions{}, mesh, nullptr, &rs).ok());
  CHECK(rs.moved_groups == 0);  // nothing was kept from the cancelled frame
  REQUIRE(build_mesh(fresh_context, vb, BuildOptions{}, fresh).ok());
  CHECK(test::same_mesh(mesh, fresh));
}

TEST_CASE("Balls within the grouping margin of touching are one group and their groups are found to overlap",
          "[remesh][groups]") {
  // may_meet joins balls whose centres are closer than (r_a + r_b)(1 + 1e-6): two unit balls
  // 2 + 1e-6 apart are joined, 2 + 4e-6 apart are not; so are their groups' spheres.
  for (const double gap : {1e-6, 4e-6}) {
    INFO("gap " << gap);
    const std::vector<double> xyzr = {0.0, 0.0, 0.0, 1.0, 2.0 + gap, 0.0, 0.0, 1.0};
    const bool joined = gap < 2e-6;
    detail::GroupingScratch scratch;
    std::vector<std::uint32_t> label;
    CHECK(detail::group_meeting_balls(xyzr, {0, 1}, scratch, label) == (joined ? 1u : 2u));
    std::vector<detail::BallSphere> spheres(2);
    spheres[0].reach = spheres[1].reach = 1.0;
    spheres[1].centre[0] = 2.0 + gap;
    std::vector<std::uint32_t> order;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    detail::overlapping_spheres(spheres, order, pairs);
    CHECK(pairs.size() == (joined ? 1u : 0u));
    CHECK(detail::groups_may_meet(xyzr, {0}, spheres[0], {1}, spheres[1], scratch) == joined);
  }
}
