// SPDX-License-Identifier: GPL-3.0-or-later
// Keeping a regular triangulation from one frame to the next (remesh/kept_triangulation_cgal.h).
//
// Why the kept triangulation is the fresh one: a triangulation whose finite cells are all
// positively oriented, whose facets between them are all locally regular (the vertex across
// each facet lies outside the cell's power sphere) and whose hull is locally convex is the
// regular triangulation of its vertices (the lifting map: locally convex is convex). With
// CGAL's symbolic perturbation as the tie-break of the local test, exactly the test its
// insertion uses, that triangulation is unique, so it is the one a fresh insertion of the
// same points builds. Balls without a vertex (hidden) are inserted again every frame: one
// that shows now is found so, one still hidden leaves the triangulation as it is. A vertex
// that ought to be hidden now fails some cell's test, so it is taken out and inserted again.
//
// Phantoms: the kept triangulation has a fresh build's four, but kept in place from frame to
// frame (kept_triangulation_cgal.h says why the complex is the same). Cells between them and
// the hull's balls change as the union turns; the repair at the new places handles those.
#include "remesh/kept_triangulation_cgal.h"

#include <algorithm>
#include <chrono>
#include <cstdint>

namespace ballmesh::detail {
namespace {

using namespace cgal;
using Rt = SequentialRt;
using Cell_handle = Rt::Cell_handle;
using Vertex_handle = Rt::Vertex_handle;

// Past this share of the balls in failing cells, a fresh insertion is faster than a repair:
// a 10k blob whose balls each moved by 0.05% of a radius (2% of the balls in failing cells)
// was repaired in 26 ms against 38 ms for a fresh insertion, by 0.1% (5%) in 43 ms.
constexpr std::size_t kMostTakenOutPerBall = 32;  // at most n / 32
constexpr std::size_t kTakenOutAlways = 32;       // but always this many (small inputs are cheap)
// Past this many rounds the repair is spreading, not converging: taken out at their old
// places, the balls of a joint between parts moving apart leave holes filled at the old
// places too, whose cells fail again at the new ones, a layer further out each round (two
// bones bending: about 100 of 3,000 balls a round). Built afresh then.
constexpr std::uint32_t kMostRepairRounds = 4;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void refresh_vertices(KeptTriangulation& kept, std::size_t n) {
  kept.vertex_of.assign(n, Vertex_handle());
  for (auto v = kept.rt.finite_vertices_begin(); v != kept.rt.finite_vertices_end(); ++v)
    if (v->info() < kPhantom) kept.vertex_of[v->info()] = v;
}

void build_afresh(KeptTriangulation& kept, const FrameBalls& frame) {
  const std::vector<WPoint>& points = *frame.points;
  kept.valid = false;
  kept.rt.clear();
  kept.insert.clear();
  for (std::uint32_t i = 0; i < points.size(); ++i)
    if (!(*frame.skip)[i]) kept.insert.emplace_back(points[i], i);
  for (std::uint32_t k = 0; k < 4; ++k) {
    kept.phantoms[k] = frame.fresh_phantoms[k];
    kept.insert.emplace_back(kept.phantoms[k], kPhantom + k);
  }
  kept.phantom_mid = frame.mid;
  kept.phantom_extent = frame.extent;
  kept.rt.insert(kept.insert.begin(), kept.insert.end());
  refresh_vertices(kept, points.size());
  kept.points = points;
  kept.valid = true;
}

// Whether the frame's box lies within 2 diagonals of the kept phantoms' centre.
bool within_phantoms(const KeptTriangulation& kept, const FrameBalls& frame) {
  const double reach = 2.0 * kept.phantom_extent;
  for (int k = 0; k < 3; ++k)
    if (!(frame.lo[k] >= kept.phantom_mid[k] - reach && frame.hi[k] <= kept.phantom_mid[k] + reach)) return false;
  return true;
}

// Every vertex at its place in `points`.
void place_vertices(KeptTriangulation& kept, const std::vector<WPoint>& points) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (kept.vertex_of[i] != Vertex_handle()) kept.vertex_of[i]->set_point(points[i]);
}

// Whether cell c fails: a finite cell must be positively oriented and regular against the
// vertices across its facets, a hull cell (with the infinite vertex) must see the vertices
// across its facets inside the hull (local convexity). Each facet between two finite cells,
// or two hull cells, is tested from one side: for two valid cells the test is symmetric.
bool cell_fails(const Rt& rt, Cell_handle c) {
  const bool infinite = rt.is_infinite(c);
  if (!infinite) {
    const WPoint &p0 = c->vertex(0)->point(), &p1 = c->vertex(1)->point(), &p2 = c->vertex(2)->point(),
                 &p3 = c->vertex(3)->point();
    if (CGAL::orientation(p0.point(), p1.point(), p2.point(), p3.point()) != CGAL::POSITIVE) return true;
  }
  for (int k = 0; k < 4; ++k) {
    const Cell_handle nb = c->neighbor(k);
    const bool nb_infinite = rt.is_infinite(nb);
    if (nb_infinite && !infinite) continue;  // tested from the hull cell
    if (nb_infinite == infinite && &*nb < &*c) continue;
    const Vertex_handle w = nb->vertex(nb->index(c));
    if (rt.is_infinite(w)) continue;
    if (rt.side_of_power_sphere(c, w->point(), true) == CGAL::ON_BOUNDED_SIDE) return true;
  }
  return false;
}

// Marks the balls of every failing cell in take_out; returns how many were newly marked, or
// kUnrepairable when a failing cell has no ball (phantoms and the infinite vertex only).
constexpr std::size_t kUnrepairable = ~std::size_t(0);
std::size_t mark_failing_cells(KeptTriangulation& kept) {
  std::size_t newly = 0;
  kept.failing.clear();
  for (auto c = kept.rt.all_cells_begin(); c != kept.rt.all_cells_end(); ++c) {
    if (!cell_fails(kept.rt, c)) continue;
    kept.failing.push_back(c);
    bool any = false;
    for (int k = 0; k < 4; ++k) {
      if (!is_real(kept.rt, c->vertex(k))) continue;
      any = true;
      const std::uint32_t id = c->vertex(k)->info();
      if (!kept.take_out[id]) {
        kept.take_out[id] = 1;
        ++newly;
      }
    }
    if (!any) return kUnrepairable;
  }
  return newly;
}

}  // namespace

