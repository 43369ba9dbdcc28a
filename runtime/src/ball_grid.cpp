// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/ball_grid.h"

#include <algorithm>
#include <cmath>

namespace ballmesh::detail {

BallGrid::BallGrid(const std::vector<Ball>& balls) : balls_(balls) {
  Vec3 lo(HUGE_VAL), hi(-HUGE_VAL);
  for (const Ball& b : balls) {
    lo = glm::min(lo, b.c);
    hi = glm::max(hi, b.c);
    rmax_ = std::max(rmax_, b.r);
  }
  lo_ = lo;
  // Cells of the largest diameter, at most 128 a side.
  const Vec3 ext = hi - lo;
  size_ = std::max({2 * rmax_, ext.x / 128, ext.y / 128, ext.z / 128, 1e-300});
  for (int k = 0; k < 3; ++k) dims_[k] = std::max<long>(1, long(std::ceil(ext[k] / size_)) + 1);
  for (std::uint32_t i = 0; i < balls.size(); ++i) {
    long c[3];
    cell(balls[i].c, c);
    cells_[key(c[0], c[1], c[2])].push_back(i);
  }
}

void BallGrid::cell(const Vec3& p, long out[3]) const {
  for (int k = 0; k < 3; ++k)
    out[k] = std::clamp<long>(long(std::floor((p[k] - lo_[k]) / size_)), 0, dims_[k] - 1);
}

double BallGrid::signed_distance(const Vec3& p) const {
  // Balls whose centres lie beyond `reach` are at least reach - rmax away: grow the search
  // until the best found is closer than that.
  const double span = glm::length(Vec3(double(dims_[0]), double(dims_[1]), double(dims_[2]))) * size_;
  for (double reach = std::max(1.01 * rmax_, size_);; reach *= 2) {
    double best = HUGE_VAL;
    for_near(p, reach, [&](std::uint32_t i) {
      best = std::min(best, glm::length(p - balls_[i].c) - balls_[i].r);
    });
    if (best <= reach - rmax_ || reach > 2 * span + glm::length(p - lo_)) {
      if (best == HUGE_VAL)
        for (const Ball& b : balls_) best = std::min(best, glm::length(p - b.c) - b.r);
      return best;
    }
  }
}

double BallGrid::exit_distance(const Vec3& p, const Vec3& d, double limit) const {
  std::vector<std::pair<double, double>> spans;
  for_near(p, rmax_ + limit, [&](std::uint32_t i) {
    const Vec3 oc = p - balls_[i].c;
    const double b = glm::dot(oc, d), c = glm::dot(oc, oc) - balls_[i].r * balls_[i].r;
    const double disc = b * b - c;
    if (disc < 0) return;
    const double q = std::sqrt(disc);
    spans.emplace_back(-b - q, -b + q);
  });
  std::sort(spans.begin(), spans.end());
  double reach = 0;
  for (const auto& s : spans) {
    if (s.first > reach) break;
    reach = std::max(reach, s.second);
  }
  return std::min(reach, limit);
}

bool BallGrid::covered_except(const Vec3& q, std::uint32_t a, std::uint32_t b) const {
  bool covered = false;
  for_near(q, 1.01 * rmax_, [&](std::uint32_t k) {
    if (covered || k == a || k == b) return;
    covered = glm::length(q - balls_[k].c) < balls_[k].r * (1 - 1e-12);
  });
  return covered;
}

double BallGrid::inside_distance_bound(const Vec3& p, const Vec3& normal, std::uint32_t ball) const {
  // Along the normal, looked at up to a few ball diameters: still inside there means no
  // bound from this direction.
  const double reach = 4 * rmax_;
  double best = exit_distance(p, normal, reach);
  if (best >= reach) best = HUGE_VAL;
  if (ball >= balls_.size()) {
    // Unknown (a mesh from elsewhere): the ball whose sphere passes nearest.
    double nearest = HUGE_VAL;
    for_near(p, 1.01 * rmax_, [&](std::uint32_t i) {
      const double g = std::fabs(glm::length(p - balls_[i].c) - balls_[i].r);
      if (g < nearest) {
        nearest = g;
        ball = i;
      }
    });
    if (ball >= balls_.size()) return best;
  }
  const Ball& bi = balls_[ball];
  for_near(p, 1.01 * rmax_, [&](std::uint32_t j) {
    if (j == ball) return;
    const Ball& bj = balls_[j];
    if (glm::length(p - bj.c) >= bj.r + best) return;
    const Vec3 a = bj.c - bi.c;
    const double aa = glm::dot(a, a);
    if (aa == 0) return;
    const double lambda = (aa + bi.r * bi.r - bj.r * bj.r) / (2 * aa);
    const double rho2 = bi.r * bi.r - lambda * lambda * aa;
    if (rho2 <= 0) return;
    const Vec3 z = bi.c + lambda * a, n = a / std::sqrt(aa);
    const Vec3 flat = (p - z) - glm::dot(p - z, n) * n;
    const double fl = glm::length(flat);
    if (fl == 0) return;
    const Vec3 q = z + (std::sqrt(rho2) / fl) * flat;
    if (!covered_except(q, ball, j)) best = std::min(best, glm::length(p - q));
  });
  if (best == HUGE_VAL) {
    // No bound near: look farther along the normal, then the other way.
    const double far = 64 * rmax_;
    best = std::min(exit_distance(p, normal, far), exit_distance(p, -normal, far));
  }
  return best;
}

}  // namespace ballmesh::detail
