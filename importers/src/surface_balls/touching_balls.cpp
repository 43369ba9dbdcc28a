// SPDX-License-Identifier: GPL-3.0-or-later
#include "surface_balls/touching_balls.h"

#include <cmath>

#include "polar/polar_stages.h"
#include "surface_balls/closest_points.h"

namespace ballmesh::importers::surface {
namespace {

double dot(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

std::array<double, 3> unit(std::array<double, 3> v) {
  const double l = std::sqrt(dot(v.data(), v.data()));
  if (l > 0)
    for (double& x : v) x /= l;
  return v;
}

// The distance from p to the segment ab.
double segment_distance(const double* p, const double* a, const double* b) {
  const double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, ap[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const double l2 = dot(ab, ab);
  const double t = l2 > 0 ? std::fmin(1.0, std::fmax(0.0, dot(ap, ab) / l2)) : 0.0;
  const double d[3] = {ap[0] - t * ab[0], ap[1] - t * ab[1], ap[2] - t * ab[2]};
  return std::sqrt(dot(d, d));
}

}  // namespace

TouchingBalls::TouchingBalls(const Mesh& mesh, const ClosestPoints& closest, const polar::MeshSide& side, double diagonal)
    : mesh_(mesh), closest_(closest), side_(side), diagonal_(diagonal) {
  offsets_.assign(mesh.positions.size() / 3 + 1, 0);
  for (const std::uint32_t v : mesh.triangles) ++offsets_[v + 1];
  for (std::size_t v = 1; v < offsets_.size(); ++v) offsets_[v] += offsets_[v - 1];
  triangles_.resize(mesh.triangles.size());
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) triangles_[fill[mesh.triangles[k]]++] = std::uint32_t(k / 3);
}

std::uint32_t TouchingBalls::vertex_at(const std::array<double, 3>& p, std::uint32_t t) const {
  const std::uint32_t* corner = &mesh_.triangles[3 * std::size_t(t)];
  for (int k = 0; k < 3; ++k) {
    const double* v = &mesh_.positions[3 * std::size_t(corner[k])];
    const double d[3] = {p[0] - v[0], p[1] - v[1], p[2] - v[2]};
    if (std::sqrt(dot(d, d)) <= kAt * diagonal_) return corner[k];
  }
  return kNoVertex;
}

std::array<double, 3> TouchingBalls::normal_at(const std::array<double, 3>& p, std::uint32_t t) const {
  const std::uint32_t* corner = &mesh_.triangles[3 * std::size_t(t)];
  std::array<double, 3> sum{};
  auto add = [&](std::uint32_t f) {
    const std::array<double, 3> n = unit(polar::face_normal(mesh_.positions, &mesh_.triangles[3 * std::size_t(f)]));
    for (int a = 0; a < 3; ++a) sum[std::size_t(a)] += n[std::size_t(a)];
  };
  if (const std::uint32_t v = vertex_at(p, t); v != kNoVertex) {
    for (std::uint32_t i = offsets_[v]; i < offsets_[v + 1]; ++i) add(triangles_[i]);
    return unit(sum);
  }
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t a = corner[k], b = corner[(k + 1) % 3];
    if (segment_distance(p.data(), &mesh_.positions[3 * std::size_t(a)], &mesh_.positions[3 * std::size_t(b)]) > kAt * diagonal_)
      continue;
    for (std::uint32_t i = offsets_[a]; i < offsets_[a + 1]; ++i) {
      const std::uint32_t* c = &mesh_.triangles[3 * std::size_t(triangles_[i])];
      if (c[0] == b || c[1] == b || c[2] == b) add(triangles_[i]);
    }
    return unit(sum);
  }
  add(t);
  return unit(sum);
}

bool TouchingBalls::near(const std::array<double, 3>& p, std::uint32_t t, double gap, std::array<double, 4>& out) const {
  std::vector<std::array<double, 3>> rays;
  const std::array<double, 3> n = normal_at(p, t);
  if (dot(n.data(), n.data()) > 0) rays.insert(rays.end(), {{-n[0], -n[1], -n[2]}, n});
  // At a vertex, also towards the mean of its neighbours: at a thin spike the normals nearly
  // cancel, and their mean points across the spike, not along it.
  if (const std::uint32_t v = vertex_at(p, t); v != kNoVertex) {
    std::array<double, 3> mean{};
    std::size_t count = 0;
    for (std::uint32_t i = offsets_[v]; i < offsets_[v + 1]; ++i)
      for (int j = 0; j < 3; ++j) {
        const std::uint32_t w = mesh_.triangles[3 * std::size_t(triangles_[i]) + std::size_t(j)];
        if (w == v) continue;
        for (int a = 0; a < 3; ++a) mean[std::size_t(a)] += mesh_.positions[3 * std::size_t(w) + std::size_t(a)];
        ++count;
      }
    const double* at = &mesh_.positions[3 * std::size_t(v)];
    const double k = double(count);
    if (count) {
      const std::array<double, 3> towards = unit({mean[0] / k - at[0], mean[1] / k - at[1], mean[2] / k - at[2]});
      if (dot(towards.data(), towards.data()) > 0) rays.push_back(towards);
    }
  }
  bool found = false;
  std::vector<double> c(3);
  for (const std::array<double, 3>& u : rays) {
    // The centre at distance s along the ray and its distance to the surface, when it is
    // inside and comes within `gap` of p; else a negative distance.
    auto radius_at = [&](double s) {
      for (int a = 0; a < 3; ++a) c[std::size_t(a)] = p[std::size_t(a)] + s * u[std::size_t(a)];
      const double d = closest_.query(ContextHooks{}, c)[0].distance;
      return s - d <= gap && side_.inside({c[0], c[1], c[2]}) ? d : -1.0;
    };
    double lo = 0, hi = diagonal_ / 8;
    if (radius_at(hi) >= 0) lo = hi;
    else
      for (int step = 0; step < 40; ++step) {
        const double s = (lo + hi) / 2;
        (radius_at(s) >= 0 ? lo : hi) = s;
      }
    const double r = lo > 0 ? radius_at(lo) : -1.0;
    if (!(r > 1e-6 * diagonal_) || (found && r * (1 - 1e-3) <= out[3])) continue;
    out = {c[0], c[1], c[2], r * (1 - 1e-3)};
    found = true;
  }
  return found;
}

bool TouchingBalls::join(const std::array<double, 4>& from, const double* to, std::vector<double>& out) const {
  const double d[3] = {to[0] - from[0], to[1] - from[1], to[2] - from[2]};
  const double length = std::sqrt(dot(d, d));
  std::vector<double> chain, c(3);
  double s = 0, r = from[3];
  for (int k = 0; k < 256; ++k) {
    if (length - s < r + to[3]) {  // this one overlaps `to`
      out.insert(out.end(), chain.begin(), chain.end());
      return true;
    }
    s += r;
    for (int a = 0; a < 3; ++a) c[std::size_t(a)] = from[std::size_t(a)] + s / length * d[a];
    r = closest_.query(ContextHooks{}, c)[0].distance * (1 - 1e-3);
    if (!(r > 1e-6 * diagonal_) || !side_.inside({c[0], c[1], c[2]})) return false;
    chain.insert(chain.end(), {c[0], c[1], c[2], r});
  }
  return false;
}

}  // namespace ballmesh::importers::surface
