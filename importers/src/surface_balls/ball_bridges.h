// SPDX-License-Identifier: GPL-3.0-or-later
// The pieces of a set of balls, as its overlap graph sees them: bridges between the pieces of
// a selection (where a few balls chosen from many, ball_cover.cpp, fall into pieces that the
// whole set joins, the fewest further balls of the set that join them again, found as shortest
// paths), and the small stray pieces of polar balls that adaptive rounds leave out.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ballmesh::importers::surface {

// Balls (4 doubles each) as a graph: two balls are neighbours when they overlap (the distance
// of their centres below the sum of their radii). Pairs come from CGAL's box intersection of
// the balls' boxes; neighbours are listed in index order.
struct OverlapGraph {
  std::vector<std::uint32_t> offsets;     // ball b's neighbours: [offsets[b], offsets[b + 1])
  std::vector<std::uint32_t> neighbours;
  explicit OverlapGraph(const std::vector<double>& xyzr);
  std::size_t size() const noexcept { return offsets.empty() ? 0 : offsets.size() - 1; }
};

// The pieces of the selected balls' union, as the overlap graph sees them (balls that only
// touch are apart): a label per ball, -1 for balls not selected; labels count from 0 in the
// order of each piece's lowest ball. Returns the number of pieces.
std::size_t label_pieces(const OverlapGraph& graph, const std::vector<bool>& selected, std::vector<std::int32_t>& label);

// Joins pieces of the selection that the whole graph joins. From a piece (first the one
// holding chosen.front()), the path through the fewest balls not yet taken to another piece
// (ties: the first found in index order), whose balls are then taken and appended to `chosen`;
// repeated until no other piece can be reached, then from the next piece not reached yet, and
// stopped where `chosen` would pass `limit` balls (0: no limit). `taken` holds the chosen balls
// and those never to be added. Returns the number of balls added.
std::size_t bridge_pieces(const OverlapGraph& graph, std::size_t limit, std::vector<bool>& taken,
                          std::vector<std::uint32_t>& chosen);

// Stray pieces of `xyzr` (4 doubles per ball), when it falls into more than `at_most` pieces:
// every piece whose box has a diagonal of at most `max_size` and which comes within `max_gap`
// of a ball of another piece (the gap between the spheres). Returns a mark per ball of such
// pieces (none when the pieces are at most `at_most`). Tips thinner than the bound (a low-poly
// ear) give single polar balls apart from the rest, which more samples do not join; the
// surface there lies within about the bound of the other balls.
std::vector<bool> stray_pieces(const std::vector<double>& xyzr, std::size_t at_most, double max_size, double max_gap);

}  // namespace ballmesh::importers::surface
