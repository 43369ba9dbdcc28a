// SPDX-License-Identifier: GPL-3.0-or-later
// The k-d split of split_into_tiles without holding the balls (plan_tiles_streaming): the
// balls are met in passes over a file, and the split is kept as its tree of cuts.
#pragma once

#include <cstdint>
#include <vector>

#include <ballmesh/context.h>
#include <ballmesh/status.h>

#include "detail/geometry.h"

namespace ballmesh::detail {

// Calls visit(user, id, centre) for every ball, ids 0 to n - 1 in order, centres in the
// working frame as given (before the contact rule). Returns a failure to stop the split.
struct BallPass {
  Status (*run)(void* pass_user, void (*visit)(void* user, std::uint32_t id, const Vec3& c), void* user) = nullptr;
  void* user = nullptr;
};

// Each inner node cuts its part where split_into_tiles cuts it: a ball goes left when
// (c[axis], id) < (cut, cut_id), the order nth_element is given there. Leaves own one tile
// (`tile`), and a part of one ball or none (never met: parts hold at least their tile count).
struct SplitTree {
  struct Node {
    int axis = -1;  // -1: a leaf
    double cut = 0;
    std::uint32_t cut_id = 0;
    std::uint32_t left = 0, right = 0;  // children's nodes
    std::uint32_t tile = 0, tiles = 1;  // the first tile of the part, and how many
    std::uint64_t count = 0;            // the part's balls
  };
  std::vector<Node> nodes;               // nodes[0] is the root
  std::vector<std::uint32_t> tile_leaf;  // the leaf owning each tile

  bool goes_left(const Node& n, const Vec3& c, std::uint32_t id) const {
    const double x = c[n.axis];
    return x < n.cut || (x == n.cut && id < n.cut_id);
  }
  // The node `c` reaches after `depth` steps down, or its leaf if sooner.
  std::uint32_t descend(const Vec3& c, std::uint32_t id, std::uint32_t depth) const {
    std::uint32_t at = 0;
    for (std::uint32_t d = 0; d < depth && nodes[at].axis >= 0; ++d)
      at = goes_left(nodes[at], c, id) ? nodes[at].left : nodes[at].right;
    return at;
  }
  std::uint32_t owner(const Vec3& c, std::uint32_t id) const { return nodes[descend(c, id, ~0u)].tile; }
};

// The split of `balls` balls into `tiles` tiles (1 <= tiles <= balls), as split_into_tiles
// makes it: each level of the tree costs a pass for its parts' boxes and a few for their cut
// balls (a radix selection on (coordinate, id), 12 bits a pass, until the candidates for each
// cut number at most a share of `memory_bytes`, which are then held and selected).
Status split_streaming(const BallPass& pass, std::uint64_t balls, std::uint32_t tiles, std::uint64_t memory_bytes,
                       SplitTree& out);

}  // namespace ballmesh::detail
