// SPDX-License-Identifier: GPL-3.0-or-later
// Uniform area sampling of a triangle mesh.
#include <ballmesh/surface.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <random>
#include <string>

namespace ballmesh {
namespace {

// std::mt19937_64 is specified bit for bit; std's distributions are not, so the conversion
// to [0, 1) is ours.
double unit(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

double triangle_area(const double* p, const double* q, const double* r) {
  const double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
  const double v[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
  const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  return 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

}  // namespace

Status sample_surface(const Mesh& mesh, std::uint32_t count, std::uint64_t seed, SurfaceSamples& out) noexcept {
  out.positions.clear();
  out.triangle.clear();
  try {
    const std::size_t nt = mesh.triangle_count();
    const std::size_t nv = mesh.vertex_count();
    std::vector<double> cumulative(nt);
    double total = 0;
    for (std::size_t t = 0; t < nt; ++t) {
      const std::uint32_t* v = &mesh.triangles[3 * t];
      if (v[0] >= nv || v[1] >= nv || v[2] >= nv)
        return {StatusCode::InvalidArgument, "triangle " + std::to_string(t) + " refers to a vertex out of range"};
      const double a = triangle_area(&mesh.positions[3 * v[0]], &mesh.positions[3 * v[1]], &mesh.positions[3 * v[2]]);
      if (!std::isfinite(a)) return {StatusCode::InvalidArgument, "triangle " + std::to_string(t) + " has a non-finite corner"};
      total += a;
      cumulative[t] = total;
    }
    if (!(total > 0)) return {StatusCode::InvalidArgument, "the mesh has no area to sample"};
    std::mt19937_64 rng(seed);
    out.positions.reserve(3 * std::size_t(count));
    out.triangle.reserve(count);
    for (std::uint32_t i = 0; i < count; ++i) {
      // The first triangle whose cumulative area exceeds the draw: zero-area triangles repeat
      // their predecessor's value and are never chosen.
      const double pick = unit(rng) * total;
      std::size_t t = std::size_t(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
      t = std::min(t, nt - 1);
      while (t > 0 && cumulative[t] == cumulative[t - 1]) --t;  // only reachable by rounding at the end
      const double s = std::sqrt(unit(rng)), w = unit(rng);
      const double a = 1 - s, b = s * (1 - w), c = s * w;
      const std::uint32_t* v = &mesh.triangles[3 * t];
      for (int k = 0; k < 3; ++k)
        out.positions.push_back(a * mesh.positions[3 * v[0] + k] + b * mesh.positions[3 * v[1] + k] +
                                c * mesh.positions[3 * v[2] + k]);
      out.triangle.push_back(std::uint32_t(t));
    }
    return Status::success();
  } catch (const std::bad_alloc&) {
    out.positions.clear();
    out.triangle.clear();
    return Status::failure(StatusCode::OutOfMemory, "out of memory");
  }
}

}  // namespace ballmesh
