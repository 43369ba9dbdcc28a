// SPDX-License-Identifier: GPL-3.0-or-later
// Boundary arcs (DESIGN.md §3): the exposed parts of the circles where two spheres meet,
// found by walking around the edges of the dual complex. The arc that leaves a boundary
// vertex runs through the cells out of K to the first K facet, where it ends on the side it
// came from: the seed paper's "finding the correct neighbour", done combinatorially.
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "cgal/regular_triangulation.h"
#include "detail/parallel.h"

namespace ballmesh::detail::cgal {
namespace {

template <class Rt>
struct Step {
  typename Rt::Cell_handle cell;
  int to_next;  // index in `cell` of the facet shared with the next cell
};

template <class Rt>
bool facet_marked(const Step<Rt>& s) { return (s.cell->info().facet_in_complex >> s.to_next) & 1u; }

// The edge of R between the real balls c->vertex(i) and c->vertex(j): its arcs, or its full
// circle, when it is in K. Arcs run through the maximal runs of cells that are out of K,
// from the vertex one K facet has on the run's side to the next one's. An edge with no K
// facet around it is in K as a whole circle iff it is unattached and the two spheres meet.
// Sets `in_complex` when the edge is in K, appending its arcs to `arcs`.
template <class Rt>
Status trace_edge(const Rt& rt, typename Rt::Cell_handle c, int i, int j, std::vector<Step<Rt>>& ring,
                  std::vector<CircleArc>& arcs, bool& in_complex) {
  using Cell_handle = typename Rt::Cell_handle;
  using Vertex_handle = typename Rt::Vertex_handle;
  in_complex = false;
  const Vertex_handle vi = c->vertex(i), vj = c->vertex(j);
  // Spheres that do not meet span no simplex of K (a coface's orthogonal sphere is
  // orthogonal to both, so no smaller than the edge's): no walk needed.
  const WPoint &pi = vi->point(), &pj = vj->point();
  if (CGAL::compare_weighted_squared_radius(pi, pj, 0.0) == CGAL::LARGER) return Status::success();

  ring.clear();
  auto circ = rt.incident_cells(c, i, j);
  const auto first = circ;
  do {
    const Cell_handle cur = circ;
    ++circ;
    const Cell_handle next = circ;
    ring.push_back({cur, cur->index(next)});
  } while (circ != first);

  bool any_facet = false;
  for (const Step<Rt>& s : ring) any_facet |= facet_marked(s);

  const std::uint32_t bi = vi->info(), bj = vj->info();
  if (!any_facet) {
    // A circle with no boundary vertex: in K iff no neighbour of the edge covers the
    // circle's centre (the edge is unattached).
    for (const Step<Rt>& s : ring) {
      const Vertex_handle apex = s.cell->vertex(s.to_next);
      if (!rt.is_infinite(apex) &&
          CGAL::power_side_of_bounded_power_sphere(pi, pj, apex->point()) == CGAL::ON_BOUNDED_SIDE)
        return Status::success();
    }
    CircleArc arc;
    arc.i = bi;
    arc.j = bj;
    arcs.push_back(arc);
  } else {
    // The circulation turns a -> b about the axis vi -> vj, where the first cell is
    // (vi, vj, a, b) and b is on the facet shared with the second cell.
    const Cell_handle c0 = ring[0].cell;
    const Vertex_handle a = c0->vertex(ring[0].to_next);
    Vertex_handle b;
    for (int k = 0; k < 4; ++k) {
      const Vertex_handle v = c0->vertex(k);
      if (v != vi && v != vj && v != a) b = v;
    }
    const bool positive = CGAL::orientation(vi->point().point(), vj->point().point(),
                                            a->point().point(), b->point().point()) == CGAL::POSITIVE;
    const std::size_t m = ring.size();
    for (std::size_t t = 0; t < m; ++t) {
      const Step<Rt>& s = ring[t];
      if (!facet_marked(s)) continue;
      const Step<Rt>& after = ring[(t + 1) % m];
      if (after.cell->info().in_complex) continue;
      // Arc starts on facet t, on the side of cell t+1, and runs to the next K facet.
      const int start = after.cell->info().bv[after.cell->index(s.cell)];
      std::size_t u = (t + 1) % m;
      while (!facet_marked(ring[u])) u = (u + 1) % m;
      const int end = ring[u].cell->info().bv[ring[u].to_next];
      if (start < 0 || end < 0)
        return {StatusCode::Internal, "an arc of the dual complex has no end point"};
      CircleArc arc;
      arc.i = bi;
      arc.j = bj;
      // In circulation order the arc goes start -> end, turning about vi -> vj in the
      // sense `positive`. On ball i it must turn positively about vj -> vi.
      if (positive) {
        arc.start = end;
        arc.end = start;
      } else {
        arc.start = start;
        arc.end = end;
      }
      arc.wraps = (u == t);
      arcs.push_back(arc);
    }
  }
  in_complex = true;
  return Status::success();
}

// An index of addresses (cells, vertices) for one vertex's star at a time: open addressing
// on the address, so that a look-up never touches the object itself (a cache miss), and a
// generation count instead of clearing between stars. find_or_add numbers the addresses
// 0, 1, 2, ... in the order they are first added.
class AddressIndex {
 public:
  void reset() {
    if (slots_.empty()) slots_.resize(256);
    if (++generation_ == 0) {  // wrapped: stale slots could look current
      std::fill(slots_.begin(), slots_.end(), Slot{});
      generation_ = 1;
    }
    size_ = 0;
  }
  // The number of `key`, and whether this call added it.
  std::pair<std::uint32_t, bool> find_or_add(const void* key) {
    if (4 * (size_ + 1) > slots_.size()) grow();
    const std::size_t mask = slots_.size() - 1;
    std::size_t at = hash(key) & mask;
    while (slots_[at].generation == generation_) {
      if (slots_[at].key == key) return {slots_[at].number, false};
      at = (at + 1) & mask;
    }
    slots_[at] = {key, generation_, size_};
    return {size_++, true};
  }

