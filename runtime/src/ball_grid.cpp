// SPDX-License-Identifier: GPL-3.0-or-later
#include "detail/ball_grid.h"

#include <algorithm>
#include <cmath>

namespace ballmesh::detail {

BallGrid::BallGrid(const std::vector<Ball>& balls) : balls_(balls) {
  Vec3 lo(HUGE_VAL), hi(-HUGE_VAL);
  double rmax = 0;
  for (const Ball& b : balls) {
    lo = glm::min(lo, b.c);
    hi = glm::max(hi, b.c);
    rmax = std::max(rmax, b.r);
  }
  if (balls.empty()) return;
  const Vec3 ext = hi - lo;
  span_ = glm::length(ext);
  // Level k holds radii in (rmax / 2^(k+1), rmax / 2^k]; the last level everything smaller.
  constexpr int kLevels = 12;
  std::vector<std::vector<std::uint32_t>> members(kLevels);
  for (std::uint32_t i = 0; i < balls.size(); ++i) {
    const double ratio = rmax / std::max(balls[i].r, 1e-300);
    const int k = std::clamp(int(std::floor(std::log2(ratio))), 0, kLevels - 1);
    members[std::size_t(k)].push_back(i);
  }
  for (const auto& ids : members) {
    if (ids.empty()) continue;
    Level level;
    for (const std::uint32_t i : ids) level.rmax = std::max(level.rmax, balls[i].r);
    level.lo = lo;
    // Cells of the level's largest diameter, at most 128 a side.
    level.size = std::max({2 * level.rmax, ext.x / 128, ext.y / 128, ext.z / 128, 1e-300});
    for (int k = 0; k < 3; ++k) level.dims[k] = std::max<long>(1, long(std::ceil(ext[k] / level.size)) + 1);
    level.box_lo = Vec3(HUGE_VAL);
    level.box_hi = Vec3(-HUGE_VAL);
    std::vector<std::pair<long, std::uint32_t>> keyed;  // (cell, ball): sorted, balls ascend per cell
    keyed.reserve(ids.size());
    for (const std::uint32_t i : ids) {
      long c[3];
      level.cell(balls[i].c, c);
      keyed.emplace_back(level.key(c[0], c[1], c[2]), i);
      level.box_lo = glm::min(level.box_lo, balls[i].c);
      level.box_hi = glm::max(level.box_hi, balls[i].c);
    }
    std::sort(keyed.begin(), keyed.end());
    for (const auto& [k, i] : keyed) {
      if (level.keys.empty() || level.keys.back() != k) {
        level.slot.emplace(k, std::uint32_t(level.keys.size()));
        level.keys.push_back(k);
        level.start.push_back(std::uint32_t(level.ids.size()));
      }
      level.ids.push_back(i);
    }
    level.start.push_back(std::uint32_t(level.ids.size()));
    levels_.push_back(std::move(level));
  }
}

void BallGrid::Level::cell(const Vec3& p, long out[3]) const {
  for (int k = 0; k < 3; ++k)
    out[k] = std::clamp<long>(long(std::floor((p[k] - lo[k]) / size)), 0, dims[k] - 1);
}

double BallGrid::signed_distance(const Vec3& p) const {
  double best = HUGE_VAL;
  for (const Level& level : levels_) {
    // No ball of this level is nearer than its centres' box less its largest radius.
    const Vec3 outside = glm::max(glm::max(level.box_lo - p, p - level.box_hi), Vec3(0.0));
    const double box_distance = glm::length(outside);
    if (box_distance - level.rmax >= best) continue;
    // A ball of this level whose centre lies beyond `reach` is at least reach - rmax away:
    // grow the search until that cannot beat the best found, or the box holds every cell.
    const double everything = 2 * span_ + glm::length(p - level.lo) + level.size;
    for (double reach = std::max({1.01 * level.rmax, level.size, box_distance});; reach *= 2) {
      auto nearest = [&](std::uint32_t i) { best = std::min(best, glm::length(p - balls_[i].c) - balls_[i].r); };
      level.for_box(p, reach, nearest);
      if (best <= reach - level.rmax || reach > everything) break;
    }
  }
  return best;
}

bool BallGrid::inside(const Vec3& p) const {
  bool found = false;
  for_within(p, 0, [&](std::uint32_t i) {
    found = glm::length(p - balls_[i].c) - balls_[i].r < 0;
    return !found;
  });
  return found;
}

double BallGrid::exit_distance(const Vec3& p, const Vec3& d, double limit) const {
  std::vector<std::pair<double, double>> spans;
  for_within(p, limit, [&](std::uint32_t i) {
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

bool BallGrid::covered_except(const Vec3& q, std::uint32_t a, std::uint32_t b, double depth) const {
  bool covered = false;
  for_within(q, 0, [&](std::uint32_t k) {
    covered = k != a && k != b && glm::length(q - balls_[k].c) < balls_[k].r * (1 - depth);
    return !covered;
  });
  return covered;
}

bool BallGrid::covered_except_three(const Vec3& q, std::uint32_t a, std::uint32_t b, std::uint32_t c,
                                    double depth) const {
  bool covered = false;
  for_within(q, 0, [&](std::uint32_t k) {
    covered = k != a && k != b && k != c && glm::length(q - balls_[k].c) < balls_[k].r * (1 - depth);
    return !covered;
  });
  return covered;
}

namespace {

// For the inside bound, a circle's point is covered by a ball only deeper than 1e-6 of its
// radius: a ball a float rounding away from another (the colliders of two bones meeting at a
// joint, 1e-8 apart) covers every point of its twin's circles by about that much, and would
// leave no boundary point near. The bound may come out that much short.
constexpr double kTwinDepth = 1e-6;

// The circle where spheres a and b meet: centre z, unit normal n (from a towards b), radius.
struct Circle {
  Vec3 z, n;
  double rho = 0, rho2 = 0;
};

bool circle_of(const Ball& a, const Ball& b, Circle& c) {
  const Vec3 ab = b.c - a.c;
  const double aa = glm::dot(ab, ab);
  if (aa == 0) return false;
  const double lambda = (aa + a.r * a.r - b.r * b.r) / (2 * aa);
  c.rho2 = a.r * a.r - lambda * lambda * aa;
  if (c.rho2 <= 0) return false;
  c.rho = std::sqrt(c.rho2);
  c.z = a.c + lambda * ab;
  c.n = ab / std::sqrt(aa);
  return true;
}

// The circle's point nearest p; false when p is on its axis (every point is as near).
bool nearest_on_circle(const Circle& c, const Vec3& p, Vec3& q) {
  const Vec3 flat = (p - c.z) - glm::dot(p - c.z, c.n) * c.n;
  const double fl = glm::length(flat);
  if (fl == 0) return false;
  q = c.z + (c.rho / fl) * flat;
  return true;
}

// The inside distance's last stage looks at the spheres passing nearest, at most this many: a
// point deep in a crowd of balls otherwise costs the cube of the crowd (48 made the corpus's
// paper-mode checks on interpolated medial axes 10 times slower, 16 adds 14% to the whole
// corpus's check time, with the same figures on ubiquitin's simplified levels).
constexpr std::size_t kMaxNearSpheres = 16;

}  // namespace

double BallGrid::inside_distance_bound(const Vec3& p, const Vec3& normal, std::uint32_t ball, double enough) const {
  // Along the normal, looked at up to a few ball diameters: still inside there means no
  // bound from this direction.
  const double rmax = levels_.empty() ? 0 : levels_.front().rmax;
  const double reach = 4 * rmax;
  double best = exit_distance(p, normal, reach);
  if (best >= reach) best = HUGE_VAL;
  if (ball >= balls_.size()) {
    // Unknown (a mesh from elsewhere): the ball whose sphere passes nearest.
    double nearest = HUGE_VAL;
    for_within(p, 0, [&](std::uint32_t i) {
      const double g = std::fabs(glm::length(p - balls_[i].c) - balls_[i].r);
      if (g < nearest) {
        nearest = g;
        ball = i;
      }
    });
    if (ball >= balls_.size()) return best;
  }
  const Ball& bi = balls_[ball];
  for_within(p, 0, [&](std::uint32_t j) {
    if (j == ball) return;
    const Ball& bj = balls_[j];
    if (glm::length(p - bj.c) >= bj.r + best) return;
    Circle c;
    Vec3 q;
    if (!circle_of(bi, bj, c) || !nearest_on_circle(c, p, q)) return;
    if (!covered_except(q, ball, j, kTwinDepth)) best = std::min(best, glm::length(p - q));
  });
  if (best == HUGE_VAL) {
    // No bound near: look farther along the normal, then the other way.
    const double far = 64 * rmax;
    best = std::min(exit_distance(p, normal, far), exit_distance(p, -normal, far));
  }
  if (!(best < HUGE_VAL) || best <= enough) return best;
  return nearer_boundary(p, best);
}

double BallGrid::inside_distance_below(const Vec3& p, double known, double cap) const {
  const double best = nearer_boundary(p, std::min(known, cap));
  return best < cap ? best : HUGE_VAL;
}

double BallGrid::nearer_boundary(const Vec3& p, double best) const {
  // Closer boundary points lie on spheres passing within `best` of p: on such a sphere, the
  // point nearest p, and on the circle where two of them meet, the point nearest p, each
  // where it is exposed; where that circle point is covered, the exposed points where a third
  // sphere cuts the circle (the ends of its arcs). The nearest boundary point is one of these,
  // so the result is exact (when no more than kMaxNearSpheres spheres pass that near). This
  // matters for triangles that span several spheres, as a simplified mesh's do: their
  // normals need not point out of the nearest ball.
  //
  // Spheres nearest first, and every stage drops those that pass farther than the best so
  // far: a point on a sphere is at least that sphere's gap away, on a circle at least the
  // larger gap of its two, so deep points (a paper-mode face's) stay cheap.
  struct Near {
    double gap;
    std::uint32_t ball;
    bool operator<(const Near& o) const { return gap != o.gap ? gap < o.gap : ball < o.ball; }
  };
  std::vector<Near> near;
  for_within(p, best, [&](std::uint32_t j) {
    const double gap = std::fabs(glm::length(p - balls_[j].c) - balls_[j].r);
    if (gap < best) near.push_back({gap, j});
  });
  std::sort(near.begin(), near.end());
  if (near.size() > kMaxNearSpheres) near.resize(kMaxNearSpheres);
  for (const Near& s : near) {
    if (s.gap >= best) break;
    const Ball& bj = balls_[s.ball];
    const Vec3 d = p - bj.c;
    const double len = glm::length(d);
    if (!(len > 0)) continue;
    if (!covered_except(bj.c + (bj.r / len) * d, s.ball, s.ball, kTwinDepth)) best = s.gap;
  }
  for (std::size_t y = 1; y < near.size() && near[y].gap < best; ++y)
    for (std::size_t x = 0; x < y; ++x) {
      Circle c;
      Vec3 q;
      if (!circle_of(balls_[near[x].ball], balls_[near[y].ball], c) || !nearest_on_circle(c, p, q)) continue;
      const Vec3 &z = c.z, &n = c.n;
      const double rho = c.rho, rho2 = c.rho2;
      const double dq = glm::length(p - q);
      if (dq >= best) continue;  // the circle's every point is farther
      if (!covered_except(q, near[x].ball, near[y].ball, kTwinDepth)) {
        best = dq;
        continue;
      }
      for (std::size_t w = 0; w < near.size() && near[w].gap < best; ++w) {
        if (w == x || w == y) continue;
        const Ball& bk = balls_[near[w].ball];
        const Vec3 to = bk.c - z;
        const Vec3 in_plane = to - glm::dot(to, n) * n;
        const double m = glm::length(in_plane);
        if (!(m > 0)) continue;
        // Circle points z + rho·e on sphere k: e · in_plane = (rho² + |to|² - r_k²) / (2 rho).
        const double cosine = (rho2 + glm::dot(to, to) - bk.r * bk.r) / (2 * rho * m);
        if (!(std::fabs(cosine) <= 1)) continue;
        const Vec3 u = in_plane / m, v = glm::cross(n, u);
        const double sine = std::sqrt(1 - cosine * cosine);
        for (const double side : {-1.0, 1.0}) {
          const Vec3 vertex = z + rho * (cosine * u + side * sine * v);
          const double dv = glm::length(p - vertex);
          if (dv < best && !covered_except_three(vertex, near[x].ball, near[y].ball, near[w].ball, kTwinDepth))
            best = dv;
        }
      }
    }
  return best;
}

}  // namespace ballmesh::detail
