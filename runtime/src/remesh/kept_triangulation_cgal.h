// SPDX-License-Identifier: GPL-3.0-or-later
// The kept regular triangulation's CGAL side (remesh/kept_triangulation.h), and how it is
// brought to the next frame's balls. Included by CGAL files only.
#pragma once

#include <vector>

#include "cgal/regular_triangulation.h"
#include "remesh/kept_triangulation.h"

namespace ballmesh::detail {

struct KeptTriangulation {
  cgal::SequentialRt rt;
  bool valid = false;  // rt holds the points below
  // The weighted points rt was last given, per ball (working frame, squared radii): the old
  // places a repair takes vertices out at.
  std::vector<cgal::WPoint> points;
  // Per ball its vertex, or none (hidden, or left out as a copy of a lower-numbered ball).
  std::vector<cgal::SequentialRt::Vertex_handle> vertex_of;
  TriangulationReuse last;
  // Scratch of the update, kept so that a steady state allocates nothing.
  std::vector<cgal::WPoint> next;
  std::vector<std::uint8_t> take_out;
  std::vector<std::pair<cgal::WPoint, std::uint32_t>> insert;
};

// Brings kept.rt to the regular triangulation of `points` (per ball; `skip[i]` leaves ball i
// out), the triangulation a fresh insertion of the same points gives (CGAL's symbolic
// perturbation makes it unique). Unlike a fresh build's it has no phantoms: its hull is the
// balls' own convex hull, which a rigid motion keeps (a phantom's cells would change with
// every rotation). It moves every vertex in place, checks each cell with the exact
// (perturbed) predicates insertion uses, takes out the balls of the cells that fail at their
// old places and inserts them at their new ones, until every cell passes; it builds afresh
// when there is nothing to reuse or when more than an eighth of the balls would be taken out.
// Returns the seconds it took; kept.rt may then have a dimension below 3 (coplanar centres,
// fewer than four balls), which the caller must not classify.
double update_kept_triangulation(KeptTriangulation& kept, const std::vector<cgal::WPoint>& points,
                                 const std::vector<std::uint8_t>& skip);

}  // namespace ballmesh::detail
