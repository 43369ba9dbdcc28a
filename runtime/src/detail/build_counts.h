// SPDX-License-Identifier: GPL-3.0-or-later
// The counts of a build made of parts (tiles, the Remesher's groups): each a sum over parts.
#pragma once

#include <ballmesh/build.h>

namespace ballmesh::detail {

// Adds the part's balls, patches, loops, boundary vertices, arcs and filled voids (with their
// boxes) to `sum`; the callers add what else their parts count.
inline void add_build_counts(const BuildStats& part, BuildStats& sum) {
  sum.hidden_balls += part.hidden_balls;
  sum.exposed_balls += part.exposed_balls;
  sum.patches += part.patches;
  sum.loops += part.loops;
  sum.boundary_vertices += part.boundary_vertices;
  sum.arcs += part.arcs;
  sum.resampled_balls += part.resampled_balls;
  sum.filled_voids += part.filled_voids;
  sum.filled_void_boxes.insert(sum.filled_void_boxes.end(), part.filled_void_boxes.begin(),
                               part.filled_void_boxes.end());
}

}  // namespace ballmesh::detail
