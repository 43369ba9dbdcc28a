// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/mesh_cleanup.h"

#include <algorithm>
#include <tuple>

#include <glm/geometric.hpp>

namespace ballmesh::detail {
namespace {

int ball_count(const std::vector<std::uint32_t>& vertex_balls, std::uint32_t v) {
  int k = 0;
  for (int j = 0; j < 3; ++j) k += vertex_balls[3 * v + j] != kNone;
  return k;
}

}  // namespace

std::uint32_t collapse_short_arcs(DualComplex& complex, const std::vector<Ball>& balls,
                                  double relative_distance) {
  const std::size_t nv = complex.vertices.size();
  std::vector<std::uint32_t> parent(nv);
  for (std::uint32_t v = 0; v < nv; ++v) parent[v] = v;
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto is_short = [&](const CircleArc& a) {
    const Vec3 d = complex.vertices[std::size_t(a.start)].p - complex.vertices[std::size_t(a.end)].p;
    const double min_distance = relative_distance * std::min(balls[a.i].r, balls[a.j].r);
    return glm::dot(d, d) < min_distance * min_distance;
  };
  // A piece of the boundary whose arcs are all short (a void or a bubble smaller than the
  // merge distance) would collapse to a point and vanish, and the union's topology with it:
  // keep such pieces whole. `web` joins the boundary vertices along every arc.
  std::vector<std::uint32_t> web(nv);
  for (std::uint32_t v = 0; v < nv; ++v) web[v] = v;
  auto find_web = [&](std::uint32_t x) {
    while (web[x] != x) x = web[x] = web[web[x]];
    return x;
  };
  for (const CircleArc& a : complex.arcs) {
    if (a.start < 0) continue;
    const std::uint32_t x = find_web(std::uint32_t(a.start)), y = find_web(std::uint32_t(a.end));
    if (x != y) web[std::max(x, y)] = std::min(x, y);
  }
  std::vector<std::uint8_t> has_long_arc(nv, 0);
  for (const CircleArc& a : complex.arcs)
    if (a.start >= 0 && (a.wraps || !is_short(a))) has_long_arc[find_web(std::uint32_t(a.start))] = 1;

  std::uint32_t merged = 0;
  for (const CircleArc& a : complex.arcs) {
    if (a.start < 0 || a.wraps || !is_short(a)) continue;
    if (!has_long_arc[find_web(std::uint32_t(a.start))]) continue;
    std::uint32_t x = find(std::uint32_t(a.start)), y = find(std::uint32_t(a.end));
    if (x == y) continue;
    if (y < x) std::swap(x, y);
    parent[y] = x;  // the lower index survives: deterministic
    ++merged;
  }
  if (merged == 0) return 0;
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
                   double relative_edge, CleanupStats& stats) {
  stats = CleanupStats{};
  const std::size_t tcount = triangles.size() / 3;
  std::vector<std::vector<std::uint32_t>> incident(positions.size());
  for (std::uint32_t t = 0; t < tcount; ++t)
    for (int k = 0; k < 3; ++k) incident[triangles[3 * t + k]].push_back(t);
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
  };
  std::vector<Candidate> candidates;
  std::vector<std::uint32_t> na, nb, common, shared;
  // Collapses can leave new short edges or needles behind: a few rounds settle them.
  for (int round = 0; round < 4; ++round) {
    // Candidates: edges shorter than relative_edge·r, and the shortest edge of a needle
    // (area below kNeedleArea·r²) when that edge is below kNeedleEdge·r.
    constexpr double kNeedleArea = 1e-10, kNeedleEdge = 1e-4;
    candidates.clear();
    for (std::size_t t = 0; t < tcount; ++t) {
      if (dead[t]) continue;
      const double r = balls[triangle_ball[t]].r;
      const double min2 = relative_edge * relative_edge * r * r;
      const std::uint32_t* f = &triangles[3 * t];
      double l2[3];
      for (int k = 0; k < 3; ++k) {
        const Vec3 d = positions[f[k]] - positions[f[(k + 1) % 3]];
        l2[k] = glm::dot(d, d);
        if (l2[k] < min2) candidates.push_back({l2[k], std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3])});
      }
      const double area = 0.5 * glm::length(glm::cross(positions[f[1]] - positions[f[0]],
                                                        positions[f[2]] - positions[f[0]]));
      const int k = int(std::min_element(l2, l2 + 3) - l2);
      if (area < kNeedleArea * r * r && l2[k] >= min2 && l2[k] < kNeedleEdge * kNeedleEdge * r * r)
        candidates.push_back({l2[k], std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3])});
    }
    if (candidates.empty()) break;
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
      return std::tie(x.length2, x.a, x.b) < std::tie(y.length2, y.a, y.b);
    });
    const std::uint32_t merged_before = stats.merged_vertices;
    stats.kept_short_edges = 0;
    for (const Candidate& c : candidates) {
      std::uint32_t a = c.a, b = c.b;
      if (merged_away[a] || merged_away[b]) continue;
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
      // vertices are the only common neighbours; and neither end's fan is a lone
      // tetrahedron.
      if (shared.size() != 2 || common.size() != 2 || na.size() <= 3 || nb.size() <= 3) {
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
        incident[a].push_back(t);
      }
      incident[b].clear();
      merged_away[b] = 1;
      ++stats.merged_vertices;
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

}  // namespace ballmesh::detail
