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
  // Four phantoms of weight 0 (info kPhantom + k), placed as a fresh build places them for
  // the box of the frame that built the triangulation, and kept while every later frame's
  // box lies within 2 of that box's diagonals of its centre: then they stay far outside the
  // union (at least 13 diagonals from any ball), their tetrahedron holds every ball, and
  // the complex, which does not depend on where they are (a phantom's power is positive on
  // the union, where the powers that decide K are <= 0), is the fresh build's.
  cgal::WPoint phantoms[4];
  Vec3 phantom_mid = Vec3(0.0);
  double phantom_extent = 0;
  TriangulationReuse last;
  // Scratch of the update, kept so that a steady state allocates nothing.
  std::vector<cgal::WPoint> next;
  std::vector<std::uint8_t> take_out;
  std::vector<std::pair<cgal::WPoint, std::uint32_t>> insert;
  std::vector<cgal::SequentialRt::Cell_handle> failing;  // the cells the last check failed
};

// The balls of one frame for update_kept_triangulation: per ball its weighted point (working
// frame, squared radius) and whether it is left out (a copy of a lower-numbered ball), the
// box of the balls, and the phantoms a fresh build would place for it.
struct FrameBalls {
  const std::vector<cgal::WPoint>* points = nullptr;
  const std::vector<std::uint8_t>* skip = nullptr;
  Vec3 lo, hi, mid;
  double extent = 0;
  cgal::WPoint fresh_phantoms[4];
  // For tests of the fill's growth: start its region from the failing cells alone instead
  // of every cell incident to their balls, so that it must grow (the result is the same).
  bool seed_failing_cells_only = false;
};

// Brings kept.rt to the regular triangulation of the frame's points and the kept phantoms,
// the triangulation a fresh insertion of the same points gives (CGAL's symbolic perturbation
// makes it unique; the phantoms change only cells no ball's complex reads). It moves every
// vertex in place, checks each cell with the exact (perturbed) predicates insertion uses,
// and repairs where cells fail: the hole around them filled at the new places
// (repair_at_new_places), or else their balls taken out at their old places and inserted at
// their new ones, round after round. It builds afresh when there is nothing to reuse, when
// the box leaves the phantoms' reach, or when the repair takes too much. Returns the seconds
// it took.
double update_kept_triangulation(KeptTriangulation& kept, const FrameBalls& frame);

// With every vertex at its new place and the balls of the failing cells marked in
// take_out: cuts out the cells around them and fills the hole with the regular triangulation
// of its other vertices at their new places, grown until it fits (local_repair_cgal.cpp).
// The marked balls, and any the fill hides, then have no vertex (vertex_of null, take_out
// set). False, with nothing changed, when it cannot (the region reaches the hull or grows
// past a quarter of the cells). `region_cells` receives the cells cut out.
// `seed_failing_cells_only`: FrameBalls says.
bool repair_at_new_places(KeptTriangulation& kept, bool seed_failing_cells_only, std::uint32_t& region_cells);

}  // namespace ballmesh::detail
