// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/mesh_cleanup.h"

#include "detail/mesh_self_check.h"
#include "detail/parallel.h"

#include <algorithm>
#include <array>
#include <tuple>

#include <glm/geometric.hpp>

namespace ballmesh::detail {
namespace {

// The triangles around each vertex, for the clean-up's few edits: packed in one array (a
// vector per vertex cost the clean-up more than all its rounds on the 100k blob, 200k small
// allocations), a vertex's list moving to a vector of its own the first time it changes.
class Incidence {
 public:
  struct Range {
    const std::uint32_t *first, *last;
    const std::uint32_t* begin() const { return first; }
    const std::uint32_t* end() const { return last; }
  };
  Incidence(std::size_t vertex_count, const std::vector<std::uint32_t>& triangles)
      : start_(vertex_count + 1, 0), own_(vertex_count, kNone) {
    for (const std::uint32_t v : triangles) ++start_[v + 1];
    for (std::size_t v = 0; v < vertex_count; ++v) start_[v + 1] += start_[v];
    packed_.resize(triangles.size());
    std::vector<std::uint32_t> at(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < triangles.size(); ++k) packed_[at[triangles[k]]++] = std::uint32_t(k / 3);
  }
  Range operator[](std::uint32_t v) const {
    if (own_[v] != kNone) return {changed_[own_[v]].data(), changed_[own_[v]].data() + changed_[own_[v]].size()};
    return {packed_.data() + start_[v], packed_.data() + start_[v + 1]};
  }
  void push_back(std::uint32_t v, std::uint32_t t) { list(v).push_back(t); }
  void clear(std::uint32_t v) { list(v).clear(); }

