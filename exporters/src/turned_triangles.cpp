// SPDX-License-Identifier: GPL-3.0-or-later
#include "turned_triangles.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

namespace ballmesh::exporters::detail {
namespace {

using Point = std::array<std::int64_t, 3>;

std::uint64_t key(const Point& g) {
  return (std::uint64_t(std::uint16_t(g[0])) << 32) | (std::uint64_t(std::uint16_t(g[1])) << 16) |
         std::uint64_t(std::uint16_t(g[2]));
}

}  // namespace

double unfold_turned_triangles(const VertexStreams& vs, double quantum, std::vector<std::int16_t>& q) {
  const std::size_t n = vs.vertex_count(), nt = vs.indices.size() / 3;
  // Copies of one mesh vertex move together: classes by source vertex.
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> copies;
  for (std::uint32_t i = 0; i < n; ++i) copies[vs.source[i]].push_back(i);
  std::vector<std::vector<std::uint32_t>> around(n);  // triangles of each stream vertex
  for (std::uint32_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) around[vs.indices[3 * t + std::size_t(k)]].push_back(t);
  auto stored = [&](std::uint32_t i) {
    return Point{q[3 * i], q[3 * i + 1], q[3 * i + 2]};
  };
  // Exact on the grid: the cross product of integer edges.
  auto stored_normal = [&](std::uint32_t t) {
    const Point a = stored(vs.indices[3 * t]), b = stored(vs.indices[3 * t + 1]), c = stored(vs.indices[3 * t + 2]);
    const Point u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    return Point{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  };
  std::vector<std::array<double, 3>> original_normal(nt);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const float* a = &vs.positions[3 * vs.indices[3 * t]];
    const float* b = &vs.positions[3 * vs.indices[3 * t + 1]];
    const float* c = &vs.positions[3 * vs.indices[3 * t + 2]];
    const double u[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    const double w[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    original_normal[t] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  }
  auto good = [&](std::uint32_t t) {
    const Point s = stored_normal(t);
    if (s[0] == 0 && s[1] == 0 && s[2] == 0) return false;
    const auto& o = original_normal[t];
    return double(s[0]) * o[0] + double(s[1]) * o[1] + double(s[2]) * o[2] > 0;
  };
  std::unordered_map<std::uint64_t, std::uint32_t> owner;  // grid point -> source vertex
  owner.reserve(2 * n);
  for (std::uint32_t i = 0; i < n; ++i) owner.emplace(key(stored(i)), vs.source[i]);

  double worst = 0;
  for (int pass = 0; pass < 4; ++pass) {
    bool changed = false;
    for (std::uint32_t t = 0; t < nt; ++t) {
      if (good(t) || stored_normal(t) == Point{0, 0, 0}) continue;  // flat ones are the collapse's
      for (int k = 0; k < 3 && !good(t); ++k) {
        const std::uint32_t i = vs.indices[3 * t + std::size_t(k)];
        const std::vector<std::uint32_t>& group = copies[vs.source[i]];
        std::vector<std::uint32_t> fan;
        for (const std::uint32_t c : group) fan.insert(fan.end(), around[c].begin(), around[c].end());
        const Point was = stored(i);
        double p[3];
        std::int64_t base[3];
        for (int a = 0; a < 3; ++a) {
          p[a] = double(vs.positions[3 * i + std::size_t(a)]) / quantum;
          base[a] = std::int64_t(std::floor(p[a]));
        }
        // The cell's other corners, nearest first.
        std::vector<std::pair<double, Point>> corners;
        for (int c = 0; c < 8; ++c) {
          const Point g{base[0] + (c & 1), base[1] + ((c >> 1) & 1), base[2] + ((c >> 2) & 1)};
          if (g == was || std::abs(g[0]) > 32767 || std::abs(g[1]) > 32767 || std::abs(g[2]) > 32767) continue;
          corners.push_back({std::hypot(g[0] - p[0], g[1] - p[1], g[2] - p[2]), g});
        }
        std::sort(corners.begin(), corners.end());
        for (const auto& [d, g] : corners) {
          if (const auto it = owner.find(key(g)); it != owner.end() && it->second != vs.source[i]) continue;
          for (const std::uint32_t c : group)
            for (int a = 0; a < 3; ++a) q[3 * c + std::size_t(a)] = std::int16_t(g[std::size_t(a)]);
          if (std::all_of(fan.begin(), fan.end(), good)) {
            owner.erase(key(was));
            owner.emplace(key(g), vs.source[i]);
            worst = std::max(worst, d * quantum);
            changed = true;
            break;
          }
          for (const std::uint32_t c : group)
            for (int a = 0; a < 3; ++a) q[3 * c + std::size_t(a)] = std::int16_t(was[std::size_t(a)]);
        }
      }
    }
    if (!changed) break;
  }
  return worst;
}

}  // namespace ballmesh::exporters::detail
