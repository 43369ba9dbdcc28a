// SPDX-License-Identifier: GPL-3.0-or-later
#include "stored_mesh_check.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <ballmesh/mesh.h>
#include <ballmesh/mesh_topology.h>

namespace ballmesh::exporters::detail {
namespace {

template <typename T>
std::array<T, 3> point(const std::vector<T>& xyz, std::size_t v) {
  return {xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]};
}

// Distinct points among xyz.
template <typename T>
std::size_t distinct_points(const std::vector<T>& xyz) {
  std::vector<std::array<T, 3>> p(xyz.size() / 3);
  for (std::size_t v = 0; v < p.size(); ++v) p[v] = point(xyz, v);
  std::sort(p.begin(), p.end());
  return std::size_t(std::unique(p.begin(), p.end()) - p.begin());
}

std::size_t flat_triangles(const std::vector<double>& xyz, const std::vector<std::uint32_t>& indices) {
  std::size_t flat = 0;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const auto a = point(xyz, indices[t]), b = point(xyz, indices[t + 1]), c = point(xyz, indices[t + 2]);
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    flat += n[0] == 0 && n[1] == 0 && n[2] == 0;
  }
  return flat;
}

// Triangles whose stored normal points against the original one: rounding moved a corner
// across the opposite edge, and the surface folds there.
std::size_t flipped_triangles(const std::vector<float>& original, const std::vector<double>& stored,
                              const std::vector<std::uint32_t>& indices) {
  auto normal = [](const auto& xyz, const std::uint32_t* f, double n[3]) {
    const double a[3] = {double(xyz[3 * f[0]]), double(xyz[3 * f[0] + 1]), double(xyz[3 * f[0] + 2])};
    const double u[3] = {double(xyz[3 * f[1]]) - a[0], double(xyz[3 * f[1] + 1]) - a[1], double(xyz[3 * f[1] + 2]) - a[2]};
    const double w[3] = {double(xyz[3 * f[2]]) - a[0], double(xyz[3 * f[2] + 1]) - a[1], double(xyz[3 * f[2] + 2]) - a[2]};
    n[0] = u[1] * w[2] - u[2] * w[1];
    n[1] = u[2] * w[0] - u[0] * w[2];
    n[2] = u[0] * w[1] - u[1] * w[0];
  };
  std::size_t flipped = 0;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    double a[3], b[3];
    normal(original, &indices[t], a);
    normal(stored, &indices[t], b);
    flipped += a[0] * b[0] + a[1] * b[1] + a[2] * b[2] < 0;
  }
  return flipped;
}

}  // namespace

std::string StoredMeshCheck::describe() const {
  std::string s;
  if (merged_vertices) s += std::to_string(merged_vertices) + " vertices merge";
  if (flat_triangles) s += (s.empty() ? "" : ", ") + std::to_string(flat_triangles) + " triangles are flat";
  if (flipped_triangles) s += (s.empty() ? "" : ", ") + std::to_string(flipped_triangles) + " triangles turn over";
  return s;
}

StoredMeshCheck check_stored_positions(const std::vector<float>& original, const std::vector<double>& stored,
                                       const std::vector<std::uint32_t>& indices) {
  StoredMeshCheck r;
  // Mesh vertices: classes of equal original positions; each must keep a stored point of
  // its own (copies of one vertex store the same point, as they round alike).
  const std::size_t n = original.size() / 3;
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return point(original, a) < point(original, b) || (point(original, a) == point(original, b) && a < b);
  });
  std::vector<std::array<double, 3>> per_vertex;
  for (std::size_t k = 0; k < n; ++k)
    if (k == 0 || point(original, order[k]) != point(original, order[k - 1]))
      per_vertex.push_back(point(stored, order[k]));
  const std::size_t vertices = per_vertex.size();
  std::sort(per_vertex.begin(), per_vertex.end());
  r.merged_vertices = vertices - std::size_t(std::unique(per_vertex.begin(), per_vertex.end()) - per_vertex.begin());
  r.flat_triangles = flat_triangles(stored, indices);
  r.flipped_triangles = flipped_triangles(original, stored, indices);
  return r;
}

