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
#include <string>

#include <glm/geometric.hpp>

#include "detail/contact_rule.h"
#include "detail/dual_complex.h"
#include "detail/mesh_cleanup.h"
#include "detail/mesh_self_check.h"
#include "detail/patch_stage.h"
#include "detail/patch_tessellation.h"
#include "detail/progress.h"
#include "detail/scratch.h"
#include "detail/working_frame.h"

namespace ballmesh {
namespace {

using detail::Ball;
using detail::Vec3;


double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Status build(Context::Scratch& s, const BallsView& view, const BuildOptions& options,
             detail::Progress& progress, Mesh& out, BuildStats& stats) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::size_t n = view.count;
  stats.balls = std::uint32_t(n);

  // Working frame and the union's bounding box.
  const detail::WorkingFrame frame = detail::read_working_frame(view, s.balls);
  const Vec3 origin = frame.origin;
  const double diagonal = frame.diagonal;
  if (!std::isfinite(diagonal))
    return {StatusCode::InvalidArgument, "the balls' extent overflows double precision"};
  detail::apply_contact_rule(s.balls);
  stats.diagonal = diagonal;

  double tolerance = 0;
  if (options.mode == MeshMode::Tolerance) {
    if (!(options.tolerance >= 0) || !std::isfinite(options.tolerance))
      return {StatusCode::InvalidArgument, "tolerance must be a finite value >= 0"};
    if (options.tolerance == 0 &&
        !(options.relative_tolerance > 0 && std::isfinite(options.relative_tolerance)))
      return {StatusCode::InvalidArgument, "relative tolerance must be a finite value > 0"};
    tolerance = options.tolerance > 0 ? options.tolerance : options.relative_tolerance * diagonal;
    // Below about 1e-7 of the diagonal, double precision cannot honour the bound.
    tolerance = std::max(tolerance, 1e-7 * diagonal);
  }
  stats.tolerance_used = tolerance;
  // Boundary points closer than 1e-5 of their balls' radii are merged into one: the clusters
  // that many spheres through one point leave after the contact shrink.
  detail::MergeScale merge;
  if (options.mode == MeshMode::Tolerance) merge.cap = 0.5 * tolerance;

  // Dual complex: boundary vertices, arcs, isolated balls.
  const auto t_complex = std::chrono::steady_clock::now();
  detail::DualComplex& complex = s.complex;
  if (Status st = detail::compute_dual_complex(s.balls, progress, complex); !st.ok()) return st;
  stats.seconds_complex = seconds_since(t_complex);
  stats.seconds_triangulation = complex.seconds_triangulation;
  stats.hidden_balls = complex.hidden_balls;
  stats.topology = complex.topology;
  const std::uint32_t merged_boundary =
      detail::collapse_short_arcs(complex, s.balls, merge);
  stats.boundary_vertices = std::uint32_t(complex.vertices.size()) - merged_boundary;
  stats.arcs = std::uint32_t(complex.arcs.size());

  // Patches: arc points shared by both sides, loops, and each ball's tessellation.
  const auto t_patches = std::chrono::steady_clock::now();
  detail::PatchStageStats patch_stats;
  if (Status st = detail::mesh_patches(s, options, tolerance, progress, patch_stats); !st.ok())
    return st;
  stats.patches = patch_stats.patches;
  stats.loops = patch_stats.loops;
  stats.exposed_balls = patch_stats.exposed_balls;
  stats.resampled_balls = patch_stats.resampled_balls;
  for (const std::uint32_t i : complex.isolated_balls) {
    if (!detail::tessellate_sphere(s.balls[i], options.mode, tolerance, options.max_triangles,
                                   s.positions, s.triangles) ||
        s.triangles.size() / 3 > options.max_triangles)
      return {StatusCode::InvalidArgument,
              "the tolerance asks for more triangles than max_triangles allows"};
    s.triangle_ball.resize(s.triangles.size() / 3, i);
    ++stats.patches;
    ++stats.exposed_balls;
  }
  stats.seconds_patches = seconds_since(t_patches);