 private:
  std::vector<std::uint32_t>& list(std::uint32_t v) {
    if (own_[v] == kNone) {
      own_[v] = std::uint32_t(changed_.size());
      changed_.emplace_back(packed_.begin() + start_[v], packed_.begin() + start_[v + 1]);
    }
    return changed_[own_[v]];
  }
  std::vector<std::uint32_t> start_, packed_, own_;
  std::vector<std::vector<std::uint32_t>> changed_;
};

int ball_count(const std::vector<std::uint32_t>& vertex_balls, std::uint32_t v) {
  int k = 0;
  for (int j = 0; j < 3; ++j) k += vertex_balls[3 * v + j] != kNone;
  return k;
}

// Drops the vertices no triangle uses, keeping the order of the rest, and renumbers.
void drop_unused_vertices(std::vector<Vec3>& positions, std::vector<std::uint32_t>& triangles,
                          std::vector<std::uint32_t>& vertex_balls) {
  std::vector<std::uint32_t> new_index(positions.size(), kNone);
  for (const std::uint32_t v : triangles) new_index[v] = 0;
  std::uint32_t next = 0;
  for (std::size_t v = 0; v < positions.size(); ++v) {
    if (new_index[v] == kNone) continue;
    new_index[v] = next;
    positions[next] = positions[v];
    for (int k = 0; k < 3; ++k) vertex_balls[3 * next + k] = vertex_balls[3 * v + k];
    ++next;
  }
  positions.resize(next);
  vertex_balls.resize(3 * next);
  for (std::uint32_t& v : triangles) v = new_index[v];
}

// Pieces of the boundary: boundary vertices joined along every arc. has_long_arc[root] is 1
// for a piece with an arc longer than the merge distance (or going round its circle).
struct Pieces {
  std::vector<std::uint32_t> web;
  std::vector<std::uint8_t> has_long_arc;
  std::uint32_t find(std::uint32_t x) {
    while (web[x] != x) x = web[x] = web[web[x]];
    return x;
  }
};

bool arc_is_short(const DualComplex& complex, const std::vector<Ball>& balls, const MergeScale& merge,
                  const CircleArc& a) {
  const Vec3 d = complex.vertex_points[std::size_t(a.start)] - complex.vertex_points[std::size_t(a.end)];
  const double min_distance = merge.distance(std::min(balls[a.i].r, balls[a.j].r));
  return glm::dot(d, d) < min_distance * min_distance;
}

Pieces boundary_pieces(const DualComplex& complex, const std::vector<Ball>& balls, const MergeScale& merge) {
  const std::size_t nv = complex.vertices.size();
  Pieces p;
  p.web.resize(nv);
  for (std::uint32_t v = 0; v < nv; ++v) p.web[v] = v;
  for (const CircleArc& a : complex.arcs) {
    if (a.start < 0) continue;
    const std::uint32_t x = p.find(std::uint32_t(a.start)), y = p.find(std::uint32_t(a.end));
    if (x != y) p.web[std::max(x, y)] = std::min(x, y);
  }
  p.has_long_arc.assign(nv, 0);
  for (const CircleArc& a : complex.arcs)
    if (a.start >= 0 && (a.wraps || !arc_is_short(complex, balls, merge, a)))
      p.has_long_arc[p.find(std::uint32_t(a.start))] = 1;
  return p;
}

// Merges the three corners of triangle t into the one on the most spheres, when the result
// is still a closed manifold around it: the merged vertex's triangles form one disk, every
// neighbour keeps three neighbours, and no triangle turns over. A vertex whose triangles all
// fold away with the merge (see "fin" below) goes too, when it is closer than `reach` to the
// merged vertex. Returns false (changing nothing) otherwise.
bool collapse_triangle(std::uint32_t t, std::vector<std::uint32_t>& triangles, const std::vector<Vec3>& positions,
                       const std::vector<std::uint32_t>& vertex_balls,
                       Incidence& incident, std::vector<std::uint8_t>& dead,
                       std::vector<std::uint8_t>& merged_away, double reach) {
  std::uint32_t corner[3] = {triangles[3 * t], triangles[3 * t + 1], triangles[3 * t + 2]};
  std::uint32_t keep = corner[0];
  for (const std::uint32_t c : corner)
    if (ball_count(vertex_balls, c) > ball_count(vertex_balls, keep) ||
        (ball_count(vertex_balls, c) == ball_count(vertex_balls, keep) && c < keep))
      keep = c;
  auto is_corner = [&](std::uint32_t v) { return v == corner[0] || v == corner[1] || v == corner[2]; };
  // The triangles around the corners, as they would be after the merge.
  struct Local {
    std::uint32_t tri;
    std::uint32_t v[3];
    bool dies;
  };
  std::vector<Local> around;
  for (const std::uint32_t c : corner)
    for (const std::uint32_t u : incident[c]) {
      if (dead[u]) continue;
      bool seen = false;
      for (const Local& l : around) seen = seen || l.tri == u;
      if (seen) continue;
      Local l{u, {triangles[3 * u], triangles[3 * u + 1], triangles[3 * u + 2]}, false};
      int corners = 0;
      for (std::uint32_t& x : l.v)
        if (is_corner(x)) {
          x = keep;
          ++corners;
        }
      l.dies = corners >= 2;
      around.push_back(l);
    }
  // A fin: two surviving triangles on the same three vertices, back to back. It appears when a
  // vertex next to two corners (an arc point between two of the cluster's boundary vertices)
  // has all its triangles around the cluster: after the merge they fold onto each other. The
  // pair goes, and with it that vertex, when every one of its triangles is gone.
  std::vector<std::uint32_t> orphans;
  for (std::size_t i = 0; i < around.size(); ++i)
    for (std::size_t j = i + 1; j < around.size(); ++j) {
      Local& x = around[i];
      Local& y = around[j];
      if (x.dies || y.dies) continue;
      const int k = y.v[0] == x.v[0] ? 0 : y.v[1] == x.v[0] ? 1 : y.v[2] == x.v[0] ? 2 : -1;
      if (k < 0) continue;
      const bool same = y.v[(k + 1) % 3] == x.v[1] && y.v[(k + 2) % 3] == x.v[2];
      const bool opposite = y.v[(k + 1) % 3] == x.v[2] && y.v[(k + 2) % 3] == x.v[1];
      if (same) return false;  // a doubled triangle: not a fin, leave it to the self-check
      if (!opposite) continue;
      x.dies = y.dies = true;
      for (const std::uint32_t w : x.v) {
        if (w == keep) continue;
        bool all_die = true;
        for (const std::uint32_t u : incident[w]) {
          if (dead[u]) continue;
          const Local* mine = nullptr;
          for (const Local& l : around) mine = l.tri == u ? &l : mine;
          all_die = all_die && mine && mine->dies;
        }
        if (!all_die) continue;
        // Dropping it re-chords its arc: only next to the cluster, never a distant point.
        if (glm::length(positions[w] - positions[keep]) >= reach) return false;
        orphans.push_back(w);
      }
    }
  // One disk around the merged vertex: its link edges (a -> b for triangle (keep, a, b)) form a
  // single cycle through distinct vertices.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> link;
  for (const Local& l : around) {
    if (l.dies) continue;
    const int k = l.v[0] == keep ? 0 : l.v[1] == keep ? 1 : 2;
    link.emplace_back(l.v[(k + 1) % 3], l.v[(k + 2) % 3]);
  }
  if (link.size() < 3) return false;
  std::sort(link.begin(), link.end());
  for (std::size_t k = 1; k < link.size(); ++k)
    if (link[k].first == link[k - 1].first) return false;
  std::size_t steps = 0;
  std::uint32_t at = link[0].first;
  do {
    const auto it = std::lower_bound(link.begin(), link.end(), std::make_pair(at, std::uint32_t(0)));
    if (it == link.end() || it->first != at) return false;
    at = it->second;
    ++steps;
  } while (at != link[0].first && steps <= link.size());
  if (steps != link.size()) return false;
  // Every neighbour keeps at least three neighbours: count them over its surviving triangles.
  for (const auto& e : link) {
    const std::uint32_t w = e.first;
    std::vector<std::uint32_t> nb;
    for (const std::uint32_t u : incident[w]) {
      if (dead[u]) continue;
      const Local* changed = nullptr;
      for (const Local& l : around) changed = l.tri == u ? &l : changed;
      if (changed && changed->dies) continue;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t x = changed ? changed->v[k] : triangles[3 * u + k];
        if (x != w) nb.push_back(x);
      }
    }
    std::sort(nb.begin(), nb.end());
    if (std::unique(nb.begin(), nb.end()) - nb.begin() < 3) return false;
  }
  // No triangle turns over.
  for (const Local& l : around) {
    if (l.dies) continue;
    const Vec3 before = glm::cross(positions[triangles[3 * l.tri + 1]] - positions[triangles[3 * l.tri]],
                                   positions[triangles[3 * l.tri + 2]] - positions[triangles[3 * l.tri]]);
    const Vec3 after = glm::cross(positions[l.v[1]] - positions[l.v[0]], positions[l.v[2]] - positions[l.v[0]]);
    if (glm::dot(before, after) <= 0) return false;
  }
  for (const Local& l : around) {
    if (l.dies) {
      dead[l.tri] = 1;
      continue;
    }
    for (int k = 0; k < 3; ++k) triangles[3 * l.tri + k] = l.v[k];
    if (std::find(incident[keep].begin(), incident[keep].end(), l.tri) == incident[keep].end())
      incident.push_back(keep, l.tri);
  }
  for (const std::uint32_t c : corner)
    if (c != keep) {
      incident.clear(c);
      merged_away[c] = 1;
    }
  for (const std::uint32_t w : orphans) {
    incident.clear(w);
    merged_away[w] = 1;
  }
  return true;
}

}  // namespace

