// SPDX-License-Identifier: GPL-3.0-or-later
#include "tiles/tile_plan.h"

#include <algorithm>
#include <numeric>

namespace ballmesh::detail {
namespace {

void split(const std::vector<Ball>& balls, std::uint32_t* first, std::uint32_t* last, std::uint32_t tile,
           std::uint32_t tiles, std::vector<std::uint32_t>& owner) {
  if (tiles == 1 || last - first <= 1) {
    for (std::uint32_t* b = first; b != last; ++b) owner[*b] = tile;
    return;
  }
  Vec3 lo(HUGE_VAL), hi(-HUGE_VAL);
  for (const std::uint32_t* b = first; b != last; ++b) {
    lo = glm::min(lo, balls[*b].c);
    hi = glm::max(hi, balls[*b].c);
  }
  const Vec3 size = hi - lo;
  const int axis = size.x >= size.y && size.x >= size.z ? 0 : size.y >= size.z ? 1 : 2;
  const std::uint32_t left_tiles = tiles / 2;
  const std::size_t count = std::size_t(last - first);
  std::uint32_t* cut = first + count * left_tiles / tiles;
  std::nth_element(first, cut, last, [&](std::uint32_t a, std::uint32_t b) {
    const double x = balls[a].c[axis], y = balls[b].c[axis];
    return x < y || (x == y && a < b);
  });
  split(balls, first, cut, tile, left_tiles, owner);
  split(balls, cut, last, tile + left_tiles, tiles - left_tiles, owner);
}

}  // namespace

void split_into_tiles(const std::vector<Ball>& balls, std::uint32_t tiles, std::vector<std::uint32_t>& owner) {
  owner.assign(balls.size(), 0);
  std::vector<std::uint32_t> ids(balls.size());
  std::iota(ids.begin(), ids.end(), 0u);
  split(balls, ids.data(), ids.data() + ids.size(), 0, std::max<std::uint32_t>(tiles, 1), owner);
}

void gather_tile(const MeetingBalls& meets, const std::vector<std::uint32_t>& owner, std::uint32_t tile,
                 std::vector<std::uint32_t>& balls, std::vector<std::uint8_t>& ring) {
  constexpr std::uint8_t kOut = 0xFF;
  std::vector<std::uint8_t> at(owner.size(), kOut);
  std::vector<std::uint32_t> frontier, next;
  for (std::uint32_t i = 0; i < owner.size(); ++i)
    if (owner[i] == tile) {
      at[i] = 0;
      frontier.push_back(i);
    }
  for (std::uint8_t r = 1; r <= kHaloRings; ++r) {
    next.clear();
    for (const std::uint32_t i : frontier)
      for (std::uint64_t k = meets.offsets[i]; k < meets.offsets[i + 1]; ++k) {
        const std::uint32_t j = meets.neighbours[k];
        if (at[j] != kOut) continue;
        at[j] = r;
        next.push_back(j);
      }
    frontier.swap(next);
  }
  balls.clear();
  ring.clear();
  for (std::uint32_t i = 0; i < owner.size(); ++i)
    if (at[i] != kOut) {
      balls.push_back(i);
      ring.push_back(at[i]);
    }
}

}  // namespace ballmesh::detail
