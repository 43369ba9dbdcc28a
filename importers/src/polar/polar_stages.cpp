// SPDX-License-Identifier: GPL-3.0-or-later
#include "polar/polar_stages.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include <ballmesh/surface.h>

namespace ballmesh::importers::polar {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<K::Point_3>;

double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

Status check_surface(const SurfaceInput& surface) {
  if (surface.positions.size() % 3 || (!surface.normals.empty() && surface.normals.size() != surface.positions.size()) ||
      surface.triangles.size() % 3)
    return {StatusCode::InvalidArgument, "positions, normals and triangles must come in threes, one normal per point"};
  const std::size_t nv = surface.positions.size() / 3;
  for (std::size_t i = 0; i < surface.positions.size(); ++i)
    if (!std::isfinite(surface.positions[i]))
      return {StatusCode::InvalidArgument, "point " + std::to_string(i / 3) + " has a non-finite coordinate"};
  for (std::size_t t = 0; t < surface.triangles.size(); ++t)
    if (surface.triangles[t] >= nv)
      return {StatusCode::InvalidArgument, "triangle " + std::to_string(t / 3) + " refers to a point out of range"};
  return Status::success();
}

std::string open_mesh_note(const MeshTopologyReport& topo) {
  return "the mesh is not closed and consistently oriented (" + std::to_string(topo.boundary_edges) + " boundary, " +
         std::to_string(topo.nonmanifold_edges) + " non-manifold, " + std::to_string(topo.misoriented_edges) +
         " misoriented edges)";
}

std::array<double, 3> face_normal(const std::vector<double>& p, const std::uint32_t* v) {
  const double* a = &p[3 * v[0]];
  const double* b = &p[3 * v[1]];
  const double* c = &p[3 * v[2]];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
}

Samples samples_of(const SurfaceInput& surface, const Mesh& mesh, const PolarBallOptions& options) {
  Samples s;
  if (mesh.triangles.empty()) {
    s.points = surface.positions;
    s.normals = surface.normals;
    return s;
  }
  if (options.samples > 0) {
    SurfaceSamples drawn;
    if (Status st = sample_surface(mesh, options.samples, options.seed, drawn); !st.ok()) throw StageFailure{st};
    s.points = std::move(drawn.positions);
    for (const std::uint32_t t : drawn.triangle) {
      const auto n = face_normal(mesh.positions, &mesh.triangles[3 * t]);
      s.normals.insert(s.normals.end(), n.begin(), n.end());
    }
    return s;
  }
  // The vertices that triangles use, with area-weighted normals.
  const std::size_t nv = mesh.vertex_count();
  std::vector<double> normals(3 * nv, 0.0);
  std::vector<bool> used(nv, false);
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const auto n = face_normal(mesh.positions, &mesh.triangles[3 * t]);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = mesh.triangles[3 * t + std::size_t(k)];
      used[v] = true;
      for (int j = 0; j < 3; ++j) normals[3 * v + std::size_t(j)] += n[std::size_t(j)];
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    s.points.insert(s.points.end(), &mesh.positions[3 * v], &mesh.positions[3 * v] + 3);
    s.normals.insert(s.normals.end(), &normals[3 * v], &normals[3 * v] + 3);
  }
  return s;
}

std::size_t remove_duplicates(Samples& s) {
  const std::size_t n = s.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  auto key = [&](std::uint32_t i) { return std::array<double, 3>{s.points[3 * i], s.points[3 * i + 1], s.points[3 * i + 2]}; };
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  std::vector<bool> keep(n, true);
  for (std::size_t k = 1; k < n; ++k)
    if (key(order[k]) == key(order[k - 1])) keep[order[k]] = false;
  if (std::find(keep.begin(), keep.end(), false) == keep.end()) return 0;
  Samples out;
  for (std::size_t i = 0; i < n; ++i) {
    if (!keep[i]) continue;
    out.points.insert(out.points.end(), &s.points[3 * i], &s.points[3 * i] + 3);
    if (!s.normals.empty()) out.normals.insert(out.normals.end(), &s.normals[3 * i], &s.normals[3 * i] + 3);
  }
  const std::size_t removed = n - out.size();
  s = std::move(out);
  return removed;
}

InsideTest choose_test(bool has_triangles, const Samples& samples, InsideTest asked, bool closed, bool oriented) {
  if (asked == InsideTest::Auto) {
    if (closed) return InsideTest::Mesh;
    if (has_triangles && !oriented) return InsideTest::PowerCrust;
    return samples.normals.empty() ? InsideTest::PowerCrust : InsideTest::Normals;
  }
  if (asked == InsideTest::Mesh && !has_triangles)
    throw StageFailure{{StatusCode::InvalidArgument, "the mesh inside test needs a mesh, and the input is a point set"}};
  if (asked == InsideTest::Mesh && !closed)
    throw StageFailure{{StatusCode::InvalidArgument,
                        "the mesh inside test needs a closed, consistently oriented mesh: use the normals or power-crust test"}};
  if (asked == InsideTest::Normals && samples.normals.empty())
    throw StageFailure{
        {StatusCode::InvalidArgument, "the normals inside test needs normals or triangles, and the input has neither"}};
  return asked;
}

