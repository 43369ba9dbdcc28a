// SPDX-License-Identifier: GPL-3.0-or-later
#include "surface_balls/ball_bridges.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <utility>

#include <CGAL/Box_intersection_d/Box_with_info_d.h>
#include <CGAL/box_intersection_d.h>

namespace ballmesh::importers::surface {

namespace {

// Calls pair(a, b) once for every two balls of `xyzr` that overlap (the distance of their
// centres below the sum of their radii), in the box intersection's order.
template <typename Pair>
void for_overlapping_pairs(const std::vector<double>& xyzr, Pair&& pair) {
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t>;
  const std::size_t n = xyzr.size() / 4;
  std::vector<Box> boxes;
  boxes.reserve(n);
  for (std::size_t b = 0; b < n; ++b) {
    const double* s = &xyzr[4 * b];
    double lo[3] = {s[0] - s[3], s[1] - s[3], s[2] - s[3]}, hi[3] = {s[0] + s[3], s[1] + s[3], s[2] + s[3]};
    boxes.emplace_back(lo, hi, std::uint32_t(b));
  }
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& a, const Box& b) {
    const double* p = &xyzr[4 * std::size_t(a.info())];
    const double* q = &xyzr[4 * std::size_t(b.info())];
    const double x = p[0] - q[0], y = p[1] - q[1], z = p[2] - q[2], r = p[3] + q[3];
    if (x * x + y * y + z * z < r * r) pair(a.info(), b.info());
  });
}

}  // namespace

OverlapGraph::OverlapGraph(const std::vector<double>& xyzr) {
  const std::size_t n = xyzr.size() / 4;
  // Pairs in whatever order the box intersection reports them; sorted below, so the graph
  // does not depend on it.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for_overlapping_pairs(xyzr, [&](std::uint32_t a, std::uint32_t b) {
    pairs.emplace_back(a, b);
    pairs.emplace_back(b, a);
  });
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  offsets.assign(n + 1, 0);
  for (const auto& [a, b] : pairs) ++offsets[a + 1];
  for (std::size_t b = 0; b < n; ++b) offsets[b + 1] += offsets[b];
  neighbours.reserve(pairs.size());
  for (const auto& [a, b] : pairs) neighbours.push_back(b);
}

std::size_t label_pieces(const OverlapGraph& graph, const std::vector<bool>& selected, std::vector<std::int32_t>& label) {
  const std::size_t n = graph.size();
  label.assign(n, -1);
  std::int32_t pieces = 0;
  std::vector<std::uint32_t> stack;
  for (std::size_t start = 0; start < n; ++start) {
    if (!selected[start] || label[start] >= 0) continue;
    label[start] = pieces;
    stack.assign(1, std::uint32_t(start));
    while (!stack.empty()) {
      const std::uint32_t b = stack.back();
      stack.pop_back();
      for (std::uint32_t e = graph.offsets[b]; e < graph.offsets[b + 1]; ++e) {
        const std::uint32_t c = graph.neighbours[e];
        if (selected[c] && label[c] < 0) {
          label[c] = pieces;
          stack.push_back(c);
        }
      }
    }
    ++pieces;
  }
  return std::size_t(pieces);
}

std::size_t bridge_pieces(const OverlapGraph& graph, std::size_t limit, std::vector<bool>& taken,
                          std::vector<std::uint32_t>& chosen) {
  const std::size_t n = graph.size();
  constexpr std::uint32_t unreached = std::numeric_limits<std::uint32_t>::max();
  std::vector<bool> in_chosen(n, false), done(n, false);
  for (const std::uint32_t b : chosen) in_chosen[b] = true;
  std::vector<std::int32_t> label;
  std::vector<std::uint32_t> cost(n), parent(n);
  std::size_t added = 0;
  label_pieces(graph, in_chosen, label);
  for (std::size_t next = 0; next < chosen.size();) {
    const std::uint32_t first = chosen[next];
    if (done[first]) {
      ++next;
      continue;
    }
    // 0-1 breadth-first search from the whole piece: entering a chosen ball costs nothing,
    // entering a ball not yet taken costs one; the first ball of another piece to leave the
    // queue ends it, at the least cost.
    const std::int32_t piece = label[first];
    std::fill(cost.begin(), cost.end(), unreached);
    std::deque<std::uint32_t> queue;
    for (std::size_t b = 0; b < n; ++b)
      if (label[b] == piece) {
        cost[b] = 0;
        parent[b] = std::uint32_t(b);
        queue.push_back(std::uint32_t(b));
      }
    std::int64_t reached = -1;
    while (!queue.empty()) {
      const std::uint32_t b = queue.front();
      queue.pop_front();
      if (in_chosen[b] && label[b] != piece) {
        reached = b;
        break;
      }
      for (std::uint32_t e = graph.offsets[b]; e < graph.offsets[b + 1]; ++e) {
        const std::uint32_t c = graph.neighbours[e];
        if (!in_chosen[c] && taken[c]) continue;  // never to be added
        const std::uint32_t step = in_chosen[c] ? 0 : 1;
        if (cost[b] + step >= cost[c]) continue;
        cost[c] = cost[b] + step;
        parent[c] = b;
        if (step == 0) queue.push_front(c);
        else queue.push_back(c);
      }
    }
    if (reached < 0) {
      // Nothing more to join from this piece: the next piece not reached yet.
      for (std::size_t b = 0; b < n; ++b)
        if (label[b] == piece) done[b] = true;
      continue;
    }
    std::vector<std::uint32_t> path;
    for (std::uint32_t b = std::uint32_t(reached); label[b] != piece; b = parent[b])
      if (!in_chosen[b]) path.push_back(b);
    if (limit > 0 && chosen.size() + path.size() > limit) break;
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      in_chosen[*it] = true;
      taken[*it] = true;
      chosen.push_back(*it);
    }
    added += path.size();
    label_pieces(graph, in_chosen, label);
    // Labels are renumbered: the pieces already finished keep their done marks by ball.
  }
  return added;
}

