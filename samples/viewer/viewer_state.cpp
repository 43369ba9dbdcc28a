// SPDX-License-Identifier: GPL-3.0-or-later
#include "viewer_state.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <system_error>

#include <ballmesh/importers/import.h>
#include <ballmesh/exporters/skinned_gltf.h>
#include <ballmesh/importers/rig.h>

namespace ballmesh::viewer {

ViewerState::ViewerState() { use_tbb(hooks_, parallel_); }

ViewerState::~ViewerState() { stop_worker(); }

void ViewerState::stop_worker() {
  if (!worker_.joinable()) return;
  cancel_ = true;
  worker_.join();
  cancel_ = false;
  done_ = false;
  if (pending_.status.code == StatusCode::Cancelled) ++cancelled_rebuilds_;
  pending_ = Result{};
}

bool ViewerState::fail(const std::string& message) {
  message_ = message;
  error_ = true;
  return false;
}

bool ViewerState::open(const std::string& path) {
  stop_worker();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return open_frames(path);
  Balls balls;
  importers::Rig rig;
  importers::ImportReport report;
  if (Status st = importers::import_rigged_balls_file(path, {}, balls, rig, &report); !st.ok()) return fail(st.message);
  if (!start_scene(path, std::move(balls), std::move(rig), {}, {})) return false;
  message_ = "opened " + path + ": " + std::to_string(report.balls) + " balls (" + importers::format_name(report.format) +
             (report.skipped ? ", " + std::to_string(report.skipped) + " records skipped" : std::string()) + ")";
  return true;
}

bool ViewerState::start_scene(const std::string& path, Balls balls, importers::Rig rig, std::vector<Balls> frames,
                              std::vector<std::string> frame_names) {
  balls_ = std::move(balls);
  rig_ = std::move(rig);
  frames_ = std::move(frames);
  frame_names_ = std::move(frame_names);
  frame_ = -1;
  animation_ = -1;
  time_ = 0;
  path_ = path;
  mesh_.clear();
  validated_ = false;
  ++generation_;
  return rebuild();
}

bool ViewerState::open_frames(const std::string& folder) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec))
    if (entry.is_regular_file(ec)) files.push_back(entry.path());
  if (ec) return fail(folder + ": " + ec.message());
  if (files.empty()) return fail(folder + ": no frames (a folder of ball files, one a frame)");
  std::sort(files.begin(), files.end());
  std::vector<Balls> frames(files.size());
  std::vector<std::string> names;
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (Status st = importers::import_balls_file(files[k].string(), {}, frames[k]); !st.ok())
      return fail("frame " + files[k].filename().string() + ": " + st.message);
    names.push_back(files[k].filename().string());
  }
  Balls first = frames[0];
  if (!start_scene(folder, std::move(first), importers::Rig{}, std::move(frames), std::move(names))) return false;
  message_ = "opened " + folder + ": " + std::to_string(frames_.size()) + " frames";
  return true;
}

