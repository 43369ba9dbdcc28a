// SPDX-License-Identifier: GPL-3.0-or-later
// Fewer balls: a greedy set cover of the surface's check points by grown balls (the discrete
// scale axis transform; at scale 1, the fewest balls within the distance bound), then bridges
// between the pieces it leaves (ball_bridges.h) and balls added back until the union has the
// surface's topology again; with max_balls, the cover's share of the budget is searched for
// and balls left to spare grow the union (surface_balls.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/context.h>
#include <ballmesh/status.h>

#include "surface_balls/union_measure.h"

namespace ballmesh::importers::surface {

struct CoverRequest {
  double scale = 1;            // balls grown by this factor for the cover
  std::uint32_t max_balls = 0; // 0: no limit
  bool keep_distance = false;  // add balls back where the distance bound fails, too
};

struct CoverResult {
  Balls balls;           // largest first
  UnionMeasure measure;  // of `balls`
  double slack = 0;      // a check point counts as covered within this distance of a grown ball
  std::size_t uncovered = 0;  // check points no grown ball covers within the slack
  std::size_t cover = 0;      // balls the cover chose
  std::size_t bridging = 0;    // balls added to join pieces the whole set joins
  std::size_t added_back = 0;  // balls added where the union still differs, and spare ones grown into
  bool converged = false;     // the topology (and with keep_distance the bound) holds
  std::vector<std::string> notes;
};

[[nodiscard]] Status cover_with_fewer_balls(Context& context, const Target& target, const Balls& balls,
                                            const CoverRequest& request, CoverResult& out);

}  // namespace ballmesh::importers::surface