std::uint32_t count_tiny_pieces(const DualComplex& complex, const std::vector<Ball>& balls,
                                const MergeScale& fill, std::vector<std::uint8_t>* tiny_vertex) {
  const std::size_t nv = complex.vertices.size();
  Pieces pieces = boundary_pieces(complex, balls, fill);
  // A slot per piece on an arc (a handful per shell), not a box per vertex.
  struct Piece {
    double rmax = 0;
    Vec3 lo{HUGE_VAL}, hi{-HUGE_VAL};
  };
  std::vector<std::uint32_t> slot(nv, kNone);  // by root vertex
  std::vector<Piece> piece;
  for (const CircleArc& a : complex.arcs) {
    if (a.start < 0) continue;
    const std::uint32_t root = pieces.find(std::uint32_t(a.start));
    if (slot[root] == kNone) {
      slot[root] = std::uint32_t(piece.size());
      piece.emplace_back();
    }
    Piece& p = piece[slot[root]];
    p.rmax = std::max({p.rmax, balls[a.i].r, balls[a.j].r});
  }
  for (std::uint32_t v = 0; v < nv; ++v) {
    const std::uint32_t k = slot[pieces.find(v)];
    if (k == kNone) continue;
    piece[k].lo = glm::min(piece[k].lo, complex.vertex_points[v]);
    piece[k].hi = glm::max(piece[k].hi, complex.vertex_points[v]);
  }
  std::vector<std::uint8_t> tiny(piece.size(), 0);
  std::uint32_t count = 0;
  for (std::size_t k = 0; k < piece.size(); ++k) {
    // Any piece may turn over (which its chords decide): every one is measured against the
    // width a turned-over void is filled under.
    const double width = pinched_void_fill_width(fill, piece[k].rmax);
    tiny[k] = glm::length(piece[k].hi - piece[k].lo) < 2 * width;
    count += tiny[k];
  }
  if (tiny_vertex) {
    tiny_vertex->assign(nv, 0);
    for (std::uint32_t v = 0; v < nv; ++v) {
      const std::uint32_t k = slot[pieces.find(v)];
      (*tiny_vertex)[v] = k != kNone && tiny[k];
    }
  }
  return count;
}

