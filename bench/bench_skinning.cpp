// SPDX-License-Identifier: GPL-3.0-or-later
// Skinned proxies: the time of the skin weights against the time of the build on the test
// rigs (the target: weights under 10% of the build), and what one frame of validation under
// animation costs on the humanoid: posing and skinning, the Embree validator at its default
// sample counts, and the exact mesh of the posed union at a tenth of the tolerance with the
// two-sided distance to it (what `ballmesh validate --animations` does per frame). Medians
// of several runs, both cores through TBB.
//
//   bench_skinning [RUNS]   (default 9)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/importers/rig.h>
#include <ballmesh/parallel.h>
#include <ballmesh/skinning.h>
#include <ballmesh/surface.h>
#include <ballmesh/validate.h>

#include "test_rigs.h"

namespace {

using namespace ballmesh;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The humanoid with balls every `spacing` radii: more balls, the same skeleton.
test::TestRig dense_humanoid(double scale_count) {
  test::TestRig rig = test::humanoid();
  if (scale_count <= 1) return rig;
  std::vector<test::RigBall> more;
  for (std::size_t i = 0; i + 1 < rig.balls.size(); ++i) {
    more.push_back(rig.balls[i]);
    const test::RigBall& a = rig.balls[i];
    const test::RigBall& b = rig.balls[i + 1];
    if (a.joint != b.joint) continue;
    for (int k = 1; k < int(scale_count); ++k) {
      const double u = double(k) / scale_count;
      more.push_back({a.joint, a.offset + (b.offset - a.offset) * u, a.radius + (b.radius - a.radius) * u});
    }
  }
  more.push_back(rig.balls.back());
  rig.balls = more;
  return rig;
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 9;
  TbbParallel parallel{0};
  ContextHooks hooks;
  use_tbb(hooks, parallel);
  Context context(hooks);

  std::printf("%-22s %7s %9s %12s %12s %8s\n", "rig", "balls", "triangles", "build (s)", "weights (s)", "ratio");
  struct Named {
    const char* name;
    test::TestRig rig;
  };
  const Named rigs[] = {{"limb", test::two_bone_limb()},
                        {"finger", test::three_joint_finger()},
                        {"humanoid", test::humanoid()},
                        {"humanoid x4 balls", dense_humanoid(4)}};
  for (const Named& n : rigs) {
    Balls balls;
    importers::Rig rig;
    if (!importers::import_rigged_balls(test::rig_glb(n.rig), n.name, {}, balls, rig).ok()) return 1;
    std::vector<double> build_s, weight_s;
    Mesh mesh;
    for (int r = 0; r < runs; ++r) {
      auto t0 = Clock::now();
      if (!build_mesh(context, balls.view(), BuildOptions{}, mesh).ok()) return 1;
      build_s.push_back(since(t0));
      SkinWeights w;
      t0 = Clock::now();
      if (!compute_skin_weights(context, balls.view(), mesh, SkinWeightOptions{}, w).ok()) return 1;
      weight_s.push_back(since(t0));
    }
    const double b = median(build_s), w = median(weight_s);
    std::printf("%-22s %7zu %9zu %12.5f %12.6f %7.1f%%\n", n.name, balls.size(), mesh.triangle_count(), b, w,
                100 * w / b);
  }

  // One frame of validation under animation, on the humanoid's walk.
  Balls balls;
  importers::Rig rig;
  if (!importers::import_rigged_balls(test::rig_glb(test::humanoid()), "humanoid", {}, balls, rig).ok()) return 1;
  Mesh mesh;
  BuildStats stats;
  if (!build_mesh(context, balls.view(), BuildOptions{}, mesh, &stats).ok()) return 1;
  SkinWeights weights;
  if (!compute_skin_weights(context, balls.view(), mesh, SkinWeightOptions{}, weights).ok()) return 1;
  std::vector<double> rest;
  if (!importers::pose_nodes(rig, -1, 0, rest).ok()) return 1;
  const std::vector<double> times = importers::animation_check_times(rig.animations[0], 3);
  std::vector<double> pose_s, validate_s, exact_s;
  ValidationOptions vo;
  vo.max_error = stats.tolerance_used;
  BuildOptions fine;
  fine.tolerance = 0.1 * stats.tolerance_used;
  for (int r = 0; r < runs; ++r) {
    const double t = times[std::size_t(r) % times.size()];
    auto t0 = Clock::now();
    std::vector<double> world, joints;
    Balls posed;
    Mesh skinned = mesh;
    if (!importers::pose_nodes(rig, 0, t, world).ok() || !importers::pose_balls(rig, world, posed).ok() ||
        !importers::joint_matrices(rig, rest, world, joints).ok() ||
        !skin_positions(mesh.positions, weights, joints.data(), joints.size() / 16, skinned.positions).ok())
      return 1;
    pose_s.push_back(since(t0));
    t0 = Clock::now();
    ValidationReport report;
    if (!validate_mesh(context, posed.view(), skinned, vo, report).ok()) return 1;
    validate_s.push_back(since(t0));
    t0 = Clock::now();
    Mesh exact;
    SurfaceDistanceReport distance;
    if (!build_mesh(context, posed.view(), fine, exact).ok() ||
        !surface_distance(context, skinned, exact, SurfaceDistanceOptions{}, distance).ok())
      return 1;
    exact_s.push_back(since(t0));
  }
  const double p = median(pose_s), v = median(validate_s), e = median(exact_s);
  std::printf("humanoid walk, one frame of validate --animations (%zu balls, %zu triangles): pose and skin %.5f s, "
              "validator %.3f s, exact mesh at tolerance/10 and distance %.3f s, total %.3f s\n",
              balls.size(), mesh.triangle_count(), p, v, e, p + v + e);
  return 0;
}
