// SPDX-License-Identifier: GPL-3.0-or-later
// Splitting balls into tiles and finding each tile's halo (DESIGN.md §8).
#pragma once

#include <cstdint>
#include <vector>

#include "detail/geometry.h"
#include "detail/meeting_balls.h"

namespace ballmesh::detail {

// The owner tile of every ball: a k-d split by count, each cut across the longest side of
// its part's box of centres at the ball that divides the count in proportion to the tiles
// on either side (ties by index). Deterministic; `tiles` >= 1. Given the balls in the
// working frame before the contact rule, as build_mesh, plan_tiles and plan_tiles_streaming
// (streamed_split.h, which makes the same split in passes) all give them.
void split_into_tiles(const std::vector<Ball>& balls, std::uint32_t tiles, std::vector<std::uint32_t>& owner);

// How far a tile's halo reaches, in steps from ball to meeting ball. Ring 1 completes the
// owned balls' neighbourhoods (their patches are then the whole input's); ring 2 completes
// ring 1's, whose triangles the clean-up of owned triangles looks at; ring 3 completes
// ring 2's complex, and is not meshed.
inline constexpr std::uint8_t kHaloRings = 3;

// Tile `tile`'s balls (ascending, so a tile orders its balls as the whole input does) and
// each one's ring: 0 for owned balls, else its distance from them.
void gather_tile(const MeetingBalls& meets, const std::vector<std::uint32_t>& owner, std::uint32_t tile,
                 std::vector<std::uint32_t>& balls, std::vector<std::uint8_t>& ring);

}  // namespace ballmesh::detail
