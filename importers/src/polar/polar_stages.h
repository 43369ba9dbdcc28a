// SPDX-License-Identifier: GPL-3.0-or-later
// The stages of polar_balls(), shared with the adaptive sampling of surface_balls(): samples,
// the inside test, the inner pole cells and the balls they give.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/importers/polar_balls.h>
#include <ballmesh/mesh.h>
#include <ballmesh/mesh_topology.h>

#include "polar/delaunay_poles.h"

namespace ballmesh::importers::polar {

// The points the poles are computed for, with outward normals where the input gives any.
struct Samples {
  std::vector<double> points, normals;  // normals empty when unknown
  std::size_t size() const noexcept { return points.size() / 3; }
};

// The input's shape: points and normals in threes, finite coordinates, indices in range.
Status check_surface(const SurfaceInput& surface);

// "the mesh is not closed and consistently oriented (B boundary, N non-manifold, M
// misoriented edges)": why a mesh's inside cannot be told by the mesh itself.
std::string open_mesh_note(const MeshTopologyReport& topo);

// The normal of triangle `v` of `positions`, its length twice the area.
std::array<double, 3> face_normal(const std::vector<double>& positions, const std::uint32_t* v);

// The samples of `surface`: the points of a point set; for a mesh (`mesh` its triangles),
// options.samples points by area from options.seed with their triangles' normals, or with 0
// the used vertices with area-weighted normals. Throws StageFailure.
Samples samples_of(const SurfaceInput& surface, const Mesh& mesh, const PolarBallOptions& options);

// Removes repeated points (keeping the first of each, and its normal); returns how many.
std::size_t remove_duplicates(Samples& samples);

// The test `asked` resolves to (Auto by what the input offers). Throws StageFailure when the
// input cannot serve the test asked for.
InsideTest choose_test(bool has_triangles, const Samples& samples, InsideTest asked, bool closed, bool oriented);

struct StageFailure {
  Status status;
};

// Which side of a closed, consistently oriented mesh a point is on (CGAL's
// Side_of_triangle_mesh over an AABB tree, exact predicates), built once.
class MeshSide {
 public:
  // Throws StageFailure when a triangle does not fit a manifold surface.
  explicit MeshSide(const Mesh& mesh);
  ~MeshSide();
  MeshSide(const MeshSide&) = delete;
  MeshSide& operator=(const MeshSide&) = delete;
  bool inside(const std::array<double, 3>& p) const;  // strictly inside

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The cells holding some sample's inner pole under `test` (not Auto; Mesh needs `side`).
// Adds to report.inner_poles and report.samples_without_inner_pole.
std::vector<bool> inner_pole_cells(InsideTest test, const Samples& samples, const DelaunayPoles& poles,
                                   const MeshSide* side, PolarBallReport& report);

// The bounding-box diagonal of points (3 doubles each).
double bounding_diagonal(const std::vector<double>& points);

// The balls of the inner cells, in cell order, leaving out those under `min_radius`
// (absolute; counted in report.dropped_small). `cell_of_ball`, when given, receives each
// ball's cell.
void collect_balls(const DelaunayPoles& poles, const std::vector<bool>& inner, double min_radius, Balls& out,
                   PolarBallReport& report, std::vector<std::uint32_t>* cell_of_ball = nullptr);

}  // namespace ballmesh::importers::polar
