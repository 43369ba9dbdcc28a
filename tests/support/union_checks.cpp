// SPDX-License-Identifier: GPL-3.0-or-later
// Independent of the mesher: brute-force geometry on the balls, with uniform grids only to
// keep the tests fast.
#include "union_checks.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>
#include <unordered_map>

#include <ballmesh/mesh_topology.h>

namespace ballmesh::test {
namespace {

struct V3 {
  double x, y, z;
};
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double norm(V3 a) { return std::sqrt(dot(a, a)); }

V3 vertex(const Mesh& m, std::uint32_t v) {
  return {m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]};
}

// A uniform grid of boxes (balls or triangles), for candidate queries.
class Grid {
 public:
  Grid(V3 lo, V3 hi, double cell) : lo_(lo), cell_(cell) {
    for (int k = 0; k < 3; ++k) {
      const double ext = k == 0 ? hi.x - lo.x : k == 1 ? hi.y - lo.y : hi.z - lo.z;
      dims_[k] = std::max<long>(1, std::min<long>(512, long(std::ceil(ext / cell)) + 1));
    }
  }
  void insert(std::uint32_t id, V3 a, V3 b) {
    long i0[3], i1[3];
    index(a, i0);
    index(b, i1);
    for (long x = i0[0]; x <= i1[0]; ++x)
      for (long y = i0[1]; y <= i1[1]; ++y)
        for (long z = i0[2]; z <= i1[2]; ++z) cells_[key(x, y, z)].push_back(id);
  }
  // Calls f(id) for every item whose cells meet the box around p of half-size `reach`
  // (an item may be reported more than once).
  template <typename F>
  void query(V3 p, double reach, F&& f) const {
    long i0[3], i1[3];
    index(p - V3{reach, reach, reach}, i0);
    index(p + V3{reach, reach, reach}, i1);
    for (long x = i0[0]; x <= i1[0]; ++x)
      for (long y = i0[1]; y <= i1[1]; ++y)
        for (long z = i0[2]; z <= i1[2]; ++z) {
          const auto it = cells_.find(key(x, y, z));
          if (it == cells_.end()) continue;
          for (const std::uint32_t id : it->second) f(id);
        }
  }

 private:
  void index(V3 p, long out[3]) const {
    const double c[3] = {p.x - lo_.x, p.y - lo_.y, p.z - lo_.z};
    for (int k = 0; k < 3; ++k)
      out[k] = std::clamp<long>(long(std::floor(c[k] / cell_)), 0, dims_[k] - 1);
  }
  long key(long x, long y, long z) const { return (x * dims_[1] + y) * dims_[2] + z; }
  V3 lo_;
  double cell_;
  long dims_[3];
  std::unordered_map<long, std::vector<std::uint32_t>> cells_;
};

struct BallIndex {
  const std::vector<Sphere>& balls;
  double rmax = 0;
  Grid grid;