std::uint32_t fill_tiny_voids(std::vector<Vec3>& positions, std::vector<std::uint32_t>& triangles,
                              std::vector<std::uint32_t>& triangle_ball,
                              std::vector<std::uint32_t>& vertex_balls, const std::vector<Ball>& balls,
                              const MergeScale& fill, double diagonal, std::vector<double>* boxes,
                              bool closed_only, std::vector<std::uint32_t>* lowest_balls) {
  const std::size_t nv = positions.size(), nt = triangles.size() / 3;
  if (nt == 0) return 0;
  std::vector<std::uint32_t> root(nv);
  for (std::uint32_t v = 0; v < nv; ++v) root[v] = v;
  auto find = [&](std::uint32_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 1; k < 3; ++k) {
      const std::uint32_t x = find(triangles[3 * t]), y = find(triangles[3 * t + k]);
      if (x != y) root[std::max(x, y)] = std::min(x, y);
    }
  // Every shell's box, largest ball and volume: a shell is filled when it is tiny and has a
  // sliver, or tiny and encloses no negative volume (a void flat to 1e-6 of its width, whose
  // chords turned it over: the sign of its volume is then rounding of the geometry).
  struct Shell {
    std::uint32_t root;
    bool sliver = false;
    bool pinched = false;  // a sliver with an edge under kPinchRelative of its ball's radius
    double rmax = 0;
    double volume = 0;
    std::uint32_t lowest_ball = kNone;
    Vec3 lo{HUGE_VAL}, hi{-HUGE_VAL};
  };
  std::vector<std::uint32_t> slot(nv, kNone);  // a shell, by its root vertex
  std::vector<Shell> shells;
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t* f = &triangles[3 * t];
    const std::uint32_t sh = find(f[0]);
    if (slot[sh] == kNone) {
      slot[sh] = std::uint32_t(shells.size());
      shells.push_back(Shell{sh});
    }
    Shell& s = shells[slot[sh]];
    const double r = balls[triangle_ball[t]].r;
    s.rmax = std::max(s.rmax, r);
    s.lowest_ball = std::min(s.lowest_ball, triangle_ball[t]);
    const Vec3& o = positions[sh];
    s.volume += glm::dot(positions[f[0]] - o, glm::cross(positions[f[1]] - o, positions[f[2]] - o)) / 6.0;
    for (int k = 0; k < 3; ++k) {
      s.lo = glm::min(s.lo, positions[f[k]]);
      s.hi = glm::max(s.hi, positions[f[k]]);
    }
    const double area = triangle_area(positions[f[0]], positions[f[1]], positions[f[2]]);
    if (area < sliver_area_bound(r, diagonal)) {
      s.sliver = true;
      const double pinch = kPinchRelative * r;
      for (int k = 0; k < 3; ++k) {
        const Vec3 d = positions[f[k]] - positions[f[(k + 1) % 3]];
        s.pinched = s.pinched || glm::dot(d, d) < pinch * pinch;
      }
    }
  }
  auto tiny = [&](const Shell& s) {
    const bool turned = !(s.volume < 0);
    if (!s.sliver && !turned) return false;
    return glm::length(s.hi - s.lo) <
           (s.pinched || turned ? pinched_void_fill_width(fill, s.rmax) : void_fill_width(fill, s.rmax));
  };
  // A tile's shell cut open at the halo's edge: every directed edge of a closed shell has its
  // reverse in the same shell (asked of the tiny shells only).
  std::vector<std::uint8_t> open_shell(shells.size(), 0);
  if (closed_only) {
    std::vector<std::array<std::uint32_t, 3>> edges;  // (slot, from, to)
    for (std::size_t t = 0; t < nt; ++t) {
      const std::uint32_t* f = &triangles[3 * t];
      const std::uint32_t k = slot[find(f[0])];
      if (k == kNone || !tiny(shells[k])) continue;
      for (int c = 0; c < 3; ++c) edges.push_back({k, f[c], f[(c + 1) % 3]});
    }
    std::sort(edges.begin(), edges.end());
    for (const auto& e : edges)
      if (!std::binary_search(edges.begin(), edges.end(), std::array<std::uint32_t, 3>{e[0], e[2], e[1]}))
        open_shell[e[0]] = 1;
  }
  std::vector<std::uint8_t> drop(nv, 0);
  std::uint32_t filled = 0;
  // A shell this small is a void, whatever the sign of its volume: a component's outer shell
  // holds whole balls of every radius on it, so it is at least as wide as its largest ball,
  // and the fill distance is at most a hundredth of that radius. The sign itself is rounding
  // noise on such a shell: a tiny void where four spheres nearly meet at a point can come out
  // flat to 1e-8 of its width (polar balls of noisy samples), its volume 1e-35 of either sign.
  // The largest ball, not the smallest: a void among unit balls that a ball of r = 3e-4 also
  // cuts is just as far below what the unit balls' patches resolve. Never wider than the cap
  // (half the tolerance), which the floor of the distance could pass.
  for (std::size_t k = 0; k < shells.size(); ++k) {
    const Shell& s = shells[k];
    if (!open_shell[k] && tiny(s)) {
      drop[s.root] = 1;
      ++filled;
      if (boxes) boxes->insert(boxes->end(), {s.lo.x, s.lo.y, s.lo.z, s.hi.x, s.hi.y, s.hi.z});
      if (lowest_balls) lowest_balls->push_back(s.lowest_ball);
    }
  }
  if (filled == 0) return 0;
  std::size_t w = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    if (drop[find(triangles[3 * t])]) continue;
    for (int k = 0; k < 3; ++k) triangles[3 * w + k] = triangles[3 * t + k];
    triangle_ball[w++] = triangle_ball[t];
  }
  triangles.resize(3 * w);
  triangle_ball.resize(w);
  drop_unused_vertices(positions, triangles, vertex_balls);
  return filled;
}

