// SPDX-License-Identifier: GPL-3.0-or-later
// Skin weights from the balls: what glTF requires of them, and what the blend rule promises.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include <ballmesh/build.h>
#include <ballmesh/importers/rig.h>
#include <ballmesh/parallel.h>
#include <ballmesh/skinning.h>

#include "built_rig.h"
#include "test_rigs.h"

using namespace ballmesh;
using test::build_rig;

namespace {

// d_b: the vertex's distance from ball b's sphere (0 on it).
double distance_to(const Balls& balls, const double* p, std::size_t b) {
  const double* q = &balls.xyzr[4 * b];
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2])) - q[3];
}

}  // namespace

TEST_CASE("skin weights are at most four joints, heaviest first, summing to one, as glTF requires") {
  for (const test::TestRig& r : {test::two_bone_limb(), test::three_joint_finger(), test::humanoid()}) {
    const test::BuiltRig b = build_rig(r);
    Context c;
    SkinWeights w;
    SkinWeightStats stats;
    REQUIRE(compute_skin_weights(c, b.balls.view(), b.mesh, SkinWeightOptions{}, w, &stats).ok());
    REQUIRE(w.vertex_count() == b.mesh.vertex_count());
    CHECK(stats.joints == std::set<std::uint32_t>(b.balls.joints.begin(), b.balls.joints.end()).size());
    CHECK(stats.blended_vertices > 0);
    for (std::size_t v = 0; v < w.vertex_count(); ++v) {
      float sum = 0;
      int nonzero = 0;
      for (int k = 0; k < 4; ++k) {
        const float x = w.weights[4 * v + std::size_t(k)];
        REQUIRE(x >= 0);
        if (k) REQUIRE(x <= w.weights[4 * v + std::size_t(k) - 1]);
        sum += x;
        nonzero += x > 0;
        if (x == 0) REQUIRE(w.joints[4 * v + std::size_t(k)] == 0);
        for (int l = 0; l < k; ++l)
          if (x > 0) REQUIRE(w.joints[4 * v + std::size_t(l)] != w.joints[4 * v + std::size_t(k)]);
      }
      REQUIRE(nonzero >= 1);
      // The Khronos validator's bound: 2e-7 per non-zero weight.
      REQUIRE(std::fabs(sum - 1.0f) <= 2e-7f * float(nonzero));
    }
  }
}

TEST_CASE("a vertex far from other joints' balls moves with its own joint alone; on an arc between joints, half and half") {
  const test::BuiltRig b = build_rig(test::two_bone_limb());
  Context c;
  SkinWeights w;
  const SkinWeightOptions o;  // smooth, half a radius
  REQUIRE(compute_skin_weights(c, b.balls.view(), b.mesh, o, w).ok());
  std::size_t rigid = 0, arcs = 0;
  for (std::size_t v = 0; v < b.mesh.vertex_count(); ++v) {
    const double* p = &b.mesh.positions[3 * v];
    const std::uint32_t* own = &b.mesh.vertex_balls[3 * v];
    const std::uint32_t j = b.balls.joints[own[0]];
    bool other_near = false, other_own = false;
    for (std::size_t i = 0; i < b.balls.size(); ++i)
      if (b.balls.joints[i] != j && distance_to(b.balls, p, i) < o.width * b.balls.xyzr[4 * i + 3] * 1.001)
        other_near = true;
    for (int k = 1; k < 3; ++k)
      if (own[k] != Mesh::no_ball && b.balls.joints[own[k]] != j) other_own = true;
    if (!other_near) {
      ++rigid;
      REQUIRE(w.weights[4 * v] == 1.0f);
      REQUIRE(w.joints[4 * v] == j);
    }
    if (other_own) {
      ++arcs;
      REQUIRE(w.weights[4 * v] == Approx(0.5f));
      REQUIRE(w.weights[4 * v + 1] == Approx(0.5f));
    }
  }
  CHECK(rigid > b.mesh.vertex_count() / 2);
  CHECK(arcs > 0);
}

TEST_CASE("rigid weights take the joints of the vertex's own balls only") {
  const test::BuiltRig b = build_rig(test::humanoid());
  Context c;
  SkinWeights w;
  SkinWeightOptions o;
  o.rule = BlendRule::Rigid;
  REQUIRE(compute_skin_weights(c, b.balls.view(), b.mesh, o, w).ok());
  for (std::size_t v = 0; v < b.mesh.vertex_count(); ++v)
    for (int k = 0; k < 4; ++k) {
      if (w.weights[4 * v + std::size_t(k)] == 0) continue;
      bool own = false;
      for (int l = 0; l < 3; ++l) {
        const std::uint32_t ball = b.mesh.vertex_balls[3 * v + std::size_t(l)];
        own = own || (ball != Mesh::no_ball && b.balls.joints[ball] == w.joints[4 * v + std::size_t(k)]);
      }
      REQUIRE(own);
    }
}

TEST_CASE("skin weights are the same bytes with and without threads") {
  const test::BuiltRig b = build_rig(test::humanoid());
  Context serial;
  ContextHooks hooks;
  TbbParallel parallel{2};
  use_tbb(hooks, parallel);
  Context threaded(hooks);
  SkinWeights a, t;
  REQUIRE(compute_skin_weights(serial, b.balls.view(), b.mesh, {}, a).ok());
  REQUIRE(compute_skin_weights(threaded, b.balls.view(), b.mesh, {}, t).ok());
  CHECK(a.joints == t.joints);
  CHECK(std::memcmp(a.weights.data(), t.weights.data(), a.weights.size() * sizeof(float)) == 0);
}

TEST_CASE("skin weights reject balls without joints, a bad width and a mesh from other balls") {
  test::BuiltRig b = build_rig(test::two_bone_limb());
  Context c;
  SkinWeights w;
  Balls no_joints = b.balls;
  no_joints.joints.clear();
  CHECK(compute_skin_weights(c, no_joints.view(), b.mesh, {}, w).code == StatusCode::InvalidArgument);
  SkinWeightOptions wide;
  wide.width = 5;
  CHECK(compute_skin_weights(c, b.balls.view(), b.mesh, wide, w).code == StatusCode::InvalidArgument);
  Balls fewer = b.balls;
  fewer.xyzr.resize(8);
  fewer.joints.resize(2);
  const Status st = compute_skin_weights(c, fewer.view(), b.mesh, {}, w);
  CHECK(st.code == StatusCode::InvalidArgument);
  CHECK_THAT(st.message, Catch::Contains("not among the 2 balls"));
  CHECK(w.weights.empty());
}
