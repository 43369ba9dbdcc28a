// SPDX-License-Identifier: GPL-3.0-or-later
#include "tiles/seam_check.h"

#include <algorithm>
#include <cmath>

#include "detail/union_find.h"

namespace ballmesh::detail {
namespace {

// A vertex's half-edges, sorted by their far end: a few, so found by a scan.
struct HalfEdge {
  std::uint32_t to, link, ball;
};

// The fan of one vertex, its half-edges [s, e) of `edges` sorted by far end: no edge twice
// the same way, every edge back where `back(h)` finds it, and the link one cycle (`next(h)`:
// the vertex's half-edge to h's link vertex, or null), as check_built_mesh asks.
template <class Edge, class Back, class Next>
VertexFault fan_fault(const Edge* edges, std::size_t s, std::size_t e, Back&& back, Next&& next) {
  for (std::size_t h = s; h < e; ++h) {
    if (h + 1 < e && edges[h].to == edges[h + 1].to) return kDuplicateEdge;
    if (!back(edges[h])) return kOpenEdge;
  }
  std::size_t steps = 0, h = s;
  do {
    const Edge* n = next(edges[h]);
    if (!n) return kOpenEdge;
    h = std::size_t(n - edges);
    ++steps;
  } while (h != s && steps <= e - s);
  return steps == e - s ? kFine : kPinched;
}

}  // namespace

bool SeamCheck::add_tile(std::uint32_t k, const TileOutput& t, const std::vector<std::uint32_t>& ids,
                         const std::vector<std::uint8_t>& ring, const std::vector<Ball>& balls, std::string& why,
                         bool& damaged) {
  damaged = false;
  const std::vector<Vec3>& P = t.positions;
  const std::vector<std::uint32_t>& T = t.triangles;
  const std::vector<std::uint32_t>& TB = t.triangle_ball;
  const std::size_t nv = P.size(), nt = TB.size();
  if (first_.size() != std::size_t(k) + 1) {
    why = "tile " + std::to_string(k) + " came out of turn";
    return false;
  }
  if (first_.back() + nv > 0xFFFFFFFEull) {
    why = "the tiles hold more vertices than 32-bit indices number";
    return false;
  }
  first_.push_back(first_.back() + nv);
  const std::uint32_t first = std::uint32_t(first_[k]);

  // 1. Every triangle: distinct corners, not a sliver, on a ball the tile owns. The triangles
  // come grouped by ball, ascending, and so do the tile's balls.
  std::size_t at = 0;
  for (std::size_t f = 0; f < nt; ++f) {
    while (at < ids.size() && ids[at] < TB[f]) ++at;
    if (at == ids.size() || ids[at] != TB[f] || ring[at] != 0) {
      why = "tile " + std::to_string(k) + " holds a triangle of ball " + std::to_string(TB[f]) +
            ", which it does not own (its file is damaged)";
      damaged = true;
      return false;
    }
    const std::uint32_t* c = &T[3 * f];
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) {
      why = repeated_vertex_failure(TB[f]);
      return false;
    }
    const double bound = sliver_area_bound(balls[at].r, diagonal_);
    if (!(triangle_area(P[c[0]], P[c[1]], P[c[2]]) >= bound)) {
      why = sliver_failure(TB[f], P[c[0]], P[c[1]], P[c[2]], bound);
      return false;
    }
  }

