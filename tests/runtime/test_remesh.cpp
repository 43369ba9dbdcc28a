// SPDX-License-Identifier: GPL-3.0-or-later
// Remesher (issue 19), its kept regular triangulation: with groups not moved
// (RemeshOptions::move_rigid_groups off) every frame's mesh is build_mesh's for that frame's
// balls, bit for bit, while the triangulation is kept and repaired between frames. The moved
// groups are test_remesh_groups.cpp's.
#include <catch2/catch.hpp>

#include <ballmesh/build.h>
#include <ballmesh/parallel.h>
#include <ballmesh/remesh.h>

#include <cmath>
#include <random>
#include <vector>

#include "random_blob.h"
#include "same_mesh.h"

using namespace ballmesh;

namespace {

// Runs `frames` through one Remesher that does not move groups and compares each frame with a
// fresh build_mesh on a context of its own; returns the remesh statistics of every frame.
std::vector<RemeshStats> check_frames(const std::vector<std::vector<double>>& frames, MeshMode mode,
                                      bool threads = true) {
  TbbParallel parallel;
  ContextHooks hooks;
  if (threads) use_tbb(hooks, parallel);
  Context context(hooks), fresh_context(hooks);
  RemeshOptions remesh_options;
  remesh_options.move_rigid_groups = false;
  Remesher remesher(context, remesh_options);
  BuildOptions options;
  options.mode = mode;
  std::vector<RemeshStats> all;
  Mesh mesh, fresh;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const BallsView view = BallsView::from_doubles(frames[f].data(), frames[f].size() / 4);
    BuildStats stats, fresh_stats;
    RemeshStats remesh;
    const Status st = remesher.update(view, options, mesh, &stats, &remesh);
    const Status fresh_st = build_mesh(fresh_context, view, options, fresh, &fresh_stats);
    INFO("frame " << f << ": " << st.message << " / " << fresh_st.message);
    REQUIRE(st.code == fresh_st.code);
    CHECK(st.message == fresh_st.message);
    CHECK(test::same_mesh(mesh, fresh));
    CHECK(stats.topology.components == fresh_stats.topology.components);
    CHECK(stats.topology.tunnels == fresh_stats.topology.tunnels);
    CHECK(stats.topology.voids == fresh_stats.topology.voids);
    CHECK(stats.hidden_balls == fresh_stats.hidden_balls);
    CHECK(stats.patches == fresh_stats.patches);
    all.push_back(remesh);
  }
  return all;
}

// Two overlapping blobs, the second turning about a joint between them frame after frame:
// each moves rigidly, so only the cells across the joint change.
std::vector<std::vector<double>> two_bones(std::size_t per_bone, int frames) {
  const std::vector<double> a = test::random_blob(per_bone, 11), b = test::random_blob(per_bone, 12);
  double extent = 0;
  for (std::size_t i = 0; i < a.size(); i += 4) extent = std::max(extent, std::fabs(a[i]) + a[i + 3]);
  std::vector<std::vector<double>> out;
  for (int f = 0; f < frames; ++f) {
    const double angle = 0.02 * f, c = std::cos(angle), s = std::sin(angle);
    std::vector<double> balls = a;
    for (std::size_t i = 0; i < b.size(); i += 4) {
      // Bone two sits beside bone one, overlapping it by a twentieth, and turns about z there.
      const double x = b[i] + 1.9 * extent, y = b[i + 1];
      const double jx = 0.95 * extent;
      balls.insert(balls.end(), {jx + c * (x - jx) - s * y, s * (x - jx) + c * y, b[i + 2], b[i + 3]});
    }
    // The whole figure walks along x as it bends, so every centre moves.
    for (std::size_t i = 0; i < balls.size(); i += 4) balls[i] += 0.37 * f;
    out.push_back(std::move(balls));
  }
  return out;
}

