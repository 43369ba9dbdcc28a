// SPDX-License-Identifier: GPL-3.0-or-later
// check_enclosure: exact distances from mesh points to the union (BallGrid), and Embree
// crossing parity for points of the union's boundary.
#include <ballmesh/enclose.h>

#include <algorithm>
#include <cmath>
#include <new>

#include "detail/ball_grid.h"
#include "detail/working_frame.h"
#include "embree/sampler.h"
#include "embree/scenes.h"

namespace ballmesh {

using detail::Ball;
using detail::Vec3;

Status grow_balls(const BallsView& balls, double margin, Balls& out) noexcept {
  try {
    if (Status s = validate_balls(balls); !s.ok()) return s;
    if (!(margin > 0) || !std::isfinite(margin)) return {StatusCode::InvalidArgument, "the margin must be finite and > 0"};
    out = Balls{};
    out.xyzr.resize(4 * balls.count);
    for (std::size_t i = 0; i < balls.count; ++i) {
      read_ball(balls, i, &out.xyzr[4 * i]);
      out.xyzr[4 * i + 3] += margin;
    }
    return Status::success();
  } catch (const std::bad_alloc&) {
    return Status::failure(StatusCode::OutOfMemory, "out of memory");
  }
}

namespace {

Status check(const BallsView& view, const Mesh& mesh, const EnclosureOptions& o, EnclosureReport& r) {
  r = EnclosureReport{};
  if (Status s = validate_balls(view); !s.ok()) return s;
  const std::size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
  if (nt == 0) return {StatusCode::InvalidArgument, "the mesh has no triangles"};
  for (const std::uint32_t v : mesh.triangles)
    if (v >= nv) return {StatusCode::InvalidArgument, "a triangle index is out of range"};
  if (!(o.max_gap > 0) || !std::isfinite(o.max_gap)) return {StatusCode::InvalidArgument, "max_gap must be finite and > 0"};
  std::vector<Ball> balls;
  const detail::WorkingFrame frame = detail::read_working_frame(view, balls);
  const detail::BallGrid grid(balls);
  std::vector<Vec3> P(nv);
  for (std::size_t v = 0; v < nv; ++v)
    P[v] = Vec3(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]) - frame.origin;

  // 1. Mesh points: outside the union, and not farther than max_gap.
  r.gap_min = HUGE_VAL;
  r.gap_max = -HUGE_VAL;
  auto visit = [&](const Vec3& p) {
    const double d = grid.signed_distance(p);
    r.gap_min = std::min(r.gap_min, d);
    r.gap_max = std::max(r.gap_max, d);
    ++r.mesh_points;
    r.mesh_points_inside += d <= 0;
  };
  for (const Vec3& p : P) visit(p);
  for (std::size_t t = 0; t < nt; ++t) {
    const Vec3 a = P[mesh.triangles[3 * t]], b = P[mesh.triangles[3 * t + 1]], c = P[mesh.triangles[3 * t + 2]];
    visit((a + b + c) / 3.0);
    visit((a + b) / 2.0);
    visit((b + c) / 2.0);
    visit((c + a) / 2.0);
  }

  // 2. Union points inside the mesh: points on each ball's sphere that no other ball covers.
  detail::embree::Scenes dev;
  if (Status st = detail::embree::build_scenes(balls, P, mesh.triangles, dev); !st.ok()) return st;
  double area = 0;
  for (const Ball& b : balls) area += b.r * b.r;
  const double eps = 1e-7 * frame.diagonal;  // as the validator: above float32 rounding of t
  double carry = 0;
  for (std::size_t i = 0; i < balls.size(); ++i) {
    carry += double(o.union_samples) * balls[i].r * balls[i].r / area;
    const auto k = std::size_t(carry);
    carry -= double(k);
    detail::embree::Sampler g(o.seed, 7, i, frame.lo, frame.hi);
    for (std::size_t s = 0; s < k; ++s) {
      const Vec3 q = balls[i].c + balls[i].r * g.direction();
      bool covered = false;
      grid.for_within(q, 0, [&](std::uint32_t j) {
        if (j != i && glm::length(q - balls[j].c) < balls[j].r) covered = true;
        return !covered;
      });
      if (covered) continue;
      ++r.union_points;
      int odd = 0;
      for (int vote = 0; vote < 3; ++vote) odd += int(detail::embree::crossings(dev.mesh, q, g.direction(), eps) % 2);
      r.union_points_outside += odd < 2;
    }
  }

  std::string f;
  auto fail = [&](const std::string& why) { f += (f.empty() ? "" : "; ") + why; };
  if (r.mesh_points_inside)
    fail(std::to_string(r.mesh_points_inside) + " mesh points inside the union (least gap " + std::to_string(r.gap_min) + ")");
  if (r.gap_max > o.max_gap)
    fail("a mesh point " + std::to_string(r.gap_max) + " outside the union, above " + std::to_string(o.max_gap));
  if (r.union_points_outside) fail(std::to_string(r.union_points_outside) + " union points outside the mesh");
  if (r.union_points == 0) fail("no point of the union's boundary was tested");
  r.failures = f;
  r.passed = f.empty();
  return Status::success();
}

}  // namespace

Status check_enclosure(Context& /*context*/, const BallsView& balls, const Mesh& mesh, const EnclosureOptions& options,
                       EnclosureReport& report) noexcept {
  try {
    return check(balls, mesh, options, report);
  } catch (const std::bad_alloc&) {
    return Status::failure(StatusCode::OutOfMemory, "out of memory");
  } catch (const std::exception& e) {
    return Status::failure(StatusCode::Internal, "unexpected error: ", e.what());
  }
}

}  // namespace ballmesh