struct MeshSide::Impl {
  SurfaceMesh mesh;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<SurfaceMesh, K>> side;
};

MeshSide::MeshSide(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    impl_->mesh.add_vertex(K::Point_3(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]));
  for (std::size_t t = 0; t < mesh.triangles.size(); t += 3) {
    const auto f = impl_->mesh.add_face(SurfaceMesh::Vertex_index(mesh.triangles[t]), SurfaceMesh::Vertex_index(mesh.triangles[t + 1]),
                                        SurfaceMesh::Vertex_index(mesh.triangles[t + 2]));
    if (f == SurfaceMesh::null_face())
      throw StageFailure{{StatusCode::InvalidArgument, "triangle " + std::to_string(t / 3) + " does not fit a manifold surface"}};
  }
  impl_->side = std::make_unique<CGAL::Side_of_triangle_mesh<SurfaceMesh, K>>(impl_->mesh);
}

MeshSide::~MeshSide() = default;

bool MeshSide::inside(const std::array<double, 3>& p) const {
  return (*impl_->side)(K::Point_3(p[0], p[1], p[2])) == CGAL::ON_BOUNDED_SIDE;
}

std::vector<bool> inner_pole_cells(InsideTest test, const Samples& samples, const DelaunayPoles& poles,
                                   const MeshSide* side, PolarBallReport& report) {
  const std::size_t n = samples.size();
  std::vector<bool> inner(poles.cells.size(), false);
  // The mesh and power-crust tests label cells; each sample's poles in inside cells are
  // inner poles.
  auto mark_labelled = [&](auto&& inside_cell) {
    for (std::size_t s = 0; s < n; ++s) {
      bool any = false;
      for (const std::int32_t p : {poles.samples[s].plus, poles.samples[s].minus})
        if (p >= 0 && inside_cell(std::size_t(p))) {
          inner[std::size_t(p)] = true;
          ++report.inner_poles;
          any = true;
        }
      report.samples_without_inner_pole += !any;
    }
  };
  if (test == InsideTest::PowerCrust) {
    const std::vector<bool> labels = power_crust_inside(samples.points, poles);
    mark_labelled([&](std::size_t c) { return bool(labels[c]); });
  } else if (test == InsideTest::Mesh) {
    std::vector<signed char> known(poles.cells.size(), -1);  // -1: not asked yet
    mark_labelled([&](std::size_t c) {
      if (known[c] < 0) known[c] = side->inside(poles.cells[c].center);
      return known[c] == 1;
    });
  } else {  // Normals: of the two poles, the one most nearly behind the sample.
    for (std::size_t s = 0; s < n; ++s) {
      const double* normal = &samples.normals[3 * s];
      std::int32_t best = kNoPole;
      double best_cos = 0;
      for (const std::int32_t p : {poles.samples[s].plus, poles.samples[s].minus}) {
        if (p < 0) continue;
        const auto& c = poles.cells[std::size_t(p)].center;
        const double d[3] = {c[0] - samples.points[3 * s], c[1] - samples.points[3 * s + 1], c[2] - samples.points[3 * s + 2]};
        const double l = std::sqrt(dot3(d, d) * dot3(normal, normal));
        if (!(l > 0)) continue;
        const double cosine = dot3(d, normal) / l;
        if (cosine < best_cos) {
          best_cos = cosine;
          best = p;
        }
      }
      if (best >= 0) {
        inner[std::size_t(best)] = true;
        ++report.inner_poles;
      } else {
        ++report.samples_without_inner_pole;
      }
    }
  }
  return inner;
}

double bounding_diagonal(const std::vector<double>& points) {
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (std::size_t i = 0; i < points.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], points[i]);
    hi[i % 3] = std::max(hi[i % 3], points[i]);
  }
  if (points.empty()) return 0;
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

void collect_balls(const DelaunayPoles& poles, const std::vector<bool>& inner, double min_radius, Balls& out,
                   PolarBallReport& report, std::vector<std::uint32_t>* cell_of_ball) {
  out.xyzr.clear();
  if (cell_of_ball) cell_of_ball->clear();
  for (std::size_t c = 0; c < poles.cells.size(); ++c) {
    if (!inner[c]) continue;
    const PoleCell& cell = poles.cells[c];
    if (cell.radius < min_radius) {
      ++report.dropped_small;
      continue;
    }
    out.xyzr.insert(out.xyzr.end(), {cell.center[0], cell.center[1], cell.center[2], cell.radius});
    if (cell_of_ball) cell_of_ball->push_back(std::uint32_t(c));
  }
  report.balls = out.size();
}

}  // namespace ballmesh::importers::polar
