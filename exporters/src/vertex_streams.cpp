// SPDX-License-Identifier: GPL-3.0-or-later
#include "vertex_streams.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

namespace ballmesh::exporters::detail {
namespace {

struct Ball {
  double c[3], r;
};

Ball ball_at(const BallsView& balls, std::uint32_t i) {
  double b[4];
  read_ball(balls, i, b);
  return {{b[0], b[1], b[2]}, b[3]};
}

void sphere_normal(const double* p, const Ball& b, double n[3]) {
  double d[3] = {p[0] - b.c[0], p[1] - b.c[1], p[2] - b.c[2]};
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (int k = 0; k < 3; ++k) n[k] = len > 0 ? d[k] / len : (k == 2 ? 1.0 : 0.0);
}

// The sphere whose normal a corner takes: the triangle's ball when the corner lies on it (every
// corner of build_mesh's triangles does), else the one of the corner's balls facing most as
// the triangle does (a simplified mesh's triangles span several spheres).
std::uint32_t corner_ball(const Mesh& mesh, const BallsView& balls, std::size_t t, std::uint32_t v) {
  const std::uint32_t own = mesh.triangle_ball[t];
  const std::uint32_t* vb = &mesh.vertex_balls[3 * std::size_t(v)];
  if (vb[0] == own || vb[1] == own || vb[2] == own || vb[0] == Mesh::no_ball) return own;
  const double* p[3];
  for (int k = 0; k < 3; ++k) p[k] = &mesh.positions[3 * mesh.triangles[3 * t + std::size_t(k)]];
  const double e1[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
  const double e2[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
  const double face[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  std::uint32_t best = own;
  double best_dot = -HUGE_VAL;
  for (int k = 0; k < 3; ++k) {
    if (vb[k] == Mesh::no_ball || vb[k] >= balls.count) continue;
    double n[3];
    sphere_normal(&mesh.positions[3 * std::size_t(v)], ball_at(balls, vb[k]), n);
    const double d = n[0] * face[0] + n[1] * face[1] + n[2] * face[2];
    if (d > best_dot) {
      best_dot = d;
      best = vb[k];
    }
  }
  return best;
}

}  // namespace

Status build_vertex_streams(const Mesh& mesh, const BallsView& balls, NormalMode normals,
                            VertexStreams& out, const double* origin) {
  out = VertexStreams{};
  const std::size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
  if (nt == 0) return {StatusCode::InvalidArgument, "the mesh has no triangles"};
  for (const std::uint32_t v : mesh.triangles)
    if (v >= nv) return {StatusCode::InvalidArgument, "a triangle index is out of range"};
  const bool have_triangle_ball = mesh.triangle_ball.size() == nt;
  if (normals != NormalMode::None) {
    if (!have_triangle_ball)
      return {StatusCode::InvalidArgument, "sphere normals need the mesh's per-triangle balls"};
    for (const std::uint32_t b : mesh.triangle_ball)
      if (b >= balls.count)
        return {StatusCode::InvalidArgument,
                "triangle ball " + std::to_string(b) + " is not among the " +
                    std::to_string(balls.count) + " balls given"};
  }

  // Bounding box centre: the node's translation, so float32 keeps its precision far away.
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (std::size_t v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], mesh.positions[3 * v + k]);
      hi[k] = std::max(hi[k], mesh.positions[3 * v + k]);
    }
  for (int k = 0; k < 3; ++k) {
    out.origin[k] = origin ? origin[k] : 0.5 * (lo[k] + hi[k]);
    out.half_extent = std::max(out.half_extent, 0.5 * (hi[k] - lo[k]));
  }
  out.diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                           (hi[2] - lo[2]) * (hi[2] - lo[2]));

  // Output vertices: one per (vertex, ball) for exact normals, one per vertex otherwise, in
  // order of first use by the triangles.
  std::vector<std::uint32_t> source;  // mesh vertex of each output vertex
  std::vector<std::uint32_t> ball;    // ball of each output vertex
  out.indices.resize(3 * nt);
  if (normals == NormalMode::Exact) {
    std::unordered_map<std::uint64_t, std::uint32_t> index;
    index.reserve(2 * nv);
    const bool have_vertex_balls = mesh.vertex_balls.size() == 3 * nv;
    for (std::size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = mesh.triangles[3 * t + k];
        const std::uint32_t b = have_vertex_balls ? corner_ball(mesh, balls, t, v) : mesh.triangle_ball[t];
        const auto key = (std::uint64_t(v) << 32) | b;
        const auto [it, added] = index.emplace(key, std::uint32_t(source.size()));
        if (added) {
          source.push_back(v);
          ball.push_back(b);
        }
        out.indices[3 * t + k] = it->second;
      }
  } else {
    std::vector<std::uint32_t> remap(nv, Mesh::no_ball);
    for (std::size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = mesh.triangles[3 * t + k];
        if (remap[v] == Mesh::no_ball) {
          remap[v] = std::uint32_t(source.size());
          source.push_back(v);
          ball.push_back(mesh.vertex_balls.size() == 3 * nv ? mesh.vertex_balls[3 * v]
                         : have_triangle_ball            ? mesh.triangle_ball[t]
                                                          : 0u);
        }
        out.indices[3 * t + k] = remap[v];
      }
  }

  const std::size_t n = source.size();
  out.positions.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      out.positions[3 * i + k] = float(mesh.positions[3 * source[i] + k] - out.origin[k]);
  out.balls = ball;
  out.source = source;

  if (normals == NormalMode::Exact) {
    out.normals.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      double nrm[3];
      sphere_normal(&mesh.positions[3 * source[i]], ball_at(balls, ball[i]), nrm);
      for (int k = 0; k < 3; ++k) out.normals[3 * i + k] = float(nrm[k]);
    }
  } else if (normals == NormalMode::Smooth) {
    // Area-weighted mean of the sphere normals of the triangles around each vertex.
    std::vector<double> sum(3 * n, 0.0);
    for (std::size_t t = 0; t < nt; ++t) {
      const double* p[3];
      for (int k = 0; k < 3; ++k) p[k] = &mesh.positions[3 * mesh.triangles[3 * t + k]];
      const double e1[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
      const double e2[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
      const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
                   cz = e1[0] * e2[1] - e1[1] * e2[0];
      const double area = 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
      const Ball b = ball_at(balls, mesh.triangle_ball[t]);
      for (int k = 0; k < 3; ++k) {
        double nrm[3];
        sphere_normal(p[k], b, nrm);
        for (int c = 0; c < 3; ++c) sum[3 * out.indices[3 * t + k] + c] += area * nrm[c];
      }
    }
    out.normals.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const double len = std::sqrt(sum[3 * i] * sum[3 * i] + sum[3 * i + 1] * sum[3 * i + 1] +
                                   sum[3 * i + 2] * sum[3 * i + 2]);
      for (int k = 0; k < 3; ++k)
        out.normals[3 * i + k] = len > 0 ? float(sum[3 * i + k] / len) : (k == 2 ? 1.0f : 0.0f);
    }
  }
  // Unit length in float, as the validator checks.
  for (std::size_t i = 0; i < out.normals.size(); i += 3) {
    const float len = std::sqrt(out.normals[i] * out.normals[i] + out.normals[i + 1] * out.normals[i + 1] +
                                out.normals[i + 2] * out.normals[i + 2]);
    for (int k = 0; k < 3; ++k) out.normals[i + k] /= len;
  }
  return Status::success();
}

}  // namespace ballmesh::exporters::detail
