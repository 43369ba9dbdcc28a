// SPDX-License-Identifier: GPL-3.0-or-later
// Posing a rig: sampling its animation channels as glTF 2.0 §3.11 defines, and the world
// matrices, joint matrices and balls of the pose.
#include <ballmesh/importers/rig.h>

#include <algorithm>
#include <cmath>
#include <new>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "gltf/gltf_data.h"

namespace ballmesh::importers {
namespace {

using detail::from_mat4;
using detail::to_mat4;

// The interval [k, k+1] of `times` holding t, and where in it t lies (t clamped to the keys).
void locate(const std::vector<float>& times, double t, std::size_t& k, double& u) {
  const std::size_t n = times.size();
  if (n == 1 || t <= times.front()) {
    k = 0;
    u = 0;
    return;
  }
  if (t >= times.back()) {
    k = n - 1;
    u = 0;
    return;
  }
  k = std::size_t(std::upper_bound(times.begin(), times.end(), float(t)) - times.begin()) - 1;
  // upper_bound on the float key: t between two floats may land on either side of a key.
  while (k > 0 && double(times[k]) > t) --k;
  while (k + 2 < n && double(times[k + 1]) <= t) ++k;
  u = (t - times[k]) / (double(times[k + 1]) - times[k]);
}

glm::dquat slerp_short(glm::dquat a, glm::dquat b, double u) {
  double d = glm::dot(a, b);
  if (d < 0) {
    b = -b;
    d = -d;
  }
  if (d > 1 - 1e-12) return glm::normalize(a * (1 - u) + b * u);
  const double theta = std::acos(std::min(d, 1.0));
  const double s = std::sin(theta);
  return a * (std::sin((1 - u) * theta) / s) + b * (std::sin(u * theta) / s);
}

// The channel's value at t: 3 or 4 components into out.
void sample(const AnimationChannel& c, double t, double out[4]) {
  const int w = c.property == AnimatedProperty::Rotation ? 4 : 3;
  const bool cubic = c.interpolation == Interpolation::CubicSpline;
  const std::size_t stride = std::size_t(w) * (cubic ? 3 : 1);
  const std::size_t off = cubic ? std::size_t(w) : 0;  // the value within a key's triple
  std::size_t k;
  double u;
  locate(c.times, t, k, u);
  const float* v0 = &c.values[k * stride + off];
  if (u == 0 || k + 1 >= c.times.size() || c.interpolation == Interpolation::Step) {
    for (int i = 0; i < w; ++i) out[i] = v0[i];
  } else if (!cubic) {
    const float* v1 = &c.values[(k + 1) * stride];
    if (w == 4) {
      const glm::dquat q = slerp_short(glm::dquat(v0[3], v0[0], v0[1], v0[2]), glm::dquat(v1[3], v1[0], v1[1], v1[2]), u);
      out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
    } else {
      for (int i = 0; i < w; ++i) out[i] = (1 - u) * v0[i] + u * v1[i];
    }
  } else {
    const double td = double(c.times[k + 1]) - c.times[k];
    const float* b0 = &c.values[k * stride + 2 * std::size_t(w)];   // out-tangent of key k
    const float* a1 = &c.values[(k + 1) * stride];                  // in-tangent of key k+1
    const float* v1 = &c.values[(k + 1) * stride + std::size_t(w)];
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    for (int i = 0; i < w; ++i) out[i] = h00 * v0[i] + h10 * td * b0[i] + h01 * v1[i] + h11 * td * a1[i];
  }
  if (w == 4) {
    const double len = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
    if (len > 0)
      for (int i = 0; i < 4; ++i) out[i] /= len;
  }
}

}  // namespace

namespace detail {
void axis_scales(const glm::dmat4& m, double s[3]) {
  for (int k = 0; k < 3; ++k) s[k] = glm::length(glm::dvec3(m[k]));
}
double mean_scale(const double s[3]) { return s[0] == s[1] && s[1] == s[2] ? s[0] : (s[0] + s[1] + s[2]) / 3.0; }
}  // namespace detail

Status pose_nodes(const Rig& rig, int animation, double time, std::vector<double>& world) noexcept {
  try {
    if (animation >= int(rig.animations.size()))
      return {StatusCode::InvalidArgument, "animation " + std::to_string(animation) + " is out of range"};
    if (!std::isfinite(time)) return {StatusCode::InvalidArgument, "the time is not finite"};
    std::vector<RigNode> local(rig.nodes);
    if (animation >= 0) {
      for (const AnimationChannel& c : rig.animations[std::size_t(animation)].channels) {
        if (c.node >= local.size()) return {StatusCode::InvalidArgument, "a channel's node is out of range"};
        double v[4];
        sample(c, time, v);
        RigNode& n = local[c.node];
        if (c.property == AnimatedProperty::Translation) std::copy(v, v + 3, n.translation);
        else if (c.property == AnimatedProperty::Rotation) std::copy(v, v + 4, n.rotation);
        else std::copy(v, v + 3, n.scale);
      }
    }
    const std::size_t nn = local.size();
    world.assign(16 * nn, 0.0);
    std::vector<std::uint8_t> done(nn, 0);
    std::vector<std::uint32_t> chain;
    for (std::size_t i = 0; i < nn; ++i) {
      // Parents first: walk up to the first node done (or a root), then back down.
      chain.clear();
      for (std::int64_t p = std::int64_t(i); p >= 0 && !done[std::size_t(p)]; p = local[std::size_t(p)].parent) {
        chain.push_back(std::uint32_t(p));
        if (chain.size() > nn) return {StatusCode::InvalidArgument, "the node hierarchy has a cycle"};
      }
      for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
        const RigNode& n = local[*it];
        const glm::dmat4 parent = n.parent >= 0 ? to_mat4(&world[16 * std::size_t(n.parent)]) : glm::dmat4(1.0);
        from_mat4(parent * detail::local_matrix(n), &world[16 * std::size_t(*it)]);
        done[*it] = 1;
      }
    }
    return Status::success();
  } catch (const std::bad_alloc&) {
    return Status::failure(StatusCode::OutOfMemory, "out of memory while posing the rig");
  } catch (...) {
    return Status::failure(StatusCode::Internal, "unexpected error while posing the rig");
  }
}

