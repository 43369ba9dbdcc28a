// SPDX-License-Identifier: GPL-3.0-or-later
#include "remesh/mesh_groups.h"

#include <algorithm>
#include <cmath>

#include "detail/build_counts.h"
#include "detail/mesh_self_check.h"

namespace ballmesh::detail {

void keep_group(const std::vector<std::uint32_t>& balls, const std::vector<double>& now, const BuildStats& stats,
                MeshMode mode, double diagonal, MeshGroup& out) {
  out.balls = balls;
  out.xyzr.resize(4 * balls.size());
  for (std::size_t k = 0; k < balls.size(); ++k)
    for (int c = 0; c < 4; ++c) out.xyzr[4 * k + c] = now[4 * std::size_t(balls[k]) + c];
  choose_anchors(out.xyzr, out.anchors);
  const double* a = &out.xyzr[4 * out.anchors[0]];
  out.reach = 0;
  for (std::size_t k = 0; k < balls.size(); ++k) {
    const double* p = &out.xyzr[4 * k];
    const double d = std::sqrt((p[0] - a[0]) * (p[0] - a[0]) + (p[1] - a[1]) * (p[1] - a[1]) + (p[2] - a[2]) * (p[2] - a[2]));
    out.reach = std::max(out.reach, d + p[3]);
  }
  for (std::uint32_t& b : out.mesh.triangle_ball) b = balls[b];
  for (std::uint32_t& b : out.mesh.vertex_balls)
    if (b != Mesh::no_ball) b = balls[b];
  out.stats = stats;
  out.movable = stats.filled_voids == 0;
  out.motion = RigidMotion{};
  out.mode = mode;
  out.tolerance = stats.tolerance_used;
  out.largest_radius = 0;
  for (std::size_t k = 0; k < balls.size(); ++k) out.largest_radius = std::max(out.largest_radius, out.xyzr[4 * k + 3]);
  out.sliver_scale = std::min(out.largest_radius, 1e-2 * diagonal);
  // The bound is at most kSliverArea · r² whatever the diagonal: a mesh above twice that
  // (room for the rounding of the area) passes it at any diagonal.
  out.above_any_sliver_bound = true;
  const Mesh& m = out.mesh;
  for (std::size_t t = 0; t < m.triangle_ball.size() && out.above_any_sliver_bound; ++t) {
    const std::size_t k = std::size_t(std::lower_bound(balls.begin(), balls.end(), m.triangle_ball[t]) - balls.begin());
    const double r = out.xyzr[4 * k + 3];
    const double* p0 = &m.positions[3 * std::size_t(m.triangles[3 * t])];
    const double* p1 = &m.positions[3 * std::size_t(m.triangles[3 * t + 1])];
    const double* p2 = &m.positions[3 * std::size_t(m.triangles[3 * t + 2])];
    const double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    const double v[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double area = 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    out.above_any_sliver_bound = area >= 2 * kSliverArea * r * r;
  }
}

bool fine_enough(const MeshGroup& group, MeshMode mode, double tolerance, double diagonal) {
  return group.mode == mode && group.tolerance <= tolerance &&
         (group.above_any_sliver_bound || std::min(group.largest_radius, 1e-2 * diagonal) <= group.sliver_scale);
}

BallSphere moved_sphere(const MeshGroup& group, double tolerance) {
  BallSphere s;
  group.motion.apply(&group.xyzr[4 * group.anchors[0]], s.centre);
  // Rounding of the motion on top of the centres' own tolerance.
  s.reach = group.reach * (1.0 + 1e-12) + tolerance;
  return s;
}

void assemble_groups(std::vector<MeshGroup*>& groups, std::size_t balls, std::vector<std::uint32_t>& ball_group,
                     std::vector<std::uint32_t>& ball_first, Mesh& out) {
  constexpr std::uint32_t kNoGroup = 0xFFFFFFFFu;
  ball_group.assign(balls, kNoGroup);
  ball_first.resize(balls);
  std::size_t triangles = 0, vertices = 0;
  for (std::uint32_t g = 0; g < groups.size(); ++g) {
    const Mesh& m = groups[g]->mesh;
    triangles += m.triangle_ball.size();
    vertices += m.positions.size() / 3;
    for (std::uint32_t t = 0; t < m.triangle_ball.size(); ++t) {
      const std::uint32_t b = m.triangle_ball[t];
      if (ball_group[b] != g) {  // a ball's triangles are one run in its group's mesh
        ball_group[b] = g;
        ball_first[b] = t;
      }
    }
    groups[g]->new_index.assign(m.positions.size() / 3, kNoGroup);
  }
  out.positions.resize(3 * vertices);
  out.vertex_balls.resize(3 * vertices);
  out.triangles.resize(3 * triangles);
  out.triangle_ball.resize(triangles);
  std::uint32_t next_vertex = 0;
  std::size_t next_triangle = 0;
  for (std::uint32_t b = 0; b < balls; ++b) {
    if (ball_group[b] == kNoGroup) continue;
    MeshGroup& g = *groups[ball_group[b]];
    const Mesh& m = g.mesh;
    for (std::size_t t = ball_first[b]; t < m.triangle_ball.size() && m.triangle_ball[t] == b; ++t) {
      for (int c = 0; c < 3; ++c) {
        const std::uint32_t v = m.triangles[3 * t + std::size_t(c)];
        if (g.new_index[v] == kNoGroup) {
          g.new_index[v] = next_vertex;
          g.motion.apply(&m.positions[3 * std::size_t(v)], &out.positions[3 * std::size_t(next_vertex)]);
          for (int k = 0; k < 3; ++k)
            out.vertex_balls[3 * std::size_t(next_vertex) + std::size_t(k)] = m.vertex_balls[3 * std::size_t(v) + std::size_t(k)];
          ++next_vertex;
        }
        out.triangles[3 * next_triangle + std::size_t(c)] = g.new_index[v];
      }
      out.triangle_ball[next_triangle++] = b;
    }
  }
  // Every vertex of a group's mesh is used by one of its triangles (build_mesh drops others).
  out.positions.resize(3 * std::size_t(next_vertex));
  out.vertex_balls.resize(3 * std::size_t(next_vertex));
}

void add_group_stats(const BuildStats& g, BuildStats& st) {
  add_build_counts(g, st);
  st.merged_vertices += g.merged_vertices;
  st.topology.components += g.topology.components;
  st.topology.tunnels += g.topology.tunnels;
  st.topology.voids += g.topology.voids;
}

}  // namespace ballmesh::detail