// A blob whose every ball takes a random step of `step` radii each frame.
std::vector<std::vector<double>> jittered_blob(std::size_t n, double step, int frames) {
  std::vector<double> balls = test::random_blob(n, 5);
  std::mt19937_64 rng(17);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<std::vector<double>> out;
  for (int f = 0; f < frames; ++f) {
    if (f > 0)
      for (std::size_t i = 0; i < balls.size(); i += 4) {
        const double d[3] = {normal(rng), normal(rng), normal(rng)};
        const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int k = 0; k < 3; ++k) balls[i + k] += step * balls[i + 3] * d[k] / len;
      }
    out.push_back(balls);
  }
  return out;
}

}  // namespace

TEST_CASE("A remesher keeps every cell of balls moving rigidly together", "[remesh]") {
  // The whole figure turns and walks: in exact arithmetic no cell among the balls changes.
  std::vector<std::vector<double>> frames;
  const std::vector<double> base = test::random_blob(4000, 21);
  for (int f = 0; f < 5; ++f) {
    const double angle = 0.07 * f, c = std::cos(angle), s = std::sin(angle);
    std::vector<double> balls = base;
    for (std::size_t i = 0; i < balls.size(); i += 4) {
      const double x = base[i], y = base[i + 1];
      balls[i] = c * x - s * y + 0.3 * f;
      balls[i + 1] = s * x + c * y - 0.1 * f;
      balls[i + 2] = base[i + 2] + 0.2 * f;
    }
    frames.push_back(std::move(balls));
  }
  for (const MeshMode mode : {MeshMode::Paper, MeshMode::Tolerance}) {
    const std::vector<RemeshStats> stats = check_frames(frames, mode);
    CHECK_FALSE(stats[0].triangulation_reused);
    for (std::size_t f = 1; f < stats.size(); ++f) {
      INFO("frame " << f);
      CHECK(stats[f].triangulation_reused);
      // Only the cells between the hull's balls and the phantoms (which stay where they are)
      // change: a few dozen hull balls are taken out and put back.
      CHECK(stats[f].reinserted_balls < 80);
      CHECK(stats[f].moved_vertices + stats[f].reinserted_balls + stats[f].retried_hidden_balls == 4000);
    }
  }
}

TEST_CASE("A remesher gives build_mesh's mesh on every frame of two bones bending", "[remesh]") {
  // The cells across the joint change every frame: they are cut out and filled anew at the
  // new places, and the mesh is build_mesh's.
  const auto frames = two_bones(1500, 6);
  for (const MeshMode mode : {MeshMode::Paper, MeshMode::Tolerance}) {
    const std::vector<RemeshStats> stats = check_frames(frames, mode);
    for (std::size_t f = 1; f < stats.size(); ++f) {
      INFO("frame " << f);
      CHECK(stats[f].triangulation_reused);
      CHECK(stats[f].repaired_region_cells > 0);
      CHECK(stats[f].moved_vertices > 4 * stats[f].reinserted_balls);
    }
  }
}

TEST_CASE("A remesher gives build_mesh's mesh on every frame of a jittering blob", "[remesh]") {
  SECTION("small steps: cells repaired in place") {
    const std::vector<RemeshStats> stats = check_frames(jittered_blob(3000, 0.0003, 5), MeshMode::Paper);
    for (std::size_t f = 1; f < stats.size(); ++f) {
      CHECK(stats[f].triangulation_reused);
      CHECK(stats[f].repaired_region_cells > 0);
    }
  }
  SECTION("large steps: built afresh when too much changed") {
    const std::vector<RemeshStats> stats = check_frames(jittered_blob(3000, 0.05, 4), MeshMode::Tolerance);
    for (std::size_t f = 1; f < stats.size(); ++f) CHECK_FALSE(stats[f].triangulation_reused);
  }
  SECTION("one thread and two give the same frames") {
    const auto frames = jittered_blob(2000, 0.002, 4);
    TbbParallel parallel;
    ContextHooks hooks;
    use_tbb(hooks, parallel);
    Context one, two(hooks);
    RemeshOptions kept_only;
    kept_only.move_rigid_groups = false;
    Remesher r1(one, kept_only), r2(two, kept_only);
    BuildOptions options;
    for (const auto& balls : frames) {
      const BallsView view = BallsView::from_doubles(balls.data(), balls.size() / 4);
      Mesh m1, m2;
      REQUIRE(r1.update(view, options, m1).ok());
      REQUIRE(r2.update(view, options, m2).ok());
      CHECK(test::same_mesh(m1, m2));
    }
  }
}

