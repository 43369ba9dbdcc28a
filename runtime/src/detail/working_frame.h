// SPDX-License-Identifier: GPL-3.0-or-later
// Balls read from a view into the working frame every stage uses: recentred on their
// bounding box (exact for inputs far from the origin when the box is small against the
// offset, by Sterbenz's lemma).
#pragma once

#include <vector>

#include <ballmesh/balls.h>

#include "detail/geometry.h"

namespace ballmesh::detail {

struct WorkingFrame {
  Vec3 origin;  // the box centre, in input coordinates
  Vec3 lo, hi;  // the box, recentred
  double diagonal = 0;
};

// Fills `balls` (recentred) from the view. Precondition: validate_balls(view) succeeded.
inline WorkingFrame read_working_frame(const BallsView& view, std::vector<Ball>& balls) {
  WorkingFrame f;
  balls.resize(view.count);
  Vec3 lo(HUGE_VAL), hi(-HUGE_VAL);
  for (std::size_t i = 0; i < view.count; ++i) {
    double b[4];
    read_ball(view, i, b);
    balls[i] = {Vec3(b[0], b[1], b[2]), b[3]};
    lo = glm::min(lo, balls[i].c - b[3]);
    hi = glm::max(hi, balls[i].c + b[3]);
  }
  f.origin = 0.5 * (lo + hi);
  for (Ball& b : balls) b.c -= f.origin;
  f.lo = lo - f.origin;
  f.hi = hi - f.origin;
  f.diagonal = glm::length(hi - lo);
  return f;
}

}  // namespace ballmesh::detail