  // Per-vertex balls: boundary vertices lie on three, arc points on two, the rest on one.
  std::vector<std::uint32_t> vertex_balls(3 * s.positions.size(), Mesh::no_ball);
  for (std::size_t v = 0; v < complex.vertices.size(); ++v)
    for (int k = 0; k < 3; ++k) vertex_balls[3 * v + k] = complex.vertices[v].ball[k];
  for (std::size_t a = 0; a < complex.arcs.size(); ++a)
    for (const std::uint32_t p : s.arc_points[a])
      if (p >= complex.vertices.size()) {
        vertex_balls[3 * p] = complex.arcs[a].i;
        vertex_balls[3 * p + 1] = complex.arcs[a].j;
      }
  for (std::size_t t = 0; t < s.triangle_ball.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = s.triangles[3 * t + k];
      if (vertex_balls[3 * v] == Mesh::no_ball) vertex_balls[3 * v] = s.triangle_ball[t];
    }

  // Every ball the complex exposes must come out of the patch stage with triangles (the
  // clean-up below may then collapse a patch smaller than the merge distance away).
  {
    std::vector<std::uint8_t> exposed(s.balls.size(), 0);
    for (const detail::CircleArc& a : complex.arcs) exposed[a.i] = exposed[a.j] = 1;
    for (const std::uint32_t i : complex.isolated_balls) exposed[i] = 1;
    const std::uint32_t lost = detail::exposed_ball_without_triangle(exposed, s.triangle_ball);
    if (lost != detail::kNone)
      return {StatusCode::MeshCheckFailed,
              "mesh check failed: ball " + std::to_string(lost) + " is exposed but its patch has no triangle"};
  }

  if (!progress.report("cleanup", 0, 1)) return {StatusCode::Cancelled, "cancelled"};
  detail::CleanupStats cleanup;
  detail::clean_up_mesh(s.positions, s.triangles, s.triangle_ball, vertex_balls,
                        s.balls, merge, diagonal, cleanup);
  stats.merged_vertices = merged_boundary + cleanup.merged_vertices;
  stats.filled_voids = detail::fill_tiny_voids(s.positions, s.triangles, s.triangle_ball, vertex_balls,
                                               s.balls, detail::void_fill_scale(merge.cap), diagonal,
                                               &stats.filled_void_boxes);
  for (std::size_t k = 0; k < stats.filled_void_boxes.size(); ++k) stats.filled_void_boxes[k] += origin[int(k % 3)];

  // The mesh must be the union's boundary before it is returned (always on; linear).
  const auto t_check = std::chrono::steady_clock::now();
  detail::SelfCheckInput check;
  check.positions = &s.positions;
  check.triangles = &s.triangles;
  check.triangle_ball = &s.triangle_ball;
  check.balls = &s.balls;
  check.topology = complex.topology;
  check.topology.voids -= stats.filled_voids;
  check.diagonal = diagonal;
  check.scratch = &s.check;
  const detail::SelfCheckResult verdict = detail::check_built_mesh(check, progress.hooks());
  stats.seconds_check = seconds_since(t_check);
  if (!verdict.ok) return {StatusCode::MeshCheckFailed, "mesh check failed: " + verdict.message};

  out.positions.resize(3 * s.positions.size());
  for (std::size_t v = 0; v < s.positions.size(); ++v) {
    const Vec3 p = s.positions[v] + origin;
    out.positions[3 * v] = p.x;
    out.positions[3 * v + 1] = p.y;
    out.positions[3 * v + 2] = p.z;
  }
  out.triangles = s.triangles;
  out.triangle_ball = s.triangle_ball;
  out.vertex_balls = std::move(vertex_balls);
  progress.report("cleanup", 1, 1);
  stats.seconds_total = seconds_since(t_start);
  return Status::success();
}

}  // namespace

Status build_mesh(Context& context, const BallsView& balls, const BuildOptions& options,
                  Mesh& out, BuildStats* stats) noexcept {
  try {
    out.clear();
    BuildStats local;
    BuildStats& st = stats ? *stats : local;
    st = BuildStats{};
    if (Status v = validate_balls(balls); !v.ok()) return v;
    if (!context.scratch()) return {StatusCode::OutOfMemory, "context has no scratch memory"};
    detail::Progress progress(context.hooks());
    Status result = build(*context.scratch(), balls, options, progress, out, st);
    if (!result.ok()) {
      out.clear();
      progress.log(LogLevel::Error, result.message.c_str());
    }
    return result;
  } catch (const std::bad_alloc&) {
    out.clear();
    return Status::failure(StatusCode::OutOfMemory, "out of memory");
  } catch (const std::exception& e) {
    out.clear();
    return Status::failure(StatusCode::Internal, "unexpected error: ", e.what());
  } catch (...) {
    out.clear();
    return Status::failure(StatusCode::Internal, "unexpected error");
  }
}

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
