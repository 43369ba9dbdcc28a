// SPDX-License-Identifier: GPL-3.0-or-later
// OpenGL 3.3 core drawing of the viewer's scene: the mesh (exact or smooth normals, plain or
// coloured by deviation, optional wireframe) and the balls as translucent instanced spheres.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>

#include <ballmesh/balls.h>
#include <ballmesh/mesh.h>

namespace ballmesh::viewer {

struct DrawSettings {
  bool show_mesh = true, show_balls = false, wireframe = false;
  bool smooth_normals = false;
  bool deviation_colours = true;
  double deviation_scale = 0;  // deviation at the top of the colour bar
  float ball_alpha = 0.3f;
};

// The colour map: 0 blue, through green and yellow, to 1 red (the shader's, for the bar).
void deviation_colour(float t, float rgb[3]);

class GlRenderer {
 public:
  GlRenderer();  // needs a current OpenGL 3.3 context
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  // `deviation`: per triangle (may be empty). Normals come from each triangle's ball
  // (exact) and from the area-weighted average at each vertex (smooth).
  void upload(const Balls& balls, const Mesh& mesh, const std::vector<float>& deviation);
  void draw(const glm::mat4& view, const glm::mat4& projection, const DrawSettings& settings) const;

 private:
  unsigned mesh_program_ = 0, ball_program_ = 0;
  unsigned mesh_vao_ = 0, mesh_vbo_ = 0, ball_vao_ = 0, sphere_vbo_ = 0, sphere_ibo_ = 0, instance_vbo_ = 0;
  int mesh_vertices_ = 0, sphere_indices_ = 0, balls_ = 0;
};

}  // namespace ballmesh::viewer
