// SPDX-License-Identifier: GPL-3.0-or-later
// Remesher: the union's mesh of balls that move, frame after frame (DESIGN.md §8).
//
// Reads: each frame's balls (the same balls moved, or any others) and build options.
// Returns: the mesh build_mesh returns for that frame's balls and options, bit for bit, with
// the same status and BuildStats (the seconds aside). Every frame is the exact union's mesh;
// nothing of an earlier frame's geometry is carried into it.
// Reuses: the regular triangulation of the last frame. Its vertices move to the new
// centres and weights in place and every cell is checked with the exact predicates (and the
// symbolic perturbation) a fresh insertion uses. Where cells fail, the cells around them are
// cut out and filled with the regular triangulation of their other vertices at the new
// places (grown until it fits, then the whole checked again), and the balls of the failing
// cells are inserted at their new places. The result is then the unique regular
// triangulation a fresh insertion gives. It is built afresh on the first frame, when the
// ball count changes, after a failure, and when more than 1/32 of the balls are in
// failing cells.
// Not reused yet: the classification and the patches (every frame redoes them), and a tiled
// build (BuildOptions::tiles > 1 builds as build_mesh does).
// Costs: the kept triangulation stays allocated between frames (as big as the one a fresh
// build makes and frees), and
// it is built and repaired sequentially (from 500k balls a fresh build_mesh uses CGAL's
// parallel insertion, about 25% faster at 1M on two cores).
// Threads: the context's parallel_for, as build_mesh. One Remesher per context, used by one
// thread at a time; it keeps a pointer to the context, which must outlive it.
#pragma once

#include <cstdint>
#include <memory>

#include <ballmesh/build.h>

namespace ballmesh {

// What an update reused, for benchmarks and logs.
struct RemeshStats {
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
  explicit Remesher(Context& context) noexcept;
  ~Remesher();
  Remesher(const Remesher&) = delete;
  Remesher& operator=(const Remesher&) = delete;

  // The mesh of `balls` with `options`, as build_mesh(context, balls, options, out, stats)
  // gives it. On failure `out` is empty, the status says why and the next update builds its
  // triangulation afresh.
  [[nodiscard]] Status update(const BallsView& balls, const BuildOptions& options, Mesh& out,
                              BuildStats* stats = nullptr, RemeshStats* remesh = nullptr) noexcept;

  // Forgets the kept triangulation and frees it (the next update builds afresh).
  void reset() noexcept;

 private:
  struct State;
  Context* context_;
  std::unique_ptr<State> state_;
};

}  // namespace ballmesh
