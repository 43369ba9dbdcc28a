// SPDX-License-Identifier: GPL-3.0-or-later
// The Remesher's entries into build_mesh: with a regular triangulation kept from the last
// build, and for some balls of a larger input in its working frame.
#pragma once

#include <atomic>
#include <vector>

#include <ballmesh/build.h>

#include "detail/geometry.h"
#include "detail/working_frame.h"

namespace ballmesh::detail {

struct KeptTriangulation;  // remesh/kept_triangulation.h
class Progress;            // detail/progress.h

// build_mesh, with `kept` (or null: build_mesh itself) holding the regular triangulation from
// one call to the next. The result is build_mesh's, bit for bit; an untiled build brings the
// kept triangulation to these balls instead of building one (a tiled build does not use it).
[[nodiscard]] Status build_mesh_kept(Context& context, const BallsView& balls, const BuildOptions& options,
                                     Mesh& out, BuildStats* stats, KeptTriangulation* kept) noexcept;

// build_mesh of some balls of a larger input: `working` are those balls in that input's
// working frame (read_working_frame's recentred balls, the contact rule not yet applied) and
// `frame` is the whole input's, whose diagonal sets the tolerance, the merge scales and the
// check, and whose origin the mesh is moved back by. Ball numbers are positions in `working`.
// When no other ball of the input meets these, the mesh is the input's build_mesh's
// triangles of these balls, bit for bit: a ball's patches depend only on the balls meeting
// it (DESIGN.md §8), and the canonical order groups triangles by ball. Errors are not logged.
// With `parent`, one of several such builds on any thread: it reports `*done` of `total` to
// `parent` as stage "groups" instead of using the context's callbacks, and stops when
// `parent` is cancelled (as a tile does).
[[nodiscard]] Status build_mesh_in_frame(Context& context, const std::vector<Ball>& working,
                                         const WorkingFrame& frame, const BuildOptions& options, Mesh& out,
                                         BuildStats& stats, Progress* parent = nullptr,
                                         const std::atomic<std::size_t>* done = nullptr,
                                         std::size_t total = 0) noexcept;

}  // namespace ballmesh::detail
