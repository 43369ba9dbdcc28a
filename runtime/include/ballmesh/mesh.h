// SPDX-License-Identifier: GPL-3.0-or-later
// The compact triangle mesh ballmesh produces.
#pragma once

#include <cstdint>
#include <vector>

namespace ballmesh {

// A closed, oriented triangle mesh: triangles are counter-clockwise seen from outside the
// material (outward normals); a shell around a void faces into the void.
struct Mesh {
  std::vector<double> positions;          // x, y, z per vertex, in the input's units and frame
  std::vector<std::uint32_t> triangles;   // 3 vertex indices per triangle
  // Per vertex: the first ball the vertex lies on, and for vertices on an arc or at a
  // boundary vertex the other balls (UINT32_MAX when absent). 3 entries per vertex.
  std::vector<std::uint32_t> vertex_balls;
  std::vector<std::uint32_t> triangle_ball;  // per triangle: the ball whose sphere it approximates

  static constexpr std::uint32_t no_ball = 0xFFFFFFFFu;

  std::size_t vertex_count() const noexcept { return positions.size() / 3; }
  std::size_t triangle_count() const noexcept { return triangles.size() / 3; }
  void clear() noexcept {
    positions.clear(); triangles.clear(); vertex_balls.clear(); triangle_ball.clear();
  }
};

}  // namespace ballmesh
