// SPDX-License-Identifier: GPL-3.0-or-later
// The patch stage of build_mesh: arc points, loops, and every ball's tessellation.
#pragma once

#include <cstdint>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/context.h>

#include "detail/progress.h"
#include "detail/scratch.h"

namespace ballmesh::detail {

struct PatchStageStats {
  std::uint32_t patches = 0, loops = 0, exposed_balls = 0;
  std::uint32_t resampled_balls = 0;  // balls whose arcs had to be sampled finer
};

// Fills s.positions (boundary vertices, then arc points, then interior points),
// s.arc_points, s.loops, s.triangles and s.triangle_ball (grouped by ball, ascending) from
// s.complex. Patches whose chords cross, or whose loops have fewer than three points, get
// their arcs sampled finer and only the balls on those arcs are tessellated again.
Status mesh_patches(Context::Scratch& s, const BuildOptions& options, double tolerance,
                    Progress& progress, PatchStageStats& stats);

}  // namespace ballmesh::detail
