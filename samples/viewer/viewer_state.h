// SPDX-License-Identifier: GPL-3.0-or-later
// What the viewer shows and does, without any graphics: the balls of a file, their mesh, its
// validation and per-triangle deviation, and the GLB export.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/build.h>
#include <ballmesh/exporters/gltf.h>
#include <ballmesh/importers/rig.h>
#include <ballmesh/mesh.h>
#include <ballmesh/skinning.h>
#include <ballmesh/parallel.h>
#include <ballmesh/remesh.h>
#include <ballmesh/validate.h>

namespace ballmesh::viewer {

class ViewerState {
 public:
  ViewerState();
  ~ViewerState();
  ViewerState(const ViewerState&) = delete;
  ViewerState& operator=(const ViewerState&) = delete;

  // Reads a ball file (any format importers::import_balls_file reads), then meshes it. A file
  // that cannot be read leaves the previous scene; balls that cannot be meshed are kept
  // without a mesh. The message says why. A folder is a sequence of frames: every file in
  // it, in name order, a frame's balls (set_frame shows them).
  bool open(const std::string& path);
  // Meshes the current balls with `build` and validates the result, on this thread.
  bool rebuild();
  // The same on a worker thread, so the window stays live: a build still running is
  // cancelled (through its progress callback) and replaced. poll() takes the result in.
  void start_rebuild();
  bool poll();  // true when a finished rebuild was taken in
  bool busy() const { return worker_.joinable(); }
  // How many running rebuilds a newer request stopped, counted only when the library
  // returned StatusCode::Cancelled for them (a build that ran to its end is not counted).
  int cancelled_rebuilds() const { return cancelled_rebuilds_; }
  double progress() const { return progress_.load(); }  // of the running rebuild, 0..1
  bool export_glb(const std::string& path);

  BuildOptions build;
  bool validate = true;
  exporters::GltfOptions gltf;

  const std::string& path() const { return path_; }
  const Balls& balls() const { return balls_; }
  const Mesh& mesh() const { return mesh_; }
  const BuildStats& stats() const { return stats_; }
  const ValidationReport& report() const { return report_; }  // empty when not validated
  bool validated() const { return validated_; }
  double seconds_validation() const { return seconds_validation_; }
  // The last error, or what the last action did.
  const std::string& message() const { return message_; }
  bool message_is_error() const { return error_; }
  // Increments whenever balls or mesh change, so the renderer knows to upload them again.
  int generation() const { return generation_; }

  // Balls on a skeleton with animations: the mesh is skinned (compute_skin_weights) and can
  // be posed at a time of an animation, showing the posed balls, the skinned mesh and each
  // triangle's deviation from the posed union at that frame.
  // Whether a pose is shown as the skinned mesh (false, the default) or remeshed: the exact
  // union's mesh of the posed balls, from a Remesher kept from pose to pose.
  bool remesh_poses = false;
  bool animated() const { return !rig_.animations.empty() && weights_.vertex_count() == mesh_.vertex_count() && mesh_.vertex_count(); }
  const importers::Rig& rig() const { return rig_; }
  // Poses animation `animation` (-1: the rest pose) at `time` seconds; false with a message
  // when it cannot.
  bool set_pose(int animation, double time);
  int animation() const { return animation_; }
  double time() const { return time_; }
  double pose_seconds() const { return pose_seconds_; }  // posing, skinning and deviation
  // What to draw: the posed balls, skinned mesh and their deviation when posed, else the
  // balls, mesh and validation's deviation.
  const Balls& shown_balls() const { return posed() ? posed_balls_ : balls_; }
  const Mesh& shown_mesh() const { return posed() ? posed_mesh_ : mesh_; }
  const std::vector<float>& shown_deviation() const { return posed() ? posed_deviation_ : report_.triangle_deviation; }
  bool posed() const { return animation_ >= 0 || frame_ >= 0; }

  // A folder of frames (open): how many, and the one shown (-1: frame 0 as opened, with its
  // validation). set_frame remeshes frame k with the Remesher (the union's mesh of that frame:
  // build_mesh's, or groups of balls that moved rigidly moved with them, ballmesh/remesh.h)
  // and measures each triangle's deviation from that frame's union; false with a message
  // when it cannot. export_glb then writes the frame shown.
  std::size_t frame_count() const { return frames_.size(); }
  const std::string& frame_name(std::size_t k) const { return frame_names_[k]; }
  bool set_frame(int k);
  int frame() const { return frame_; }
  double remesh_seconds() const { return remesh_seconds_; }  // of the last pose or frame remeshed

 private:
  bool fail(const std::string& message);
  bool open_frames(const std::string& folder);
  // The scene opened (a file's balls and rig, or a folder's frames, the first shown), meshed.
  bool start_scene(const std::string& path, Balls balls, importers::Rig rig, std::vector<Balls> frames,
                   std::vector<std::string> frame_names);
  // The posed balls' mesh by the Remesher into posed_mesh_, and its per-triangle deviation.
  Status remesh_posed();
  Status posed_deviation();
  struct Result {
    Status status;
    Mesh mesh;
    BuildStats stats;
    ValidationReport report;
    bool validated = false;
    double seconds_validation = 0;
  };
  // Builds and validates into `r`; `hooks` carry the progress and cancellation.
  void mesh_into(const ContextHooks& hooks, const BuildOptions& build, bool validate, Result& r) const;
  void take(Result& r);
  void stop_worker();
  std::thread worker_;
  std::atomic<bool> cancel_{false}, done_{false};
  std::atomic<double> progress_{0};
  Result pending_;
  TbbParallel parallel_{0};
  ContextHooks hooks_;
  std::string path_;
  Balls balls_;
  Mesh mesh_;
  BuildStats stats_;
  ValidationReport report_;
  bool validated_ = false;
  double seconds_validation_ = 0;
  std::string message_;
  bool error_ = false;
  int generation_ = 0;
  int cancelled_rebuilds_ = 0;
  importers::Rig rig_;
  SkinWeights weights_;
  int animation_ = -1;
  double time_ = 0, pose_seconds_ = 0;
  Balls posed_balls_;
  Mesh posed_mesh_;
  BuildStats posed_stats_;  // of the last pose or frame remeshed
  std::vector<float> posed_deviation_;
  std::vector<Balls> frames_;
  std::vector<std::string> frame_names_;
  int frame_ = -1;
  double remesh_seconds_ = 0;
  std::unique_ptr<Context> remesh_context_;  // made with remesher_, which points to it
  std::unique_ptr<Remesher> remesher_;
};

}  // namespace ballmesh::viewer