  static V3 lo_of(const std::vector<Sphere>& b) {
    V3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL};
    for (const Sphere& s : b) lo = {std::min(lo.x, s.x - s.r), std::min(lo.y, s.y - s.r), std::min(lo.z, s.z - s.r)};
    return lo;
  }
  static V3 hi_of(const std::vector<Sphere>& b) {
    V3 hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (const Sphere& s : b) hi = {std::max(hi.x, s.x + s.r), std::max(hi.y, s.y + s.r), std::max(hi.z, s.z + s.r)};
    return hi;
  }
  static double cell_of(const std::vector<Sphere>& b) {
    double r = 0;
    for (const Sphere& s : b) r = std::max(r, s.r);
    return 2 * r;
  }
  explicit BallIndex(const std::vector<Sphere>& b)
      : balls(b), grid(lo_of(b), hi_of(b), cell_of(b)) {
    for (std::uint32_t i = 0; i < b.size(); ++i) {
      rmax = std::max(rmax, b[i].r);
      grid.insert(i, {b[i].x, b[i].y, b[i].z}, {b[i].x, b[i].y, b[i].z});
    }
  }
  // min_i |p - c_i| - r_i over balls whose centre is within `reach` (+inf if none).
  double signed_distance(V3 p, double reach) const {
    double best = HUGE_VAL;
    grid.query(p, reach, [&](std::uint32_t i) {
      const Sphere& s = balls[i];
      best = std::min(best, norm(p - V3{s.x, s.y, s.z}) - s.r);
    });
    return best;
  }
  double signed_distance(V3 p) const {
    double d = signed_distance(p, 1.01 * rmax);
    if (d > 0.01 * rmax) {  // far from every ball: fall back to all of them
      d = HUGE_VAL;
      for (const Sphere& s : balls) d = std::min(d, norm(p - V3{s.x, s.y, s.z}) - s.r);
    }
    return d;
  }
  // How far the ray p + t·d (|d| = 1) stays in the union, looked at up to `limit`.
  double exit_distance(V3 p, V3 d, double limit) const {
    std::vector<std::pair<double, double>> spans;
    grid.query(p, rmax + limit, [&](std::uint32_t i) {
      const Sphere& s = balls[i];
      const V3 oc = p - V3{s.x, s.y, s.z};
      const double b = dot(oc, d), c = dot(oc, oc) - s.r * s.r;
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
};

double point_triangle_distance(V3 p, V3 a, V3 b, V3 c) {
  // Ericson, Real-Time Collision Detection, 5.1.5.
  const V3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return norm(p - a);
  const V3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return norm(p - b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return norm(p - (a + (d1 / (d1 - d3)) * ab));
  const V3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return norm(p - c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return norm(p - (a + (d2 / (d2 - d6)) * ac));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return norm(p - (b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b)));
  const double denom = 1.0 / (va + vb + vc);
  return norm(p - (a + (vb * denom) * ab + (vc * denom) * ac));
}

}  // namespace

double point_triangle_distance(const double p[3], const double a[3], const double b[3], const double c[3]) {
  return point_triangle_distance(V3{p[0], p[1], p[2]}, V3{a[0], a[1], a[2]}, V3{b[0], b[1], b[2]},
                                 V3{c[0], c[1], c[2]});
}

std::vector<Sphere> spheres_of(const std::vector<double>& xyzr) {
  std::vector<Sphere> out;
  for (std::size_t i = 0; i + 3 < xyzr.size(); i += 4) out.push_back({xyzr[i], xyzr[i + 1], xyzr[i + 2], xyzr[i + 3]});
  return out;
}

double bounding_diagonal(const std::vector<Sphere>& balls) {
  return norm(BallIndex::hi_of(balls) - BallIndex::lo_of(balls));
}

double union_signed_distance(const std::vector<Sphere>& balls, const double p[3]) {
  double d = HUGE_VAL;
  for (const Sphere& s : balls) d = std::min(d, norm(V3{p[0], p[1], p[2]} - V3{s.x, s.y, s.z}) - s.r);
  return d;
}

double union_exit_distance(const std::vector<Sphere>& balls, const double p[3], const double d[3]) {
  const BallIndex index(balls);
  return index.exit_distance({p[0], p[1], p[2]}, {d[0], d[1], d[2]}, HUGE_VAL);
}

double max_vertex_offset(const std::vector<Sphere>& balls, const Mesh& mesh) {
  const BallIndex index(balls);
  double worst = 0;
  for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v)
    worst = std::max(worst, std::fabs(index.signed_distance(vertex(mesh, v))));
  return worst;
}

double min_triangle_area(const Mesh& mesh) {
  double best = HUGE_VAL;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const V3 a = vertex(mesh, mesh.triangles[3 * t]), b = vertex(mesh, mesh.triangles[3 * t + 1]),
             c = vertex(mesh, mesh.triangles[3 * t + 2]);
    best = std::min(best, 0.5 * norm(cross(b - a, c - a)));
  }
  return best;
}

double min_vertex_distance(const Mesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return mesh.positions[3 * a] < mesh.positions[3 * b];
  });
  double best = HUGE_VAL;
  for (std::size_t i = 0; i < n; ++i) {
    const V3 p = vertex(mesh, order[i]);
    for (std::size_t j = i + 1; j < n; ++j) {
      const V3 q = vertex(mesh, order[j]);
      if (q.x - p.x >= best) break;
      best = std::min(best, norm(q - p));
    }
  }
  return best;
}

