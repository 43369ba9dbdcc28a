// SPDX-License-Identifier: GPL-3.0-or-later
#include "remesh/rigid_motion.h"

#include <cmath>

namespace ballmesh::detail {
namespace {

double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// An orthonormal frame (columns e[0], e[1], e[2]) from three points; false when p1 = p0.
// Nearly collinear points take a perpendicular chosen from e[0] alone: the balls then lie
// near one line, and the check of every centre decides whether the turn about it matters.
bool frame_of(const double* p0, const double* p1, const double* p2, double e[3][3]) {
  double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  const double lu = std::sqrt(dot(u, u));
  if (!(lu > 0)) return false;
  for (double& x : u) x /= lu;
  double v[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
  const double along = dot(v, u);
  for (int k = 0; k < 3; ++k) v[k] -= along * u[k];
  double lv = std::sqrt(dot(v, v));
  if (!(lv > 1e-6 * lu)) {
    // Any unit vector across u: from the axis u is least along.
    const int axis = std::fabs(u[0]) <= std::fabs(u[1]) && std::fabs(u[0]) <= std::fabs(u[2]) ? 0
                     : std::fabs(u[1]) <= std::fabs(u[2])                                     ? 1
                                                                                              : 2;
    double a[3] = {0, 0, 0};
    a[axis] = 1;
    const double t = dot(a, u);
    for (int k = 0; k < 3; ++k) v[k] = a[k] - t * u[k];
    lv = std::sqrt(dot(v, v));
  }
  for (double& x : v) x /= lv;
  const double w[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  for (int k = 0; k < 3; ++k) {
    e[k][0] = u[k];
    e[k][1] = v[k];
    e[k][2] = w[k];
  }
  return true;
}

}  // namespace

void choose_anchors(const std::vector<double>& xyzr, std::uint32_t anchors[3]) {
  const std::size_t m = xyzr.size() / 4;
  anchors[0] = anchors[1] = anchors[2] = 0;
  const double* p0 = &xyzr[0];
  double best = -1;
  for (std::uint32_t k = 0; k < m; ++k) {
    const double d[3] = {xyzr[4 * k] - p0[0], xyzr[4 * k + 1] - p0[1], xyzr[4 * k + 2] - p0[2]};
    if (dot(d, d) > best) {
      best = dot(d, d);
      anchors[1] = k;
    }
  }
  const double* p1 = &xyzr[4 * anchors[1]];
  double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  const double lu = std::sqrt(dot(u, u));
  if (!(lu > 0)) return;
  for (double& x : u) x /= lu;
  best = -1;
  for (std::uint32_t k = 0; k < m; ++k) {
    double d[3] = {xyzr[4 * k] - p0[0], xyzr[4 * k + 1] - p0[1], xyzr[4 * k + 2] - p0[2]};
    const double along = dot(d, u);
    for (int c = 0; c < 3; ++c) d[c] -= along * u[c];
    if (dot(d, d) > best) {
      best = dot(d, d);
      anchors[2] = k;
    }
  }
}

bool moved_rigidly(const std::vector<double>& cached, const std::vector<double>& now,
                   const std::vector<std::uint32_t>& ids, const std::uint32_t anchors[3], double tolerance,
                   RigidMotion& motion) {
  const std::size_t m = ids.size();
  motion = RigidMotion{};
  bool same = true;
  for (std::size_t k = 0; k < m && same; ++k)
    for (int c = 0; c < 4; ++c) same = same && cached[4 * k + c] == now[4 * std::size_t(ids[k]) + c];
  if (same) return true;
  for (std::size_t k = 0; k < m; ++k)
    if (cached[4 * k + 3] != now[4 * std::size_t(ids[k]) + 3]) return false;
  motion.identity = false;
  const double* c0 = &cached[4 * anchors[0]];
  const double* n0 = &now[4 * std::size_t(ids[anchors[0]])];
  double e[3][3], f[3][3];
  const bool turns = frame_of(c0, &cached[4 * anchors[1]], &cached[4 * anchors[2]], e);
  if (turns != frame_of(n0, &now[4 * std::size_t(ids[anchors[1]])], &now[4 * std::size_t(ids[anchors[2]])], f))
    return false;
  if (turns)  // rotation = F E^T
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) motion.rotation[r][c] = f[r][0] * e[c][0] + f[r][1] * e[c][1] + f[r][2] * e[c][2];
  for (int k = 0; k < 3; ++k) {
    motion.from[k] = c0[k];
    motion.to[k] = n0[k];
  }
  const double limit = tolerance * tolerance;
  for (std::size_t k = 0; k < m; ++k) {
    double p[3];
    motion.apply(&cached[4 * k], p);
    const double* q = &now[4 * std::size_t(ids[k])];
    const double d[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
    if (!(dot(d, d) <= limit)) return false;
  }
  return true;
}

}  // namespace ballmesh::detail
