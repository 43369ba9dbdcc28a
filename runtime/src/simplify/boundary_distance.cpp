// SPDX-License-Identifier: GPL-3.0-or-later
#include "simplify/boundary_distance.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace ballmesh::detail {
namespace {

constexpr int kMaxDepth = 6;

// The distance from p to the union's boundary when it is at most `enough`, else a value above
// `enough`, over the balls in `near` (those that may come within `enough` of p): exact outside
// the union; inside, the exit along `normal` when shorter, else the exact distance as BallGrid
// finds it from that exit (its nearer exposed sphere, circle and vertex points).
double distance_above(const BallGrid& grid, const std::vector<std::uint32_t>& near, const Vec3& p,
                      const Vec3& normal, double enough, std::vector<std::pair<double, double>>& spans) {
  const std::vector<Ball>& balls = grid.balls();
  double sd = HUGE_VAL;
  spans.clear();
  for (const std::uint32_t i : near) {
    const Vec3 oc = p - balls[i].c;
    const double oo = glm::dot(oc, oc), r = balls[i].r;
    if (oo > (r + enough) * (r + enough)) continue;
    sd = std::min(sd, std::sqrt(oo) - r);
    const double b = glm::dot(oc, normal), disc = b * b - (oo - r * r);
    if (disc >= 0) spans.emplace_back(-b - std::sqrt(disc), -b + std::sqrt(disc));
  }
  if (sd >= 0) return sd;  // exact, or more than `enough` (then so is the distance)
  std::sort(spans.begin(), spans.end());
  double reach = 0;
  for (const auto& s : spans) {
    if (s.first > reach) break;
    reach = std::max(reach, s.second);
  }
  // The exit along the normal bounds the distance; when it is too long, the nearest exposed
  // sphere, circle or vertex point within `enough` may bound it tighter.
  if (reach < enough) return reach;
  return grid.inside_distance_below(p, reach, enough);
}

struct Query {
  const BallGrid& grid;
  const std::vector<std::uint32_t>& near;
  const Vec3& normal;
  double bound;
  std::vector<std::pair<double, double>> spans;
};

bool within(Query& q, const Vec3& a, const Vec3& b, const Vec3& c, int depth, double& worst) {
  const Vec3 g = (a + b + c) / 3.0;
  const double radius = std::max({glm::length(a - g), glm::length(b - g), glm::length(c - g)});
  // A sub-triangle wider than the bound cannot pass whatever its centroid's distance: split.
  if (radius < q.bound) {
    const double d = distance_above(q.grid, q.near, g, q.normal, q.bound, q.spans);
    if (d + radius <= q.bound) {
      worst = std::max(worst, d + radius);
      return true;
    }
    if (d > q.bound) return false;
  }
  if (depth == kMaxDepth) return false;
  const Vec3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
  double w = worst;
  if (!within(q, a, ab, ca, depth + 1, w) || !within(q, ab, b, bc, depth + 1, w) ||
      !within(q, ca, bc, c, depth + 1, w) || !within(q, ab, bc, ca, depth + 1, w))
    return false;
  worst = w;
  return true;
}

}  // namespace

bool triangle_within(const BallGrid& grid, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& normal,
                     double bound, double& worst) {
  // The balls that may come within the bound of any of its points, gathered once.
  const Vec3 g = (a + b + c) / 3.0;
  const double radius = std::max({glm::length(a - g), glm::length(b - g), glm::length(c - g)});
  std::vector<std::uint32_t> near;
  grid.for_within(g, radius + bound, [&](std::uint32_t i) { near.push_back(i); });
  Query q{grid, near, normal, bound, {}};
  return within(q, a, b, c, 0, worst);
}

}  // namespace ballmesh::detail
