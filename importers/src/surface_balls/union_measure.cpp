// SPDX-License-Identifier: GPL-3.0-or-later
#include "surface_balls/union_measure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cctype>
#include <cstdlib>
#include <map>

#include "detail/parallel.h"
#include "surface_balls/local_genus.h"

namespace ballmesh::importers::surface {
namespace {

bool same(const Topology& a, const Topology& b) {
  return a.components == b.components && a.tunnels == b.tunnels && a.voids == b.voids;
}

std::array<double, 3> centre(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  return {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
}

Defect defect_of(const Mesh& mesh, const Shell& shell, std::string what) {
  Defect d;
  d.lo = shell.lo;
  d.hi = shell.hi;
  std::vector<bool> seen(mesh.vertex_count(), false);
  for (const std::uint32_t t : shell.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = mesh.triangles[3 * std::size_t(t) + std::size_t(k)];
      if (seen[v]) continue;
      seen[v] = true;
      d.vertices.insert(d.vertices.end(), &mesh.positions[3 * std::size_t(v)], &mesh.positions[3 * std::size_t(v)] + 3);
    }
  d.what = std::move(what) + " around " + point_text(centre(shell.lo, shell.hi));
  return d;
}

// Marks `d` (a shell of the union's mesh) as a void the surface does not have, with the
// radius of a ball at its box's centre that holds every vertex of it, and room for the mesh's
// tolerance (the true boundary lies within it).
void mark_void(Defect& d, double tolerance) {
  d.extra_void = true;
  const std::array<double, 3> c = centre(d.lo, d.hi);
  double r2 = 0;
  for (std::size_t k = 0; k < d.vertices.size(); k += 3) r2 = std::max(r2, distance2(&d.vertices[k], c.data()));
  d.fill_radius = std::sqrt(r2) + 2 * tolerance;
}

// The union's shells against the surface's: each union shell belongs to the surface shell
// most of its vertices are closest to; per surface shell, the largest union shell of its
// orientation is its match and every other one a defect, as is a match of another genus.
void find_defects(const Target& target, UnionMeasure& m) {
  const Shells& surface = *target.shells;
  const Shells mine = find_shells(m.mesh);
  std::vector<std::int64_t> owner(mine.shells.size(), -1);
  for (std::size_t u = 0; u < mine.shells.size(); ++u) {
    std::map<std::uint32_t, std::size_t> votes;
    for (const std::uint32_t t : mine.shells[u].triangles)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = m.mesh.triangles[3 * std::size_t(t) + std::size_t(k)];
        ++votes[surface.shell_of_triangle[m.vertex_closest[v].triangle]];
      }
    std::size_t best = 0;
    for (const auto& [s, n] : votes)
      if (n > best) {
        best = n;
        owner[u] = s;
      }
  }
  for (std::size_t s = 0; s < surface.shells.size(); ++s) {
    const Shell& want = surface.shells[s];
    const bool outward = want.volume > 0;
    std::int64_t match = -1;
    for (std::size_t u = 0; u < mine.shells.size(); ++u) {
      if (owner[u] != std::int64_t(s)) continue;
      const Shell& got = mine.shells[u];
      if ((got.volume > 0) != outward) {
        m.defects.push_back(defect_of(m.mesh, got, got.volume > 0 ? "a component the surface does not have"
                                                                 : "a void the surface does not have"));
        if (got.volume < 0) mark_void(m.defects.back(), target.measure_tolerance);
        continue;
      }
      if (match < 0 || std::abs(got.volume) > std::abs(mine.shells[std::size_t(match)].volume)) {
        if (match >= 0) {
          m.defects.push_back(defect_of(m.mesh, mine.shells[std::size_t(match)],
                                        outward ? "a component the surface does not have" : "a void the surface does not have"));
          if (!outward) mark_void(m.defects.back(), target.measure_tolerance);
        }
        match = std::int64_t(u);
      } else {
        m.defects.push_back(defect_of(m.mesh, got, outward ? "a component the surface does not have"
                                                           : "a void the surface does not have"));
        if (!outward) mark_void(m.defects.back(), target.measure_tolerance);
      }
    }
    if (match < 0) {
      Defect d;
      d.lo = want.lo;
      d.hi = want.hi;
      d.what = std::string("no union shell for the surface's ") + (outward ? "component" : "void") + " around " +
               point_text(centre(want.lo, want.hi));
      m.defects.push_back(std::move(d));
    } else if (mine.shells[std::size_t(match)].genus() != want.genus()) {
      const Shell& got = mine.shells[std::size_t(match)];
      const std::string genus = "genus " + std::to_string(got.genus()) + " where the surface's shell has " + std::to_string(want.genus());
      // Where: the cubes whose genus differs, the smaller cubes first (local_genus.h).
      std::vector<GenusCell> cells;
      for (const double side : {8 * target.tolerance, 32 * target.tolerance})
        if (cells.empty() && target.mesh) cells = genus_differences(m.mesh, got.triangles, *target.mesh, want.triangles, side);
      for (GenusCell& c : cells) {
        Defect d;
        d.lo = c.lo;
        d.hi = c.hi;
        d.vertices = std::move(c.vertices);
        d.local = true;
        d.what = genus + (c.genus > c.other_genus ? ": a tunnel the surface does not have around " : ": a tunnel closed around ") +
                 point_text(centre(c.lo, c.hi));
        m.defects.push_back(std::move(d));
      }
      if (cells.empty()) m.defects.push_back(defect_of(m.mesh, got, genus));
    }
  }
  // Voids too small for the mesh, which build_mesh filled (BuildStats::filled_void_boxes):
  // the union has them all the same. A ball as wide as the box's diagonal holds one (its
  // vertices are on the union's boundary, and arcs bulge out of their box by far less); at
  // least a quarter of the measuring tolerance, since a ball as small as the void would make
  // slivers of its own.
  for (std::size_t k = 0; k + 6 <= m.filled_void_boxes.size(); k += 6) {
    Defect d;
    d.lo = {m.filled_void_boxes[k], m.filled_void_boxes[k + 1], m.filled_void_boxes[k + 2]};
    d.hi = {m.filled_void_boxes[k + 3], m.filled_void_boxes[k + 4], m.filled_void_boxes[k + 5]};
    d.what = "a void too small for the mesh around " + point_text(centre(d.lo, d.hi));
    d.extra_void = true;
    d.fill_radius = std::max(std::sqrt(distance2(d.lo.data(), d.hi.data())), target.measure_tolerance / 4);
    m.defects.push_back(std::move(d));
  }
  // Shells no surface shell claimed (no vertex had a closest point: an empty surface tree).
  for (std::size_t u = 0; u < mine.shells.size(); ++u)
    if (owner[u] < 0) m.defects.push_back(defect_of(m.mesh, mine.shells[u], "a shell far from every surface shell"));
}

}  // namespace

void add_vertex_check_points(Target& target, std::size_t at_most) {
  target.check_vertices = 0;
  const Mesh& mesh = *target.mesh;
  if (mesh.vertex_count() > at_most) return;
  std::vector<std::int64_t> triangle_of(mesh.vertex_count(), -1);
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      std::int64_t& first = triangle_of[mesh.triangles[3 * t + std::size_t(k)]];
      if (first < 0) first = std::int64_t(t);
    }
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    if (triangle_of[v] < 0) continue;  // on no triangle: not on the surface
    target.check.insert(target.check.end(), &mesh.positions[3 * v], &mesh.positions[3 * v] + 3);
    target.check_triangle.push_back(std::uint32_t(triangle_of[v]));
    ++target.check_vertices;
  }
}

