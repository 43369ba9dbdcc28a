// SPDX-License-Identifier: GPL-3.0-or-later
// Validation under animation: at each checked time, the rig's balls posed as the file moves
// them (each with its own node), the skinned file's mesh posed by linear blend skinning with
// its own skeleton and animation (as a glTF client does), and the Embree validator between
// the two. A frame's deviation is the larger of the validator's ray deviation (first hits,
// exact) and the sampled two-sided distance to the exact mesh of the posed union (built at
// each frame at a tenth of the threshold, so the figure is the true distance to within that):
// where the skin folds the mesh into the union, the validator's own inside distances are only
// upper bounds. A frame is within the threshold when that deviation is; the validator's own
// verdict (topology, rays, parity) is counted beside it.
#include "animation_check.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/importers/rig.h>
#include <ballmesh/importers/skinned_mesh.h>
#include <ballmesh/mesh_topology.h>
#include <ballmesh/parallel.h>
#include <ballmesh/surface.h>
#include <ballmesh/validate.h>

namespace ballmesh::cli {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

struct Frame {
  double time = 0;
  double deviation = 0;  // the larger of the ray deviation and the distance to the exact mesh
  double p99 = 0;        // of the ray deviation
  bool passed = false;   // the validator's verdict at the threshold
  bool within = false;   // deviation <= threshold
  std::string failures;
  std::size_t exact_triangles = 0;
  double exact_seconds = 0;
};

struct AnimationResult {
  std::string name;
  std::vector<Frame> frames;
  std::size_t worst = 0;
  double diagonal = 0;
  std::uint64_t self_intersections = 0;
  std::size_t exact_triangles = 0;
  double exact_seconds = 0, seconds_per_frame = 0;
};


}  // namespace

