// SPDX-License-Identifier: GPL-3.0-or-later
#include "viewer_state.h"

#include <chrono>

#include <ballmesh/importers/import.h>

namespace ballmesh::viewer {

ViewerState::ViewerState() { use_tbb(hooks_, parallel_); }

bool ViewerState::fail(const std::string& message) {
  message_ = message;
  error_ = true;
  return false;
}

bool ViewerState::open(const std::string& path) {
  Balls balls;
  importers::ImportReport report;
  if (Status st = importers::import_balls_file(path, {}, balls, &report); !st.ok()) return fail(st.message);
  balls_ = std::move(balls);
  path_ = path;
  mesh_.clear();
  validated_ = false;
  ++generation_;
  if (!rebuild()) return false;
  message_ = "opened " + path + ": " + std::to_string(report.balls) + " balls (" + importers::format_name(report.format) +
             (report.skipped ? ", " + std::to_string(report.skipped) + " records skipped" : std::string()) + ")";
  return true;
}

bool ViewerState::rebuild() {
  if (balls_.size() == 0) return fail("no balls: open a file first");
  Context context(hooks_);
  Mesh mesh;
  BuildStats stats;
  if (Status st = build_mesh(context, balls_.view(), build, mesh, &stats); !st.ok()) return fail("build: " + st.message);
  mesh_ = std::move(mesh);
  stats_ = stats;
  validated_ = false;
  report_ = {};
  seconds_validation_ = 0;
  if (validate) {
    ValidationOptions vo;
    vo.max_error = stats.tolerance_used > 0 ? stats.tolerance_used : 1e-3 * stats.diagonal;
    vo.per_triangle = true;
    const auto t = std::chrono::steady_clock::now();
    if (Status st = validate_mesh(context, balls_.view(), mesh_, vo, report_); !st.ok()) return fail("validate: " + st.message);
    seconds_validation_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    validated_ = true;
  }
  ++generation_;
  message_ = "meshed in " + std::to_string(stats_.seconds_total) + " s";
  error_ = false;
  return true;
}

bool ViewerState::export_glb(const std::string& path) {
  if (mesh_.triangle_count() == 0) return fail("nothing to export: open a file first");
  exporters::GltfOptions g = gltf;
  g.binary = true;
  g.ball_count = stats_.balls;
  g.mode = build.mode == MeshMode::Paper ? "paper" : "tolerance";
  g.tolerance = stats_.tolerance_used;
  if (validated_) g.measured_error = report_.deviation_max;
  if (g.max_position_error == 0)
    g.max_position_error = stats_.tolerance_used > 0 ? 0.1 * stats_.tolerance_used : 1e-4 * stats_.diagonal;
  exporters::GltfReport written;
  if (Status st = exporters::write_gltf(path, mesh_, balls_.view(), g, &written); !st.ok()) return fail("export: " + st.message);
  message_ = "wrote " + path + " (" + std::to_string(written.bytes) + " bytes)";
  error_ = false;
  return true;
}

}  // namespace ballmesh::viewer
