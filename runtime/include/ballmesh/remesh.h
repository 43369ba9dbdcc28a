// SPDX-License-Identifier: GPL-3.0-or-later
// Remesher: the union's mesh of balls that move, frame after frame (DESIGN.md §8).
//
// Reads: each frame's balls (the same balls moved, or any others) and build options.
// Returns, per frame, a mesh made of groups: the balls fall into groups no ball of which
// meets a ball of another (each one or more components of the union), and each group's
// triangles are one of two things.
// - Built this frame: the triangles build_mesh returns for that frame's balls, bit for bit.
// - Moved (RemeshOptions::move_rigid_groups): a group that was built in an earlier frame and
//   whose balls have since moved rigidly (every radius the same, every centre within
//   rigid_tolerance of the diagonal of where one rigid motion takes it), that meets no other
//   group, and whose build is as fine as this frame asks (the same mode, a tolerance no
//   coarser than this frame's, no triangle below this frame's sliver bound), keeps the
//   triangles of that build moved by that motion: the same triangles, each vertex where the
//   motion takes the vertex build_mesh placed then. They need not be the triangles
//   build_mesh gives this frame (a turned patch is not always tessellated the same way).
//   Its topology is the union's; it can differ from this frame's build_mesh only where the
//   balls are within rigid_tolerance of a degenerate configuration (a tangency, four spheres
//   through a point). A group with a filled void (BuildStats::filled_voids) is always built.
// The arrays are in build_mesh's order (triangles by ball, vertices by first use), so a frame
// with no moved group is build_mesh's mesh bit for bit. The status and BuildStats are
// build_mesh's in every frame, the seconds aside (its counts are sums over groups, which
// equal the whole's; filled_void_boxes come group by group); an error returns build_mesh's
// own error for the whole frame.
// Determinism: a frame's mesh depends on the frames before it (which group was built when):
// the same sequence of updates from a new Remesher or reset() gives the same bytes.
// Reuses: besides moved groups, the regular triangulation of the last frame when one group
// holds every ball. Its vertices move to the new
// centres and weights in place and every cell is checked with the exact predicates (and the
// symbolic perturbation) a fresh insertion uses. Where cells fail, the cells around them are
// cut out and filled with the regular triangulation of their other vertices at the new
// places (grown until it fits, then the whole checked again), and the balls of the failing
// cells are inserted at their new places. The result is then the unique regular
// triangulation a fresh insertion gives. It is built afresh on the first frame, when the
// ball count changes, after a failure, and when more than 1/32 of the balls are in
// failing cells.
// Not reused yet: the classification and the patches of a group that did not move rigidly
// (every frame redoes them), and a tiled build (BuildOptions::tiles > 1 builds as
// build_mesh does, without groups).
// Costs: the kept triangulation and every group's last mesh stay allocated between frames;
// the triangulation is built and repaired sequentially (from 500k balls a fresh build_mesh
// uses CGAL's parallel insertion, about 25% faster at 1M on two cores).
// Threads: the context's parallel_for, as build_mesh. One Remesher per context, used by one
// thread at a time; it keeps a pointer to the context, which must outlive it.
#pragma once

#include <cstdint>
#include <memory>

#include <ballmesh/build.h>

namespace ballmesh {

// What a Remesher may reuse.
struct RemeshOptions {
  // Keep a group's mesh from the frame it was built in and move it while its balls move
  // rigidly. Off: every frame is build_mesh's mesh bit for bit. [Default: true]
  bool move_rigid_groups = true;
  // How far a centre may be from where the group's rigid motion takes it, as a fraction of
  // the frame's bounding-box diagonal: the most a moved vertex can be off the union beyond
  // build_mesh's own bound (1e-9 of the diagonal). Balls moved by double-precision rigid
  // transforms are within 1e-15; single-precision ones need about 1e-6. [Default: 1e-9;
  // Limit: finite, >= 0]
  double rigid_tolerance = 1e-9;
};

// What an update reused, for benchmarks and logs.
struct RemeshStats {
  std::uint32_t groups = 0;        // groups of the frame's balls (none of one meets another's)
  std::uint32_t moved_groups = 0;  // of them, kept from an earlier frame and moved rigidly
  std::uint32_t moved_balls = 0;   // the balls of those
  std::uint32_t built_groups = 0;  // of them, built this frame
  double seconds_grouping = 0.0;   // the rigid checks and the grouping of the balls
  // The kept regular triangulation (used when one group holds every ball):
  bool triangulation_reused = false;   // false: built afresh this frame
  std::uint32_t moved_vertices = 0;    // vertices moved in place, their cells still regular
  std::uint32_t reinserted_balls = 0;  // taken out where cells failed and inserted again
  std::uint32_t retried_hidden_balls = 0;  // balls with no vertex before, inserted again
  std::uint32_t repaired_region_cells = 0;  // cells around failing ones cut out and filled anew
  std::uint32_t repair_rounds = 0;     // rounds of taking balls out at their old places
  double seconds_check = 0.0;          // the exact checks of the moved cells
};

class Remesher {
 public:
  explicit Remesher(Context& context, const RemeshOptions& options = {}) noexcept;
  ~Remesher();
  Remesher(const Remesher&) = delete;
  Remesher& operator=(const Remesher&) = delete;

  // The mesh of `balls` with `options` (see the top of this file for how it relates to
  // build_mesh(context, balls, options, out, stats)). On failure `out` is empty, the status
  // says why and the next update builds everything afresh.
  [[nodiscard]] Status update(const BallsView& balls, const BuildOptions& options, Mesh& out,
                              BuildStats* stats = nullptr, RemeshStats* remesh = nullptr) noexcept;

  // Forgets the kept triangulation and groups and frees them (the next update builds afresh).
  void reset() noexcept;

 private:
  struct State;
  Context* context_;
  RemeshOptions options_;
  std::unique_ptr<State> state_;
};

}  // namespace ballmesh