  // 2. Half-edges by their first vertex, each vertex's sorted by its far end.
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (const std::uint32_t v : T) ++start[v + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<HalfEdge> out(T.size());
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t f = 0; f < nt; ++f)
      for (int c = 0; c < 3; ++c)
        out[fill[T[3 * f + c]]++] = {T[3 * f + (c + 1) % 3], T[3 * f + (c + 2) % 3], TB[f]};
  }
  for (std::size_t v = 0; v < nv; ++v)
    std::sort(out.begin() + start[v], out.begin() + start[v + 1],
              [](const HalfEdge& a, const HalfEdge& b) { return a.to < b.to; });
  auto find_out = [&](std::uint32_t from, std::uint32_t to) -> const HalfEdge* {
    for (std::uint32_t e = start[from]; e < start[from + 1]; ++e)
      if (out[e].to == to) return &out[e];
    return nullptr;
  };

  // 3. The fan of every vertex not on a seam, whole in this tile; a seam vertex's half-edges
  // are kept for finish().
  for (std::uint32_t v = 0; v < nv; ++v) {
    const std::uint32_t s = start[v], e = start[v + 1];
    if (s == e) {  // a tile stores only vertices its triangles use
      why = "tile " + std::to_string(k) + " holds vertex " + std::to_string(v) +
            ", which none of its triangles uses (its file is damaged)";
      damaged = true;
      return false;
    }
    if (t.shared[v]) {
      for (std::uint32_t h = s; h < e; ++h)
        seam_edges_.push_back({first + v, first + out[h].to, first + out[h].link, out[h].ball});
      continue;
    }
    const VertexFault fault = fan_fault(
        out.data(), s, e, [&](const HalfEdge& h) { return find_out(h.to, v) != nullptr; },
        [&](const HalfEdge& h) { return find_out(v, h.link); });
    if (fault != kFine) {
      why = manifold_failure(fault, out[s].ball);
      return false;
    }
  }

  // 4. The tile's parts: its components, each one's volume about one of its vertices, its
  // corner sum, its vertices off the seams and its triangles.
  UnionFind components(nv);
  for (std::size_t f = 0; f < nt; ++f) {
    components.unite(T[3 * f], T[3 * f + 1]);
    components.unite(T[3 * f], T[3 * f + 2]);
  }
  std::vector<std::uint32_t> part_of(nv, kNone);
  for (std::uint32_t v = 0; v < nv; ++v) {
    const std::uint32_t root = components.find(v);
    if (part_of[root] == kNone) {
      part_of[root] = std::uint32_t(parts_.size());
      parts_.emplace_back();
      parts_.back().origin = P[root];
    }
    part_of[v] = part_of[root];
    Part& p = parts_[part_of[v]];
    if (t.shared[v]) {
      seam_.push_back({weld_key(t, v), first + v, part_of[v]});
      ++shared_copies_;
    } else {
      p.twice_chi += 2;
    }
  }
  for (std::size_t f = 0; f < nt; ++f) {
    const std::uint32_t* c = &T[3 * f];
    Part& p = parts_[part_of[c[0]]];
    const Vec3 a = P[c[0]] - p.origin, b = P[c[1]] - p.origin, d = P[c[2]] - p.origin;
    p.volume += glm::dot(a, glm::cross(b, d)) / 6.0;
    p.corners += glm::cross(a, b) + glm::cross(b, d) + glm::cross(d, a);
    p.twice_chi -= 1;
    if (p.triangles++ == 0) p.ball = TB[f];
    for (int q = 0; q < 3; ++q) {
      p.lo = glm::min(p.lo, P[c[q]]);
      p.hi = glm::max(p.hi, P[c[q]]);
    }
  }
  return true;
}

std::size_t SeamCheck::seam_slot(std::uint32_t raw) const {
  const auto it = std::lower_bound(seam_raw_.begin(), seam_raw_.end(), raw);
  return it != seam_raw_.end() && *it == raw ? std::size_t(it - seam_raw_.begin()) : seam_raw_.size();
}

std::uint32_t SeamCheck::weld(std::uint32_t raw) const {
  const std::size_t x = seam_slot(raw);
  return x < seam_raw_.size() ? seam_weld_[x] : raw;
}

std::uint32_t SeamCheck::welded_vertex(std::uint32_t k, std::uint32_t local) const {
  const std::size_t x = seam_slot(std::uint32_t(first_[k] + local));
  return x < seam_raw_.size() ? seam_number_[x] : kNone;
}

