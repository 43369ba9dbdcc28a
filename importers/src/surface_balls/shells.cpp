// SPDX-License-Identifier: GPL-3.0-or-later
#include "surface_balls/shells.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <utility>

namespace ballmesh::importers::surface {
namespace {

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

}  // namespace

Shells find_shells(const Mesh& mesh) {
  const std::size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
  std::vector<std::uint32_t> parent(nv);
  std::iota(parent.begin(), parent.end(), 0u);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t* v = &mesh.triangles[3 * t];
    for (int k = 1; k < 3; ++k) {
      const std::uint32_t a = find(parent, v[0]), b = find(parent, v[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  Shells out;
  out.shell_of_triangle.assign(nt, 0);
  std::vector<std::int64_t> shell_of_root(nv, -1);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t root = find(parent, mesh.triangles[3 * t]);
    if (shell_of_root[root] < 0) {
      shell_of_root[root] = std::int64_t(out.shells.size());
      out.shells.emplace_back();
    }
    const std::size_t s = std::size_t(shell_of_root[root]);
    out.shell_of_triangle[t] = std::uint32_t(s);
    out.shells[s].triangles.push_back(std::uint32_t(t));
  }
  for (Shell& shell : out.shells) {
    std::set<std::uint32_t> vertices;
    std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
    shell.lo = {HUGE_VAL, HUGE_VAL, HUGE_VAL};
    shell.hi = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (const std::uint32_t t : shell.triangles) {
      const std::uint32_t* v = &mesh.triangles[3 * std::size_t(t)];
      const double* a = &mesh.positions[3 * std::size_t(v[0])];
      const double* b = &mesh.positions[3 * std::size_t(v[1])];
      const double* c = &mesh.positions[3 * std::size_t(v[2])];
      shell.volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                       a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
      for (int k = 0; k < 3; ++k) {
        vertices.insert(v[k]);
        edges.insert(std::minmax(v[k], v[(k + 1) % 3]));
        for (int a2 = 0; a2 < 3; ++a2) {
          const double x = mesh.positions[3 * std::size_t(v[k]) + std::size_t(a2)];
          shell.lo[std::size_t(a2)] = std::min(shell.lo[std::size_t(a2)], x);
          shell.hi[std::size_t(a2)] = std::max(shell.hi[std::size_t(a2)], x);
        }
      }
    }
    shell.euler = std::int64_t(vertices.size()) - std::int64_t(edges.size()) + std::int64_t(shell.triangles.size());
  }
  return out;
}

Topology solid_topology(const Shells& shells) {
  Topology t;
  for (const Shell& s : shells.shells) {
    if (s.volume > 0) ++t.components;
    else ++t.voids;
    t.tunnels += std::uint32_t(std::max<std::int64_t>(0, s.genus()));
  }
  return t;
}

}  // namespace ballmesh::importers::surface
