// SPDX-License-Identifier: GPL-3.0-or-later
#include "surface_balls/local_genus.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "detail/union_find.h"

namespace ballmesh::importers::surface {
namespace {

using CellKey = std::array<std::int64_t, 3>;

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) { return (std::uint64_t(a) << 32) | b; }

// One shell's triangles with the triangle across each directed edge.
struct ShellEdges {
  const Mesh& mesh;
  const std::vector<std::uint32_t>& triangles;
  std::unordered_map<std::uint64_t, std::uint32_t> local_of_edge;  // a -> b: the local triangle holding it

  ShellEdges(const Mesh& m, const std::vector<std::uint32_t>& t) : mesh(m), triangles(t) {
    local_of_edge.reserve(3 * t.size());
    for (std::uint32_t l = 0; l < t.size(); ++l)
      for (int k = 0; k < 3; ++k) local_of_edge.emplace(edge_key(corner(l, k), corner(l, k + 1)), l);
  }
  std::uint32_t corner(std::uint32_t local, int k) const {
    return mesh.triangles[3 * std::size_t(triangles[local]) + std::size_t(k % 3)];
  }
  // The local triangle across edge k of `local` (its edge b -> a), or -1.
  std::int64_t across(std::uint32_t local, int k) const {
    const auto it = local_of_edge.find(edge_key(corner(local, k + 1), corner(local, k)));
    return it == local_of_edge.end() ? -1 : std::int64_t(it->second);
  }
};

struct CellPatch {
  std::int64_t genus = 0;
  std::array<double, 3> lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  std::vector<std::uint32_t> vertices;
};

// The genus of every cube's patch: per edge-connected piece, V (once per fan) - E + F and its
// boundary loops.
std::map<CellKey, CellPatch> cell_patches(const ShellEdges& shell, double cell, const std::array<double, 3>& origin) {
  const Mesh& mesh = shell.mesh;
  const std::uint32_t n = std::uint32_t(shell.triangles.size());
  std::vector<CellKey> key(n);
  for (std::uint32_t l = 0; l < n; ++l)
    for (int a = 0; a < 3; ++a) {
      double c = 0;
      for (int k = 0; k < 3; ++k) c += mesh.positions[3 * std::size_t(shell.corner(l, k)) + std::size_t(a)];
      key[l][std::size_t(a)] = std::int64_t(std::floor((c / 3 - origin[std::size_t(a)]) / cell));
    }
  detail::UnionFind pieces_of(n);
  std::vector<std::array<std::int64_t, 3>> across(n);
  for (std::uint32_t l = 0; l < n; ++l)
    for (int k = 0; k < 3; ++k) {
      std::int64_t t = shell.across(l, k);
      if (t >= 0 && key[std::size_t(t)] != key[l]) t = -1;  // the twin is in another cube: a boundary edge here
      across[l][std::size_t(k)] = t;
      if (t >= 0) pieces_of.unite(l, std::uint32_t(t));
    }
  // Per piece: faces, boundary half-edges, and per vertex its boundary half-edges going out.
  struct Piece {
    std::int64_t faces = 0, boundary = 0, loops = 0;
    std::map<std::uint32_t, std::int64_t> out;  // vertex -> boundary half-edges starting there
  };
  std::map<std::uint32_t, Piece> pieces;
  // Per half-edge (4 * local triangle + k): not on the boundary, on it and not walked, walked.
  enum : std::uint8_t { kInside, kBoundary, kWalked };
  std::vector<std::uint8_t> half_edge(4 * std::size_t(n), kInside);
  for (std::uint32_t l = 0; l < n; ++l) {
    Piece& p = pieces[pieces_of.find(l)];
    ++p.faces;
    for (int k = 0; k < 3; ++k) {
      p.out[shell.corner(l, k)];  // every vertex of the piece is listed
      if (across[l][std::size_t(k)] >= 0) continue;
      ++p.boundary;
      ++p.out[shell.corner(l, k)];
      half_edge[4 * std::size_t(l) + std::size_t(k)] = kBoundary;
    }
  }
  // Boundary loops: from a boundary half-edge u -> v, turn around v inside the piece to the
  // next boundary half-edge leaving v.
  for (std::size_t id = 0; id < half_edge.size(); ++id) {
    if (half_edge[id] != kBoundary) continue;
    ++pieces[pieces_of.find(std::uint32_t(id >> 2))].loops;
    std::uint32_t t = std::uint32_t(id >> 2);
    int k = int(id & 3);
    for (std::size_t steps = 0; steps <= 3 * std::size_t(n); ++steps) {
      half_edge[4 * std::size_t(t) + std::size_t(k)] = kWalked;
      const std::uint32_t v = shell.corner(t, k + 1);
      int j = (k + 1) % 3;  // the edge of t leaving v
      std::size_t turns = 0;
      while (across[t][std::size_t(j)] >= 0 && turns++ <= std::size_t(n)) {
        t = std::uint32_t(across[t][std::size_t(j)]);
        j = 0;
        while (j < 3 && shell.corner(t, j) != v) ++j;
        if (j == 3) break;  // not a manifold fan: give up on this loop
      }
      if (j == 3) break;
      k = j;
      if (half_edge[4 * std::size_t(t) + std::size_t(k)] != kBoundary) break;
    }
  }
  std::map<CellKey, CellPatch> out;
  for (const auto& [root, p] : pieces) {
    std::int64_t vertices = 0;
    for (const auto& [v, o] : p.out) vertices += std::max<std::int64_t>(1, o);
    const std::int64_t edges = (3 * p.faces + p.boundary) / 2;
    const std::int64_t euler = vertices - edges + p.faces;
    CellPatch& c = out[key[root]];
    c.genus += (2 - euler - p.loops) / 2;
    for (const auto& [v, o] : p.out) {
      c.vertices.push_back(v);
      for (int a = 0; a < 3; ++a) {
        const double x = mesh.positions[3 * std::size_t(v) + std::size_t(a)];
        c.lo[std::size_t(a)] = std::min(c.lo[std::size_t(a)], x);
        c.hi[std::size_t(a)] = std::max(c.hi[std::size_t(a)], x);
      }
    }
  }
  return out;
}

}  // namespace

