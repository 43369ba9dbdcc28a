// SPDX-License-Identifier: GPL-3.0-or-later
// Ball input: a strided view over caller-owned x, y, z, r values (floats or doubles).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <ballmesh/status.h>

namespace ballmesh {

// A non-owning view of `count` balls. Ball i is the four values x, y, z, r that start
// `i * stride_bytes` bytes after `data`. The data must outlive the call it is passed to.
struct BallsView {
  enum class Scalar : std::uint8_t { Float32, Float64 };

  const void* data = nullptr;
  std::size_t count = 0;
  std::size_t stride_bytes = 0;  // 0 means tightly packed (4 scalars per ball)
  Scalar scalar = Scalar::Float64;
  // Optional: the skeleton joint each ball hangs on (ballmesh/skinning.h), a std::uint32_t
  // per ball that starts `i * joint_stride_bytes` bytes after `joints` (0: packed). Null
  // when the balls are not rigged; build_mesh ignores it.
  const void* joints = nullptr;
  std::size_t joint_stride_bytes = 0;

  static BallsView from_doubles(const double* xyzr, std::size_t count,
                                std::size_t stride_bytes = 0) noexcept {
    return {xyzr, count, stride_bytes, Scalar::Float64};
  }
  static BallsView from_floats(const float* xyzr, std::size_t count,
                               std::size_t stride_bytes = 0) noexcept {
    return {xyzr, count, stride_bytes, Scalar::Float32};
  }
};

// An owning list of balls, the form importers produce.
struct Balls {
  std::vector<double> xyzr;  // 4 values per ball
  // Per ball, the index of its joint in the rig it came with; empty when not rigged.
  std::vector<std::uint32_t> joints;
  std::size_t size() const noexcept { return xyzr.size() / 4; }
  BallsView view() const noexcept {
    BallsView v = BallsView::from_doubles(xyzr.data(), size());
    if (!joints.empty() && joints.size() == size()) v.joints = joints.data();
    return v;
  }
};

// Reads ball i of a view as doubles. Precondition: i < view.count and view.data != nullptr.
void read_ball(const BallsView& view, std::size_t i, double out_xyzr[4]) noexcept;

// Reads ball i's joint. Precondition: i < view.count and view.joints != nullptr.
std::uint32_t read_joint(const BallsView& view, std::size_t i) noexcept;

// Checks that the view is usable: non-null data when count > 0, at least one ball, finite
// coordinates, finite radii > 0. The message names the first offending ball index.
[[nodiscard]] Status validate_balls(const BallsView& view) noexcept;

}  // namespace ballmesh
