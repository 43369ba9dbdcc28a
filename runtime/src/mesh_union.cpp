// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/mesh_union.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "detail/dual_complex.h"
#include "detail/mesh_self_check.h"
#include "detail/patch_tessellation.h"

namespace ballmesh::detail {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Status meshing_parameters(const BuildOptions& options, double diagonal, UnionMeshing& out) {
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
  // Boundary points closer than 1e-5 of their balls' radii are merged into one: the clusters
  // that many spheres through one point leave after the contact shrink.
  MergeScale merge;
  if (options.mode == MeshMode::Tolerance) merge.cap = 0.5 * tolerance;
  out.options = &options;
  out.tolerance = tolerance;
  out.merge = merge;
  out.diagonal = diagonal;
  return Status::success();
}

void write_output_mesh(const std::vector<Vec3>& positions, std::vector<std::uint32_t>& triangles,
                       std::vector<std::uint32_t>& triangle_ball, std::vector<std::uint32_t>& vertex_balls,
                       const Vec3& origin, Mesh& out) {
  out.positions.resize(3 * positions.size());
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const Vec3 p = positions[v] + origin;
    out.positions[3 * v] = p.x;
    out.positions[3 * v + 1] = p.y;
    out.positions[3 * v + 2] = p.z;
  }
  out.triangles.swap(triangles);
  out.triangle_ball.swap(triangle_ball);
  out.vertex_balls.swap(vertex_balls);
}

Status mesh_union(Context::Scratch& s, const UnionMeshing& in, Progress& progress, BuildStats& stats,
                  std::vector<std::uint32_t>& vertex_balls) {
  const BuildOptions& options = *in.options;
  auto owned = [&](std::uint32_t ball) { return !in.owned || (*in.owned)[ball]; };

  // Dual complex: boundary vertices, arcs, isolated balls.
  const auto t_complex = std::chrono::steady_clock::now();
  DualComplex& complex = s.complex;
  if (Status st = compute_dual_complex(s.balls, progress, complex, in.owned, in.kept); !st.ok()) return st;
  stats.seconds_complex = seconds_since(t_complex);
  stats.seconds_triangulation = complex.seconds_triangulation;
  stats.hidden_balls = complex.hidden_balls;
  stats.topology = complex.topology;
  const std::uint32_t merged_boundary = collapse_short_arcs(complex, s.balls, in.merge);
  stats.boundary_vertices = std::uint32_t(complex.vertices.size()) - merged_boundary;
  stats.arcs = std::uint32_t(complex.arcs.size());

  // Patches: arc points shared by both sides, loops, and each ball's tessellation.
  const auto t_patches = std::chrono::steady_clock::now();
  PatchStageStats patch_stats;
  if (Status st = mesh_patches(s, options, in.tolerance, progress, patch_stats, in.tile); !st.ok())
    return st;
  stats.patches = patch_stats.patches;
  stats.loops = patch_stats.loops;
  stats.exposed_balls = patch_stats.exposed_balls;
  stats.resampled_balls = patch_stats.resampled_balls;
  for (const std::uint32_t i : complex.isolated_balls) {
    if (!owned(i)) continue;
    if (!tessellate_sphere(s.balls[i], options.mode, in.tolerance, options.max_triangles,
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
  vertex_balls.assign(3 * s.positions.size(), Mesh::no_ball);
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
    for (const CircleArc& a : complex.arcs) exposed[a.i] = exposed[a.j] = 1;
    for (const std::uint32_t i : complex.isolated_balls) exposed[i] = 1;
    if (in.owned)
      for (std::size_t i = 0; i < exposed.size(); ++i) exposed[i] = exposed[i] && (*in.owned)[i];
    const std::uint32_t lost = exposed_ball_without_triangle(exposed, s.triangle_ball);
    if (lost != kNone)
      return {StatusCode::MeshCheckFailed,
              "mesh check failed: ball " + std::to_string(lost) + " is exposed but its patch has no triangle"};
  }

  // The patch stage's inputs are no longer read (it has let its own go). At a million loose
  // balls these were 480 MB with the boundary balls, lifting the clean-up's peak (its
  // incidence table) by as much.
  s.arc_points = ArcPoints{};
  if (!in.keep_complex) s.complex = DualComplex{};

  if (!progress.report("cleanup", 0, 1)) return {StatusCode::Cancelled, "cancelled"};
  CleanupStats cleanup;
  clean_up_mesh(s.positions, s.triangles, s.triangle_ball, vertex_balls, s.balls, in.merge, in.diagonal,
                cleanup, progress.hooks());
  stats.merged_vertices = merged_boundary + cleanup.merged_vertices;
  stats.filled_voids = fill_tiny_voids(s.positions, s.triangles, s.triangle_ball, vertex_balls, s.balls,
                                       void_fill_scale(in.merge.cap), in.diagonal, &stats.filled_void_boxes,
                                       in.owned != nullptr, in.filled_lowest_balls);
  return Status::success();
}

}  // namespace ballmesh::detail