std::uint32_t collapse_short_arcs(DualComplex& complex, const std::vector<Ball>& balls,
                                  const MergeScale& merge) {
  const std::size_t nv = complex.vertices.size();
  std::vector<std::uint32_t> parent(nv);
  for (std::uint32_t v = 0; v < nv; ++v) parent[v] = v;
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto is_short = [&](const CircleArc& a) { return arc_is_short(complex, balls, merge, a); };
  // A piece of the boundary whose arcs are all short (a void or a bubble smaller than the
  // merge distance) would collapse to a point and vanish, and the union's topology with it:
  // keep such pieces whole.
  Pieces pieces = boundary_pieces(complex, balls, merge);
  auto find_web = [&](std::uint32_t x) { return pieces.find(x); };
  const std::vector<std::uint8_t>& has_long_arc = pieces.has_long_arc;
  // Clusters: the boundary vertices joined by short arcs. A cluster that holds both ends
  // of a long arc would squeeze that arc to a point (a tiny void whose arcs are all short
  // but one would vanish): such clusters are left as they are.
  auto merge_clusters = [&](const std::vector<std::uint8_t>* keep_whole) {
    for (std::uint32_t v = 0; v < nv; ++v) parent[v] = v;
    std::uint32_t merged = 0;
    for (const CircleArc& a : complex.arcs) {
      if (a.start < 0 || a.wraps || !is_short(a)) continue;
      if (!has_long_arc[find_web(std::uint32_t(a.start))]) continue;
      if (keep_whole && (*keep_whole)[std::uint32_t(a.start)]) continue;
      std::uint32_t x = find(std::uint32_t(a.start)), y = find(std::uint32_t(a.end));
      if (x == y) continue;
      if (y < x) std::swap(x, y);
      parent[y] = x;  // the lower index survives: deterministic
      ++merged;
    }
    return merged;
  };
  std::uint32_t merged = merge_clusters(nullptr);
  if (merged == 0) return 0;
  std::vector<std::uint8_t> squeezed(nv, 0);
  bool any_squeezed = false;
  for (const CircleArc& a : complex.arcs)
    if (a.start >= 0 && !a.wraps && !is_short(a) && find(std::uint32_t(a.start)) == find(std::uint32_t(a.end))) {
      squeezed[find(std::uint32_t(a.start))] = 1;
      any_squeezed = true;
    }
  if (any_squeezed) {
    std::vector<std::uint8_t> keep_whole(nv, 0);
    for (std::uint32_t v = 0; v < nv; ++v) keep_whole[v] = squeezed[find(v)];
    merged = merge_clusters(&keep_whole);
    if (merged == 0) return 0;
  }
  std::size_t w = 0;
  for (std::size_t k = 0; k < complex.arcs.size(); ++k) {
    CircleArc a = complex.arcs[k];
    if (a.start >= 0) {
      a.start = std::int32_t(find(std::uint32_t(a.start)));
      a.end = std::int32_t(find(std::uint32_t(a.end)));
      if (a.start == a.end && !a.wraps) continue;  // collapsed to a point
    }
    complex.arcs[w++] = a;
  }
  complex.arcs.resize(w);
  return merged;
}