Status joint_matrices(const Rig& rig, const std::vector<double>& rest, const std::vector<double>& posed,
                      std::vector<double>& out) noexcept {
  try {
    if (rest.size() != 16 * rig.nodes.size() || posed.size() != rest.size())
      return {StatusCode::InvalidArgument, "joint_matrices needs a world matrix per node for both poses"};
    out.assign(16 * rig.joints.size(), 0.0);
    for (std::size_t k = 0; k < rig.joints.size(); ++k) {
      const std::size_t n = rig.joints[k];
      if (n >= rig.nodes.size()) return {StatusCode::InvalidArgument, "a joint's node is out of range"};
      from_mat4(to_mat4(&posed[16 * n]) * glm::inverse(to_mat4(&rest[16 * n])), &out[16 * k]);
    }
    return Status::success();
  } catch (...) {
    return Status::failure(StatusCode::OutOfMemory, "out of memory while computing joint matrices");
  }
}

Status pose_balls(const Rig& rig, const std::vector<double>& posed, Balls& out) noexcept {
  try {
    const std::size_t n = rig.ball_nodes.size();
    if (rig.ball_local.size() != 4 * n) return {StatusCode::InvalidArgument, "the rig's balls are incomplete"};
    if (posed.size() != 16 * rig.nodes.size())
      return {StatusCode::InvalidArgument, "pose_balls needs a world matrix per node"};
    out.xyzr.resize(4 * n);
    out.joints.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (rig.ball_nodes[i] >= rig.nodes.size()) return {StatusCode::InvalidArgument, "a ball's node is out of range"};
      const glm::dmat4 m = to_mat4(&posed[16 * rig.ball_nodes[i]]);
      double s[3];
      detail::axis_scales(m, s);
      const double big = std::max({s[0], s[1], s[2]}), small = std::min({s[0], s[1], s[2]});
      if (!(small > 0) || big - small > kUniformScaleTolerance * big) {
        const RigNode& node = rig.nodes[rig.ball_nodes[i]];
        return {StatusCode::InvalidArgument,
                "ball " + std::to_string(i) + " (node " + std::to_string(rig.ball_nodes[i]) +
                    (node.name.empty() ? "" : " '" + node.name + "'") + "): the pose scales it non-uniformly (" +
                    std::to_string(s[0]) + ", " + std::to_string(s[1]) + ", " + std::to_string(s[2]) +
                    "): it would be an ellipsoid"};
      }
      const double* l = &rig.ball_local[4 * i];
      const glm::dvec4 c = m * glm::dvec4(l[0], l[1], l[2], 1.0);
      out.xyzr[4 * i] = c.x;
      out.xyzr[4 * i + 1] = c.y;
      out.xyzr[4 * i + 2] = c.z;
      out.xyzr[4 * i + 3] = l[3] * detail::mean_scale(s);
    }
    return Status::success();
  } catch (...) {
    return Status::failure(StatusCode::OutOfMemory, "out of memory while posing the balls");
  }
}

std::vector<double> animation_check_times(const Animation& animation, int between) {
  std::vector<double> keys;
  for (const AnimationChannel& c : animation.channels) keys.insert(keys.end(), c.times.begin(), c.times.end());
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<double> out;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    out.push_back(keys[k]);
    if (k + 1 < keys.size())
      for (int j = 1; j <= between; ++j) out.push_back(keys[k] + (keys[k + 1] - keys[k]) * j / (between + 1));
  }
  return out;
}

}  // namespace ballmesh::importers
