// SPDX-License-Identifier: GPL-3.0-or-later
// Degeneracy clean-up (DESIGN.md §6): boundary points that nearly coincide (many spheres
// through one point, tiny arcs) are merged by edge collapses that keep the mesh manifold.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <ballmesh/context.h>

#include "detail/dual_complex.h"
#include "detail/geometry.h"

namespace ballmesh::detail {

// How close two boundary points must be to be merged, for balls of radius r: `relative`·r,
// but no more than `cap` (half the tolerance: merging moves the mesh by that much) and no
// less than `floor_relative`·r (closer points are rounding noise that no sampling of the
// arcs separates). Merging boundary points farther apart than 1e-5 r before tessellation
// makes loops touch themselves (measured: a 10,000-ball blob breaks at 1e-4 r); the
// clean-up collapses what is left of the slivers after tessellation, where the link
// condition keeps the mesh manifold.
struct MergeScale {
  double relative = 1e-5, floor_relative = 1e-5, cap = HUGE_VAL;
  double distance(double r) const { return std::max(floor_relative * r, std::min(relative * r, cap)); }
};

// Before tessellation: an arc whose ends are closer than the merge distance of the
// smaller radius of its two balls (four or more
// spheres through one point, as in grids of equal balls and unions of polar balls) is
// collapsed: its two boundary vertices become one and the arc is dropped, unless every arc
// of its connected piece of the boundary is that short (a tiny void or bubble, which would
// vanish: it is kept as it is). Returns the
// number of vertices merged away; they stay in `complex.vertices` but no arc uses them.
std::uint32_t collapse_short_arcs(DualComplex& complex, const std::vector<Ball>& balls,
                                  const MergeScale& merge);

// Voids with a sliver that fit in a box 1e-2 of their largest ball's radius across (and at
// most half the tolerance) are filled: the clean-up cannot collapse a closed tetrahedron.
inline MergeScale void_fill_scale(double cap) {
  MergeScale s;
  s.relative = 1e-2;
  s.cap = cap;
  return s;
}

// How wide a shell fill_tiny_voids fills, for the largest radius among its balls.
inline double void_fill_width(const MergeScale& fill, double largest_radius) {
  return std::min(fill.distance(largest_radius), fill.cap);
}

// A void pinched at two corners closer than kPinchRelative of a radius (the merge floor),
// which the clean-up cannot merge without flattening the void, has slivers on that pair at
// any size: a triangle on an edge e needs a corner 2e-8 r²/e away from it, and the void may
// have none that far (the 20M-ball packing of bench_tiles: a tetrahedral void 0.025 across,
// 1.7e-2 of its radius, two corners 1.28e-5 apart, the apexes under 3e-3 off their line).
// Such a void is filled when it fits within a tenth of its largest ball's radius (ten times
// other voids' width; a component's outer shell holds that ball whole, so it cannot be one)
// and within the cap (half the tolerance). Since the pinch makes slivers unavoidable at any
// size, the width only bounds how much of the union's boundary a fill may leave out.
inline constexpr double kPinchRelative = 1e-5;
inline constexpr double kPinchedFillRelative = 1e-1;
inline double pinched_void_fill_width(const MergeScale& fill, double largest_radius) {
  return std::min(kPinchedFillRelative * largest_radius, fill.cap);
}

// The pieces of the boundary (boundary vertices joined by arcs) that fit in a box twice
// pinched_void_fill_width (for the largest ball of their arcs) across: with void_fill_scale,
// an upper bound on the voids fill_tiny_voids fills (the factor two covers the vertices the
// merges move, by far less than the width, along a shell). Every piece is measured against
// that width, the widest fill_tiny_voids uses: whether a void's chords turn it over is not
// known from the complex.
// `tiny_vertex`, when given, flags the boundary vertices of those pieces.
std::uint32_t count_tiny_pieces(const DualComplex& complex, const std::vector<Ball>& balls,
                                const MergeScale& fill, std::vector<std::uint8_t>* tiny_vertex = nullptr);

// After the clean-up: removes every shell that has a sliver (for a bounding box of this
// `diagonal`) and fits in a box whose diagonal is below `fill`'s distance for its largest
// ball and its cap (void_fill_scale), or below pinched_void_fill_width when one of its
// slivers has an edge under kPinchRelative of its ball's radius; and every shell that
// encloses no negative volume (a void its corners' chords turned over) below
// pinched_void_fill_width. A shell that small can only be a void (a component's outer shell
// holds its largest ball whole), whichever way its nearly flat triangles make its volume's
// sign; one its chords turned over is not resolved by them at any width (the 4M-ball packing
// of bench_tiles: 1.8e-2 of its radius across, two corners 1.4e-5 of a radius apart, +1.5e-12),
// so it is filled like a pinched one (the self-check's shell counts would catch it otherwise). Such a void is below what the
// mesh resolves (its every triangle would be a sliver), and filling it moves the surface by
// less than that distance (at most half the tolerance). Returns the number of voids filled;
// `boxes`, when given, receives each filled shell's box (lo x, y, z, hi x, y, z), in the
// order of their first sliver. With `closed_only` (a tile, whose mesh is open at the halo's
// edge), a shell with an edge on one triangle is not a void and is kept; `lowest_balls`, when
// given, receives the lowest ball of each filled shell (which tile counts it).
std::uint32_t fill_tiny_voids(std::vector<Vec3>& positions, std::vector<std::uint32_t>& triangles,
                              std::vector<std::uint32_t>& triangle_ball,
                              std::vector<std::uint32_t>& vertex_balls, const std::vector<Ball>& balls,
                              const MergeScale& fill, double diagonal, std::vector<double>* boxes = nullptr,
                              bool closed_only = false, std::vector<std::uint32_t>* lowest_balls = nullptr);

struct CleanupStats {
  std::uint32_t merged_vertices = 0;
  std::uint32_t kept_short_edges = 0;  // short edges whose collapse would break the manifold
};

// Collapses edges shorter than the merge distance of their triangle's ball's radius,
// and an edge of every sliver (detail/mesh_self_check.h's bound, for a bounding-box
// `diagonal`), shortest first, each only when the link condition holds (the two
// ends share exactly the two neighbours of the edge) and no remaining triangle flips. The
// survivor is the end on more spheres, so vertices stay on the union's boundary. Unused
// vertices are then dropped and the rest renumbered in their original order. `hooks` may
// run the scans over all triangles in parallel; the result does not depend on it.
void clean_up_mesh(std::vector<Vec3>& positions, std::vector<std::uint32_t>& triangles,
                   std::vector<std::uint32_t>& triangle_ball,
                   std::vector<std::uint32_t>& vertex_balls, const std::vector<Ball>& balls,
                   const MergeScale& merge, double diagonal, CleanupStats& stats,
                   const ContextHooks& hooks = {});

}  // namespace ballmesh::detail