void KeptTriangulationDeleter::operator()(KeptTriangulation* kept) const noexcept { delete kept; }

KeptTriangulationPtr make_kept_triangulation() { return KeptTriangulationPtr(new KeptTriangulation); }

TriangulationReuse last_reuse(const KeptTriangulation& kept) { return kept.last; }

void clear_kept_triangulation(KeptTriangulation& kept) {
  kept.rt.clear();
  kept.valid = false;
  kept.points.clear();
  kept.vertex_of.clear();
}

double update_kept_triangulation(KeptTriangulation& kept, const FrameBalls& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<WPoint>& points = *frame.points;
  const std::vector<std::uint8_t>& skip = *frame.skip;
  const std::size_t n = points.size();
  TriangulationReuse& r = kept.last;
  r = TriangulationReuse{};
  // Until it is done, the kept triangulation is not the one its points say.
  const bool reusable =
      kept.valid && kept.points.size() == n && kept.rt.dimension() == 3 && within_phantoms(kept, frame);
  kept.valid = false;
  if (!reusable) {
    build_afresh(kept, frame);
    return seconds_since(t0);
  }

  // Balls that are now copies of lower-numbered ones leave; then every vertex moves.
  kept.take_out.assign(n, 0);
  std::size_t taken = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (skip[i] && kept.vertex_of[i] != Vertex_handle()) {
      kept.take_out[i] = 1;
      ++taken;
    }
  place_vertices(kept, points);
  auto t_check = std::chrono::steady_clock::now();
  std::size_t newly = mark_failing_cells(kept);
  r.seconds_check += seconds_since(t_check);
  // Too much changed (parts moving apart across empty space, every ball on its own): a
  // fresh insertion is faster than a repair.
  bool afresh = newly == kUnrepairable || taken + newly > std::max(n / kMostTakenOutPerBall, kTakenOutAlways);
  std::size_t pending = afresh ? 0 : taken + newly;
  // First at the new places: the hole around the failing cells filled there.
  std::uint32_t region_cells = 0;
  if (pending != 0 && repair_at_new_places(kept, frame.seed_failing_cells_only, region_cells)) {
    r.repaired_region_cells = region_cells;
    pending = 0;
  }
  while (pending != 0) {
    std::size_t marked = 0;
    for (std::size_t i = 0; i < n; ++i) marked += kept.take_out[i];
    if (marked > std::max(n / kMostTakenOutPerBall, kTakenOutAlways) || r.repair_rounds == kMostRepairRounds) {
      afresh = true;
      break;
    }
    ++r.repair_rounds;
    // Back at the old places the triangulation is the old points' regular one (less what
    // earlier rounds took out): removals there are removals from a valid triangulation.
    place_vertices(kept, kept.points);
    for (std::size_t i = 0; i < n; ++i)
      if (kept.take_out[i] && kept.vertex_of[i] != Vertex_handle()) {
        kept.rt.remove(kept.vertex_of[i]);
        kept.vertex_of[i] = Vertex_handle();
      }
    if (kept.rt.dimension() != 3) {
      afresh = true;
      break;
    }
    place_vertices(kept, points);
    t_check = std::chrono::steady_clock::now();
    pending = mark_failing_cells(kept);
    r.seconds_check += seconds_since(t_check);
    if (pending == kUnrepairable) {
      afresh = true;
      break;
    }
  }
  if (afresh) {
    build_afresh(kept, frame);
    return seconds_since(t0);
  }

  // Every remaining cell is regular at the new places: insert the balls taken out and those
  // that had no vertex.
  kept.insert.clear();
  for (std::uint32_t i = 0; i < n; ++i) {
    if (skip[i] || kept.vertex_of[i] != Vertex_handle()) continue;
    kept.insert.emplace_back(points[i], i);
    if (kept.take_out[i]) ++r.reinserted;
    else ++r.retried_hidden;
  }
  for (std::size_t i = 0; i < n; ++i) r.moved += kept.vertex_of[i] != Vertex_handle();
  if (!kept.insert.empty()) {
    kept.rt.insert(kept.insert.begin(), kept.insert.end());
    refresh_vertices(kept, n);  // an insertion may hide (delete) other vertices
  }
  // A fill made by hand is checked whole again: every cell passing proves the result is the
  // regular triangulation whatever the fill did. (CGAL's removals and insertions keep it so.)
  kept.take_out.assign(n, 0);
  std::size_t failing = 0;
  if (r.repaired_region_cells != 0) {
    t_check = std::chrono::steady_clock::now();
    failing = mark_failing_cells(kept);
    r.seconds_check += seconds_since(t_check);
  }
  if (failing != 0) {
    build_afresh(kept, frame);
    return seconds_since(t0);
  }
  kept.points = points;
  kept.valid = true;
  r.reused = true;
  return seconds_since(t0);
}

}  // namespace ballmesh::detail