bool drop_collapsed_triangles(const std::vector<float>& original, const std::vector<double>& stored,
                              std::vector<std::uint32_t>& indices,
                              std::uint32_t shells, std::uint32_t genus) {
  // Weld the stream vertices by stored point.
  const std::size_t n = stored.size() / 3;
  std::vector<std::uint32_t> order(n), weld(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return point(stored, a) < point(stored, b) || (point(stored, a) == point(stored, b) && a < b);
  });
  Mesh welded;
  for (std::size_t k = 0; k < n; ++k) {
    if (k == 0 || point(stored, order[k]) != point(stored, order[k - 1])) {
      const auto p = point(stored, order[k]);
      welded.positions.insert(welded.positions.end(), p.begin(), p.end());
    }
    weld[order[k]] = std::uint32_t(welded.positions.size() / 3 - 1);
  }
  std::vector<std::uint32_t> kept;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const std::uint32_t a = weld[indices[t]], b = weld[indices[t + 1]], c = weld[indices[t + 2]];
    if (a == b || b == c || a == c) continue;  // two corners on one point: collapsed
    kept.insert(kept.end(), {indices[t], indices[t + 1], indices[t + 2]});
    welded.triangles.insert(welded.triangles.end(), {a, b, c});
  }
  if (flat_triangles(stored, kept) != 0 || flipped_triangles(original, stored, kept) != 0) return false;
  const MeshTopologyReport topo = analyze_mesh_topology(welded);
  if (!topo.closed_manifold() || topo.shells != shells || topo.total_genus != genus) return false;
  indices.swap(kept);
  return true;
}

StoredMeshCheck check_decoded_mesh(const std::vector<float>& original, const std::vector<double>& decoded,
                                   const std::vector<std::uint32_t>& decoded_indices, double bound) {
  StoredMeshCheck r;
  const std::size_t before = distinct_points(original), after = distinct_points(decoded);
  r.merged_vertices = before > after ? before - after : 0;
  r.flat_triangles = flat_triangles(decoded, decoded_indices);
  if (!r.ok()) return r;
  // Each decoded point to the original position it stores (the nearest, within the bound;
  // with no merge there is one), then each decoded triangle's normal against its original's.
  const double cell = std::max(2 * bound, 1e-300);
  auto key = [&](double x, double y, double z) {
    return std::array<long long, 3>{(long long)std::floor(x / cell), (long long)std::floor(y / cell),
                                    (long long)std::floor(z / cell)};
  };
  std::map<std::array<long long, 3>, std::vector<std::uint32_t>> grid;
  for (std::uint32_t v = 0; v < original.size() / 3; ++v)
    grid[key(original[3 * v], original[3 * v + 1], original[3 * v + 2])].push_back(v);
  std::vector<std::uint32_t> source(decoded.size() / 3, ~0u);
  for (std::size_t p = 0; p < source.size(); ++p) {
    const auto k = key(decoded[3 * p], decoded[3 * p + 1], decoded[3 * p + 2]);
    double best = HUGE_VAL;
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == grid.end()) continue;
          for (const std::uint32_t v : it->second) {
            const double d = std::hypot(decoded[3 * p] - original[3 * v], decoded[3 * p + 1] - original[3 * v + 1],
                                        decoded[3 * p + 2] - original[3 * v + 2]);
            if (d < best) {
              best = d;
              source[p] = v;
            }
          }
        }
  }
  std::vector<float> mapped;  // the decoded triangles over the original positions
  mapped.reserve(decoded.size());
  for (std::size_t p = 0; p < source.size(); ++p) {
    if (source[p] == ~0u) {
      ++r.flipped_triangles;  // a point that stores no mesh vertex: no triangle of it can be trusted
      return r;
    }
    mapped.insert(mapped.end(), &original[3 * source[p]], &original[3 * source[p]] + 3);
  }
  r.flipped_triangles = flipped_triangles(mapped, decoded, decoded_indices);
  return r;
}

}  // namespace ballmesh::exporters::detail