double sampled_mesh_to_union(const std::vector<Sphere>& balls, const Mesh& mesh,
                             std::size_t samples, std::uint32_t seed) {
  const BallIndex index(balls);
  std::vector<double> cdf(mesh.triangle_count());
  double total = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const V3 a = vertex(mesh, mesh.triangles[3 * t]), b = vertex(mesh, mesh.triangles[3 * t + 1]),
             c = vertex(mesh, mesh.triangles[3 * t + 2]);
    total += 0.5 * norm(cross(b - a, c - a));
    cdf[t] = total;
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  double worst = 0;
  for (std::size_t s = 0; s < samples; ++s) {
    const std::size_t t = std::min<std::size_t>(
        cdf.size() - 1, std::size_t(std::lower_bound(cdf.begin(), cdf.end(), u01(rng) * total) - cdf.begin()));
    double r1 = u01(rng), r2 = u01(rng);
    if (r1 + r2 > 1) { r1 = 1 - r1; r2 = 1 - r2; }
    const V3 a = vertex(mesh, mesh.triangles[3 * t]), b = vertex(mesh, mesh.triangles[3 * t + 1]),
             c = vertex(mesh, mesh.triangles[3 * t + 2]);
    const V3 p = a + r1 * (b - a) + r2 * (c - a);
    const double sd = index.signed_distance(p);
    double dist = sd;
    if (sd < 0) {
      const Sphere& ball = balls[mesh.triangle_ball[t]];
      V3 dir = p - V3{ball.x, ball.y, ball.z};
      dir = (1.0 / norm(dir)) * dir;
      dist = index.exit_distance(p, dir, 1e3 * bounding_diagonal(balls));
      // Near a crease the nearest boundary point is on the circle where two spheres meet:
      // any exposed point of such a circle bounds the distance too.
      const std::uint32_t i = mesh.triangle_ball[t];
      index.grid.query(p, index.rmax, [&](std::uint32_t j) {
        if (j == i) return;
        const Sphere& o = balls[j];
        const V3 ci{ball.x, ball.y, ball.z}, cj{o.x, o.y, o.z};
        const V3 a = cj - ci;
        const double aa = dot(a, a);
        if (norm(p - cj) >= o.r + dist || aa == 0) return;
        const double lambda = (aa + ball.r * ball.r - o.r * o.r) / (2 * aa);
        const double rho2 = ball.r * ball.r - lambda * lambda * aa;
        if (rho2 <= 0) return;
        const V3 z = ci + lambda * a, n = (1.0 / std::sqrt(aa)) * a;
        V3 flat = (p - z) - dot(p - z, n) * n;
        const double fl = norm(flat);
        if (fl == 0) return;
        const V3 q = z + (std::sqrt(rho2) / fl) * flat;
        bool covered = false;
        index.grid.query(q, index.rmax, [&](std::uint32_t k) {
          const Sphere& b = balls[k];
          auto same = [](const Sphere& u, const Sphere& v) { return u.x == v.x && u.y == v.y && u.z == v.z && u.r == v.r; };
          if (k == i || k == j || covered || same(b, ball) || same(b, o)) return;  // copies too
          covered = norm(q - V3{b.x, b.y, b.z}) < b.r * (1 - 1e-12);
        });
        if (!covered) dist = std::min(dist, norm(p - q));
      });
    }
    worst = std::max(worst, dist);
  }
  return worst;
}

