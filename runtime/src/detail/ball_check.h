// SPDX-License-Identifier: GPL-3.0-or-later
// The check of one ball that validate_balls makes of every ball (balls.cpp), for callers that
// meet balls one chunk at a time (plan_tiles_streaming).
#pragma once

#include <cstddef>

#include <ballmesh/status.h>

namespace ballmesh::detail {

// Finite centre, finite radius > 0; the failure names the ball by `index`.
Status check_ball(const double xyzr[4], std::size_t index);

}  // namespace ballmesh::detail
