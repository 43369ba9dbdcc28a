// SPDX-License-Identifier: GPL-3.0-or-later
// Balls on a skeleton: the node hierarchy, skins and animations of a rigged input (glTF, or
// the JSON and CSV forms for engine tools), the joint each ball hangs on, and the posing of
// nodes and balls at a time of an animation, as glTF 2.0 defines it (§3.7.3, §3.11).
//
// The rig lives in the importer/exporter layer; the runtime sees only the joint of each ball
// (BallsView::joints) and the joint matrices of a pose (ballmesh/skinning.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/importers/import.h>
#include <ballmesh/status.h>

namespace ballmesh::importers {

struct RigNode {
  std::string name;
  std::int32_t parent = -1;
  std::vector<std::uint32_t> children;
  // The local transform: TRS (rotation a unit quaternion x, y, z, w, as glTF), or a
  // column-major matrix when has_matrix (such a node cannot be animated).
  double translation[3] = {0, 0, 0};
  double rotation[4] = {0, 0, 0, 1};
  double scale[3] = {1, 1, 1};
  bool has_matrix = false;
  double matrix[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
};

enum class Interpolation : std::uint8_t { Linear, Step, CubicSpline };
enum class AnimatedProperty : std::uint8_t { Translation, Rotation, Scale };

// One sampler driving one property of one node, its data as the file stores it (decoded to
// float when the file used normalized integers).
struct AnimationChannel {
  std::uint32_t node = 0;
  AnimatedProperty property = AnimatedProperty::Translation;
  Interpolation interpolation = Interpolation::Linear;
  std::vector<float> times;   // seconds, increasing
  // Per key 3 (translation, scale) or 4 (rotation x, y, z, w) values; for CubicSpline three
  // such elements per key: in-tangent, value, out-tangent.
  std::vector<float> values;
};

struct Animation {
  std::string name;
  std::vector<AnimationChannel> channels;
  double start = 0, end = 0;     // the earliest and latest key time over the channels
  std::size_t ignored_channels = 0;  // morph-target weights: not a ball's motion
};

struct Skin {
  std::string name;
  std::vector<std::uint32_t> joints;         // node indices
  std::vector<double> inverse_bind_matrices; // 16 per joint, column-major (identity if absent)
  std::int32_t skeleton = -1;
};

struct Rig {
  std::vector<RigNode> nodes;
  std::vector<std::uint32_t> roots;  // the scene's root nodes
  std::vector<Skin> skins;           // as in the file
  std::vector<Animation> animations; // as in the file (TRS channels)
  // The skeleton the balls hang on: joint k is node joints[k]. The joints of the file's skin
  // `skin` when one skin holds them all; otherwise (skin = -1) made from the skinned or
  // animated nodes the balls hang on, with their animated ancestors, in node order.
  std::vector<std::uint32_t> joints;
  std::int32_t skin = -1;
  // Per ball: the node whose collider it is (its joint for JSON and CSV rigs), and the ball
  // in that node's frame (x, y, z, r), to pose it as the file moves it.
  std::vector<std::uint32_t> ball_nodes;
  std::vector<double> ball_local;

  bool empty() const noexcept { return joints.empty(); }
  void clear() noexcept { *this = Rig{}; }
};

// Relative spread of a node's world scale axes that counts as rounding, not a real
// non-uniform scale: exporters such as Blender's leave (1, 0.9999998, 0.99999994) on joints,
// which multiplies down a chain. Within it a sphere's radius takes the mean scale (an error
// of at most half the spread times the radius); beyond it the sphere would be an ellipsoid
// and the input is rejected.
inline constexpr double kUniformScaleTolerance = 1e-4;

// Reads balls and, when the file has one, their rig: glTF (skins, animations, colliders on
// joints or their descendants; each ball belongs to its nearest joint ancestor), JSON with a
// "joints" array and [x, y, z, r, joint] balls (bind pose, world units), or CSV with a `joint`
// column (a flat skeleton of identity joints). Other formats and unrigged files give an empty
// rig. Balls::joints is filled when the rig is not empty.
[[nodiscard]] Status import_rigged_balls(std::string_view bytes, const std::string& name,
                                         const ImportOptions& options, Balls& out, Rig& rig,
                                         ImportReport* report = nullptr) noexcept;
[[nodiscard]] Status import_rigged_balls_file(const std::string& path, const ImportOptions& options,
                                              Balls& out, Rig& rig, ImportReport* report = nullptr) noexcept;

// World matrices (column-major, 16 per node) of every node at `time` seconds of animation
// `animation` (-1: the rest pose, the nodes' own transforms). glTF's rules: times outside
// the keys clamp; LINEAR interpolates translation and scale linearly and rotation by slerp
// (the shorter way), STEP holds the earlier key, CUBICSPLINE is the Hermite spline of the
// keys' tangents scaled by the key interval, rotations normalised after.
[[nodiscard]] Status pose_nodes(const Rig& rig, int animation, double time, std::vector<double>& world) noexcept;

// The joint matrices of a pose for the mesh built at the rest pose: per joint k,
// world(joints[k]) · inverse(rest world(joints[k])), 16 per joint, column-major.
[[nodiscard]] Status joint_matrices(const Rig& rig, const std::vector<double>& rest_world,
                                    const std::vector<double>& posed_world, std::vector<double>& out) noexcept;

// The balls where the pose puts them: ball i at world(ball_nodes[i]) applied to ball_local[i],
// its radius times the world matrix's mean axis scale. InvalidArgument names a ball whose node
// is scaled non-uniformly beyond kUniformScaleTolerance in that pose.
[[nodiscard]] Status pose_balls(const Rig& rig, const std::vector<double>& posed_world, Balls& out) noexcept;

// The times worth checking in an animation: every key time of every channel, and `between`
// evenly spaced times between consecutive distinct key times, sorted and unique.
std::vector<double> animation_check_times(const Animation& animation, int between);

}  // namespace ballmesh::importers
