// SPDX-License-Identifier: GPL-3.0-or-later
// A regular triangulation kept from one build to the next of the same balls moving (the
// Remesher's; ballmesh/remesh.h). Opaque here: its CGAL types are in
// kept_triangulation_cgal.h, for the files that build or read it.
#pragma once

#include <cstdint>
#include <memory>

namespace ballmesh::detail {

struct KeptTriangulation;
struct KeptTriangulationDeleter {
  void operator()(KeptTriangulation* kept) const noexcept;
};
using KeptTriangulationPtr = std::unique_ptr<KeptTriangulation, KeptTriangulationDeleter>;
KeptTriangulationPtr make_kept_triangulation();

// What the last update did with the triangulation it kept.
struct TriangulationReuse {
  bool reused = false;           // false: built afresh (first frame, new ball count, too much changed)
  std::uint32_t moved = 0;       // vertices moved in place (their cells still regular)
  std::uint32_t reinserted = 0;  // balls taken out where cells failed, and inserted at their new place
  std::uint32_t retried_hidden = 0;  // balls without a vertex before, inserted again (hidden ones may show)
  std::uint32_t repair_rounds = 0;   // rounds of taking vertices out at their old places
  std::uint32_t repaired_region_cells = 0;  // cells cut out and filled at the new places
  double seconds_check = 0;      // the exact checks of the moved cells
};
TriangulationReuse last_reuse(const KeptTriangulation& kept);

// Forgets the triangulation (the next update builds afresh) and frees it.
void clear_kept_triangulation(KeptTriangulation& kept);

}  // namespace ballmesh::detail
