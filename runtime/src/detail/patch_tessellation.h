// SPDX-License-Identifier: GPL-3.0-or-later
// Tessellating the exposed part of one sphere (DESIGN.md §4).
#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/status.h>

#include "detail/boundary_loops.h"
#include "detail/geometry.h"

namespace ballmesh::detail {

// For each boundary point v (the first `size()` vertex ids): the balls whose patch loops
// pass through it, ascending, in balls[offsets[v] .. offsets[v + 1]).
struct BoundaryBalls {
  std::vector<std::uint32_t> offsets, balls;
  std::size_t size() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  const std::uint32_t* begin(std::uint32_t v) const { return balls.data() + offsets[v]; }
  const std::uint32_t* end(std::uint32_t v) const { return balls.data() + offsets[v + 1]; }
};

// Interior points a patch adds are numbered from here in its own output; the caller
// renumbers them when it appends them (patches run concurrently, each on its own output).
constexpr std::uint32_t kNewPointBase = 0x80000000u;

struct PatchRequest {
  Ball ball;
  std::uint32_t ball_id = kNone;
  const BoundaryBalls* boundary_balls = nullptr;
  // The balls that cut this sphere (those of its arcs): interior points inside one of them
  // are not inserted.
  const std::vector<Ball>* neighbours = nullptr;
  // Boundary loops as vertex indices into `positions`, each running with the exposed
  // region on its left seen from outside the ball. Their points lie on the sphere.
  const std::vector<std::vector<std::uint32_t>>* loops = nullptr;
  // Unit direction from the centre to a point of the sphere that is covered by another
  // ball: the projection pole, mapped to infinity.
  Vec3 pole;
  MeshMode mode = MeshMode::Tolerance;
  double tolerance = 0;  // sagitta bound for interior triangles (tolerance mode)
  std::uint64_t max_points = 0;  // refinement stops with an error past this many points
};

struct PatchResult {
  std::uint32_t components = 0;  // connected exposed regions
  // Chords of different arcs cross, or a loop has fewer than three points: sample the
  // arcs of this ball finer and try again.
  bool needs_finer_arcs = false;
  // When known, the chords (pairs of consecutive loop points) that crossed: only their arcs
  // need finer sampling. Empty means every arc of the ball.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bad_chords;
};

// The buffers a patch works in, kept between patches so that a run of patches allocates
// only when one is bigger than those before it (the triangulation's own storage aside: CGAL
// frees it with the triangulation). One per thread at a time.
struct PatchScratch {
  struct Buffers;  // holds CGAL handles: defined where the triangulation is
  std::unique_ptr<Buffers> buffers;  // made by the first patch

  PatchScratch();
  ~PatchScratch();
  PatchScratch(PatchScratch&&) noexcept;
  PatchScratch& operator=(PatchScratch&&) noexcept;
};

// One ball's tessellation, done apart from the shared output (patches run concurrently).
struct PatchJob {
  // The ball's loops, chained in the job (link_status says whether they closed).
  BallLoops loops;
  LinkScratch link;
  Status link_status;
  Status status;
  PatchResult result;
  std::vector<Vec3> points;
  std::vector<std::uint32_t> triangles;
  PatchScratch scratch;  // reused by the patch in this slot of every block
};

// Triangulates the region bounded by the loops (projected stereographically from the pole,
// constrained Delaunay, refined in tolerance mode, lifted back onto the sphere). Appends
// interior points to `new_points` (vertex id kNewPointBase + their index there) and
// outward-oriented triangles to `triangles`. Reads `positions` only: safe to run for
// several balls at once.
Status tessellate_patch(const PatchRequest& request, const std::vector<Vec3>& positions,
                        PatchScratch& scratch, std::vector<Vec3>& new_points, std::vector<std::uint32_t>& triangles,
                        PatchResult& result);

// Triangles of a whole sphere, for a ball that touches no other: an icosahedron, subdivided
// in tolerance mode until every triangle is within `tolerance` of the sphere. Returns false
// (appending nothing) when that would take more than `max_triangles`.
bool tessellate_sphere(const Ball& ball, MeshMode mode, double tolerance,
                       std::uint64_t max_triangles, std::vector<Vec3>& positions,
                       std::vector<std::uint32_t>& triangles);

}  // namespace ballmesh::detail
