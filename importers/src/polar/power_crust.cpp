// SPDX-License-Identifier: GPL-3.0-or-later
// Inside/outside labels for the poles of a point set without normals: the labelling of
// Amenta, Choi and Kolluri, "The power crust" (2001), §4.2, over all Delaunay cells.
#include <algorithm>
#include <cmath>
#include <queue>
#include <utility>

#include "polar/delaunay_poles.h"

namespace ballmesh::importers::polar {
namespace {

// The cosine of the angle between the two spheres' outward normals where they meet: 1 for
// concentric balls, -1 for externally tangent ones. Deep intersections (near 1) mean the two
// balls are on the same side of the surface.
double meeting_cosine(const PoleCell& a, const PoleCell& b) {
  const std::array<double, 3> d{a.center[0] - b.center[0], a.center[1] - b.center[1], a.center[2] - b.center[2]};
  const double c = (a.radius * a.radius + b.radius * b.radius - dot(d, d)) / (2 * a.radius * b.radius);
  return std::clamp(c, -1.0, 1.0);
}

struct Opposite {
  std::int32_t a, b;
  double weight;  // -cos of the angle at the sample between its two poles
};

}  // namespace

std::vector<bool> power_crust_inside(const std::vector<double>& points, const DelaunayPoles& poles) {
  const std::size_t m = poles.cells.size();
  std::vector<double> in(m, 0), out(m, 0), priority(m, 0);
  std::vector<bool> labelled(m, false), inside(m, false);

  // A sample's poles lie on opposite sides of the surface, the more surely the more nearly
  // opposite they are seen from the sample. A pole at infinity is outside.
  std::vector<Opposite> opposite;
  for (std::size_t s = 0; s < poles.samples.size(); ++s) {
    const SamplePoles& p = poles.samples[s];
    if (p.minus < 0) continue;
    const PoleCell& minus = poles.cells[std::size_t(p.minus)];
    const std::array<double, 3> to_minus{minus.center[0] - points[3 * s], minus.center[1] - points[3 * s + 1],
                                         minus.center[2] - points[3 * s + 2]};
    const double l = std::sqrt(dot(to_minus, to_minus) * dot(p.plus_direction, p.plus_direction));
    if (!(l > 0)) continue;
    const double w = -dot(to_minus, p.plus_direction) / l;
    if (p.plus == kAtInfinity) in[std::size_t(p.minus)] = std::max(in[std::size_t(p.minus)], w);
    else opposite.push_back({p.plus, p.minus, w});
  }
  std::vector<std::vector<std::pair<std::int32_t, double>>> opposite_of(m);
  for (const Opposite& o : opposite) {
    opposite_of[std::size_t(o.a)].emplace_back(o.b, o.weight);
    opposite_of[std::size_t(o.b)].emplace_back(o.a, o.weight);
  }
  // A circumsphere reaching beyond a hull facet meets the outside half-space deeply.
  for (std::size_t c = 0; c < m; ++c)
    for (int k = 0; k < 4; ++k)
      if (poles.cells[c].neighbour[std::size_t(k)] == kAtInfinity) out[c] = std::max(out[c], poles.cells[c].hull_depth[std::size_t(k)]);

  // The most confident decision first; a pole with evidence both ways waits (priority < 0).
  using Entry = std::pair<double, std::int32_t>;  // (priority, -index): ties go to the lower index
  std::priority_queue<Entry> queue;
  auto update = [&](std::size_t c) {
    priority[c] = in[c] > 0 && out[c] > 0 ? std::fabs(in[c] - out[c]) - 1 : std::max(in[c], out[c]);
    if (in[c] > 0 || out[c] > 0) queue.emplace(priority[c], -std::int32_t(c));
  };
  for (std::size_t c = 0; c < m; ++c)
    if (poles.cells[c].usable) update(c);
  while (!queue.empty()) {
    const auto [pri, neg] = queue.top();
    queue.pop();
    const std::size_t c = std::size_t(-neg);
    if (labelled[c] || pri != priority[c]) continue;  // decided already, or a stale entry
    labelled[c] = true;
    inside[c] = in[c] > out[c];
    const PoleCell& cell = poles.cells[c];
    for (const std::int32_t nb : cell.neighbour) {
      if (nb < 0 || labelled[std::size_t(nb)] || !poles.cells[std::size_t(nb)].usable) continue;
      const double w = meeting_cosine(cell, poles.cells[std::size_t(nb)]);
      if (w <= 0) continue;
      double& conf = inside[c] ? in[std::size_t(nb)] : out[std::size_t(nb)];
      if (w > conf) {
        conf = w;
        update(std::size_t(nb));
      }
    }
    for (const auto& [q, w] : opposite_of[c]) {
      if (labelled[std::size_t(q)] || w <= 0) continue;
      double& conf = inside[c] ? out[std::size_t(q)] : in[std::size_t(q)];
      if (w > conf) {
        conf = w;
        update(std::size_t(q));
      }
    }
  }
  // Cells no evidence reached stay outside.
  return inside;
}

}  // namespace ballmesh::importers::polar