void clean_up_mesh(std::vector<Vec3>& positions, std::vector<std::uint32_t>& triangles,
                   std::vector<std::uint32_t>& triangle_ball,
                   std::vector<std::uint32_t>& vertex_balls, const std::vector<Ball>& balls,
                   const MergeScale& merge, double diagonal, CleanupStats& stats, const ContextHooks& hooks) {
  stats = CleanupStats{};
  const std::size_t tcount = triangles.size() / 3;
  Incidence incident(positions.size(), triangles);
  std::vector<std::uint8_t> dead(tcount, 0);
  std::vector<std::uint8_t> merged_away(positions.size(), 0);

  auto neighbours = [&](std::uint32_t v, std::vector<std::uint32_t>& out) {
    out.clear();
    for (const std::uint32_t t : incident[v]) {
      if (dead[t]) continue;
      for (int k = 0; k < 3; ++k)
        if (triangles[3 * t + k] != v) out.push_back(triangles[3 * t + k]);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  };
  auto normal = [&](std::uint32_t t, std::uint32_t from, std::uint32_t to) {
    Vec3 p[3];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = triangles[3 * t + k];
      p[k] = positions[v == from ? to : v];
    }
    return glm::cross(p[1] - p[0], p[2] - p[0]);
  };

  struct Candidate {
    double length2;
    std::uint32_t a, b;
    std::uint32_t sliver;  // the sliver this edge would remove, or kNone for a short edge
  };
  // Candidates: edges shorter than the merge distance, and the edges of a sliver (area below
  // twice the self-check's bound, so that what the collapses move does not leave one just
  // under it), shortest first.
  constexpr double kSliverMargin = 2.0;
  auto add_candidates = [&](std::size_t t, std::vector<Candidate>& out) {
    if (dead[t]) return;
    const double r = balls[triangle_ball[t]].r;
    const double min_edge = merge.distance(r);
    const double min2 = min_edge * min_edge;
    const std::uint32_t* f = &triangles[3 * t];
    double l2[3];
    for (int k = 0; k < 3; ++k) {
      const Vec3 d = positions[f[k]] - positions[f[(k + 1) % 3]];
      l2[k] = glm::dot(d, d);
      if (l2[k] < min2)
        out.push_back({l2[k], std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3]), kNone});
    }
    const double area = triangle_area(positions[f[0]], positions[f[1]], positions[f[2]]);
    // Only edges below a hundredth of the radius (and the merge cap): a flat "cap" of three
    // nearly collinear far-apart points is left for the self-check to report.
    const double max_edge = std::min(1e-2 * r, merge.cap);
    if (area < kSliverMargin * sliver_area_bound(r, diagonal))
      for (int k = 0; k < 3; ++k)
        if (l2[k] >= min2 && l2[k] < max_edge * max_edge)
          out.push_back({l2[k], std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3]), std::uint32_t(t)});
  };
  // A live sliver too small for an edge collapse, which collapse_triangle may take whole.
  auto whole_sliver = [&](std::size_t t) {
    if (dead[t]) return false;
    const std::uint32_t* f = &triangles[3 * t];
    const double r = balls[triangle_ball[t]].r;
    const double area = triangle_area(positions[f[0]], positions[f[1]], positions[f[2]]);
    const double longest = std::max({glm::length(positions[f[1]] - positions[f[0]]),
                                     glm::length(positions[f[2]] - positions[f[1]]),
                                     glm::length(positions[f[0]] - positions[f[2]])});
    return !(area >= kSliverMargin * sliver_area_bound(r, diagonal) || longest >= std::min(1e-2 * r, merge.cap));
  };
  // The scans over every triangle run in blocks on the context's threads; the edits stay on
  // this thread, in triangle order (a block's candidates follow the block before's).
  constexpr std::size_t kGrain = 4096;
  const std::size_t blocks = (tcount + kGrain - 1) / kGrain;
  std::vector<std::vector<Candidate>> block_candidates(blocks);
  std::vector<Candidate> candidates;
  std::vector<std::uint8_t> maybe_sliver(tcount, 0);
  std::vector<std::uint32_t> na, nb, nx, common, shared;
  // Collapses can leave new short edges or needles behind: a few rounds settle them.
  for (int round = 0; round < 4; ++round) {
    candidates.clear();
    parallel_for(hooks, blocks, 1, [&](std::size_t b0, std::size_t b1) {
      for (std::size_t b = b0; b < b1; ++b) {
        block_candidates[b].clear();
        for (std::size_t t = b * kGrain; t < std::min(tcount, (b + 1) * kGrain); ++t)
          add_candidates(t, block_candidates[b]);
      }
    });
    for (const std::vector<Candidate>& c : block_candidates) candidates.insert(candidates.end(), c.begin(), c.end());
    if (candidates.empty()) break;
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
      return std::tie(x.length2, x.a, x.b, x.sliver) < std::tie(y.length2, y.a, y.b, y.sliver);
    });
    const std::uint32_t merged_before = stats.merged_vertices;
    stats.kept_short_edges = 0;
    for (const Candidate& c : candidates) {
      std::uint32_t a = c.a, b = c.b;
      if (merged_away[a] || merged_away[b]) continue;
      // A sliver's longer edges are tried only while the sliver is still there.
      if (c.sliver != kNone) {
        const std::uint32_t* f = &triangles[3 * c.sliver];
        if (dead[c.sliver] || (f[0] != a && f[1] != a && f[2] != a) || (f[0] != b && f[1] != b && f[2] != b))
          continue;
      }
      neighbours(a, na);
      if (!std::binary_search(na.begin(), na.end(), b)) continue;
      neighbours(b, nb);
      common.clear();
      std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
      shared.clear();
      for (const std::uint32_t t : incident[a]) {
        if (dead[t]) continue;
        for (int k = 0; k < 3; ++k)
          if (triangles[3 * t + k] == b) shared.push_back(t);
      }
      // Link condition for a closed manifold: the edge has two triangles whose third
      // vertices are the only common neighbours. And nothing is left with fewer than three
      // neighbours: the two apexes each lose one, the merged vertex has na + nb - 4.
      bool thin_apex = false;
      if (common.size() == 2)
        for (const std::uint32_t x : common) {
          neighbours(x, nx);
          thin_apex = thin_apex || nx.size() <= 3;
        }
      if (shared.size() != 2 || common.size() != 2 || thin_apex || na.size() + nb.size() < 7) {
        ++stats.kept_short_edges;
        continue;
      }
      // Keep the end that lies on more spheres: it is the more exact boundary point.
      if (ball_count(vertex_balls, b) > ball_count(vertex_balls, a)) std::swap(a, b);
      bool flips = false;
      for (const std::uint32_t t : incident[b]) {
        if (dead[t] || t == shared[0] || t == shared[1]) continue;
        if (glm::dot(normal(t, b, b), normal(t, b, a)) <= 0) {
          flips = true;
          break;
        }
      }
      if (flips) {
        ++stats.kept_short_edges;
        continue;
      }
      dead[shared[0]] = dead[shared[1]] = 1;
      for (const std::uint32_t t : incident[b]) {
        if (dead[t]) continue;
        for (int k = 0; k < 3; ++k)
          if (triangles[3 * t + k] == b) triangles[3 * t + k] = a;
        incident.push_back(a, t);
      }
      incident.clear(b);
      merged_away[b] = 1;
      ++stats.merged_vertices;
    }
    // A sliver none of whose edges could collapse (a tiny patch in a cluster where four
    // spheres nearly meet, every pair of its corners joined by an arc) goes as a whole: its
    // three corners become one, kept when the result checks out locally.
    // Until a collapse succeeds the triangles are those the parallel scan saw (positions never
    // move); from then on each is looked at as it is reached, as a collapse edits those after it.
    parallel_for(hooks, tcount, kGrain, [&](std::size_t t0, std::size_t t1) {
      for (std::size_t t = t0; t < t1; ++t) maybe_sliver[t] = whole_sliver(t);
    });
    bool edited = false;
    for (std::uint32_t t = 0; t < tcount; ++t) {
      if (!(edited ? whole_sliver(t) : maybe_sliver[t])) continue;
      const double r = balls[triangle_ball[t]].r;
      if (collapse_triangle(t, triangles, positions, vertex_balls, incident, dead, merged_away,
                            std::min(1e-2 * r, merge.cap))) {
        stats.merged_vertices += 2;
        edited = true;
      }
    }
    if (stats.merged_vertices == merged_before) break;
  }

  // Compact triangles, then vertices, keeping their order.
  std::size_t w = 0;
  for (std::size_t t = 0; t < tcount; ++t) {
    if (dead[t]) continue;
    for (int k = 0; k < 3; ++k) triangles[3 * w + k] = triangles[3 * t + k];
    triangle_ball[w] = triangle_ball[t];
    ++w;
  }
  triangles.resize(3 * w);
  triangle_ball.resize(w);
  drop_unused_vertices(positions, triangles, vertex_balls);
}

}  // namespace ballmesh::detail