int validate_animations(const ValidateSettings& s, double threshold, std::ostream& out, std::ostream& err) {
  Balls balls;
  importers::Rig rig;
  if (Status st = importers::import_rigged_balls_file(s.balls, s.import, balls, rig); !st.ok()) {
    err << "ballmesh: error: " << st.message << "\n";
    return kExitInput;
  }
  if (rig.empty()) {
    err << "ballmesh: error: " << s.balls << ": --animations needs balls on a skeleton (a glTF with skins or animations, "
        << "or a JSON rig)\n";
    return kExitUsage;
  }
  importers::SkinnedMesh skinned;
  if (Status st = importers::import_skinned_mesh_file(s.mesh, skinned); !st.ok()) {
    err << "ballmesh: error: " << st.message << "\n";
    return kExitInput;
  }
  if (skinned.rig.animations.size() != rig.animations.size()) {
    err << "ballmesh: error: " << s.mesh << ": " << skinned.rig.animations.size() << " animation(s), the rig has "
        << rig.animations.size() << ": was it made from " << s.balls << "?\n";
    return kExitInput;
  }
  ContextHooks hooks;
  TbbParallel parallel{s.threads};
  use_tbb(hooks, parallel);
  Context context(hooks);
  ValidationOptions o;
  o.max_error = threshold;
  BuildOptions exact_options;
  if (threshold > 0) exact_options.tolerance = 0.1 * threshold;
  else exact_options.relative_tolerance = 1e-4;

  // The bind pose, then every animation.
  std::vector<AnimationResult> results;
  for (int a = -1; a < int(rig.animations.size()); ++a) {
    AnimationResult res;
    res.name = a < 0 ? "bind pose" : rig.animations[std::size_t(a)].name;
    const std::vector<double> times =
        a < 0 ? std::vector<double>{0.0} : importers::animation_check_times(rig.animations[std::size_t(a)], s.samples);
    Balls posed;
    Mesh mesh;
    std::vector<double> world_balls, world_mesh;
    const auto t0 = std::chrono::steady_clock::now();
    for (const double t : times) {
      Status st = importers::pose_nodes(rig, a, t, world_balls);
      if (st.ok()) st = importers::pose_balls(rig, world_balls, posed);
      if (st.ok()) st = importers::pose_nodes(skinned.rig, a, t, world_mesh);
      if (st.ok()) st = importers::skinned_mesh_at(skinned, world_mesh, mesh);
      ValidationReport r;
      if (st.ok()) st = validate_mesh(context, posed.view(), mesh, o, r);
      Mesh exact;
      BuildStats stats;
      if (st.ok()) st = build_mesh(context, posed.view(), exact_options, exact, &stats);
      SurfaceDistanceReport distance;
      if (st.ok()) st = surface_distance(context, mesh, exact, SurfaceDistanceOptions{}, distance);
      if (!st.ok()) {
        err << "ballmesh: error: " << res.name << " at " << t << " s: " << st.message << "\n";
        return kExitInput;
      }
      const double deviation = std::max(r.deviation_max, distance.max());
      res.frames.push_back({t, deviation, r.deviation_p99, r.passed, deviation <= r.threshold, r.failures,
                            exact.triangle_count(), stats.seconds_total});
      res.diagonal = std::max(res.diagonal, r.diagonal);
    }
    res.seconds_per_frame =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / double(times.size());
    for (std::size_t k = 0; k < res.frames.size(); ++k)
      if (res.frames[k].deviation > res.frames[res.worst].deviation) res.worst = k;
    // The worst frame again: the skinned mesh's self-intersections there.
    const double tw = res.frames[res.worst].time;
    Status st = importers::pose_nodes(skinned.rig, a, tw, world_mesh);
    if (st.ok()) st = importers::skinned_mesh_at(skinned, world_mesh, mesh);
    if (st.ok()) st = count_self_intersections(mesh, res.self_intersections);
    if (!st.ok()) {
      err << "ballmesh: error: " << res.name << " at " << tw << " s: " << st.message << "\n";
      return kExitInput;
    }
    res.exact_triangles = res.frames[res.worst].exact_triangles;
    res.exact_seconds = res.frames[res.worst].exact_seconds;
    results.push_back(std::move(res));
  }

  bool over = false;
  if (s.json) out << "{\"balls\": " << balls.size() << ", \"mesh_triangles\": " << skinned.mesh.triangle_count()
                  << ", \"threshold\": " << num(threshold) << ", \"animations\": [";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const AnimationResult& r = results[k];
    const Frame& w = r.frames[r.worst];
    double p99 = 0;
    std::size_t passed = 0, within = 0;
    for (const Frame& f : r.frames) {
      p99 = std::max(p99, f.p99);
      passed += f.passed;
      within += f.within;
    }
    over = over || (s.fail_above > 0 && w.deviation > s.fail_above);
    if (s.json) {
      out << (k ? ", " : "") << "{\"name\": \"" << r.name << "\", \"bind_pose\": " << (k == 0 ? "true" : "false")
          << ", \"frames\": " << r.frames.size() << ", \"frames_within_threshold\": " << within
          << ", \"frames_validator_passed\": " << passed << ", \"worst_time\": " << num(w.time)
          << ", \"worst_deviation\": " << num(w.deviation) << ", \"worst_relative\": " << num(w.deviation / r.diagonal)
          << ", \"p99_deviation\": " << num(p99) << ", \"p99_relative\": " << num(p99 / r.diagonal)
          << ", \"self_intersections_at_worst\": " << r.self_intersections << ", \"exact_triangles_at_worst\": "
          << r.exact_triangles << ", \"exact_build_seconds_at_worst\": " << num(r.exact_seconds)
          << ", \"seconds_per_frame\": " << num(r.seconds_per_frame) << ", \"frame_deviations\": [";
      for (std::size_t f = 0; f < r.frames.size(); ++f)
        out << (f ? ", " : "") << "[" << num(r.frames[f].time) << ", " << num(r.frames[f].deviation) << "]";
      out << "]}";
    } else {
      out << (k == 0 ? "bind pose:  " : "animation:  '" + r.name + "', ") << r.frames.size() << " frame(s), " << within
          << " within the threshold " << threshold << " (the validator passes " << passed << ")\n"
          << "            worst " << w.deviation << " (" << w.deviation / r.diagonal << " of the diagonal) at "
          << w.time << " s; p99 " << p99 << " (" << p99 / r.diagonal << ")\n"
          << "            at the worst frame: " << r.self_intersections << " self-intersecting triangle pair(s); the "
          << "exact mesh there has " << r.exact_triangles << " triangles, built in " << r.exact_seconds << " s\n"
          << "            validation " << r.seconds_per_frame << " s per frame\n";
      if (!w.passed) out << "            the validator at the worst frame: " << w.failures << "\n";
    }
  }
  if (s.json) out << "]}\n";
  return over ? kExitInvalid : kExitOk;
}

}  // namespace ballmesh::cli
