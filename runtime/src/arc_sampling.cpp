// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/arc_sampling.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace ballmesh::detail {
namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr double kPaperMaxTurn = kTwoPi / 3.0;
constexpr std::uint32_t kMaxSegments = 1u << 16;

// A unit vector perpendicular to unit `u`, chosen the same way every time.
Vec3 any_perpendicular(const Vec3& u) {
  const Vec3 helper = std::fabs(u.x) < 0.6 ? Vec3(1, 0, 0)
                      : std::fabs(u.y) < 0.6 ? Vec3(0, 1, 0)
                                             : Vec3(0, 0, 1);
  return glm::normalize(glm::cross(u, helper));
}
}  // namespace

ArcGeometry arc_geometry(const std::vector<Ball>& balls, const std::vector<Vec3>& vertex_points,
                         const CircleArc& arc) {
  const Ball& bi = balls[arc.i];
  const Ball& bj = balls[arc.j];
  const Vec3 a = bj.c - bi.c;
  const double aa = glm::dot(a, a);
  const double lambda = (aa + bi.r * bi.r - bj.r * bj.r) / (2.0 * aa);
  ArcGeometry g;
  g.centre = bi.c + lambda * a;
  g.radius = std::sqrt(std::max(0.0, bi.r * bi.r - lambda * lambda * aa));
  g.axis = -a / std::sqrt(aa);
  if (arc.start < 0) {
    g.e1 = any_perpendicular(g.axis);
    g.e2 = glm::cross(g.axis, g.e1);
    g.sweep = kTwoPi;
    return g;
  }
  const Vec3 ps = vertex_points[std::size_t(arc.start)] - g.centre;
  const Vec3 pe = vertex_points[std::size_t(arc.end)] - g.centre;
  const Vec3 ps_flat = ps - glm::dot(ps, g.axis) * g.axis;
  const double len = glm::length(ps_flat);
  g.e1 = len > 0 ? ps_flat / len : any_perpendicular(g.axis);
  g.e2 = glm::cross(g.axis, g.e1);
  double phi = std::atan2(glm::dot(pe, g.e2), glm::dot(pe, g.e1));
  if (phi < 0) phi += kTwoPi;
  // Nearly coincident ends: the combinatorics say whether the arc is whole or empty.
  if (glm::length(pe - ps) <= 1e-9 * std::max(g.radius, 1e-300))
    phi = arc.wraps ? kTwoPi : 0.0;
  g.sweep = phi;
  return g;
}

std::uint32_t arc_segments(const ArcGeometry& g, MeshMode mode, double tolerance) {
  const bool full = g.sweep >= kTwoPi;
  double max_turn = kPaperMaxTurn;
  if (mode == MeshMode::Tolerance && g.radius > 0) {
    // Chord sagitta radius·(1 - cos(θ/2)) <= tolerance.
    const double c = 1.0 - tolerance / g.radius;
    if (c > -1.0) max_turn = std::min(max_turn, 2.0 * std::acos(c));
  }
  const double count = std::ceil(g.sweep / max_turn - 1e-12);
  std::uint32_t m = count >= kMaxSegments ? kMaxSegments : std::uint32_t(std::max(1.0, count));
  if (full) m = std::max<std::uint32_t>(m, 3);
  return m;
}

Vec3 arc_point(const ArcGeometry& g, double t) {
  const double phi = t * g.sweep;
  return g.centre + g.radius * (std::cos(phi) * g.e1 + std::sin(phi) * g.e2);
}

}  // namespace ballmesh::detail
