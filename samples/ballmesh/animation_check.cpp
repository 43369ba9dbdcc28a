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
#include <ballmesh/exporters/png.h>
#include <ballmesh/render.h>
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


// A rig file and its skinned file, read and checked to belong together.
struct Loaded {
  Balls balls;
  importers::Rig rig;
  importers::SkinnedMesh skinned;
};

int load(const std::string& balls_path, const importers::ImportOptions& import, const std::string& mesh_path,
         Loaded& l, std::ostream& err) {
  if (Status st = importers::import_rigged_balls_file(balls_path, import, l.balls, l.rig); !st.ok()) {
    err << "ballmesh: error: " << st.message << "\n";
    return kExitInput;
  }
  if (l.rig.empty()) {
    err << "ballmesh: error: " << balls_path << ": --animations needs balls on a skeleton (a glTF with skins or "
        << "animations, or a JSON rig)\n";
    return kExitUsage;
  }
  if (Status st = importers::import_skinned_mesh_file(mesh_path, l.skinned); !st.ok()) {
    err << "ballmesh: error: " << st.message << "\n";
    return kExitInput;
  }
  if (l.skinned.rig.animations.size() != l.rig.animations.size()) {
    err << "ballmesh: error: " << mesh_path << ": " << l.skinned.rig.animations.size() << " animation(s), the rig has "
        << l.rig.animations.size() << ": was it made from " << balls_path << "?\n";
    return kExitInput;
  }
  return kExitOk;
}

// The balls as the rig file moves them and the mesh as the skinned file's skin moves it, at
// time t of animation a (-1: the rest pose).
Status pose_frame(const Loaded& l, int a, double t, Balls& posed, Mesh& mesh) {
  std::vector<double> world;
  Status st = importers::pose_nodes(l.rig, a, t, world);
  if (st.ok()) st = importers::pose_balls(l.rig, world, posed);
  if (st.ok()) st = importers::pose_nodes(l.skinned.rig, a, t, world);
  if (st.ok()) st = importers::skinned_mesh_at(l.skinned, world, mesh);
  return st;
}

// Every checked frame of animation a; the worst one's self-intersections, and the exact mesh
// of the posed union there at the threshold (the mesh a rebuild per frame would give).
Status check_animation(const Loaded& l, int a, int samples, double threshold, Context& context, AnimationResult& res) {
  ValidationOptions o;
  o.max_error = threshold;
  BuildOptions fine, comparable;
  if (threshold > 0) {
    fine.tolerance = 0.1 * threshold;
    comparable.tolerance = threshold;
  } else {
    fine.relative_tolerance = 1e-4;
  }
  res.name = a < 0 ? "bind pose" : l.rig.animations[std::size_t(a)].name;
  const std::vector<double> times =
      a < 0 ? std::vector<double>{0.0} : importers::animation_check_times(l.rig.animations[std::size_t(a)], samples);
  Balls posed;
  Mesh mesh;
  const auto t0 = std::chrono::steady_clock::now();
  for (const double t : times) {
    Status st = pose_frame(l, a, t, posed, mesh);
    ValidationReport r;
    if (st.ok()) st = validate_mesh(context, posed.view(), mesh, o, r);
    Mesh exact;
    if (st.ok()) st = build_mesh(context, posed.view(), fine, exact);
    SurfaceDistanceReport distance;
    if (st.ok()) st = surface_distance(context, mesh, exact, SurfaceDistanceOptions{}, distance);
    if (!st.ok()) return Status::failure(st.code, res.name, " at ", std::to_string(t), " s: ", st.message);
    const double deviation = std::max(r.deviation_max, distance.max());
    res.frames.push_back({t, deviation, r.deviation_p99, r.passed, deviation <= r.threshold, r.failures});
    res.diagonal = std::max(res.diagonal, r.diagonal);
  }
  res.seconds_per_frame = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / double(times.size());
  for (std::size_t k = 0; k < res.frames.size(); ++k)
    if (res.frames[k].deviation > res.frames[res.worst].deviation) res.worst = k;
  const double tw = res.frames[res.worst].time;
  Status st = pose_frame(l, a, tw, posed, mesh);
  if (st.ok()) st = count_self_intersections(mesh, res.self_intersections);
  Mesh exact;
  BuildStats stats;
  if (st.ok()) st = build_mesh(context, posed.view(), comparable, exact, &stats);
  if (!st.ok()) return Status::failure(st.code, res.name, " at ", std::to_string(tw), " s: ", st.message);
  res.exact_triangles = exact.triangle_count();
  res.exact_seconds = stats.seconds_total;
  return Status::success();
}

Context make_context(int threads, TbbParallel& parallel) {
  ContextHooks hooks;
  parallel.threads = threads;
  use_tbb(hooks, parallel);
  return Context(hooks);
}

}  // namespace

int validate_animations(const ValidateSettings& s, double threshold, std::ostream& out, std::ostream& err) {
  Loaded l;
  if (const int code = load(s.balls, s.import, s.mesh, l, err)) return code;
  const Balls& balls = l.balls;
  const importers::SkinnedMesh& skinned = l.skinned;
  TbbParallel parallel;
  Context context = make_context(s.threads, parallel);
  // The bind pose, then every animation.
  std::vector<AnimationResult> results;
  for (int a = -1; a < int(l.rig.animations.size()); ++a) {
    AnimationResult res;
    if (Status st = check_animation(l, a, s.samples, threshold, context, res); !st.ok()) {
      err << "ballmesh: error: " << st.message << "\n";
      return kExitInput;
    }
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

int render_worst_frame(const RenderSettings& s, std::ostream& out, std::ostream& err) {
  Loaded l;
  if (const int code = load(s.input, {}, s.mesh, l, err)) return code;
  TbbParallel parallel;
  Context context = make_context(0, parallel);
  // The threshold a ballmesh file records does not change which frame is worst.
  double worst = -1, time = 0;
  int which = -1;
  std::string name;
  for (int a = 0; a < int(l.rig.animations.size()); ++a) {
    AnimationResult res;
    if (Status st = check_animation(l, a, s.samples, 0, context, res); !st.ok()) {
      err << "ballmesh: error: " << st.message << "\n";
      return kExitInput;
    }
    if (res.frames[res.worst].deviation > worst) {
      worst = res.frames[res.worst].deviation;
      time = res.frames[res.worst].time;
      which = a;
      name = res.name;
    }
  }
  if (which < 0) {
    err << "ballmesh: error: " << s.input << ": the rig has no animation to render\n";
    return kExitInput;
  }
  Balls posed;
  Mesh mesh;
  Image image;
  Status st = pose_frame(l, which, time, posed, mesh);
  if (st.ok()) st = render_preview(context, posed.view(), &mesh, RenderOptions{}, image);
  if (st.ok()) st = exporters::write_png(s.output, image);
  if (!st.ok()) {
    err << "ballmesh: error: " << st.message << "\n";
    return kExitOutput;
  }
  out << "worst frame: '" << name << "' at " << time << " s, deviation " << worst << "\n"
      << "wrote " << s.output << " (" << image.width << "x" << image.height << ")\n";
  return kExitOk;
}

}  // namespace ballmesh::cli
