// SPDX-License-Identifier: GPL-3.0-or-later
// validate_mesh() with Embree 3 (DESIGN.md §7): the mesh as triangles and the balls as
// RTC_GEOMETRY_TYPE_SPHERE_POINT, both in float around the balls' bounding-box centre;
// exact distances to the union in double through a grid of the balls.
#include <ballmesh/validate.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <random>
#include <string>

#include <ballmesh/mesh_topology.h>

#include "detail/ball_grid.h"
#include "detail/contact_rule.h"
#include "detail/dual_complex.h"
#include "detail/geometry.h"
#include "detail/progress.h"
#include "detail/working_frame.h"
#include "embree/scenes.h"

namespace ballmesh {
namespace {

using detail::Ball;
using detail::Vec3;

using detail::kContactShrink;

using detail::embree::first_hit;
using detail::embree::Hit;

// Crossings of the line o + t·d, t > 0, with the mesh; hits at nearly the same t (a shared
// edge reported by both triangles) count once.
std::uint64_t crossings(RTCScene scene, const Vec3& o, const Vec3& d, double eps) {
  std::uint64_t n = 0;
  double t = 0;
  for (int guard = 0; guard < 1 << 16; ++guard) {
    const Hit h = first_hit(scene, o, d, t);
    if (!h.hit) break;
    ++n;
    t = std::max(h.t, t) + eps;
  }
  return n;
}

struct ClosestQuery {
  const std::vector<Vec3>* positions;
  const std::vector<std::uint32_t>* triangles;
  Vec3 p;
  double best2;
};

Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + (vb * denom) * ab + (vc * denom) * ac;
}

bool closest_callback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<ClosestQuery*>(args->userPtr);
  const std::uint32_t* f = &(*q->triangles)[3 * std::size_t(args->primID)];
  const auto& P = *q->positions;
  const Vec3 c = closest_on_triangle(q->p, P[f[0]], P[f[1]], P[f[2]]);
  const double d2 = glm::dot(c - q->p, c - q->p);
  if (d2 < q->best2) {
    q->best2 = d2;
    args->query->radius = float(std::sqrt(d2));
    return true;
  }
  return false;
}

double distance_to_mesh(RTCScene scene, const std::vector<Vec3>& positions,
                        const std::vector<std::uint32_t>& triangles, const Vec3& p) {
  RTCPointQuery query;
  query.x = float(p.x);
  query.y = float(p.y);
  query.z = float(p.z);
  query.time = 0;
  query.radius = std::numeric_limits<float>::infinity();
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  ClosestQuery q{&positions, &triangles, p, HUGE_VAL};
  rtcPointQuery(scene, &query, &ctx, closest_callback, &q);
  return std::sqrt(q.best2);
}

Vec3 random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1);
  for (;;) {
    const Vec3 d(g(rng), g(rng), g(rng));
    const double l = glm::length(d);
    if (l > 1e-9) return d / l;
  }
}