TEST_CASE("A remesher follows balls that hide, show, copy and change in number", "[remesh]") {
  // A blob and three balls of their own beside it, which are surely vertices: A, B and C.
  std::vector<double> base = test::random_blob(400, 9);
  const std::size_t a = 400, b = 401, c = 402;
  base.insert(base.end(), {20.0, 0.0, 0.0, 1.0, 20.0, 4.0, 0.0, 0.5, 20.0, 8.0, 0.0, 0.7});
  std::vector<std::vector<double>> frames;
  frames.push_back(base);
  // B moves into A, smaller (hidden), and C onto A exactly (a copy, left out).
  std::vector<double> f1 = base;
  f1[4 * b] = 20.2;
  f1[4 * b + 1] = 0.0;
  for (int k = 0; k < 4; ++k) f1[4 * c + k] = f1[4 * a + k];
  frames.push_back(f1);
  // They move out again, everything shifted and grown a little.
  std::vector<double> f2 = base;
  for (std::size_t i = 0; i < f2.size(); i += 4) {
    f2[i] += 0.01;
    f2[i + 3] *= 1.00001;
  }
  frames.push_back(f2);
  // Fewer balls, then as many again.
  frames.emplace_back(base.begin(), base.begin() + 4 * 300);
  frames.push_back(base);
  // Coplanar centres (no three-dimensional triangulation of the balls alone), then back.
  std::vector<double> flat;
  for (int i = 0; i < 6; ++i) flat.insert(flat.end(), {0.8 * i, 0.3 * (i % 2), 0.0, 0.5});
  frames.push_back(flat);
  frames.push_back(base);
  const std::vector<RemeshStats> stats = check_frames(frames, MeshMode::Tolerance);
  CHECK(stats[1].triangulation_reused);
  CHECK(stats[1].reinserted_balls >= 2);  // B hidden and C a copy: both taken out, B put back
  CHECK(stats[2].triangulation_reused);
  CHECK(stats[2].retried_hidden_balls > 0);  // B and C come back as hidden balls tried again
  CHECK_FALSE(stats[3].triangulation_reused);  // another count
}

TEST_CASE("A remesher reports bad balls as build_mesh does and starts afresh after", "[remesh]") {
  std::vector<double> balls = test::random_blob(300, 4);
  Context context;
  Remesher remesher(context);
  BuildOptions options;
  Mesh mesh;
  RemeshStats remesh;
  REQUIRE(remesher.update(BallsView::from_doubles(balls.data(), 300), options, mesh, nullptr, &remesh).ok());
  std::vector<double> bad = balls;
  bad[4 * 7 + 3] = -1.0;
  const Status st = remesher.update(BallsView::from_doubles(bad.data(), 300), options, mesh, nullptr, &remesh);
  CHECK(st.code == StatusCode::InvalidArgument);
  CHECK(st.message.find("ball 7") != std::string::npos);
  CHECK(mesh.triangle_count() == 0);
  REQUIRE(remesher.update(BallsView::from_doubles(balls.data(), 300), options, mesh, nullptr, &remesh).ok());
  CHECK_FALSE(remesh.triangulation_reused);
  Mesh fresh;
  Context other;
  REQUIRE(build_mesh(other, BallsView::from_doubles(balls.data(), 300), options, fresh).ok());
  CHECK(test::same_mesh(mesh, fresh));
  remesher.reset();
  REQUIRE(remesher.update(BallsView::from_doubles(balls.data(), 300), options, mesh, nullptr, &remesh).ok());
  CHECK_FALSE(remesh.triangulation_reused);
  CHECK(test::same_mesh(mesh, fresh));
}