double sampled_union_to_mesh(const std::vector<Sphere>& balls, const Mesh& mesh,
                             std::size_t samples, std::uint32_t seed) {
  const BallIndex index(balls);
  // Triangle grid with cells about the size of the largest triangle.
  V3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  double longest = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      const V3 p = vertex(mesh, mesh.triangles[3 * t + k]);
      const V3 q = vertex(mesh, mesh.triangles[3 * t + (k + 1) % 3]);
      longest = std::max(longest, norm(q - p));
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
  const double diag = norm(hi - lo);
  Grid grid(lo, hi, std::max(longest, diag / 256));
  for (std::uint32_t t = 0; t < mesh.triangle_count(); ++t) {
    V3 a = vertex(mesh, mesh.triangles[3 * t]), b = a;
    for (int k = 1; k < 3; ++k) {
      const V3 p = vertex(mesh, mesh.triangles[3 * t + k]);
      a = {std::min(a.x, p.x), std::min(a.y, p.y), std::min(a.z, p.z)};
      b = {std::max(b.x, p.x), std::max(b.y, p.y), std::max(b.z, p.z)};
    }
    grid.insert(t, a, b);
  }
  std::vector<double> cdf(balls.size());
  double total = 0;
  for (std::size_t i = 0; i < balls.size(); ++i) cdf[i] = total += balls[i].r * balls[i].r;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  double worst = 0;
  std::size_t taken = 0;
  for (std::size_t attempt = 0; attempt < 50 * samples && taken < samples; ++attempt) {
    const std::size_t i = std::min<std::size_t>(
        balls.size() - 1, std::size_t(std::lower_bound(cdf.begin(), cdf.end(), u01(rng) * total) - cdf.begin()));
    V3 d{gauss(rng), gauss(rng), gauss(rng)};
    d = (1.0 / norm(d)) * d;
    const Sphere& s = balls[i];
    const V3 q = V3{s.x, s.y, s.z} + s.r * d;
    bool covered = false;
    index.grid.query(q, index.rmax, [&](std::uint32_t j) {
      if (j == i || covered) return;
      const Sphere& o = balls[j];
      covered = norm(q - V3{o.x, o.y, o.z}) < o.r;
    });
    if (covered) continue;
    ++taken;
    double best = HUGE_VAL;
    for (double reach = std::max(longest, diag / 256);; reach *= 2) {
      grid.query(q, reach, [&](std::uint32_t t) {
        best = std::min(best, point_triangle_distance(q, vertex(mesh, mesh.triangles[3 * t]),
                                                      vertex(mesh, mesh.triangles[3 * t + 1]),
                                                      vertex(mesh, mesh.triangles[3 * t + 2])));
      });
      if (best <= reach || reach > 4 * diag) break;
    }
    worst = std::max(worst, best);
  }
  // Asked for samples and found no exposed point: no evidence, not a distance of 0.
  return samples > 0 && taken == 0 ? HUGE_VAL : worst;
}

bool self_intersects(const Mesh& mesh) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using SM = CGAL::Surface_mesh<K::Point_3>;
  SM sm;
  std::vector<SM::Vertex_index> vs;
  for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v)
    vs.push_back(sm.add_vertex(K::Point_3(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2])));
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    sm.add_face(vs[mesh.triangles[3 * t]], vs[mesh.triangles[3 * t + 1]], vs[mesh.triangles[3 * t + 2]]);
  return CGAL::Polygon_mesh_processing::does_self_intersect(sm);
}

// The contact rule's second half, written again: a ball whose centre coordinates and radius
// are within 1e-9 of an earlier ball's radius is that ball. Sorted by x, each ball looks back
// over the window of centres that close. Copies are set to their ball, so indices stay.
std::vector<Sphere> snap_near_duplicates(std::vector<Sphere> balls) {
  std::vector<std::size_t> by_x(balls.size());
  for (std::size_t i = 0; i < by_x.size(); ++i) by_x[i] = i;
  std::sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) { return balls[a].x < balls[b].x; });
  std::vector<std::size_t> same(balls.size());
  for (std::size_t i = 0; i < same.size(); ++i) same[i] = i;
  double rmax = 0;
  for (const Sphere& b : balls) rmax = std::max(rmax, b.r);
  auto near = [&](const Sphere& o, const Sphere& b) {
    const double reach = 1e-9 * o.r;
    return std::fabs(o.x - b.x) <= reach && std::fabs(o.y - b.y) <= reach && std::fabs(o.z - b.z) <= reach &&
           std::fabs(o.r - b.r) <= reach;
  };
  // In index order, each ball looks both ways along x for a lower-indexed ball it is near
  // that is not a copy itself.
  std::vector<std::size_t> at(balls.size());
  for (std::size_t k = 0; k < by_x.size(); ++k) at[by_x[k]] = k;
  for (std::size_t i = 0; i < balls.size(); ++i) {
    const Sphere& b = balls[i];
    const double window = 2e-9 * rmax;
    for (std::size_t m = at[i]; m-- > 0 && b.x - balls[by_x[m]].x <= window;)
      if (by_x[m] < i && same[by_x[m]] == by_x[m] && near(balls[by_x[m]], b)) same[i] = std::min(same[i], by_x[m]);
    for (std::size_t m = at[i] + 1; m < by_x.size() && balls[by_x[m]].x - b.x <= window; ++m)
      if (by_x[m] < i && same[by_x[m]] == by_x[m] && near(balls[by_x[m]], b)) same[i] = std::min(same[i], by_x[m]);
  }
  for (std::size_t i = 0; i < balls.size(); ++i) balls[i] = balls[same[i]];
  return balls;
}