Status ViewerState::remesh_posed() {
  if (!remesher_) {
    remesh_context_ = std::make_unique<Context>(hooks_);
    remesher_ = std::make_unique<Remesher>(*remesh_context_);
  }
  const auto t0 = std::chrono::steady_clock::now();
  Status st = remesher_->update(posed_balls_.view(), build, posed_mesh_, &posed_stats_);
  remesh_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

// Each triangle's deviation from the posed union; none of the validator's sampled checks.
Status ViewerState::posed_deviation() {
  ValidationOptions vo;
  vo.rays = vo.parity_lines = vo.inside_points = vo.surface_samples = vo.probes_per_ball = 0;
  vo.volume_samples = 0;
  vo.per_triangle = true;
  ValidationReport r;
  Context context(hooks_);
  Status st = validate_mesh(context, posed_balls_.view(), posed_mesh_, vo, r);
  if (st.ok()) posed_deviation_ = std::move(r.triangle_deviation);
  return st;
}

bool ViewerState::set_frame(int k) {
  if (frames_.empty()) return fail("no frames: open a folder of ball files");
  if (k < 0 || std::size_t(k) >= frames_.size()) return fail("no frame " + std::to_string(k));
  stop_worker();
  const auto t0 = std::chrono::steady_clock::now();
  posed_balls_ = frames_[std::size_t(k)];
  Status st = remesh_posed();
  if (!st.ok()) st.message = "remesh: " + st.message;
  if (st.ok()) st = posed_deviation();
  if (!st.ok()) {
    frame_ = -1;
    ++generation_;
    return fail("frame " + frame_names_[std::size_t(k)] + ": " + st.message);
  }
  frame_ = k;
  animation_ = -1;
  pose_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++generation_;
  return true;
}

void ViewerState::mesh_into(const ContextHooks& hooks, const BuildOptions& options, bool with_validation,
                            Result& r) const {
  Context context(hooks);
  r.status = build_mesh(context, balls_.view(), options, r.mesh, &r.stats);
  if (!r.status.ok()) {
    r.status.message = "build: " + r.status.message;
    return;
  }
  if (!with_validation) return;
  ValidationOptions vo;
  vo.max_error = r.stats.tolerance_used > 0 ? r.stats.tolerance_used : 1e-3 * r.stats.diagonal;
  vo.per_triangle = true;
  const auto t = std::chrono::steady_clock::now();
  r.status = validate_mesh(context, balls_.view(), r.mesh, vo, r.report);
  if (!r.status.ok()) {
    r.status.message = "validate: " + r.status.message;
    return;
  }
  r.seconds_validation = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  r.validated = true;
}

void ViewerState::take(Result& r) {
  weights_ = SkinWeights{};
  if (!rig_.empty()) {
    Context context(hooks_);
    if (Status st = compute_skin_weights(context, balls_.view(), r.mesh, SkinWeightOptions{}, weights_); !st.ok())
      weights_ = SkinWeights{};
  }
  animation_ = -1;
  frame_ = -1;
  mesh_ = std::move(r.mesh);
  stats_ = r.stats;
  report_ = std::move(r.report);
  validated_ = r.validated;
  seconds_validation_ = r.seconds_validation;
  ++generation_;
  message_ = "meshed in " + std::to_string(stats_.seconds_total) + " s";
  error_ = false;
}

bool ViewerState::rebuild() {
  stop_worker();
  if (balls_.size() == 0) return fail("no balls: open a file first");
  Result r;
  mesh_into(hooks_, build, validate, r);
  if (!r.status.ok()) return fail(r.status.message);
  take(r);
  return true;
}

void ViewerState::start_rebuild() {
  stop_worker();
  if (balls_.size() == 0) {
    fail("no balls: open a file first");
    return;
  }
  progress_ = 0;
  pending_ = Result{};
  ContextHooks hooks = hooks_;
  // Called on the worker, the thread that called the library: records the fraction and
  // stops the build when a newer one is wanted.
  hooks.progress = [](void* user, const char*, double fraction) {
    auto* self = static_cast<ViewerState*>(user);
    self->progress_ = fraction;
    return !self->cancel_.load();
  };
  hooks.progress_user = this;
  const BuildOptions options = build;
  const bool with_validation = validate;
  worker_ = std::thread([this, hooks, options, with_validation] {
    mesh_into(hooks, options, with_validation, pending_);
    done_ = true;
  });
}

bool ViewerState::poll() {
  if (!worker_.joinable() || !done_) return false;
  worker_.join();
  done_ = false;
  if (!pending_.status.ok()) return fail(pending_.status.message);
  take(pending_);
  return true;
}

bool ViewerState::set_pose(int animation, double time) {
  if (!animated()) return fail("no animation: open balls on an animated skeleton");
  if (animation >= int(rig_.animations.size())) return fail("no animation " + std::to_string(animation));
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> rest, world, joints;
  Status st = importers::pose_nodes(rig_, -1, 0, rest);
  if (st.ok()) st = importers::pose_nodes(rig_, animation, time, world);
  if (st.ok()) st = importers::pose_balls(rig_, world, posed_balls_);
  if (st.ok()) st = importers::joint_matrices(rig_, rest, world, joints);
  if (st.ok() && remesh_poses) {
    st = remesh_posed();  // the exact mesh of the posed balls
  } else if (st.ok()) {
    posed_mesh_.triangles = mesh_.triangles;
    posed_mesh_.triangle_ball = mesh_.triangle_ball;
    posed_mesh_.vertex_balls = mesh_.vertex_balls;
    st = skin_positions(mesh_.positions, weights_, joints.data(), joints.size() / 16, posed_mesh_.positions);
  }
  if (st.ok()) st = posed_deviation();
  if (!st.ok()) {
    animation_ = -1;
    ++generation_;
    return fail("pose: " + st.message);
  }
  frame_ = -1;
  animation_ = animation;
  time_ = time;
  pose_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++generation_;
  return true;
}

bool ViewerState::export_glb(const std::string& path) {
  if (busy()) return fail("still meshing: export when it is done");
  if (mesh_.triangle_count() == 0) return fail("nothing to export: open a file first");
  // A folder's frame shown: that frame's mesh and balls. Otherwise the mesh as opened; balls
  // on a skeleton export skinned, with the rig's animations (whatever pose is shown).
  const bool frame_shown = frame_ >= 0;
  const BuildStats& stats = frame_shown ? posed_stats_ : stats_;
  exporters::GltfOptions g = gltf;
  g.binary = true;
  g.ball_count = stats.balls;
  g.mode = build.mode == MeshMode::Paper ? "paper" : "tolerance";
  g.tolerance = stats.tolerance_used;
  if (validated_ && !frame_shown) g.measured_error = report_.deviation_max;
  if (g.max_position_error == 0)
    g.max_position_error = stats.tolerance_used > 0 ? 0.1 * stats.tolerance_used : 1e-4 * stats.diagonal;
  exporters::GltfReport written;
  const Status st =
      frame_shown  ? exporters::write_gltf(path, posed_mesh_, posed_balls_.view(), g, &written)
      : animated() ? exporters::write_skinned_gltf(path, mesh_, balls_.view(), weights_, rig_, g, false, &written)
                   : exporters::write_gltf(path, mesh_, balls_.view(), g, &written);
  if (!st.ok()) return fail("export: " + st.message);
  message_ = "wrote " + path + " (" + std::to_string(written.bytes) + " bytes)";
  error_ = false;
  return true;
}

}  // namespace ballmesh::viewer
