// SPDX-License-Identifier: GPL-3.0-or-later
// build_mesh(): the boundary of a union of balls as a closed triangle mesh.
//
// Method: Tam and Heidrich, "Computing Polygonal Surfaces From Unions of Balls", done
// exactly: a regular triangulation of the weighted centres, the dual complex at alpha 0
// classified with exact predicates, boundary vertices on the dual triangles, arcs found by
// walking around the dual edges, and every exposed sphere patch tessellated on its sphere.
#pragma once

#include <cstdint>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/context.h>
#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh {

enum class MeshMode : std::uint8_t {
  // The mesh lies within `tolerance` of the union's boundary both ways: arcs are
  // subdivided and patches refined until every chord and every triangle is close enough.
  Tolerance,
  // The seed paper's surface: only the boundary vertices, plus the few extra points that
  // full circles, isolated balls and long arcs need. Coarse, on the order of the ball count.
  Paper,
};

struct BuildOptions {
  MeshMode mode = MeshMode::Tolerance;
  // Absolute tolerance in input units. [Limit: >= 0] [Default: 0 = use relative_tolerance]
  // Tolerances below 1e-7 of the diagonal are raised to it (double precision's limit).
  double tolerance = 0.0;
  // Tolerance as a fraction of the bounding-box diagonal of the union, used when
  // `tolerance` is 0. [Limit: > 0] [Default: 1e-3]
  double relative_tolerance = 1e-3;
  // Upper bound on the triangles emitted; a build that would exceed it fails with
  // InvalidArgument instead of exhausting memory. A tiled build holds every tile to it (its
  // halo's triangles included) and then the joined mesh. [Default: 50 million]
  std::uint64_t max_triangles = 50'000'000;
  // Tiles to split the build into (DESIGN.md §8): a k-d split of the balls by count, each
  // tile meshing the balls it owns with a halo of the balls within three steps of meeting
  // ones, run through the context's parallel_for. The mesh is the untiled build's, the same
  // arrays bit for bit: a tile whose halo balls asked for other finer arcs than the tiles
  // owning them did (a chain of resampling reaching past the halo) runs again with the
  // owners' requests; after 8 such passes, or when a tile fails, the build falls back to one
  // tile, logged as a warning and seen in BuildStats::tiles. Never more tiles than balls.
  // [Default: 0, which is one tile (untiled) today: on two cores tiles do not pay; README
  // "Tiled builds" has the figures]
  std::uint32_t tiles = 0;
};

// The dual complex's Betti numbers: what the union's topology is.
struct Topology {
  std::uint32_t components = 0;  // b0
  std::uint32_t tunnels = 0;     // b1
  std::uint32_t voids = 0;       // b2
};

struct BuildStats {
  std::uint32_t balls = 0;           // balls given
  std::uint32_t hidden_balls = 0;    // balls that contribute nothing to the boundary
  std::uint32_t exposed_balls = 0;   // balls with at least one patch
  std::uint32_t patches = 0;         // connected exposed regions of spheres (the seed's "faces")
  std::uint32_t loops = 0;           // boundary loops of those patches
  std::uint32_t boundary_vertices = 0;  // points where three spheres meet on the boundary
  std::uint32_t arcs = 0;            // circle arcs between boundary vertices (full circles too)
  std::uint32_t merged_vertices = 0; // vertices removed by the degeneracy clean-up
  std::uint32_t resampled_balls = 0; // patches whose arcs had to be sampled finer and redone
  // Voids with a sliver and less than 1e-2 of their largest ball's radius across (and less
  // than half the tolerance) are filled: their triangles cannot be made bigger. So are voids
  // pinched at two corners closer than 1e-5 of a radius (slivers at any size) up to 1e-1 of
  // their largest radius across (and half the tolerance), and voids under the first width
  // whose corners' chords turn them over (a positive volume, flat to 1e-6 of their width).
  // The mesh then has topology.voids - filled_voids inner shells.
  std::uint32_t filled_voids = 0;
  // Where: per filled void, the box of its shell's vertices (lo x, y, z, hi x, y, z).
  std::vector<double> filled_void_boxes;
  Topology topology;                 // of the dual complex (equal to the union's)
  double tolerance_used = 0.0;       // absolute tolerance applied (0 in paper mode)
  double diagonal = 0.0;             // bounding-box diagonal of the union
  double seconds_complex = 0.0;     // regular triangulation and its classification
  double seconds_triangulation = 0.0;  // of which building the regular triangulation
  double seconds_patches = 0.0;
  double seconds_check = 0.0;        // build_mesh's check of its own output
  double seconds_total = 0.0;
  // Tiles the mesh was built in (1: untiled, also after a tiled build fell back). A tiled
  // build counts each simplex, patch and ball once, in the tile owning it, does not count
  // merged_vertices (0), and sums the seconds of the complex and the patches over its tiles
  // (time on all threads, not elapsed time).
  std::uint32_t tiles = 1;
  // Tiles run again with their halo's requests for finer arcs taken from the tiles owning
  // those balls (a chain of resampling that reached past a halo; DESIGN.md §8).
  std::uint32_t tile_reruns = 0;
};

// Contact rule: radii are shrunk by a relative 1e-9 first, so balls that only touch (tangent,
// or meeting in a circle of radius below about 4.5e-5·sqrt(r_i·r_j)) do not connect and the
// boundary never pinches; vertices stay within 1e-9 of a radius of the true boundary.
//
// Builds the mesh of the union of `balls`. On success `out` holds the mesh (replacing its
// contents) and `stats`, when non-null, what was built. On failure `out` is empty and the
// status says why; invalid input names the first offending ball.
// Before returning success the mesh is checked (always, in time linear in its size): closed,
// edge- and vertex-manifold, consistently oriented, as many outward shells as the union has
// components and inward ones as it has voids, total genus equal to its tunnels, a triangle on
// every exposed ball and none smaller than the sliver bound (1e-12 of the diagonal squared;
// 1e-8 r² on a ball of radius r below a hundredth of the diagonal). A mesh that fails is
// not returned: the status is MeshCheckFailed and its message names a ball involved.
// Thread safety: concurrent calls are safe when each uses its own Context.
// Determinism: the same balls and options give the same mesh, bit for bit.
[[nodiscard]] Status build_mesh(Context& context, const BallsView& balls,
                                const BuildOptions& options, Mesh& out,
                                BuildStats* stats = nullptr) noexcept;

// The union's topology (its dual complex's Betti numbers under the contact rule) without
// building a mesh; `hidden_balls`, when non-null, receives the balls that add nothing.
[[nodiscard]] Status union_topology(Context& context, const BallsView& balls, Topology& out,
                                    std::uint32_t* hidden_balls = nullptr) noexcept;

}  // namespace ballmesh