std::string check_union_mesh(const std::vector<double>& xyzr, const Mesh& mesh,
                             const BuildStats& stats, double tolerance,
                             bool check_self_intersection, std::size_t samples) {
  std::ostringstream fail;
  const std::vector<Sphere> balls = snap_near_duplicates(spheres_of(xyzr));
  const double diag = bounding_diagonal(balls);
  if (mesh.triangle_count() == 0) return "mesh is empty";
  const MeshTopologyReport topo = analyze_mesh_topology(mesh);
  if (!topo.closed_manifold())
    fail << "not a closed oriented manifold: " << topo.boundary_edges << " boundary edges, "
         << topo.nonmanifold_edges << " non-manifold edges, " << topo.misoriented_edges
         << " misoriented edges, " << topo.nonmanifold_vertices << " non-manifold vertices, "
         << topo.degenerate_triangles << " degenerate triangles; ";
  if (topo.unused_vertices) fail << topo.unused_vertices << " unused vertices; ";
  // Voids too small to mesh without slivers are filled by design (BuildStats::filled_voids).
  Topology b = stats.topology;
  b.voids -= stats.filled_voids;
  if (topo.shells != b.components + b.voids)
    fail << topo.shells << " shells but the dual complex has " << b.components
         << " components and " << b.voids << " voids; ";
  if (topo.total_genus != b.tunnels)
    fail << "total genus " << topo.total_genus << " but " << b.tunnels << " tunnels; ";
  std::uint32_t negative = 0, positive = 0;
  for (const double v : topo.shell_volumes) (v < 0 ? negative : positive) += 1;
  if (negative != b.voids || positive != b.components)
    fail << positive << " outward and " << negative << " inward shells, expected "
         << b.components << " and " << b.voids << "; ";
  // Slivers: below 1e-12 of the diagonal squared, or on a ball under a hundredth of the
  // diagonal 1e-8 r² (a sphere of 5e-7 of the diagonal has less area than four triangles of
  // 1e-12 diag²). build.h states the same bound.
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::uint32_t* f = &mesh.triangles[3 * t];
    const V3 a = vertex(mesh, f[0]), b = vertex(mesh, f[1]), c = vertex(mesh, f[2]);
    const double s = std::min(balls[mesh.triangle_ball[t]].r, 1e-2 * diag);
    const double area = 0.5 * norm(cross(b - a, c - a));
    if (area < 1e-8 * s * s) {
      fail << "a sliver of area " << area << " on ball " << mesh.triangle_ball[t] << "; ";
      break;
    }
  }
  const double close = min_vertex_distance(mesh);
  if (close < 1e-9 * diag) fail << "two vertices " << close << " apart; ";
  const double offset = max_vertex_offset(balls, mesh);
  if (offset > 1e-9 * diag) fail << "a vertex " << offset << " off the union boundary; ";
  if (tolerance > 0) {
    const double out = sampled_mesh_to_union(balls, mesh, samples, 7);
    if (out > tolerance) fail << "mesh point " << out << " from the union (tolerance " << tolerance << "); ";
    const double in = sampled_union_to_mesh(balls, mesh, samples, 11);
    if (in > tolerance) fail << "union point " << in << " from the mesh (tolerance " << tolerance << "); ";
  }
  if (check_self_intersection && self_intersects(mesh)) fail << "the mesh intersects itself; ";
  return fail.str();
}

}  // namespace ballmesh::test
