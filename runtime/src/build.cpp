// SPDX-License-Identifier: GPL-3.0-or-later
// build_mesh(): the pipeline from balls to a closed mesh, and the API boundary (no
// exception leaves this file).
//
// Working frame: the balls are recentred on their bounding box (exact for inputs far from
// the origin, by Sterbenz's lemma, when the box is small against its offset) and every
// radius is shrunk by the relative amount kContactShrink. The shrink is the contact rule:
// balls that only touch (tangent, or meeting in a circle smaller than about 4.5e-5 of their
// radii) do not connect, so the union's boundary never pinches to a point. It moves the
// surface by at most 1e-9 of a radius.

#include <ballmesh/build.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <new>
#include <optional>
#include <string>
#include <utility>

#include <glm/geometric.hpp>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "detail/api_guard.h"
#include "detail/canonical_order.h"
#include "detail/contact_rule.h"
#include "detail/mesh_self_check.h"
#include "detail/mesh_union.h"
#include "detail/progress.h"
#include "detail/scratch.h"
#include "detail/working_frame.h"
#include "detail/build_kept.h"
#include "tiles/tile_plan.h"
#include "tiles/tiled_build.h"

namespace ballmesh {
namespace {

using detail::Ball;
using detail::Vec3;


double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The self-check's input for a mesh of s.balls (the topology to be filled in).
detail::SelfCheckInput check_input(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& triangles,
                                   const std::vector<std::uint32_t>& triangle_ball, Context::Scratch& s,
                                   double diagonal) {
  detail::SelfCheckInput check;
  check.positions = &positions;
  check.triangles = &triangles;
  check.triangle_ball = &triangle_ball;
  check.balls = &s.balls;
  check.diagonal = diagonal;
  check.scratch = &s.check;
  return check;
}

// The default is one tile: on the two cores of the build machine tiles do not pay (the 1M
// blob: 10.7 s in 2 tiles against 8.8 s untiled, bench_peers 2026-12-24; the loose 1M union:
// 50.8 s against 45.0 s before that), since everything already runs on both cores (the
// regular triangulation of 500k balls or more too, by CGAL's parallel insertion), and the
// tiles add their halos, the search for meeting balls and the join. Where tiles pay off
// (more cores, less memory at a time) they are asked for.
std::uint32_t tile_count(const BuildOptions& options, std::size_t balls) {
  if (options.tiles == 0) return 1;
  return std::uint32_t(std::min<std::size_t>(options.tiles, std::max<std::size_t>(balls, 1)));
}

// The tiled build (BuildOptions::tiles), from the balls in their working frame. `built`
// says whether `out` and `stats` now hold the mesh; when not (the tiles could not be shown to
// give the untiled mesh), the caller builds untiled.
Status build_in_tiles(Context::Scratch& s, const detail::UnionMeshing& meshing, std::uint32_t tiles,
                      const std::vector<std::uint32_t>& owner, const detail::WorkingFrame& frame,
                      detail::Progress& progress, Mesh& out, BuildStats& stats, bool& built) {
  built = false;
  detail::TiledMesh tiled;
  bool equal = false;
  std::string why;
  if (Status st = detail::build_tiled(s.balls, owner, meshing, tiles, s.tile_scratch, progress, tiled, equal, why); !st.ok()) return st;
  if (equal)
    if (Status st = detail::check_triangle_limit(tiled.triangles.size() / 3, meshing.options->max_triangles);
        !st.ok())
      return st;
  if (equal && detail::finish_tiled_mesh(tiled, s.balls, meshing.diagonal, frame.origin, tiles, &s.check,
                                         progress.hooks(), out, stats, why)) {
    progress.report("cleanup", 1, 1);
    built = true;
    return Status::success();
  }
  const std::string message = "the tiled build fell back to one tile: " + why;
  progress.log(LogLevel::Warning, message.c_str());
  return Status::success();
}

// The clean-up's and the void filling's temporaries are mid-sized: glibc keeps them in its
// heap once freed (133 MiB of the loose 1M union's), where the check's half-edges, mapped
// apart, cannot use them. Handed back to the system, the check no longer peaks on top of
// them (1,020 MiB there before; 945 after, 342 MB of it the half-edges).
void hand_back_free_heap() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

// The untiled build of s.balls (in their working frame, the contact rule applied) with
// `meshing`'s parameters: the complex, the patches, the clean-up, the check, the canonical
// order, and the mesh written back in input coordinates.
Status build_untiled(Context::Scratch& s, const detail::UnionMeshing& meshing, const detail::WorkingFrame& frame,
                     detail::Progress& progress, Mesh& out, BuildStats& stats,
                     std::chrono::steady_clock::time_point t_start) {
  const Vec3 origin = frame.origin;
  const double diagonal = frame.diagonal;
  std::vector<std::uint32_t> vertex_balls;
  if (Status st = detail::mesh_union(s, meshing, progress, stats, vertex_balls); !st.ok()) return st;
  for (std::size_t k = 0; k < stats.filled_void_boxes.size(); ++k) stats.filled_void_boxes[k] += origin[int(k % 3)];

  // The mesh must be the union's boundary before it is returned (always on; linear).
  hand_back_free_heap();
  const auto t_check = std::chrono::steady_clock::now();
  detail::SelfCheckInput check = check_input(s.positions, s.triangles, s.triangle_ball, s, diagonal);
  check.topology = stats.topology;  // the complex's; mesh_union has let the complex go
  check.topology.voids -= stats.filled_voids;
  const detail::SelfCheckResult verdict = detail::check_built_mesh(check, progress.hooks());
  stats.seconds_check = seconds_since(t_check);
  if (!verdict.ok) return {StatusCode::MeshCheckFailed, "mesh check failed: " + verdict.message};
  detail::put_in_canonical_order(s.positions, s.triangles, s.triangle_ball, vertex_balls);

  detail::write_output_mesh(s.positions, s.triangles, s.triangle_ball, vertex_balls, origin, out);
  progress.report("cleanup", 1, 1);
  stats.seconds_total = seconds_since(t_start);
  return Status::success();
}

Status build(Context::Scratch& s, const BallsView& view, const BuildOptions& options,
             detail::Progress& progress, Mesh& out, BuildStats& stats, detail::KeptTriangulation* kept) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::size_t n = view.count;
  stats.balls = std::uint32_t(n);

