// SPDX-License-Identifier: GPL-3.0-or-later
#include "embree/exposed_coverage.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "detail/ball_grid.h"
#include "detail/parallel.h"
#include "embree/sampler.h"
#include "embree/scenes.h"

namespace ballmesh::detail::embree {
namespace {

// Stages of the validator's sampling (embree/validate.cpp uses 1 to 6).
constexpr std::uint64_t kProbeStage = 7, kSharedStage = 8;
// Balls per wave between progress reports.
constexpr std::size_t kWave = 4096;

// A random rotation: an orthonormal, right-handed frame drawn from g.
void random_frame(Sampler& g, Vec3 frame[3]) {
  frame[2] = g.direction();
  for (;;) {
    const Vec3 d = g.direction();
    const Vec3 x = d - glm::dot(d, frame[2]) * frame[2];
    const double l = glm::length(x);
    if (l > 1e-3) {
      frame[0] = x / l;
      break;
    }
  }
  frame[1] = glm::cross(frame[2], frame[0]);
}

// Point k of n of the Fibonacci lattice on the unit sphere: n nearly equal areas, one point
// each, so every cap of area above about 4π·2/n holds a point.
Vec3 lattice_point(std::uint32_t k, std::uint32_t n, const Vec3 frame[3]) {
  constexpr double kGoldenAngle = 2.399963229728653;  // π(3 - √5)
  const double z = 1.0 - (2.0 * k + 1.0) / n;
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double phi = kGoldenAngle * k;
  return s * std::cos(phi) * frame[0] + s * std::sin(phi) * frame[1] + z * frame[2];
}

}  // namespace

bool measure_exposed_coverage(const CoverageRequest& rq, Progress& progress, CoverageResult& result) {
  result = CoverageResult{};
  const std::vector<Ball>& all = *rq.balls;
  // One ball per set of copies: the first in index order.
  std::vector<std::uint32_t> order(all.size());
  std::iota(order.begin(), order.end(), 0u);
  auto key = [&](std::uint32_t i) { return std::tie(all[i].c.x, all[i].c.y, all[i].c.z, all[i].r); };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key(a) != key(b) ? key(a) < key(b) : a < b;
  });
  std::vector<std::uint8_t> is_copy(all.size(), 0);
  for (std::size_t k = 1; k < order.size(); ++k)
    if (key(order[k]) == key(order[k - 1])) is_copy[order[k]] = 1;
  std::vector<Ball> distinct;
  std::vector<std::uint32_t> original;  // distinct -> index in `all`
  for (std::uint32_t i = 0; i < all.size(); ++i)
    if (!is_copy[i]) {
      distinct.push_back(all[i]);
      original.push_back(i);
    }
  const BallGrid grid(distinct);
  const std::size_t n = distinct.size();
  const ContextHooks& hooks = progress.hooks();
  // Distance to the mesh, 0 near an excluded point. They can be many (polar balls have
  // thousands of tiny pieces): looked through only for a point farther from the mesh than
  // twice the radius (the validator's threshold), which a good mesh never has.
  auto distance = [&](const Vec3& q) {
    const double d = distance_to_mesh(rq.mesh, *rq.positions, *rq.triangles, q);
    if (d > 2 * rq.excluded_radius && rq.excluded_points)
      for (const Vec3& x : *rq.excluded_points)
        if (glm::length(q - x) <= rq.excluded_radius) return 0.0;
    return d;
  };

  // 1. Probes: a rotated lattice on every sphere. Its exposed share gives the ball's exposed
  // area, which sets its share of the samples below.
  std::vector<double> exposed_area(n, 0), ball_max(n, 0);
  const std::uint32_t probes = rq.probes_per_ball;
  for (std::size_t first = 0; first < n; first += kWave) {
    if (!progress.report("exposed balls", first, 2 * n)) return false;
    const std::size_t last = std::min(n, first + kWave);
    parallel_for(hooks, last - first, 64, [&](std::size_t b0, std::size_t b1) {
      for (std::size_t x = first + b0; x < first + b1; ++x) {
        Sampler g(rq.seed, kProbeStage, original[x], Vec3(0), Vec3(0));
        Vec3 frame[3];
        random_frame(g, frame);
        const Ball& b = distinct[x];
        std::uint32_t exposed = 0;
        double worst = 0;
        for (std::uint32_t k = 0; k < probes; ++k) {
          const Vec3 q = b.c + b.r * lattice_point(k, probes, frame);
          if (grid.covered_except(q, std::uint32_t(x), std::uint32_t(x))) continue;
          ++exposed;
          worst = std::max(worst, distance(q));
        }
        exposed_area[x] = 4 * M_PI * b.r * b.r * double(exposed) / double(probes);
        ball_max[x] = worst;
      }
    });
  }
  // 2. Shared samples, uniform on each exposed sphere, as many as its exposed area's share.
  const double total_area = std::accumulate(exposed_area.begin(), exposed_area.end(), 0.0);
  if (total_area > 0 && rq.shared_samples > 0) {
    for (std::size_t first = 0; first < n; first += kWave) {
      if (!progress.report("exposed balls", n + first, 2 * n)) return false;
      const std::size_t last = std::min(n, first + kWave);
      parallel_for(hooks, last - first, 64, [&](std::size_t b0, std::size_t b1) {
        for (std::size_t x = first + b0; x < first + b1; ++x) {
          const auto count = std::uint64_t(std::floor(rq.shared_samples * exposed_area[x] / total_area + 0.5));
          if (count == 0) continue;
          Sampler g(rq.seed, kSharedStage, original[x], Vec3(0), Vec3(0));
          const Ball& b = distinct[x];
          double worst = ball_max[x];
          for (std::uint64_t k = 0; k < count; ++k) {
            const Vec3 q = b.c + b.r * g.direction();
            if (!grid.covered_except(q, std::uint32_t(x), std::uint32_t(x))) worst = std::max(worst, distance(q));
          }
          ball_max[x] = worst;
        }
      });
    }
  }
  for (std::size_t x = 0; x < n; ++x) {
    result.exposed_balls += exposed_area[x] > 0;
    if (ball_max[x] > result.max_distance) {
      result.max_distance = ball_max[x];
      result.worst_ball = original[x];
    }
  }

  // 3. The boundary points where three spheres meet: exact points of the union's boundary,
  // on every exposed ball however small its patch.
  if (rq.boundary_points) {
    const std::vector<Vec3>& points = *rq.boundary_points;
    std::vector<double> point_distance(points.size(), 0);
    parallel_for(hooks, points.size(), 1024, [&](std::size_t b0, std::size_t b1) {
      for (std::size_t v = b0; v < b1; ++v) point_distance[v] = distance(points[v]);
    });
    result.boundary_points = points.size();
    for (std::size_t v = 0; v < points.size(); ++v)
      if (point_distance[v] > result.max_distance) {
        result.max_distance = point_distance[v];
        result.worst_ball = (*rq.boundary_ball)[v];
      }
  }
  return progress.report("exposed balls", 2 * n, 2 * n);
}

}  // namespace ballmesh::detail::embree
