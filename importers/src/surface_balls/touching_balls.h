// SPDX-License-Identifier: GPL-3.0-or-later
// Balls inside a closed surface that come close to a given surface point. Adaptive rounds use
// them where a surface point stays too far from the union although a sample sits on it: a
// sample whose poles both lie outside (a sharp rim or tip, a part thinner than the samples'
// spacing), where no polar ball reaches and no new sample can be placed.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <ballmesh/mesh.h>

namespace ballmesh::importers::polar {
class MeshSide;
}

namespace ballmesh::importers::surface {

class ClosestPoints;

class TouchingBalls {
 public:
  // `closest` and `side` are on `mesh` and outlive this.
  TouchingBalls(const Mesh& mesh, const ClosestPoints& closest, const polar::MeshSide& side, double diagonal);

  // The largest ball found that lies inside the surface and comes within `gap` of `p`, a point
  // of triangle `t`; false when none above a millionth of the diagonal was found. Its centre
  // is on a ray from p into the solid, at the largest distance (bisection, 40 steps, up to an
  // eighth of the diagonal) where the centre is inside and its distance to the surface falls
  // short of its distance to p by at most `gap`; its radius is that distance to the surface,
  // a thousandth less so that it holds no surface point. On a smooth part this is the shrinking
  // ball of Ma, Bae, Choi and Ma (2012), opened by `gap`; at a rim or corner, where every
  // ball tangent at p is a point, it sits in the wedge. The ray is against the mean of the unit
  // normals of the triangles at p (the triangle's; at an edge or vertex of it, theirs), whose
  // orientation is not trusted: both directions are tried; at a vertex, also towards the mean
  // of its neighbours. The largest ball is kept.
  bool near(const std::array<double, 3>& p, std::uint32_t t, double gap, std::array<double, 4>& out) const;

  // Balls that join `from` to `to` (4 doubles each), appended to `out`: centres on the segment
  // between their centres, each as large as its distance to the surface allows (a thousandth
  // less), each the previous one's radius further on, so that each overlaps the one before,
  // until one overlaps `to`. At a part thinner than the samples' spacing, the ball near the
  // point is a piece of its own without them. False (and `out` unchanged) when a centre falls
  // outside, a radius below a millionth of the diagonal, or 256 balls do not get there.
  bool join(const std::array<double, 4>& from, const double* to, std::vector<double>& out) const;

 private:
  static constexpr double kAt = 1e-7;  // of the diagonal: p is "at" a vertex or edge this near
  static constexpr std::uint32_t kNoVertex = 0xFFFFFFFFu;
  // The vertex of triangle t that p is at, or kNoVertex.
  std::uint32_t vertex_at(const std::array<double, 3>& p, std::uint32_t t) const;
  std::array<double, 3> normal_at(const std::array<double, 3>& p, std::uint32_t t) const;

  const Mesh& mesh_;
  const ClosestPoints& closest_;
  const polar::MeshSide& side_;
  double diagonal_;
  std::vector<std::uint32_t> offsets_, triangles_;  // per vertex, its triangles
};

}  // namespace ballmesh::importers::surface
