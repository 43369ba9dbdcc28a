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

#include "detail/api_guard.h"
#include "detail/ball_grid.h"
#include "detail/contact_rule.h"
#include "detail/dual_complex.h"
#include "detail/geometry.h"
#include "detail/mesh_cleanup.h"
#include "detail/parallel.h"
#include "detail/progress.h"
#include "detail/working_frame.h"
#include "embree/exposed_coverage.h"
#include "embree/sampler.h"
#include "embree/scenes.h"

namespace ballmesh {
namespace {

using detail::Ball;
using detail::Vec3;


using detail::embree::distance_to_mesh;
using detail::embree::first_hit;
using detail::embree::Hit;
using detail::embree::Sampler;

using detail::embree::crossings;

// Samples per block of the sampling stages: each block draws from its own generator.
constexpr std::size_t kBlock = 256;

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
  // The union is judged as the mesher sees it: near-duplicate balls as one. (Two spheres
  // 1e-11 apart would otherwise cover each other's every crease point.)
  detail::snap_near_duplicates(balls);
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
      grid.for_within(centroid, 0, [&](std::uint32_t i) {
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

  const ContextHooks& hooks = progress.hooks();
  {
    // Vertices against the boundary, by blocks; the maximum does not depend on the threads.
    constexpr std::size_t kVertexBlock = 4096;
    std::vector<double> block_max((nv + kVertexBlock - 1) / kVertexBlock, 0.0);
    detail::parallel_for(hooks, block_max.size(), 1, [&](std::size_t b0, std::size_t b1) {
      for (std::size_t b = b0; b < b1; ++b)
        for (std::size_t v = b * kVertexBlock; v < std::min(nv, (b + 1) * kVertexBlock); ++v)
          block_max[b] = std::max(block_max[b], std::fabs(grid.signed_distance(P[v])));
    });
    for (const double x : block_max) r.vertex_offset_max = std::max(r.vertex_offset_max, x);
  }
  const double radius = 0.6 * diag + 1e-300;
  const double eps = 1e-7 * diag;
  // Distance of a mesh point (on triangle t) to the union's boundary: exact outside, an upper
  // bound inside, exact where that bound is above half the threshold (BallGrid).
  auto mesh_point_distance = [&](const Vec3& p, std::size_t t) {
    const double sd = grid.signed_distance(p);
    if (sd >= 0) return sd;
    return grid.inside_distance_bound(p, normal[t], triangle_ball[t], 0.5 * thr);
  };
  if (o.per_triangle) {
    r.triangle_deviation.resize(nt);
    detail::parallel_for(progress.hooks(), nt, 1024, [&](std::size_t begin, std::size_t end) {
      for (std::size_t t = begin; t < end; ++t) {
        const std::uint32_t* f = &mesh.triangles[3 * t];
        r.triangle_deviation[t] = float(mesh_point_distance((P[f[0]] + P[f[1]] + P[f[2]]) / 3.0, t));
      }
    });
  }

  // The union's topology (a dual complex of the balls) is independent of the sampling: it
  // runs beside it.
  Status topology_status;
  detail::DualComplex complex;
  std::vector<std::uint8_t> tiny_vertex;  // on a piece of boundary small enough to be filled
  auto topology = [&] {
    const MeshTopologyReport topo = analyze_mesh_topology(mesh);
    r.closed_manifold = topo.closed_manifold();
    r.mesh_shells = topo.shells;
    r.mesh_genus = topo.total_genus;
    std::vector<Ball> shrunk = balls;
    detail::apply_contact_rule(shrunk);  // snapped already: only the shrink acts
    topology_status = detail::compute_dual_complex(shrunk, progress, complex);
    r.union_topology = complex.topology;
    // build_mesh fills voids below 1e-2 of a radius across, and pinched or turned-over ones
    // below 1e-1 (at most half its tolerance): as many as there are pieces of the boundary
    // that small may be missing from the mesh.
    if (topology_status.ok()) {
      r.fillable_voids = detail::count_tiny_pieces(complex, shrunk, detail::void_fill_scale(0.5 * thr), &tiny_vertex);
    }
  };

  auto sampling = [&] {
    // Samples come in blocks, each drawn from its own generator seeded by (seed, stage,
    // block), and are combined in block order: the report does not depend on threads.
    auto sampler = [&](std::uint64_t stage, std::size_t block) {
      return Sampler(o.seed, stage, block, lo, hi);
    };
    auto blocks = [](std::uint64_t n) { return std::size_t((n + kBlock - 1) / kBlock); };
    // Calls sample(g, k) for the n samples k of a stage, a block at a time through the
    // parallel_for, g drawing that block's numbers; `name`, when given, is the progress stage.
    // Each sample writes only its own output. Returns false when cancelled.
    auto in_blocks = [&](std::uint64_t stage, const char* name, std::size_t n, auto&& sample) {
      detail::parallel_for(hooks, blocks(n), 1, [&](std::size_t b0, std::size_t b1) {
        for (std::size_t b = b0; b < b1; ++b) {
          if (name && !progress.report(name, b * kBlock, n)) return;
          Sampler g = sampler(stage, b);
          for (std::size_t k = b * kBlock; k < std::min(n, (b + 1) * kBlock); ++k) sample(g, k);
        }
      });
      return !progress.cancelled();
    };

    // 1. Ray agreement.
    struct RayResult {
      std::uint8_t kind;  // 0 missed both, 1 hit both, 2 grazing, 3 mesh only, 4 union only
      double deviation;
      Vec3 at;
    };
    std::vector<RayResult> rays(o.rays);
    const bool rays_done = in_blocks(1, "rays", o.rays, [&](Sampler& g, std::size_t k) {
      const Vec3 from = radius * g.direction();
      const Vec3 d = glm::normalize(g.in_box() - from);
      const Hit m = first_hit(dev.mesh, from, d), u = first_hit(dev.spheres, from, d);
      RayResult& out = rays[k];
      out = RayResult{0, 0, Vec3(0)};
      if (m.hit && u.hit) {
        out.kind = 1;
        out.deviation = std::min(std::fabs(m.t - u.t), mesh_point_distance(from + m.t * d, m.prim));
      } else if (m.hit || u.hit) {
        const Vec3 p = from + (m.hit ? m.t : u.t) * d;
        const double gap = m.hit ? grid.signed_distance(p) : distance_to_mesh(dev.mesh, P, mesh.triangles, p);
        out.kind = gap <= thr ? 2 : m.hit ? 3 : 4;
        out.at = p;
      }
    });
    if (!rays_done) return;
    std::vector<double> deviations;
    for (const RayResult& x : rays) {
      ++r.rays;
      switch (x.kind) {
        case 0: ++r.rays_missed_both; break;
        case 1: ++r.rays_hit_both; deviations.push_back(x.deviation); break;
        case 2: ++r.rays_grazing; break;
        default:
          (x.kind == 3 ? r.rays_mesh_only : r.rays_union_only) += 1;
          if (r.one_sided_points.size() < 32) {
            const Vec3 w = x.at + origin;
            r.one_sided_points.push_back({w.x, w.y, w.z});
          }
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
    std::vector<std::uint8_t> odd_line(o.parity_lines, 0);
    const bool parity_done = in_blocks(2, "parity", o.parity_lines, [&](Sampler& g, std::size_t k) {
      const Vec3 from = radius * g.direction();
      const Vec3 d = glm::normalize(g.in_box() - from);
      if (crossings(dev.mesh, from, d, eps) % 2 == 0) return;
      int odd = 1;
      for (int again = 0; again < 2; ++again) {
        const Vec3 side = glm::normalize(glm::cross(d, g.direction()));
        odd += crossings(dev.mesh, from + 1e-5 * diag * side, d, eps) % 2;
      }
      odd_line[k] = odd >= 2;
    });
    if (!parity_done) return;
    r.parity_lines = o.parity_lines;
    for (const std::uint8_t x : odd_line) r.parity_odd += x;

    // 0: too near the surface to tell within the tolerance, 1: agrees, 2: disagrees.
    std::vector<std::uint8_t> inside(o.inside_points, 0);
    const bool inside_done = in_blocks(3, "inside", o.inside_points, [&](Sampler& g, std::size_t k) {
      const Vec3 q = g.in_box();
      const double sd = grid.signed_distance(q);
      if (std::fabs(sd) <= thr) return;
      int votes = 0;
      for (int vote = 0; vote < 3; ++vote) votes += crossings(dev.mesh, q, g.direction(), eps) % 2;
      inside[k] = (votes >= 2) != (sd < 0) ? 2 : 1;
    });
    if (!inside_done) return;
    for (const std::uint8_t x : inside) {
      r.inside_points += x != 0;
      r.inside_disagree += x == 2;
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
    const std::uint32_t mesh_samples = area > 0 ? o.surface_samples : 0;
    std::vector<double> mesh_distance(mesh_samples, 0.0);
    const bool surface_done = in_blocks(4, "surface", mesh_samples, [&](Sampler& g, std::size_t k) {
      const std::size_t t = std::min<std::size_t>(nt - 1, std::size_t(std::lower_bound(cdf.begin(), cdf.end(), g.uniform() * area) - cdf.begin()));
      double a = g.uniform(), c = g.uniform();
      if (a + c > 1) {
        a = 1 - a;
        c = 1 - c;
      }
      const std::uint32_t* f = &mesh.triangles[3 * t];
      const Vec3 p = P[f[0]] + a * (P[f[1]] - P[f[0]]) + c * (P[f[2]] - P[f[0]]);
      mesh_distance[k] = std::fabs(mesh_point_distance(p, t));
    });
    if (!surface_done) return;
    for (const double x : mesh_distance) r.mesh_to_union_max = std::max(r.mesh_to_union_max, x);

    // Exposed sphere points to the mesh: blocks of attempts until `surface_samples` points
    // were exposed (or 50 times as many attempts), a wave of blocks at a time.
    std::vector<double> ball_cdf(balls.size());
    double sphere_area = 0;
    for (std::size_t i = 0; i < balls.size(); ++i) ball_cdf[i] = sphere_area += 4 * M_PI * balls[i].r * balls[i].r;
    struct Attempts {
      std::uint64_t exposed = 0;
      double max = 0;
      std::uint32_t ball = detail::kNone;  // where max was found
    };
    const std::uint64_t attempt_blocks = blocks(50ull * o.surface_samples);
    constexpr std::size_t kWave = 64;
    std::vector<Attempts> wave(kWave);
    std::uint64_t attempts = 0, exposed = 0;
    for (std::uint64_t first = 0; first < attempt_blocks && exposed < o.surface_samples; first += kWave) {
      const std::size_t count = std::size_t(std::min<std::uint64_t>(kWave, attempt_blocks - first));
      detail::parallel_for(hooks, count, 1, [&](std::size_t b0, std::size_t b1) {
        for (std::size_t w = b0; w < b1; ++w) {
          Sampler g = sampler(5, first + w);
          Attempts& a = wave[w];
          a = Attempts{};
          for (std::size_t k = 0; k < kBlock; ++k) {
            const std::size_t i = std::min<std::size_t>(balls.size() - 1, std::size_t(std::lower_bound(ball_cdf.begin(), ball_cdf.end(), g.uniform() * sphere_area) - ball_cdf.begin()));
            const Vec3 q = balls[i].c + balls[i].r * g.direction();
            if (grid.covered_except(q, std::uint32_t(i), std::uint32_t(i))) continue;
            ++a.exposed;
            const double d = distance_to_mesh(dev.mesh, P, mesh.triangles, q);
            if (d > a.max) {
              a.max = d;
              a.ball = std::uint32_t(i);
            }
          }
        }
      });
      for (std::size_t w = 0; w < count && exposed < o.surface_samples; ++w) {
        attempts += kBlock;
        exposed += wave[w].exposed;
        if (wave[w].max > r.union_to_mesh_max) {
          r.union_to_mesh_max = wave[w].max;
          r.union_to_mesh_worst_ball = wave[w].ball;
        }
      }
      if (!progress.report("surface", std::size_t(exposed), o.surface_samples)) return;
    }
    if (attempts) {
      const double f = double(exposed) / double(attempts);
      r.union_area = sphere_area * f;
      r.union_area_stderr = sphere_area * std::sqrt(f * (1 - f) / double(attempts));
    }

    // 4. Volumes.
    r.mesh_volume = mesh_signed_volume(mesh);
    std::vector<std::uint8_t> in_union_sample(o.volume_samples, 0);
    in_blocks(6, nullptr, o.volume_samples,
              [&](Sampler& g, std::size_t k) { in_union_sample[k] = grid.inside(g.in_box()); });
    std::uint64_t in_union = 0;
    for (const std::uint8_t x : in_union_sample) in_union += x;
    const double box = (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
    const double f = o.volume_samples ? double(in_union) / double(o.volume_samples) : 0;
    r.union_volume = box * f;
    r.union_volume_stderr = o.volume_samples ? box * std::sqrt(f * (1 - f) / double(o.volume_samples)) : 0;
  };

  detail::parallel_for(hooks, 2, 1, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t job = b0; job < b1; ++job) {
      if (job == 0) topology();
      else sampling();
    }
  });
  if (progress.cancelled()) return {StatusCode::Cancelled, "cancelled"};
  if (!topology_status.ok()) return topology_status;

  // 5. Union -> mesh ball by ball, and at every boundary point of the dual complex.
  if (o.probes_per_ball > 0) {
    // The boundary of a void build_mesh may have filled is not looked for, nor samples near it.
    std::vector<Vec3> boundary_points, filled_points;
    std::vector<std::uint32_t> boundary_ball;
    for (std::size_t v = 0; v < complex.vertices.size(); ++v) {
      if (!tiny_vertex.empty() && tiny_vertex[v]) {
        filled_points.push_back(complex.vertex_points[v]);
        continue;
      }
      boundary_points.push_back(complex.vertex_points[v]);
      boundary_ball.push_back(complex.vertices[v].ball[0]);
    }
    detail::embree::CoverageRequest request;
    request.balls = &balls;
    request.boundary_points = &boundary_points;
    request.boundary_ball = &boundary_ball;
    request.mesh = dev.mesh;
    request.positions = &P;
    request.triangles = &mesh.triangles;
    request.seed = o.seed;
    request.probes_per_ball = o.probes_per_ball;
    request.shared_samples = o.surface_samples;
    request.excluded_points = &filled_points;
    request.excluded_radius = 0.5 * thr;
    detail::embree::CoverageResult coverage;
    if (!detail::embree::measure_exposed_coverage(request, progress, coverage))
      return {StatusCode::Cancelled, "cancelled"};
    r.exposed_balls_probed = coverage.exposed_balls;
    r.boundary_points_checked = coverage.boundary_points;
    if (coverage.max_distance > r.union_to_mesh_max) {
      r.union_to_mesh_max = coverage.max_distance;
      r.union_to_mesh_worst_ball = coverage.worst_ball;
    }
  }

  // Verdict.
  std::string f;
  auto fail = [&](const std::string& what) { f += (f.empty() ? "" : "; ") + what; };
  if (r.deviation_max > thr) fail("ray deviation " + std::to_string(r.deviation_max) + " above " + std::to_string(thr));
  if (r.mesh_to_union_max > thr) fail("mesh point " + std::to_string(r.mesh_to_union_max) + " from the union");
  if (r.union_to_mesh_max > thr)
    fail("union point " + std::to_string(r.union_to_mesh_max) + " from the mesh" +
         (r.union_to_mesh_worst_ball != detail::kNone
              ? " (on ball " + std::to_string(r.union_to_mesh_worst_ball) + ")"
              : std::string()));
  if (r.rays_mesh_only) fail(std::to_string(r.rays_mesh_only) + " rays hit only the mesh");
  if (r.rays_union_only) fail(std::to_string(r.rays_union_only) + " rays hit only the union");
  if (r.parity_odd) fail(std::to_string(r.parity_odd) + " lines cross the mesh an odd number of times");
  if (r.inside_disagree) fail(std::to_string(r.inside_disagree) + " points inside one but not the other");
  if (!r.closed_manifold) fail("the mesh is not a closed oriented manifold");
  const Topology& b = r.union_topology;
  const std::uint32_t shells = b.components + b.voids;
  if (r.mesh_shells > shells || r.mesh_shells + r.fillable_voids < shells || r.mesh_genus != b.tunnels)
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
  return detail::guarded_call([&] {
    detail::Progress progress(context.hooks());
    return validate(balls, mesh, options, report, progress);
  });
}

}  // namespace ballmesh
