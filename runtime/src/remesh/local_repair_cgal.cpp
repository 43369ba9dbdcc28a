// SPDX-License-Identifier: GPL-3.0-or-later
// The kept triangulation repaired at the new places (remesh/kept_triangulation_cgal.h).
//
// With every vertex at its new place, the cells that fail the check are where parts moved
// against each other (a joint). Their balls F are taken out: the region H of the cells
// incident to F is cut out and filled with the regular triangulation S of its other vertices
// at their new places, grown by the neighbouring cell wherever S does not have a facet of H's
// boundary or is not regular across it. Then every cell is positively oriented (S's and the
// outside's, which passed the check) and every facet locally regular (S's inside, the
// outside's by the check, the boundary's by the growth), so the triangulation is the regular
// one of its vertices; F is inserted at its new places after. Unlike taking F out at the old
// places, nothing is filled at the old places, so the repair does not spread.
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include "remesh/kept_triangulation_cgal.h"

namespace ballmesh::detail {
namespace {

using namespace cgal;
using Rt = SequentialRt;
using Cell_handle = Rt::Cell_handle;
using Vertex_handle = Rt::Vertex_handle;

// The fill's own small triangulation: vertex info is the index in the region's vertex list.
using LocalVb = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, K, CGAL::Regular_triangulation_vertex_base_3<K>>;
using LocalCb = CGAL::Regular_triangulation_cell_base_3<K>;
using LocalRt = CGAL::Regular_triangulation_3<K, CGAL::Triangulation_data_structure_3<LocalVb, LocalCb>>;

// A region bigger than this share of the cells is not worth it: a fresh insertion is faster.
constexpr std::size_t kMostRegionCellsPerCell = 4;  // at most a quarter
constexpr int kMostGrowths = 64;

struct BoundaryFacet {
  Cell_handle inside;   // the region's cell
  int index;            // of the facet in `inside`
  Cell_handle outside;  // the cell across, kept
  int outside_index;    // of the facet in `outside`
};

// A facet as one number: cells are far more than 4 bytes apart.
std::uintptr_t facet_key(const void* cell, int index) {
  return reinterpret_cast<std::uintptr_t>(cell) * 4 + std::uintptr_t(index);
}

CGAL::Orientation side(const WPoint& a, const WPoint& b, const WPoint& c, const WPoint& p) {
  return CGAL::orientation(a.point(), b.point(), c.point(), p.point());
}

}  // namespace

bool repair_at_new_places(KeptTriangulation& kept, bool seed_failing_cells_only, std::uint32_t& region_cells) {
  Rt& rt = kept.rt;
  const std::size_t n = kept.vertex_of.size();
  region_cells = 0;
  // The region: every cell incident to a ball taken out (or, for tests, the failing cells
  // alone: the growth below then adds the rest, since a ball taken out is not the fill's).
  std::unordered_set<const void*> in_region;
  std::vector<Cell_handle> region;
  auto add = [&](Cell_handle c) {
    if (in_region.insert(&*c).second) region.push_back(c);
  };
  std::vector<Cell_handle> incident;
  if (seed_failing_cells_only)
    for (const Cell_handle c : kept.failing) add(c);
  for (std::size_t i = 0; i < n && !seed_failing_cells_only; ++i) {
    if (!kept.take_out[i] || kept.vertex_of[i] == Vertex_handle()) continue;
    incident.clear();
    rt.incident_cells(kept.vertex_of[i], std::back_inserter(incident));
    for (const Cell_handle c : incident) add(c);
  }
  std::vector<Vertex_handle> vertices;  // the region's kept vertices, by local index
  std::unordered_map<const void*, std::uint32_t> local;
  std::vector<std::pair<WPoint, std::uint32_t>> points;
  std::vector<LocalRt::Vertex_handle> local_vertex;
  std::vector<BoundaryFacet> boundary;
  std::vector<LocalRt::Cell_handle> fill_of;  // per boundary facet, the fill's cell inside
  std::vector<int> fill_index;
  LocalRt fill;
  for (int growth = 0;; ++growth) {
    if (growth == kMostGrowths || region.size() > rt.number_of_cells() / kMostRegionCellsPerCell) return false;
    // The hull is the phantoms' tetrahedron; a region reaching it would move a phantom.
    for (const Cell_handle c : region)
      if (rt.is_infinite(c)) return false;
    // The region's vertices, less those taken out.
    vertices.clear();
    local.clear();
    points.clear();
    for (const Cell_handle c : region)
      for (int k = 0; k < 4; ++k) {
        const Vertex_handle v = c->vertex(k);
        if (v->info() < kPhantom && kept.take_out[v->info()]) continue;
        if (local.emplace(&*v, std::uint32_t(vertices.size())).second) {
          points.emplace_back(v->point(), std::uint32_t(vertices.size()));
          vertices.push_back(v);
        }
      }
    fill.clear();
    fill.insert(points.begin(), points.end());
    if (fill.dimension() != 3) {
      // Too few vertices left to fill anything: take in every neighbour and try again.
      const std::size_t cells = region.size();
      for (std::size_t x = 0; x < cells; ++x)
        for (int k = 0; k < 4; ++k) add(region[x]->neighbor(k));
      continue;
    }
    local_vertex.assign(vertices.size(), LocalRt::Vertex_handle());
    for (auto v = fill.finite_vertices_begin(); v != fill.finite_vertices_end(); ++v) local_vertex[v->info()] = v;
    // Each boundary facet must be the fill's, with the fill regular across it.
    boundary.clear();
    fill_of.clear();
    fill_index.clear();
    std::vector<Cell_handle> grow;
    for (const Cell_handle c : region)
      for (int k = 0; k < 4; ++k) {
        const Cell_handle nb = c->neighbor(k);
        if (in_region.count(&*nb)) continue;
        const int nk = nb->index(c);
        LocalRt::Vertex_handle u[3];
        bool known = true;
        for (int t = 0; t < 3; ++t) {
          const Vertex_handle v = c->vertex((k + 1 + t) & 3);
          const auto at = local.find(&*v);
          known = known && at != local.end() && local_vertex[at->second] != LocalRt::Vertex_handle();
          if (known) u[t] = local_vertex[at->second];
        }
        LocalRt::Cell_handle fc;
        int i0, i1, i2;
        if (!known || !fill.is_facet(u[0], u[1], u[2], fc, i0, i1, i2)) {
          grow.push_back(nb);
          continue;
        }
        const int fi = 6 - i0 - i1 - i2;
        // The fill's cell on the region's side: across the facet from the outside apex.
        const LocalRt::Cell_handle other = fc->neighbor(fi);
        const int other_index = other->index(fc);
        const WPoint &a = u[0]->point(), &b = u[1]->point(), &d = u[2]->point();
        LocalRt::Cell_handle inner;
        int inner_index;
        if (rt.is_infinite(nb->vertex(nk))) {
          // Outside the hull beyond this facet: the fill's finite side, if it has only one.
          const bool fc_finite = !fill.is_infinite(fc), other_finite = !fill.is_infinite(other);
          if (fc_finite == other_finite) {
            grow.push_back(nb);
            continue;
          }
          inner = fc_finite ? fc : other;
          inner_index = fc_finite ? fi : other_index;
        } else {
          const CGAL::Orientation outside_side = side(a, b, d, nb->vertex(nk)->point());
          const bool fc_opposite = !fill.is_infinite(fc->vertex(fi)) &&
                                   side(a, b, d, fc->vertex(fi)->point()) == -outside_side;
          const bool other_opposite = !fill.is_infinite(other->vertex(other_index)) &&
                                      side(a, b, d, other->vertex(other_index)->point()) == -outside_side;
          if (fc_opposite == other_opposite || fill.is_infinite(fc_opposite ? fc : other)) {
            grow.push_back(nb);
            continue;
          }
          inner = fc_opposite ? fc : other;
          inner_index = fc_opposite ? fi : other_index;
          if (fill.side_of_power_sphere(inner, nb->vertex(nk)->point(), true) == CGAL::ON_BOUNDED_SIDE) {
            grow.push_back(nb);
            continue;
          }
        }
        boundary.push_back({c, k, nb, nk});
        fill_of.push_back(inner);
        fill_index.push_back(inner_index);
      }
    // Every ball taken out leaves with its whole star.
    for (std::size_t i = 0; i < n && grow.empty(); ++i) {
      if (!kept.take_out[i] || kept.vertex_of[i] == Vertex_handle()) continue;
      incident.clear();
      rt.incident_cells(kept.vertex_of[i], std::back_inserter(incident));
      for (const Cell_handle c : incident)
        if (!in_region.count(&*c)) grow.push_back(c);
    }
    if (!grow.empty()) {
      for (const Cell_handle c : grow) add(c);
      continue;
    }
    // The fill's cells inside: flooded from the boundary's inner cells, never across a
    // boundary facet. Reaching an infinite cell means the boundary does not close.
    std::unordered_map<std::uintptr_t, std::size_t> boundary_at;  // facet_key(fill cell, index) -> facet
    for (std::size_t f = 0; f < boundary.size(); ++f) boundary_at.emplace(facet_key(&*fill_of[f], fill_index[f]), f);
    std::unordered_map<const void*, Cell_handle> made;  // fill cell -> new cell
    std::vector<LocalRt::Cell_handle> inside, stack;
    std::unordered_set<const void*> seen;
    for (const LocalRt::Cell_handle c : fill_of)
      if (seen.insert(&*c).second) stack.push_back(c);
    bool closed = true;
    while (!stack.empty() && closed) {
      const LocalRt::Cell_handle c = stack.back();
      stack.pop_back();
      if (fill.is_infinite(c)) {
        closed = false;
        break;
      }
      inside.push_back(c);
      for (int k = 0; k < 4; ++k) {
        if (boundary_at.count(facet_key(&*c, k))) continue;
        const LocalRt::Cell_handle nb = c->neighbor(k);
        if (seen.insert(&*nb).second) stack.push_back(nb);
      }
    }
    if (!closed) return false;
    // Vertices of the region that are in no new cell: taken out, or hidden by the fill's.
    std::unordered_set<const void*> used;
    for (const LocalRt::Cell_handle c : inside)
      for (int k = 0; k < 4; ++k) used.insert(&*vertices[c->vertex(k)->info()]);
    std::vector<Vertex_handle> gone;
    for (const Cell_handle c : region)
      for (int k = 0; k < 4; ++k) {
        const Vertex_handle v = c->vertex(k);
        if (used.insert(&*v).second) gone.push_back(v);
      }
    for (const Vertex_handle v : gone)
      if (v->info() >= kPhantom) return false;  // a phantom hidden: cannot be
    // The region is replaced by the fill's inside cells.
    for (const LocalRt::Cell_handle c : inside) {
      const Cell_handle nc = rt.tds().create_cell(vertices[c->vertex(0)->info()], vertices[c->vertex(1)->info()],
                                                  vertices[c->vertex(2)->info()], vertices[c->vertex(3)->info()]);
      made.emplace(&*c, nc);
    }
    for (const LocalRt::Cell_handle c : inside) {
      const Cell_handle nc = made.at(&*c);
      for (int k = 0; k < 4; ++k) {
        const auto b = boundary_at.find(facet_key(&*c, k));
        if (b != boundary_at.end()) {
          const BoundaryFacet& f = boundary[b->second];
          nc->set_neighbor(k, f.outside);
          f.outside->set_neighbor(f.outside_index, nc);
        } else {
          nc->set_neighbor(k, made.at(&*c->neighbor(k)));
        }
      }
      for (int k = 0; k < 4; ++k) nc->vertex(k)->set_cell(nc);
    }
    region_cells = std::uint32_t(region.size());
    for (const Cell_handle c : region) rt.tds().delete_cell(c);
    for (const Vertex_handle v : gone) {
      const std::uint32_t id = v->info();
      kept.take_out[id] = 1;
      kept.vertex_of[id] = Vertex_handle();
      rt.tds().delete_vertex(v);
    }
    return true;
  }
}

}  // namespace ballmesh::detail
