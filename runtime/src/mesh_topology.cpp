// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/mesh_topology.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "detail/union_find.h"

namespace ballmesh {
namespace {

using detail::UnionFind;

// Volume of the tetrahedron (o, a, b, c), measured from a local origin o so that meshes far
// from the coordinate origin do not lose the volume to cancellation.
double tet_volume(const double* o, const double* pa, const double* pb, const double* pc) {
  const double a[3] = {pa[0] - o[0], pa[1] - o[1], pa[2] - o[2]};
  const double b[3] = {pb[0] - o[0], pb[1] - o[1], pb[2] - o[2]};
  const double c[3] = {pc[0] - o[0], pc[1] - o[1], pc[2] - o[2]};
  return (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
          a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
}

// The centre of the vertices' bounding box.
void local_origin(const Mesh& mesh, double o[3]) {
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], mesh.positions[3 * v + k]);
      hi[k] = std::max(hi[k], mesh.positions[3 * v + k]);
    }
  for (int k = 0; k < 3; ++k) o[k] = mesh.vertex_count() ? 0.5 * (lo[k] + hi[k]) : 0.0;
}

}  // namespace

double mesh_signed_volume(const Mesh& mesh) noexcept {
  double v = 0, o[3];
  local_origin(mesh, o);
  const std::size_t nv = mesh.vertex_count();
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::uint32_t* f = &mesh.triangles[3 * t];
    if (f[0] >= nv || f[1] >= nv || f[2] >= nv) continue;
    v += tet_volume(o, &mesh.positions[3 * f[0]], &mesh.positions[3 * f[1]], &mesh.positions[3 * f[2]]);
  }
  return v;
}

