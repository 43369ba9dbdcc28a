// SPDX-License-Identifier: GPL-3.0-or-later
// The poles of surface samples from their Delaunay triangulation (CGAL), in plain arrays.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace ballmesh::importers::polar {

inline double dot(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

constexpr std::int32_t kAtInfinity = -1;  // a pole of an unbounded Voronoi cell
constexpr std::int32_t kNoPole = -2;

// A finite Delaunay cell: a Voronoi vertex, and the circumball centred there.
struct PoleCell {
  std::array<double, 3> center{};
  double radius = 0;
  bool usable = false;  // false for a flat cell: no finite circumcentre
  // Across the facet opposite corner k: the neighbouring finite cell's index, or kAtInfinity
  // on the convex hull. For hull facets, `hull_depth[k]` is how far the centre lies beyond the
  // facet's plane, over the radius: the cosine of the angle at which the circumsphere meets
  // the half-space outside (the power crust's confidence that the ball is outside).
  std::array<std::int32_t, 4> neighbour{};
  std::array<double, 4> hull_depth{};
};

struct SamplePoles {
  std::int32_t plus = kNoPole;  // the farthest Voronoi vertex, or kAtInfinity
  std::array<double, 3> plus_direction{};  // from the sample towards `plus`
  std::int32_t minus = kNoPole;  // the farthest on the other side of the sample
};

struct DelaunayPoles {
  std::vector<PoleCell> cells;       // in a canonical order (by their sorted corner samples)
  std::vector<SamplePoles> samples;  // one per sample point
};

// `points`: distinct points, 3 doubles each. Returns false when they span no volume (fewer
// than 4 points, or all coplanar). Throws std::bad_alloc.
bool compute_poles(const std::vector<double>& points, DelaunayPoles& out);

// The power crust's labelling of every cell as inside (true) or outside, from poles at
// infinity outwards: a sample's two poles get opposite labels, cells whose circumspheres meet
// deeply get the same one, the most confident decision first.
std::vector<bool> power_crust_inside(const std::vector<double>& points, const DelaunayPoles& poles);

}  // namespace ballmesh::importers::polar