  // Working frame and the union's bounding box.
  const detail::WorkingFrame frame = detail::read_working_frame(view, s.balls);
  const double diagonal = frame.diagonal;
  if (!std::isfinite(diagonal))
    return {StatusCode::InvalidArgument, "the balls' extent overflows double precision"};
  // Tiles are split on the balls as given, before the contact rule moves near-duplicates
  // together: a plan that streams the balls splits them so (tiles/tile_plan.h).
  const std::uint32_t tiles = tile_count(options, n);
  std::vector<std::uint32_t> owner;
  if (tiles > 1) detail::split_into_tiles(s.balls, tiles, owner);
  detail::apply_contact_rule(s.balls);
  stats.diagonal = diagonal;

  detail::UnionMeshing meshing;
  if (Status st = detail::meshing_parameters(options, diagonal, meshing); !st.ok()) return st;
  stats.tolerance_used = meshing.tolerance;
  meshing.kept = tiles > 1 ? nullptr : kept;
  if (tiles > 1) {
    bool built = false;
    Status st = build_in_tiles(s, meshing, tiles, owner, frame, progress, out, stats, built);
    std::vector<std::uint32_t>().swap(owner);
    if (!st.ok() || built) {
      if (st.ok()) stats.seconds_total = seconds_since(t_start);
      return st;
    }
  }

