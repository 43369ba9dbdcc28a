// SPDX-License-Identifier: GPL-3.0-or-later
// `ballmesh validate RIG SKINNED --animations`: the skinned mesh against the posed balls,
// frame by frame.
#pragma once

#include <iosfwd>

#include "convert.h"

namespace ballmesh::cli {

// `threshold`: the validator's max_error (0: 1e-3 of each frame's diagonal).
int validate_animations(const ValidateSettings& settings, double threshold, std::ostream& out, std::ostream& err);

// `ballmesh render RIG SKINNED OUT.png --animations`: the worst frame of every animation (as
// validate_animations finds it), posed balls and skinned mesh with its deviation heatmap.
int render_worst_frame(const RenderSettings& settings, std::ostream& out, std::ostream& err);

}  // namespace ballmesh::cli