SelfCheckResult SeamCheck::finish(const SelfCheckInput& in) {
  SelfCheckResult r;
  auto fail = [&](std::string what) {
    r.ok = false;
    r.message = std::move(what);
    return r;
  };

  // 1. The welds: seam vertices with one key are one vertex (as join_tile_outputs welds
  // them), named by the copy first in tile order, numbered in key order.
  std::sort(seam_.begin(), seam_.end(), [](const SeamVertex& a, const SeamVertex& b) {
    return a.key < b.key || (a.key == b.key && a.raw < b.raw);
  });
  UnionFind shells(parts_.size());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> weld_of;  // raw, its weld's first raw
  std::vector<std::uint32_t> number_of(seam_.size());
  weld_of.reserve(seam_.size());
  welded_count_ = 0;
  for (std::size_t x = 0; x < seam_.size(); ++x) {
    const bool same = x > 0 && seam_[x].key == seam_[x - 1].key;
    if (!same) {
      ++welded_count_;
      parts_[seam_[x].part].twice_chi += 2;  // once per welded vertex
    } else {
      shells.unite(seam_[x].part, seam_[x - 1].part);
    }
    weld_of.emplace_back(seam_[x].raw, same ? weld_of.back().second : seam_[x].raw);
    number_of[x] = std::uint32_t(welded_count_ - 1);
  }
  {
    std::vector<std::size_t> by_raw(seam_.size());
    for (std::size_t x = 0; x < by_raw.size(); ++x) by_raw[x] = x;
    std::sort(by_raw.begin(), by_raw.end(), [&](std::size_t a, std::size_t b) { return seam_[a].raw < seam_[b].raw; });
    seam_raw_.resize(seam_.size());
    seam_weld_.resize(seam_.size());
    seam_number_.resize(seam_.size());
    for (std::size_t x = 0; x < by_raw.size(); ++x) {
      seam_raw_[x] = weld_of[by_raw[x]].first;
      seam_weld_[x] = weld_of[by_raw[x]].second;
      seam_number_[x] = number_of[by_raw[x]];
    }
  }
  std::vector<SeamVertex>().swap(seam_);

  // 2. The fans of the welded vertices, from the half-edges of all their copies.
  for (SeamHalfEdge& h : seam_edges_) {
    h.from = weld(h.from);
    h.to = weld(h.to);
    h.link = weld(h.link);
  }
  std::sort(seam_edges_.begin(), seam_edges_.end(), [](const SeamHalfEdge& a, const SeamHalfEdge& b) {
    return a.from < b.from || (a.from == b.from && a.to < b.to);
  });
  auto is_seam = [&](std::uint32_t raw) { return seam_slot(raw) < seam_raw_.size(); };
  auto find_out = [&](std::uint32_t from, std::uint32_t to) -> const SeamHalfEdge* {
    const SeamHalfEdge key{from, to, 0, 0};
    const auto it = std::lower_bound(seam_edges_.begin(), seam_edges_.end(), key,
                                     [](const SeamHalfEdge& a, const SeamHalfEdge& b) {
                                       return a.from < b.from || (a.from == b.from && a.to < b.to);
                                     });
    return it != seam_edges_.end() && it->from == from && it->to == to ? &*it : nullptr;
  };
  for (std::size_t s = 0; s < seam_edges_.size();) {
    std::size_t e = s;
    while (e < seam_edges_.size() && seam_edges_[e].from == seam_edges_[s].from) ++e;
    const std::uint32_t v = seam_edges_[s].from;
    // The way back from a vertex off the seams was found by that vertex's own check.
    const VertexFault fault = fan_fault(
        seam_edges_.data(), s, e,
        [&](const SeamHalfEdge& h) { return !is_seam(h.to) || find_out(h.to, v) != nullptr; },
        [&](const SeamHalfEdge& h) { return find_out(v, h.link); });
    if (fault != kFine) return fail(manifold_failure(fault, seam_edges_[s].ball));
    s = e;
  }
  std::vector<SeamHalfEdge>().swap(seam_edges_);

  // 3. Shells: parts joined at welded vertices, their volumes about the first part's origin.
  std::vector<std::uint32_t> shell_of(parts_.size(), kNone);
  std::vector<ShellSummary> summary;
  std::vector<Vec3> shell_origin;
  for (std::uint32_t p = 0; p < parts_.size(); ++p) {
    const std::uint32_t root = shells.find(p);
    if (shell_of[root] == kNone) {
      shell_of[root] = std::uint32_t(summary.size());
      summary.emplace_back();
      summary.back().ball = parts_[root].ball;
      shell_origin.push_back(parts_[root].origin);
    }
    shell_of[p] = shell_of[root];
    const Part& part = parts_[p];
    ShellSummary& sh = summary[shell_of[p]];
    sh.volume += part.volume - glm::dot(shell_origin[shell_of[p]] - part.origin, part.corners) / 6.0;
    sh.twice_chi += part.twice_chi;
  }
  check_shells(summary, in, r, [&](std::uint32_t shell, std::uint64_t& triangles, Vec3& lo, Vec3& hi) {
    for (std::uint32_t p = 0; p < parts_.size(); ++p)
      if (shell_of[p] == shell) {
        triangles += parts_[p].triangles;
        lo = glm::min(lo, parts_[p].lo);
        hi = glm::max(hi, parts_[p].hi);
      }
  });
  return r;
}

}  // namespace ballmesh::detail