std::vector<GenusCell> genus_differences(const Mesh& mine_mesh, const std::vector<std::uint32_t>& mine,
                                         const Mesh& other_mesh, const std::vector<std::uint32_t>& other, double cell) {
  std::vector<GenusCell> out;
  if (!(cell > 0) || mine.empty()) return out;
  const ShellEdges a(mine_mesh, mine), b(other_mesh, other);
  std::vector<std::array<double, 3>> centres;
  for (int shift = 0; shift < 8; ++shift) {
    const std::array<double, 3> origin{(shift & 1) * cell / 2, ((shift >> 1) & 1) * cell / 2, ((shift >> 2) & 1) * cell / 2};
    const std::map<CellKey, CellPatch> pa = cell_patches(a, cell, origin), pb = cell_patches(b, cell, origin);
    for (const auto& [key, patch] : pa) {
      const auto it = pb.find(key);
      const std::int64_t g = it == pb.end() ? 0 : it->second.genus;
      if (patch.genus == g) continue;
      const std::array<double, 3> c{(patch.lo[0] + patch.hi[0]) / 2, (patch.lo[1] + patch.hi[1]) / 2, (patch.lo[2] + patch.hi[2]) / 2};
      bool known = false;
      for (const auto& q : centres)
        known = known || std::max({std::fabs(q[0] - c[0]), std::fabs(q[1] - c[1]), std::fabs(q[2] - c[2])}) < cell / 2;
      if (known) continue;
      centres.push_back(c);
      GenusCell d;
      d.genus = patch.genus;
      d.other_genus = g;
      d.lo = patch.lo;
      d.hi = patch.hi;
      for (const std::uint32_t v : patch.vertices)
        d.vertices.insert(d.vertices.end(), &mine_mesh.positions[3 * std::size_t(v)], &mine_mesh.positions[3 * std::size_t(v)] + 3);
      out.push_back(std::move(d));
    }
  }
  return out;
}

}  // namespace ballmesh::importers::surface
