// SPDX-License-Identifier: GPL-3.0-or-later
// The rigid motion a group of balls made between two frames, found from three of its balls
// (anchors) and checked on all of them.
#pragma once

#include <cstdint>
#include <vector>

namespace ballmesh::detail {

// x -> rotation (x - from) + to.
struct RigidMotion {
  double rotation[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double from[3] = {0, 0, 0}, to[3] = {0, 0, 0};
  bool identity = true;  // every ball where it was: points stay as they are, bit for bit

  void apply(const double in[3], double out[3]) const {
    if (identity) {
      for (int k = 0; k < 3; ++k) out[k] = in[k];
      return;
    }
    const double d[3] = {in[0] - from[0], in[1] - from[1], in[2] - from[2]};
    for (int k = 0; k < 3; ++k)
      out[k] = rotation[k][0] * d[0] + rotation[k][1] * d[1] + rotation[k][2] * d[2] + to[k];
  }
};

// Three balls of `xyzr` (4 doubles per ball, m balls) that fix a frame as well as any: the
// first, the one farthest from it, and the one farthest from the line through those two.
void choose_anchors(const std::vector<double>& xyzr, std::uint32_t anchors[3]);

// Whether the balls `ids` of `now` (4 doubles per ball, indexed by ids) are the balls
// `cached` (in the order of ids) moved rigidly: every radius the same and every centre within
// `tolerance` of where the motion through the anchors takes the cached one. The motion is
// written to `motion`.
bool moved_rigidly(const std::vector<double>& cached, const std::vector<double>& now,
                   const std::vector<std::uint32_t>& ids, const std::uint32_t anchors[3], double tolerance,
                   RigidMotion& motion);

}  // namespace ballmesh::detail