MeshTopologyReport analyze_mesh_topology(const Mesh& mesh) noexcept {
  MeshTopologyReport r;
  try {
    const std::size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
    r.vertices = nv;
    r.triangles = nt;
    // Directed edges (from, to, triangle), sorted by undirected key.
    struct HalfEdge {
      std::uint32_t lo, hi, tri;
      bool forward;  // from lo to hi
    };
    std::vector<HalfEdge> edges;
    edges.reserve(3 * nt);
    std::vector<std::uint8_t> used(nv, 0);
    std::vector<std::uint8_t> good(nt, 1);
    for (std::uint32_t t = 0; t < nt; ++t) {
      const std::uint32_t* f = &mesh.triangles[3 * t];
      if (f[0] >= nv || f[1] >= nv || f[2] >= nv || f[0] == f[1] || f[1] == f[2] ||
          f[0] == f[2]) {
        ++r.degenerate_triangles;
        good[t] = 0;
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = f[k], b = f[(k + 1) % 3];
        used[a] = 1;
        edges.push_back({std::min(a, b), std::max(a, b), t, a < b});
      }
    }
    std::sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
      return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.tri < y.tri;
    });
    UnionFind shells(nt);
    std::uint64_t undirected = 0;
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i;
      while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
      ++undirected;
      const HalfEdge* group = edges.data() + i;
      const std::size_t count = j - i;
      if (count == 1) ++r.boundary_edges;
      else if (count > 2) ++r.nonmanifold_edges;
      else if (group[0].forward == group[1].forward) ++r.misoriented_edges;
      for (std::size_t k = 1; k < count; ++k) shells.unite(group[0].tri, group[k].tri);
      i = j;
    }
    std::uint64_t used_vertices = 0;
    for (std::size_t v = 0; v < nv; ++v) used_vertices += used[v];
    r.unused_vertices = nv - used_vertices;
    r.euler_characteristic = std::int64_t(used_vertices) - std::int64_t(undirected) +
                             std::int64_t(nt - r.degenerate_triangles);

    // Vertex manifoldness: the triangles around a vertex form one fan (connected through
    // edges at that vertex).
    std::vector<std::vector<std::uint32_t>> around(nv);
    for (std::uint32_t t = 0; t < nt; ++t)
      if (good[t])
        for (int k = 0; k < 3; ++k) around[mesh.triangles[3 * t + k]].push_back(t);
    for (std::size_t v = 0; v < nv; ++v) {
      const auto& tris = around[v];
      if (tris.size() < 2) continue;
      // Link edges: in each triangle the two other vertices; the fan is one piece iff the
      // link graph over those vertices is connected.
      std::vector<std::uint32_t> verts;
      for (const std::uint32_t t : tris)
        for (int k = 0; k < 3; ++k)
          if (mesh.triangles[3 * t + k] != v) verts.push_back(mesh.triangles[3 * t + k]);
      std::sort(verts.begin(), verts.end());
      verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
      UnionFind link(verts.size());
      auto idx = [&](std::uint32_t x) {
        return std::uint32_t(std::lower_bound(verts.begin(), verts.end(), x) - verts.begin());
      };
      for (const std::uint32_t t : tris) {
        std::uint32_t o[2];
        int m = 0;
        for (int k = 0; k < 3; ++k)
          if (mesh.triangles[3 * t + k] != v) o[m++] = mesh.triangles[3 * t + k];
        link.unite(idx(o[0]), idx(o[1]));
      }
      std::uint32_t pieces = 0;
      for (std::uint32_t k = 0; k < verts.size(); ++k) pieces += link.find(k) == k;
      if (pieces != 1) ++r.nonmanifold_vertices;
    }

    // Shells: components, their volumes and Euler characteristics.
    std::vector<std::uint32_t> shell_of(nt, 0xFFFFFFFFu);
    std::vector<std::uint32_t> root_to_shell(nt, 0xFFFFFFFFu);
    for (std::uint32_t t = 0; t < nt; ++t) {
      if (!good[t]) continue;
      const std::uint32_t root = shells.find(t);
      if (root_to_shell[root] == 0xFFFFFFFFu) root_to_shell[root] = r.shells++;
      shell_of[t] = root_to_shell[root];
    }
    r.shell_volumes.assign(r.shells, 0.0);
    // Each shell's volume from one of its own vertices: a tiny shell far from the others
    // (a void of 1e-4 of a radius) keeps its sign, which cancellation from a common origin
    // would lose.
    std::vector<const double*> shell_origin(r.shells, nullptr);
    r.shell_euler.assign(r.shells, 0);
    std::vector<std::uint32_t> vertex_shell(nv, 0xFFFFFFFFu);
    for (std::uint32_t t = 0; t < nt; ++t) {
      if (!good[t]) continue;
      const std::uint32_t* f = &mesh.triangles[3 * t];
      const double*& o = shell_origin[shell_of[t]];
      if (!o) o = &mesh.positions[3 * f[0]];
      r.shell_volumes[shell_of[t]] += tet_volume(o, &mesh.positions[3 * f[0]],
                                                 &mesh.positions[3 * f[1]],
                                                 &mesh.positions[3 * f[2]]);
      r.shell_euler[shell_of[t]] += 1;  // faces
      for (int k = 0; k < 3; ++k) vertex_shell[f[k]] = shell_of[t];
    }
    for (std::size_t v = 0; v < nv; ++v)
      if (vertex_shell[v] != 0xFFFFFFFFu) r.shell_euler[vertex_shell[v]] += 1;
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i;
      while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
      r.shell_euler[shell_of[edges[i].tri]] -= 1;
      i = j;
    }
    if (r.closed_manifold()) {
      std::int64_t genus = 0;
      for (const std::int64_t chi : r.shell_euler) genus += (2 - chi) / 2;
      r.total_genus = std::uint32_t(std::max<std::int64_t>(0, genus));
    }
    r.triangle_shell = std::move(shell_of);
  } catch (...) {
    // Out of memory: the report stays partial; callers see nonzero counts or zero shells.
  }
  return r;
}

}  // namespace ballmesh
