// SPDX-License-Identifier: GPL-3.0-or-later
// An orbit camera around a target: drag to orbit, drag with the right button to pan, scroll
// to zoom. Framed on a bounding sphere.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace ballmesh::viewer {

struct OrbitCamera {
  glm::dvec3 target{0.0};
  double distance = 3, yaw = 0.7, pitch = 0.45;  // radians
  double radius = 1;                               // of what is framed: sets near and far

  void frame(const glm::dvec3& centre, double bounding_radius) {
    target = centre;
    radius = std::max(bounding_radius, 1e-12);
    distance = radius / std::sin(0.5 * kFov) * 1.05;
  }
  glm::dvec3 eye() const {
    return target + distance * glm::dvec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
  }
  glm::dmat4 view() const { return glm::lookAt(eye(), target, glm::dvec3(0, 1, 0)); }
  glm::dmat4 projection(double aspect) const {
    const double near_plane = std::max(distance - 2 * radius, distance * 1e-3);
    return glm::perspective(kFov, aspect, near_plane, distance + 2 * radius);
  }
  void orbit(double dx, double dy) {  // in pixels
    yaw -= dx * 0.008;
    pitch = std::clamp(pitch + dy * 0.008, -1.55, 1.55);
  }
  void pan(double dx, double dy, double viewport_height) {
    const glm::dmat4 v = view();
    const glm::dvec3 right(v[0][0], v[1][0], v[2][0]), up(v[0][1], v[1][1], v[2][1]);
    const double per_pixel = 2 * distance * std::tan(0.5 * kFov) / std::max(viewport_height, 1.0);
    target += (-dx * right + dy * up) * per_pixel;
  }
  void zoom(double steps) { distance = std::clamp(distance * std::pow(0.88, steps), radius * 0.05, radius * 50); }

  static constexpr double kFov = 0.7;  // vertical, radians
};

}  // namespace ballmesh::viewer