 private:
  struct Slot {
    const void* key = nullptr;
    std::uint32_t generation = 0;
    std::uint32_t number = 0;
  };
  static std::size_t hash(const void* key) {
    return std::size_t((std::uintptr_t(key) >> 4) * 0x9E3779B97F4A7C15ull >> 24);
  }
  void grow() {
    std::vector<Slot> old(2 * slots_.size());
    old.swap(slots_);
    const std::uint32_t current = generation_;
    generation_ = 1;
    const std::size_t mask = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.generation != current) continue;
      std::size_t at = hash(s.key) & mask;
      while (slots_[at].generation == generation_) at = (at + 1) & mask;
      slots_[at] = {s.key, generation_, s.number};
    }
  }
  std::vector<Slot> slots_;
  std::uint32_t size_ = 0;
  std::uint32_t generation_ = 0;
};

// What one block of vertices found.
struct EdgeBlock {
  Status status;
  std::vector<CircleArc> arcs;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> complex_edges;  // (i, j), i < j
};

// An edge (v, w) of v's star: one cell around it, and whether every cell around it is in K.
template <class Rt>
struct StarEdge {
  typename Rt::Cell_handle cell;
  int i, j;  // v and w in `cell`
  bool interior;
};

// Walks the star of each vertex across the facets that contain it (CGAL's incident_cells
// marks cells as visited in the triangulation: not safe on two threads), and meets every
// edge (v, w) on the way: the cells around it are the star's cells that have w. Each cell
// and vertex is prefetched when first found, so the walk's cache misses overlap.
template <class Rt>
void trace_block(const Rt& rt, const std::vector<typename Rt::Vertex_handle>& vertices, std::size_t first,
                 std::size_t last, EdgeBlock& block) {
  using Cell_handle = typename Rt::Cell_handle;
  using Vertex_handle = typename Rt::Vertex_handle;
  block = EdgeBlock{};
  AddressIndex seen_cells, seen_vertices;
  std::vector<Cell_handle> cells;
  std::vector<StarEdge<Rt>> edges;
  std::vector<Step<Rt>> ring;
  for (std::size_t x = first; x < last; ++x) {
    const Vertex_handle v = vertices[x];
    const std::uint32_t bi = v->info();
    cells.clear();
    edges.clear();
    seen_cells.reset();
    seen_vertices.reset();
    cells.push_back(v->cell());
    seen_cells.find_or_add(&*v->cell());
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const Cell_handle c = cells[k];
      const int iv = c->index(v);
      const bool in = c->info().in_complex;
      for (int f = 0; f < 4; ++f) {
        if (f == iv) continue;
        const Vertex_handle w = c->vertex(f);
        const auto [number, added] = seen_vertices.find_or_add(&*w);
        if (added) {
          __builtin_prefetch(&*w);
          edges.push_back({c, iv, f, in});
        } else {
          edges[number].interior = edges[number].interior && in;
        }
        const Cell_handle nb = c->neighbor(f);
        if (seen_cells.find_or_add(&*nb).second) {
          __builtin_prefetch(&*nb);
          cells.push_back(nb);
        }
      }
    }
    // The order of the edges does not matter: canonicalize() sorts the arcs.
    for (const StarEdge<Rt>& e : edges) {
      // Each edge once, from its lower-numbered ball.
      const Vertex_handle w = e.cell->vertex(e.j);
      if (!is_real(rt, w) || w->info() <= bi) continue;
      // An edge whose cells are all in K is in K and bounds no arc: no walk needed.
      if (e.interior) {
        block.complex_edges.emplace_back(bi, w->info());
        continue;
      }
      bool in_complex = false;
      block.status = trace_edge(rt, e.cell, e.i, e.j, ring, block.arcs, in_complex);
      if (!block.status.ok()) return;
      if (in_complex) block.complex_edges.emplace_back(bi, w->info());
    }
  }
}

}  // namespace