namespace {

// The pieces of all of `xyzr` by union-find over the overlapping pairs (no graph kept): a
// label per ball, counted from 0 in the order of each piece's lowest ball.
std::size_t pieces_of(const std::vector<double>& xyzr, std::vector<std::int32_t>& label) {
  const std::size_t n = xyzr.size() / 4;
  std::vector<std::uint32_t> parent(n);
  for (std::size_t b = 0; b < n; ++b) parent[b] = std::uint32_t(b);
  auto find = [&](std::uint32_t b) {
    while (parent[b] != b) b = parent[b] = parent[parent[b]];
    return b;
  };
  for_overlapping_pairs(xyzr, [&](std::uint32_t a, std::uint32_t b) {
    const std::uint32_t ra = find(a), rb = find(b);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  });
  label.assign(n, -1);
  std::int32_t pieces = 0;
  for (std::size_t b = 0; b < n; ++b) {
    const std::uint32_t root = find(std::uint32_t(b));
    if (label[root] < 0) label[root] = pieces++;
    label[b] = label[root];
  }
  return std::size_t(pieces);
}

}  // namespace

std::vector<bool> stray_pieces(const std::vector<double>& xyzr, std::size_t at_most, double max_size, double max_gap) {
  const std::size_t n = xyzr.size() / 4;
  std::vector<bool> stray(n, false);
  std::vector<std::int32_t> label;
  const std::size_t pieces = pieces_of(xyzr, label);
  if (pieces <= at_most) return stray;
  // Each piece's box.
  std::vector<double> box(6 * pieces);
  for (std::size_t p = 0; p < pieces; ++p)
    for (std::size_t a = 0; a < 3; ++a) {
      box[6 * p + a] = HUGE_VAL;
      box[6 * p + 3 + a] = -HUGE_VAL;
    }
  for (std::size_t b = 0; b < n; ++b) {
    double* bx = &box[6 * std::size_t(label[b])];
    for (std::size_t a = 0; a < 3; ++a) {
      bx[a] = std::min(bx[a], xyzr[4 * b + a] - xyzr[4 * b + 3]);
      bx[3 + a] = std::max(bx[3 + a], xyzr[4 * b + a] + xyzr[4 * b + 3]);
    }
  }
  std::vector<bool> small(pieces, false);
  for (std::size_t p = 0; p < pieces; ++p) {
    const double* bx = &box[6 * p];
    const double dx = bx[3] - bx[0], dy = bx[4] - bx[1], dz = bx[5] - bx[2];
    small[p] = std::sqrt(dx * dx + dy * dy + dz * dz) <= max_size;
  }
  // A small piece is stray when one of its balls comes within max_gap of another piece's
  // ball (small pieces hold few balls: each is checked against every ball).
  std::vector<bool> near(pieces, false);
  for (std::size_t b = 0; b < n; ++b) {
    const std::size_t p = std::size_t(label[b]);
    if (!small[p] || near[p]) continue;
    const double* x = &xyzr[4 * b];
    for (std::size_t c = 0; c < n && !near[p]; ++c) {
      if (std::size_t(label[c]) == p) continue;
      const double* y = &xyzr[4 * c];
      const double gap = std::sqrt((x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) + (x[2] - y[2]) * (x[2] - y[2])) - x[3] - y[3];
      near[p] = gap < max_gap;
    }
  }
  for (std::size_t b = 0; b < n; ++b) stray[b] = near[std::size_t(label[b])];
  return stray;
}

}  // namespace ballmesh::importers::surface
