// SPDX-License-Identifier: GPL-3.0-or-later
#include "gl_renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/vec3.hpp>

namespace ballmesh::viewer {
namespace {

// Mesh vertex: position, exact normal, smooth normal, deviation (0..1 of the bar, < 0 none).
constexpr int kMeshFloats = 10;

const char* kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 exact_normal;
layout(location = 2) in vec3 smooth_normal;
layout(location = 3) in float deviation;
uniform mat4 view_projection;
uniform int use_smooth;
out vec3 normal;
out float dev;
void main() {
  normal = use_smooth != 0 ? smooth_normal : exact_normal;
  dev = deviation;
  gl_Position = view_projection * vec4(position, 1.0);
}
)";

const char* kMeshFragment = R"(#version 330 core
in vec3 normal;
in float dev;
uniform vec3 light;
uniform int colour_mode;  // 0 plain, 1 deviation, 2 wireframe
uniform float scale;
out vec4 colour;
vec3 ramp(float t) {
  t = clamp(t, 0.0, 1.0);
  return t < 0.5 ? mix(vec3(0.15, 0.3, 0.95), vec3(0.2, 0.85, 0.3), t * 2.0)
                 : mix(vec3(0.95, 0.85, 0.2), vec3(0.9, 0.15, 0.1), t * 2.0 - 1.0);
}
void main() {
  if (colour_mode == 2) { colour = vec4(0.05, 0.05, 0.08, 1.0); return; }
  vec3 n = normalize(gl_FrontFacing ? normal : -normal);
  float lambert = 0.25 + 0.75 * max(dot(n, light), 0.0);
  vec3 base = colour_mode == 1 && dev >= 0.0 ? ramp(dev / scale) : vec3(0.78, 0.74, 0.68);
  colour = vec4(base * lambert, 1.0);
}
)";

const char* kBallVertex = R"(#version 330 core
layout(location = 0) in vec3 unit;
layout(location = 1) in vec4 ball;  // centre, radius
uniform mat4 view_projection;
out vec3 normal;
void main() {
  normal = unit;
  gl_Position = view_projection * vec4(ball.xyz + ball.w * unit, 1.0);
}
)";

const char* kBallFragment = R"(#version 330 core
in vec3 normal;
uniform vec3 light;
uniform float alpha;
out vec4 colour;
void main() {
  float lambert = 0.3 + 0.7 * max(dot(normalize(normal), light), 0.0);
  colour = vec4(vec3(0.35, 0.6, 0.95) * lambert, alpha);
}
)";

unsigned compile(GLenum type, const char* source) {
  const unsigned s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader: ") + log);
  }
  return s;
}

unsigned program(const char* vertex, const char* fragment) {
  const unsigned p = glCreateProgram(), v = compile(GL_VERTEX_SHADER, vertex), f = compile(GL_FRAGMENT_SHADER, fragment);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("shader program does not link");
  return p;
}

// A unit icosphere, subdivided twice (320 triangles).
void unit_sphere(std::vector<float>& vertices, std::vector<unsigned>& indices) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  std::vector<glm::vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<unsigned> f = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
                             3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  for (glm::vec3& p : v) p = glm::normalize(p);
  for (std::size_t k = 0; k < f.size(); k += 3)  // counter-clockwise from outside, for culling
    if (glm::dot(glm::cross(v[f[k + 1]] - v[f[k]], v[f[k + 2]] - v[f[k]]), v[f[k]] + v[f[k + 1]] + v[f[k + 2]]) < 0)
      std::swap(f[k + 1], f[k + 2]);
  for (int round = 0; round < 2; ++round) {
    std::vector<unsigned> next;
    for (std::size_t k = 0; k < f.size(); k += 3) {
      unsigned m[3];
      for (int e = 0; e < 3; ++e) {
        v.push_back(glm::normalize(v[f[k + std::size_t(e)]] + v[f[k + std::size_t((e + 1) % 3)]]));
        m[e] = unsigned(v.size() - 1);
      }
      next.insert(next.end(), {f[k], m[0], m[2], m[0], f[k + 1], m[1], m[2], m[1], f[k + 2], m[0], m[1], m[2]});
    }
    f = std::move(next);
  }
  for (const glm::vec3& p : v) vertices.insert(vertices.end(), {p.x, p.y, p.z});
  indices = std::move(f);
}

}  // namespace

void deviation_colour(float t, float rgb[3]) {
  t = std::clamp(t, 0.0f, 1.0f);
  const glm::vec3 c = t < 0.5f ? glm::mix(glm::vec3(0.15f, 0.3f, 0.95f), glm::vec3(0.2f, 0.85f, 0.3f), t * 2)
                               : glm::mix(glm::vec3(0.95f, 0.85f, 0.2f), glm::vec3(0.9f, 0.15f, 0.1f), t * 2 - 1);
  rgb[0] = c.x;
  rgb[1] = c.y;
  rgb[2] = c.z;
}