template <class Rt>
Status trace_boundary_arcs(Rt& rt, Progress& progress, std::size_t progress_base,
                           std::size_t progress_total, DualComplex& out,
                           std::vector<std::uint8_t>& ball_in_complex, UnionFind& components,
                           const std::vector<std::uint8_t>* owned) {
  // Each edge once, from its lower-numbered ball, found among that ball's cells (CGAL's edge
  // iterator walks around every edge of every cell to find its canonical cell, which costs
  // more than the classification). Blocks of balls run through the context's parallel_for
  // and are merged in order; canonicalize() fixes the final order anyway.
  std::vector<typename Rt::Vertex_handle> vertices;
  vertices.reserve(ball_in_complex.size());
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
    if (is_real(rt, v)) vertices.push_back(v);
  // Room for every arc at once: each boundary vertex ends three arcs (one on each of its
  // circles) and each arc but a full circle has two ends, with up to one full circle for two
  // balls besides. Grown by doubling, the last copy of the arcs (113 MB for the loose 1M
  // union) came where the classification peaks, the triangulation still held; room not used
  // is never touched.
  out.arcs.reserve(out.arcs.size() + 3 * out.vertices.size() / 2 + ball_in_complex.size() / 2);
  constexpr std::size_t kBlock = 256, kWave = 64;
  const std::size_t blocks = (vertices.size() + kBlock - 1) / kBlock;
  std::vector<EdgeBlock> wave(std::min(kWave, blocks));
  for (std::size_t first = 0; first < blocks; first += kWave) {
    if (!progress.report("classification",
                         progress_base + (progress_total - progress_base) * first / (blocks + 1),
                         progress_total))
      return {StatusCode::Cancelled, "cancelled"};
    const std::size_t count = std::min(kWave, blocks - first);
    parallel_for(progress.hooks(), count, 1, [&](std::size_t b0, std::size_t b1) {
      for (std::size_t b = b0; b < b1; ++b) {
        const std::size_t lo = (first + b) * kBlock;
        trace_block(rt, vertices, lo, std::min(vertices.size(), lo + kBlock), wave[b]);
      }
    });
    for (std::size_t b = 0; b < count; ++b) {
      EdgeBlock& block = wave[b];
      if (!block.status.ok()) return block.status;
      out.arcs.insert(out.arcs.end(), block.arcs.begin(), block.arcs.end());
      for (const auto& [bi, bj] : block.complex_edges) {
        ++out.complex_edges;
        ball_in_complex[bi] = ball_in_complex[bj] = 1;
        components.unite(bi, bj);
        if (owned && (*owned)[bi]) out.owned_edge_list.emplace_back(bi, bj);
      }
    }
  }
  return Status::success();
}

template Status trace_boundary_arcs(SequentialRt&, Progress&, std::size_t, std::size_t, DualComplex&,
                                    std::vector<std::uint8_t>&, UnionFind&, const std::vector<std::uint8_t>*);
template Status trace_boundary_arcs(ParallelRt&, Progress&, std::size_t, std::size_t, DualComplex&,
                                    std::vector<std::uint8_t>&, UnionFind&, const std::vector<std::uint8_t>*);

}  // namespace ballmesh::detail::cgal