std::string topology_text(const Topology& t) {
  return std::to_string(t.components) + (t.components == 1 ? " component, " : " components, ") + std::to_string(t.tunnels) +
         (t.tunnels == 1 ? " tunnel, " : " tunnels, ") + std::to_string(t.voids) + (t.voids == 1 ? " void" : " voids");
}

std::string point_text(const std::array<double, 3>& p) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.6g, %.6g, %.6g)", p[0], p[1], p[2]);
  return buffer;
}

Status measure_union(Context& context, const Target& target, Balls& balls, UnionMeasure& m) {
  m = {};
  BuildOptions build;
  build.tolerance = target.measure_tolerance;
  BuildStats stats;
  for (int attempt = 0;; ++attempt) {
    const Status st = build_mesh(context, balls.view(), build, m.mesh, &stats);
    if (st.ok()) break;
    // build_mesh names the ball it could not mesh ("... (ball N)", "arcs of balls N and M"): where the near-degenerate
    // unions polar balls make defeat it, that ball is left out and the rest measured.
    std::size_t at = st.message.rfind("(ball ");
    if (at != std::string::npos) at += 6;
    else if ((at = st.message.find("balls ")) != std::string::npos) at += 6;  // "arcs of balls N and M ..."
    if (attempt >= 16 || (st.code != StatusCode::Internal && st.code != StatusCode::MeshCheckFailed) ||
        at == std::string::npos || !std::isdigit(static_cast<unsigned char>(st.message[at])))
      return st;
    const unsigned long ball = std::strtoul(st.message.c_str() + at, nullptr, 10);
    if (ball >= balls.size() || balls.size() < 2) return st;
    balls.xyzr.erase(balls.xyzr.begin() + std::ptrdiff_t(4 * ball), balls.xyzr.begin() + std::ptrdiff_t(4 * ball + 4));
    m.left_out.push_back(st.message);
  }
  m.topology = stats.topology;
  m.filled_void_boxes = std::move(stats.filled_void_boxes);

  // Surface to union: every check point to the union's mesh.
  const ClosestPoints on_union(m.mesh);
  const std::vector<Closest> to_union = on_union.query(context.hooks(), target.check);
  m.check_distance.resize(to_union.size());
  for (std::size_t i = 0; i < to_union.size(); ++i) {
    m.check_distance[i] = to_union[i].distance;
    if (to_union[i].distance > m.surface_to_union) {
      m.surface_to_union = to_union[i].distance;
      m.worst_surface_point = {target.check[3 * i], target.check[3 * i + 1], target.check[3 * i + 2]};
    }
  }
  // Union to surface: every vertex of the union's mesh to the surface (a point set: to its
  // nearest point).
  if (target.closest) {
    m.vertex_closest = target.closest->query(context.hooks(), m.mesh.positions);
  } else {
    m.vertex_closest.resize(m.mesh.vertex_count());
    detail::parallel_for(context.hooks(), m.mesh.vertex_count(), 256, [&](std::size_t begin, std::size_t end) {
      for (std::size_t v = begin; v < end; ++v) {
        const auto [i, d2] = target.point_grid->nearest(&m.mesh.positions[3 * v]);
        Closest& c = m.vertex_closest[v];
        c.point = {target.check[3 * std::size_t(i)], target.check[3 * std::size_t(i) + 1], target.check[3 * std::size_t(i) + 2]};
        c.distance = std::sqrt(d2);
      }
    });
  }
  for (std::size_t v = 0; v < m.vertex_closest.size(); ++v)
    if (m.vertex_closest[v].distance > m.union_to_surface) {
      m.union_to_surface = m.vertex_closest[v].distance;
      m.worst_union_point = {m.mesh.positions[3 * v], m.mesh.positions[3 * v + 1], m.mesh.positions[3 * v + 2]};
    }
  m.within = m.distance() + target.measure_tolerance <= target.tolerance;
  if (target.has_topology) {
    m.topology_matches = same(m.topology, target.topology);
    if (!m.topology_matches && target.shells) find_defects(target, m);
  }
  return Status::success();
}

}  // namespace ballmesh::importers::surface
