// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/balls.h>

#include <cmath>
#include <cstring>
#include <string>

#include "detail/ball_check.h"

namespace ballmesh {

void read_ball(const BallsView& view, std::size_t i, double out[4]) noexcept {
  const std::size_t scalar = view.scalar == BallsView::Scalar::Float32 ? 4 : 8;
  const std::size_t stride = view.stride_bytes ? view.stride_bytes : 4 * scalar;
  const auto* p = static_cast<const unsigned char*>(view.data) + i * stride;
  for (int k = 0; k < 4; ++k) {
    if (scalar == 4) {
      float f;
      std::memcpy(&f, p + 4 * k, 4);
      out[k] = f;
    } else {
      std::memcpy(&out[k], p + 8 * k, 8);
    }
  }
}

std::uint32_t read_joint(const BallsView& view, std::size_t i) noexcept {
  const std::size_t stride = view.joint_stride_bytes ? view.joint_stride_bytes : sizeof(std::uint32_t);
  std::uint32_t j;
  std::memcpy(&j, static_cast<const unsigned char*>(view.joints) + i * stride, sizeof j);
  return j;
}

namespace detail {

Status check_ball(const double b[4], std::size_t i) {
  if (!std::isfinite(b[0]) || !std::isfinite(b[1]) || !std::isfinite(b[2]))
    return {StatusCode::InvalidArgument, "ball " + std::to_string(i) + " has a coordinate that is not finite"};
  if (!std::isfinite(b[3]))
    return {StatusCode::InvalidArgument, "ball " + std::to_string(i) + " has a radius that is not finite"};
  if (!(b[3] > 0))
    return {StatusCode::InvalidArgument,
            "ball " + std::to_string(i) + " has radius " + std::to_string(b[3]) + " (radii must be > 0)"};
  return Status::success();
}

}  // namespace detail

Status validate_balls(const BallsView& view) noexcept {
  try {
    if (view.count == 0) return {StatusCode::InvalidArgument, "no balls given"};
    if (view.data == nullptr) return {StatusCode::InvalidArgument, "ball data is null"};
    const std::size_t scalar = view.scalar == BallsView::Scalar::Float32 ? 4 : 8;
    if (view.stride_bytes != 0 && view.stride_bytes < 4 * scalar)
      return {StatusCode::InvalidArgument,
              "ball stride " + std::to_string(view.stride_bytes) +
                  " bytes is smaller than one ball (" + std::to_string(4 * scalar) + " bytes)"};
    if (view.count > 0xFFFFFF00u)
      return {StatusCode::InvalidArgument, "too many balls (at most 4294967040)"};
    for (std::size_t i = 0; i < view.count; ++i) {
      double b[4];
      read_ball(view, i, b);
      if (Status st = detail::check_ball(b, i); !st.ok()) return st;
    }
    return Status::success();
  } catch (...) {
    return Status::failure(StatusCode::OutOfMemory, "out of memory while validating balls");
  }
}

}  // namespace ballmesh