GlRenderer::GlRenderer() {
  mesh_program_ = program(kMeshVertex, kMeshFragment);
  ball_program_ = program(kBallVertex, kBallFragment);
  glGenVertexArrays(1, &mesh_vao_);
  glGenBuffers(1, &mesh_vbo_);
  glBindVertexArray(mesh_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo_);
  const GLsizei stride = kMeshFloats * sizeof(float);
  const int offsets[4] = {0, 3, 6, 9}, sizes[4] = {3, 3, 3, 1};
  for (GLuint a = 0; a < 4; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, sizes[a], GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(std::size_t(offsets[a]) * sizeof(float)));
  }
  std::vector<float> sphere;
  std::vector<unsigned> indices;
  unit_sphere(sphere, indices);
  sphere_indices_ = int(indices.size());
  glGenVertexArrays(1, &ball_vao_);
  glGenBuffers(1, &sphere_vbo_);
  glGenBuffers(1, &sphere_ibo_);
  glGenBuffers(1, &instance_vbo_);
  glBindVertexArray(ball_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, sphere_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(sphere.size() * sizeof(float)), sphere.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, sphere_ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(unsigned)), indices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, instance_vbo_);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  glVertexAttribDivisor(1, 1);
  glBindVertexArray(0);
}

GlRenderer::~GlRenderer() {
  const unsigned buffers[4] = {mesh_vbo_, sphere_vbo_, sphere_ibo_, instance_vbo_}, arrays[2] = {mesh_vao_, ball_vao_};
  glDeleteBuffers(4, buffers);
  glDeleteVertexArrays(2, arrays);
  glDeleteProgram(mesh_program_);
  glDeleteProgram(ball_program_);
}

void GlRenderer::upload(const Balls& balls, const Mesh& mesh, const std::vector<float>& deviation) {
  const std::size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
  std::vector<glm::dvec3> smooth(nv, glm::dvec3(0.0));
  auto at = [&](std::uint32_t v) { return glm::dvec3(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]); };
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t* f = &mesh.triangles[3 * t];
    const glm::dvec3 n = glm::cross(at(f[1]) - at(f[0]), at(f[2]) - at(f[0]));  // area weighted
    for (int k = 0; k < 3; ++k) smooth[f[k]] += n;
  }
  std::vector<float> data;
  data.reserve(nt * 3 * kMeshFloats);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t* f = &mesh.triangles[3 * t];
    const glm::dvec3 face = glm::normalize(glm::cross(at(f[1]) - at(f[0]), at(f[2]) - at(f[0])));
    const std::uint32_t b = t < mesh.triangle_ball.size() ? mesh.triangle_ball[t] : Mesh::no_ball;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 p = at(f[k]);
      glm::dvec3 exact = face;
      if (b < balls.size()) exact = glm::normalize(p - glm::dvec3(balls.xyzr[4 * b], balls.xyzr[4 * b + 1], balls.xyzr[4 * b + 2]));
      const double sl = glm::length(smooth[f[k]]);
      const glm::dvec3 s = sl > 0 ? smooth[f[k]] / sl : face;
      data.insert(data.end(), {float(p.x), float(p.y), float(p.z), float(exact.x), float(exact.y), float(exact.z), float(s.x),
                               float(s.y), float(s.z), t < deviation.size() ? deviation[t] : -1.0f});
    }
  }
  mesh_vertices_ = int(nt * 3);
  glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
  std::vector<float> instances(balls.xyzr.begin(), balls.xyzr.end());
  balls_ = int(balls.size());
  glBindBuffer(GL_ARRAY_BUFFER, instance_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(instances.size() * sizeof(float)), instances.data(), GL_STATIC_DRAW);
}

void GlRenderer::draw(const glm::mat4& view, const glm::mat4& projection, const DrawSettings& s) const {
  const glm::mat4 vp = projection * view;
  // A light over the viewer's right shoulder, fixed to the camera.
  const glm::vec3 light = glm::normalize(glm::vec3(glm::inverse(view) * glm::vec4(0.4f, 0.6f, 1.0f, 0.0f)));
  glEnable(GL_DEPTH_TEST);
  if (s.show_mesh && mesh_vertices_ > 0) {
    glUseProgram(mesh_program_);
    glUniformMatrix4fv(glGetUniformLocation(mesh_program_, "view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
    glUniform3fv(glGetUniformLocation(mesh_program_, "light"), 1, glm::value_ptr(light));
    glUniform1i(glGetUniformLocation(mesh_program_, "use_smooth"), s.smooth_normals ? 1 : 0);
    glUniform1f(glGetUniformLocation(mesh_program_, "scale"), float(std::max(s.deviation_scale, 1e-30)));
    glUniform1i(glGetUniformLocation(mesh_program_, "colour_mode"), s.deviation_colours ? 1 : 0);
    glBindVertexArray(mesh_vao_);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);  // the wireframe drawn next stays in front of its faces
    glDrawArrays(GL_TRIANGLES, 0, mesh_vertices_);
    glDisable(GL_POLYGON_OFFSET_FILL);
    if (s.wireframe) {
      glUniform1i(glGetUniformLocation(mesh_program_, "colour_mode"), 2);
      glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
      glDrawArrays(GL_TRIANGLES, 0, mesh_vertices_);
      glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    }
  }
  if (s.show_balls && balls_ > 0) {
    // Translucent: blended over the mesh, not hiding each other in the depth buffer.
    glUseProgram(ball_program_);
    glUniformMatrix4fv(glGetUniformLocation(ball_program_, "view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
    glUniform3fv(glGetUniformLocation(ball_program_, "light"), 1, glm::value_ptr(light));
    glUniform1f(glGetUniformLocation(ball_program_, "alpha"), s.ball_alpha);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glEnable(GL_CULL_FACE);
    glBindVertexArray(ball_vao_);
    glDrawElementsInstanced(GL_TRIANGLES, sphere_indices_, GL_UNSIGNED_INT, nullptr, balls_);
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
  glBindVertexArray(0);
}

}  // namespace ballmesh::viewer