Status validate(const BallsView& view, const Mesh& mesh, const ValidationOptions& o,
                ValidationReport& r, detail::Progress& progress) {
  r = ValidationReport{};
  if (Status s = validate_balls(view); !s.ok()) return s;
  const std::size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
  if (nt == 0) return {StatusCode::InvalidArgument, "the mesh has no triangles"};
  for (const std::uint32_t v : mesh.triangles)
    if (v >= nv) return {StatusCode::InvalidArgument, "a triangle index is out of range"};
  if (!(o.max_error >= 0) || !std::isfinite(o.max_error))
    return {StatusCode::InvalidArgument, "max_error must be a finite value >= 0"};

  // Working frame: the balls' bounding-box centre.
  std::vector<Ball> balls;
  const detail::WorkingFrame frame = detail::read_working_frame(view, balls);
  const Vec3 origin = frame.origin, lo = frame.lo, hi = frame.hi;
  const double diag = frame.diagonal;
  r.diagonal = diag;
  r.threshold = o.max_error > 0 ? o.max_error : 1e-3 * diag;
  const double thr = r.threshold;
  std::vector<Vec3> P(nv);
  for (std::size_t v = 0; v < nv; ++v)
    P[v] = Vec3(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]) - origin;
  std::vector<Vec3> normal(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t* f = &mesh.triangles[3 * t];
    const Vec3 n = glm::cross(P[f[1]] - P[f[0]], P[f[2]] - P[f[0]]);
    const double l = glm::length(n);
    normal[t] = l > 0 ? n / l : Vec3(0, 0, 1);
  }
  const detail::BallGrid grid(balls);
  // Each triangle's ball: given by build_mesh, else the ball whose sphere its corners lie on
  // most nearly (meshes read from files).
  std::vector<std::uint32_t> triangle_ball = mesh.triangle_ball;
  if (triangle_ball.size() != nt) {
    triangle_ball.assign(nt, detail::kNone);
    for (std::size_t t = 0; t < nt; ++t) {
      const std::uint32_t* f = &mesh.triangles[3 * t];
      const Vec3 centroid = (P[f[0]] + P[f[1]] + P[f[2]]) / 3.0;
      double best = HUGE_VAL;
      grid.for_near(centroid, 1.01 * grid.max_radius(), [&](std::uint32_t i) {
        double worst = 0;
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(glm::length(P[f[k]] - balls[i].c) - balls[i].r));
        if (worst < best) {
          best = worst;
          triangle_ball[t] = i;
        }
      });
    }
  }

  detail::embree::Scenes dev;
  if (Status st = detail::embree::build_scenes(balls, P, mesh.triangles, dev); !st.ok()) return st;

  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u01(0, 1);
  auto in_box = [&]() { return Vec3(lo.x + u01(rng) * (hi.x - lo.x), lo.y + u01(rng) * (hi.y - lo.y), lo.z + u01(rng) * (hi.z - lo.z)); };
  const double radius = 0.6 * diag + 1e-300;
  const double eps = 1e-7 * diag;
  // Distance of a mesh point (on triangle t) to the union's boundary: exact outside, an upper
  // bound inside.
  auto mesh_point_distance = [&](const Vec3& p, std::size_t t) {
    const double sd = grid.signed_distance(p);
    if (sd >= 0) return sd;
    return grid.inside_distance_bound(p, normal[t], triangle_ball[t]);
  };

  // 1. Ray agreement.
  std::vector<double> deviations;
  for (std::uint32_t k = 0; k < o.rays; ++k) {
    if ((k & 1023) == 0 && !progress.report("rays", k, o.rays)) return {StatusCode::Cancelled, "cancelled"};
    const Vec3 from = radius * random_direction(rng);
    const Vec3 d = glm::normalize(in_box() - from);
    const Hit m = first_hit(dev.mesh, from, d), u = first_hit(dev.spheres, from, d);
    ++r.rays;
    if (m.hit && u.hit) {
      ++r.rays_hit_both;
      const Vec3 p = from + m.t * d;
      deviations.push_back(std::min(std::fabs(m.t - u.t), mesh_point_distance(p, m.prim)));
    } else if (m.hit || u.hit) {
      const Vec3 p = from + (m.hit ? m.t : u.t) * d;
      const double gap = m.hit ? grid.signed_distance(p) : distance_to_mesh(dev.mesh, P, mesh.triangles, p);
      if (gap <= thr) {
        ++r.rays_grazing;
      } else {
        (m.hit ? r.rays_mesh_only : r.rays_union_only) += 1;
        if (r.one_sided_points.size() < 32) {
          const Vec3 w = p + origin;
          r.one_sided_points.push_back({w.x, w.y, w.z});
        }
      }
    } else {
      ++r.rays_missed_both;
    }
  }
  if (!deviations.empty()) {
    double sum = 0, sum2 = 0;
    for (const double x : deviations) {
      sum += x;
      sum2 += x * x;
    }
    r.deviation_mean = sum / double(deviations.size());
    r.deviation_rms = std::sqrt(sum2 / double(deviations.size()));
    std::sort(deviations.begin(), deviations.end());
    r.deviation_max = deviations.back();
    r.deviation_p99 = deviations[std::min(deviations.size() - 1, std::size_t(0.99 * double(deviations.size())))];
  }

  // 2. Watertightness: crossing parity along lines, and inside/outside agreement.
  // Float ray tracing can slip through a shared edge or count it twice: a line or a point
  // counts as a defect only when two of three nearby tries agree on it.
  auto nudge = [&](const Vec3& d) {
    const Vec3 side = glm::normalize(glm::cross(d, random_direction(rng)));
    return 1e-5 * diag * side;
  };
  for (std::uint32_t k = 0; k < o.parity_lines; ++k) {
    const Vec3 from = radius * random_direction(rng);
    const Vec3 d = glm::normalize(in_box() - from);
    ++r.parity_lines;
    if (crossings(dev.mesh, from, d, eps) % 2 == 0) continue;
    int odd = 1;
    for (int again = 0; again < 2; ++again) odd += crossings(dev.mesh, from + nudge(d), d, eps) % 2;
    if (odd >= 2) ++r.parity_odd;
  }
  if (!progress.report("inside", 0, 1)) return {StatusCode::Cancelled, "cancelled"};
  for (std::uint32_t k = 0; k < o.inside_points; ++k) {
    const Vec3 q = in_box();
    const double sd = grid.signed_distance(q);
    if (std::fabs(sd) <= thr) continue;  // too near the surface to tell within the tolerance
    ++r.inside_points;
    int votes = 0;
    for (int vote = 0; vote < 3; ++vote) votes += crossings(dev.mesh, q, random_direction(rng), eps) % 2;
    if ((votes >= 2) != (sd < 0)) ++r.inside_disagree;
  }

  // 3. Two-sided distance, and the mesh's area.
  std::vector<double> cdf(nt);
  double area = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t* f = &mesh.triangles[3 * t];
    area += 0.5 * glm::length(glm::cross(P[f[1]] - P[f[0]], P[f[2]] - P[f[0]]));
    cdf[t] = area;
  }
  r.mesh_area = area;
  for (std::uint32_t k = 0; k < o.surface_samples && area > 0; ++k) {
    const std::size_t t = std::min<std::size_t>(nt - 1, std::size_t(std::lower_bound(cdf.begin(), cdf.end(), u01(rng) * area) - cdf.begin()));
    double a = u01(rng), b = u01(rng);
    if (a + b > 1) {
      a = 1 - a;
      b = 1 - b;
    }
    const std::uint32_t* f = &mesh.triangles[3 * t];
    const Vec3 p = P[f[0]] + a * (P[f[1]] - P[f[0]]) + b * (P[f[2]] - P[f[0]]);
    r.mesh_to_union_max = std::max(r.mesh_to_union_max, std::fabs(mesh_point_distance(p, t)));
  }
  if (!progress.report("surface", 0, 1)) return {StatusCode::Cancelled, "cancelled"};
  std::vector<double> ball_cdf(balls.size());
  double sphere_area = 0;
  for (std::size_t i = 0; i < balls.size(); ++i) ball_cdf[i] = sphere_area += 4 * M_PI * balls[i].r * balls[i].r;
  std::uint64_t attempts = 0, exposed = 0;
  for (std::uint64_t k = 0; k < 50ull * o.surface_samples && exposed < o.surface_samples; ++k) {
    const std::size_t i = std::min<std::size_t>(balls.size() - 1, std::size_t(std::lower_bound(ball_cdf.begin(), ball_cdf.end(), u01(rng) * sphere_area) - ball_cdf.begin()));
    const Vec3 q = balls[i].c + balls[i].r * random_direction(rng);
    ++attempts;
    if (grid.covered_except(q, std::uint32_t(i), std::uint32_t(i))) continue;
    ++exposed;
    r.union_to_mesh_max = std::max(r.union_to_mesh_max, distance_to_mesh(dev.mesh, P, mesh.triangles, q));
  }
  if (attempts) {
    const double f = double(exposed) / double(attempts);
    r.union_area = sphere_area * f;
    r.union_area_stderr = sphere_area * std::sqrt(f * (1 - f) / double(attempts));
  }

  // 4. Volumes.
  r.mesh_volume = mesh_signed_volume(mesh);
  {
    std::uint64_t inside = 0;
    for (std::uint32_t k = 0; k < o.volume_samples; ++k) inside += grid.inside(in_box());
    const double box = (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
    const double f = o.volume_samples ? double(inside) / double(o.volume_samples) : 0;
    r.union_volume = box * f;
    r.union_volume_stderr = o.volume_samples ? box * std::sqrt(f * (1 - f) / double(o.volume_samples)) : 0;
  }

  // 5. Topology: the mesh's, and the union's under build_mesh's contact rule.
  const MeshTopologyReport topo = analyze_mesh_topology(mesh);
  r.closed_manifold = topo.closed_manifold();
  r.mesh_shells = topo.shells;
  r.mesh_genus = topo.total_genus;
  {
    std::vector<Ball> shrunk = balls;
    for (Ball& b : shrunk) b.r *= 1 - kContactShrink;
    detail::DualComplex complex;
    if (Status s = detail::compute_dual_complex(shrunk, progress, complex); !s.ok()) return s;
    r.union_topology = complex.topology;
  }

  // Verdict.
  std::string f;
  auto fail = [&](const std::string& what) { f += (f.empty() ? "" : "; ") + what; };
  if (r.deviation_max > thr) fail("ray deviation " + std::to_string(r.deviation_max) + " above " + std::to_string(thr));
  if (r.mesh_to_union_max > thr) fail("mesh point " + std::to_string(r.mesh_to_union_max) + " from the union");
  if (r.union_to_mesh_max > thr) fail("union point " + std::to_string(r.union_to_mesh_max) + " from the mesh");
  if (r.rays_mesh_only) fail(std::to_string(r.rays_mesh_only) + " rays hit only the mesh");
  if (r.rays_union_only) fail(std::to_string(r.rays_union_only) + " rays hit only the union");
  if (r.parity_odd) fail(std::to_string(r.parity_odd) + " lines cross the mesh an odd number of times");
  if (r.inside_disagree) fail(std::to_string(r.inside_disagree) + " points inside one but not the other");
  if (!r.closed_manifold) fail("the mesh is not a closed oriented manifold");
  const Topology& b = r.union_topology;
  if (r.mesh_shells != b.components + b.voids || r.mesh_genus != b.tunnels)
    fail("mesh topology (" + std::to_string(r.mesh_shells) + " shells, genus " + std::to_string(r.mesh_genus) +
         ") differs from the union's (" + std::to_string(b.components) + " components, " +
         std::to_string(b.voids) + " voids, " + std::to_string(b.tunnels) + " tunnels)");
  r.failures = f;
  r.passed = f.empty();
  return Status::success();
}

}  // namespace

Status validate_mesh(Context& context, const BallsView& balls, const Mesh& mesh,
                     const ValidationOptions& options, ValidationReport& report) noexcept {
  try {
    detail::Progress progress(context.hooks());
    return validate(balls, mesh, options, report, progress);
  } catch (const std::bad_alloc&) {
    return {StatusCode::OutOfMemory, "out of memory"};
  } catch (const std::exception& e) {
    return {StatusCode::Internal, std::string("unexpected error: ") + e.what()};
  } catch (...) {
    return {StatusCode::Internal, "unexpected error"};
  }
}

}  // namespace ballmesh