  return build_untiled(s, meshing, frame, progress, out, stats, t_start);
}

// Some balls of a larger input, in its working frame: built untiled with its diagonal.
Status build_in_frame(Context::Scratch& s, const std::vector<Ball>& working, const detail::WorkingFrame& frame,
                      const BuildOptions& options, detail::Progress& progress, Mesh& out, BuildStats& stats) {
  const auto t_start = std::chrono::steady_clock::now();
  stats.balls = std::uint32_t(working.size());
  s.balls = working;
  detail::apply_contact_rule(s.balls);
  stats.diagonal = frame.diagonal;
  detail::UnionMeshing meshing;
  if (Status st = detail::meshing_parameters(options, frame.diagonal, meshing); !st.ok()) return st;
  stats.tolerance_used = meshing.tolerance;
  return build_untiled(s, meshing, frame, progress, out, stats, t_start);
}

}  // namespace

Status build_mesh(Context& context, const BallsView& balls, const BuildOptions& options,
                  Mesh& out, BuildStats* stats) noexcept {
  return detail::build_mesh_kept(context, balls, options, out, stats, nullptr);
}

namespace detail {

namespace {

// The API boundary's guard (api_guard.h), the mesh emptied whenever the call fails.
template <class Body>
Status without_exceptions(Mesh& out, Body&& body) noexcept {
  Status st = guarded_call(std::forward<Body>(body));
  if (!st.ok()) out.clear();
  return st;
}

}  // namespace

Status build_mesh_kept(Context& context, const BallsView& balls, const BuildOptions& options, Mesh& out,
                       BuildStats* stats, KeptTriangulation* kept) noexcept {
  return without_exceptions(out, [&]() -> Status {
    out.clear();
    BuildStats local;
    BuildStats& st = stats ? *stats : local;
    st = BuildStats{};
    if (Status v = validate_balls(balls); !v.ok()) return v;
    if (!context.scratch()) return {StatusCode::OutOfMemory, "context has no scratch memory"};
    detail::Progress progress(context.hooks());
    Status result = build(*context.scratch(), balls, options, progress, out, st, kept);
    if (!result.ok()) {
      out.clear();
      progress.log(LogLevel::Error, result.message.c_str());
    }
    return result;
  });
}

Status build_mesh_in_frame(Context& context, const std::vector<Ball>& working, const WorkingFrame& frame,
                           const BuildOptions& options, Mesh& out, BuildStats& stats, Progress* parent,
                           const std::atomic<std::size_t>* done, std::size_t total) noexcept {
  return without_exceptions(out, [&]() -> Status {
    out.clear();
    stats = BuildStats{};
    if (!context.scratch()) return {StatusCode::OutOfMemory, "context has no scratch memory"};
    std::optional<detail::Progress> own, child;
    if (parent) child.emplace(*parent, "groups", done, total);
    else own.emplace(context.hooks());
    detail::Progress& progress = parent ? *child : *own;
    Status result = build_in_frame(*context.scratch(), working, frame, options, progress, out, stats);
    if (!result.ok()) out.clear();
    return result;
  });
}

}  // namespace detail

Status union_topology(Context& context, const BallsView& balls, Topology& out,
                      std::uint32_t* hidden_balls) noexcept {
  try {
    out = Topology{};
    if (Status v = validate_balls(balls); !v.ok()) return v;
    // The same working frame as build_mesh, so degenerate inputs classify the same way.
    std::vector<Ball> working;
    detail::read_working_frame(balls, working);
    detail::apply_contact_rule(working);
    detail::Progress progress(context.hooks());
    detail::DualComplex complex;
    if (Status s = detail::compute_dual_complex(working, progress, complex); !s.ok()) return s;
    out = complex.topology;
    if (hidden_balls) *hidden_balls = complex.hidden_balls;
    return Status::success();
  } catch (const std::bad_alloc&) {
    return Status::failure(StatusCode::OutOfMemory, "out of memory");
  } catch (...) {
    return Status::failure(StatusCode::Internal, "unexpected error");
  }
}

}  // namespace ballmesh
