// SPDX-License-Identifier: GPL-3.0-or-later
// The dual complex of a union of balls (Edelsbrunner 1995, as used by Tam and Heidrich):
// the regular triangulation R of the weighted centres, each simplex classified as in or out
// of the complex K at alpha 0 with CGAL's exact predicates, then read off as boundary
// vertices (boundary_vertices.cpp) and arcs (boundary_arcs.cpp), isolated balls, and K's
// Betti numbers (DESIGN.md §1-3).
//
// Four phantom points of weight 0, far outside the union, make R three-dimensional for any
// input (one ball, collinear or coplanar centres) and keep every real simplex interior. A
// phantom's power is positive everywhere on the union, so no simplex that has one is in K.

#include "detail/dual_complex.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>
#include <utility>

#include "cgal/regular_triangulation.h"
#include "detail/parallel.h"
#include "detail/parallel_sort.h"
#include "detail/tbb_arena.h"
#include "remesh/kept_triangulation_cgal.h"

#include <tbb/scalable_allocator.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace ballmesh::detail {
namespace {

// CGAL 5.5's Triangulation_data_structure_3::_insert_in_small_hole fills a per-thread table
// (a function-local static thread_local) and empties it only when the insertion completes.
// An exception in between (out of memory in create_cell, found by
// tests/runtime/test_fault_injection.cpp) leaves it filled: later insertions on the thread
// then fail CGAL assertions or could link cells wrongly. Such a thread's later builds are
// refused, loudly, instead of trusting the table.
thread_local bool t_insertion_interrupted = false;
// The same for CGAL's parallel insertion, where the interrupted thread may be any of TBB's:
// every later build in the process is refused.
std::atomic<bool> g_parallel_insertion_interrupted{false};

// CGAL's parallel insertion inserts the first 100 points alone, then locks cells of a grid
// of kLockGridCells³ over the box. On the two cores of the build machine (bench_build, random
// blobs, the triangulation alone) it is slower below 100k balls (10k: 0.038 s against
// 0.028 s), gains 5-14% from 100k to 400k for 12-22% more peak memory (tbbmalloc's), and
// 25% at 1M (3.2 s against 4.3 s) for 1%: it is used from kParallelInsertionMin balls.
constexpr std::size_t kParallelInsertionMin = 500000;
std::atomic<std::size_t> g_parallel_insertion_min{kParallelInsertionMin};
constexpr int kLockGridCells = 50;

using namespace cgal;

// Sorts vertices by (balls, side) and arcs by (i, j, start), with i < j on every arc, so the
// output does not depend on the triangulation's internal storage order (its point location
// walks are randomised). Both keys are unique, so the order is the same on any threads.
void canonicalize(const ContextHooks& hooks, DualComplex& out) {
  const std::size_t nv = out.vertices.size();
  struct Keyed {
    std::uint64_t high, low;  // (ball 0, ball 1), (ball 2, side)
    std::uint32_t vertex;
  };
  std::vector<Keyed> keyed(nv);
  parallel_for(hooks, nv, 65536, [&](std::size_t b, std::size_t e) {
    for (std::size_t v = b; v < e; ++v) {
      const BoundaryVertex& x = out.vertices[v];
      keyed[v] = {std::uint64_t(x.ball[0]) << 32 | x.ball[1], std::uint64_t(x.ball[2]) << 8 | x.side,
                  std::uint32_t(v)};
    }
  });
  parallel_sort(hooks, keyed, [](const Keyed& x, const Keyed& y) {
    return x.high < y.high || (x.high == y.high && x.low < y.low);
  });
  std::vector<std::int32_t> rank(nv);
  std::vector<BoundaryVertex> sorted(nv);
  parallel_for(hooks, nv, 65536, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      rank[keyed[k].vertex] = std::int32_t(k);
      sorted[k] = out.vertices[keyed[k].vertex];
    }
  });
  std::vector<Keyed>().swap(keyed);
  out.vertices.swap(sorted);
  parallel_for(hooks, out.arcs.size(), 65536, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      CircleArc& a = out.arcs[k];
      if (a.start >= 0) {
        a.start = rank[std::size_t(a.start)];
        a.end = rank[std::size_t(a.end)];
      }
      if (a.i > a.j) {
        std::swap(a.i, a.j);
        std::swap(a.start, a.end);
      }
    }
  });
  parallel_sort(hooks, out.arcs, [](const CircleArc& x, const CircleArc& y) {
    return std::tie(x.i, x.j, x.start, x.end) < std::tie(y.i, y.j, y.start, y.end);
  });
}

// Inserts the points, and returns the seconds it took. The parallel triangulation inserts
// with CGAL's TBB insertion in the context's arena (run only when tbb_arena_available).
double insert_points(SequentialRt& rt, const std::vector<std::pair<WPoint, std::uint32_t>>& points,
                     const ContextHooks&) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    rt.insert(points.begin(), points.end());
  } catch (...) {
    t_insertion_interrupted = true;
    throw;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double insert_points(ParallelRt& rt, const std::vector<std::pair<WPoint, std::uint32_t>>& points,
                     const ContextHooks& hooks) {
  const auto t0 = std::chrono::steady_clock::now();
  struct Job {
    ParallelRt* rt;
    const std::vector<std::pair<WPoint, std::uint32_t>>* points;
  } job{&rt, &points};
  try {
    run_in_tbb_arena(
        hooks, [](void* data) {
          auto* j = static_cast<Job*>(data);
          j->rt->insert(j->points->begin(), j->points->end());
        },
        &job);
  } catch (...) {
    // Whichever of TBB's threads was interrupted is not known.
    t_insertion_interrupted = true;
    g_parallel_insertion_interrupted = true;
    throw;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The dual complex of the balls from their regular triangulation (every point inserted).
template <class Rt>
Status classify(Rt& rt, const std::vector<Ball>& balls, Progress& progress, DualComplex& out,
                const std::vector<std::uint8_t>* owned) {
  using Cell_handle = typename Rt::Cell_handle;
  using Vertex_handle = typename Rt::Vertex_handle;
  const std::size_t n = balls.size();
  if (!progress.report("triangulation", 1, 1)) return {StatusCode::Cancelled, "cancelled"};
  if (rt.dimension() != 3)
    return {StatusCode::Internal, "regular triangulation is not three-dimensional"};

  auto power_sign_le_zero = [](const WPoint& p, const WPoint& q, const WPoint& r,
                               const WPoint& t) {
    return CGAL::compare_weighted_squared_radius(p, q, r, t, 0.0) != CGAL::LARGER;
  };

  // Cells in the triangulation's storage order, numbered: blocks of them are classified
  // through the context's parallel_for, each writing only its own cells' data.
  std::vector<Cell_handle> cells;
  cells.reserve(rt.number_of_cells());
  for (auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c) {
    c->info() = CellInfo{};
    c->info().id = std::uint32_t(cells.size());
    cells.push_back(c);
  }
  const std::uint32_t cell_count = std::uint32_t(cells.size());
  constexpr std::size_t kGrain = 8192;

  // 1. Cells: in K iff the orthosphere's weight is <= 0 (its power vertex lies in U).
  parallel_for(progress.hooks(), cells.size(), kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t x = b; x < e; ++x) {
      const Cell_handle c = cells[x];
      if (rt.is_infinite(c) || !cell_is_real(rt, c)) continue;
      c->info().in_complex = power_sign_le_zero(c->vertex(0)->point(), c->vertex(1)->point(),
                                                c->vertex(2)->point(), c->vertex(3)->point());
    }
  });
  // A tile's share of K: the simplices whose lowest ball it owns.
  auto lowest_owned = [&](Cell_handle c, int skip) {
    std::uint32_t lowest = kNone;
    for (int k = 0; k < 4; ++k)
      if (k != skip) lowest = std::min(lowest, c->vertex(k)->info());
    return (*owned)[lowest] != 0;
  };
  for (const Cell_handle c : cells) {
    out.complex_cells += c->info().in_complex;
    if (owned && c->info().in_complex) out.owned_cells += lowest_owned(c, -1);
  }
  if (!progress.report("classification", 1, 4)) return {StatusCode::Cancelled, "cancelled"};

  // 2. Facets: in K iff a side cell is, or (both out) the facet is unattached and its own
  // orthosphere weight is <= 0. Each facet is decided by its lower-numbered cell, which
  // writes the answer for both sides into facet_in[4 * cell + index].
  std::vector<std::uint8_t> facet_in(4 * std::size_t(cell_count), 0);
  parallel_for(progress.hooks(), cells.size(), kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t x = b; x < e; ++x) {
      const Cell_handle c = cells[x];
      for (int k = 0; k < 4; ++k) {
        const Cell_handle c2 = c->neighbor(k);
        if (c2->info().id < c->info().id) continue;
        const Vertex_handle v0 = c->vertex((k + 1) & 3), v1 = c->vertex((k + 2) & 3),
                            v2 = c->vertex((k + 3) & 3);
        if (!is_real(rt, v0) || !is_real(rt, v1) || !is_real(rt, v2)) continue;
        const int k2 = c2->index(c);
        bool in = c->info().in_complex || c2->info().in_complex;
        if (!in) {
          const WPoint &p0 = v0->point(), &p1 = v1->point(), &p2 = v2->point();
          const bool attached =
              (!rt.is_infinite(c->vertex(k)) &&
               CGAL::power_side_of_bounded_power_sphere(p0, p1, p2, c->vertex(k)->point()) ==
                   CGAL::ON_BOUNDED_SIDE) ||
              (!rt.is_infinite(c2->vertex(k2)) &&
               CGAL::power_side_of_bounded_power_sphere(p0, p1, p2, c2->vertex(k2)->point()) ==
                   CGAL::ON_BOUNDED_SIDE);
          in = !attached && CGAL::compare_weighted_squared_radius(p0, p1, p2, 0.0) != CGAL::LARGER;
        }
        if (!in) continue;
        facet_in[4 * std::size_t(c->info().id) + std::size_t(k)] = 2;  // 2: decided here
        facet_in[4 * std::size_t(c2->info().id) + std::size_t(k2)] = 1;
      }
    }
  });
  // The triangles of K and their boundary vertices: blocks of cells count theirs, then
  // write them at their block's offset, so the numbering does not depend on threads.
  const std::size_t blocks = (cells.size() + kGrain - 1) / kGrain;
  std::vector<std::size_t> block_first(blocks + 1, 0), block_triangles(blocks, 0),
      block_owned_triangles(blocks, 0);
  parallel_for(progress.hooks(), blocks, 1, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      block_triangles[b] = block_owned_triangles[b] = block_first[b + 1] = 0;
      for (std::size_t x = b * kGrain; x < std::min(cells.size(), (b + 1) * kGrain); ++x) {
        const Cell_handle c = cells[x];
        for (int k = 0; k < 4; ++k) {
          const std::uint8_t state = facet_in[4 * x + std::size_t(k)];
          if (!state) continue;
          c->info().facet_in_complex |= std::uint8_t(1u << k);
          if (state != 2) continue;
          ++block_triangles[b];
          if (owned && lowest_owned(c, k)) ++block_owned_triangles[b];
          block_first[b + 1] += std::size_t(boundary_vertex_count(c, k));
        }
      }
    }
  });
  for (std::size_t b = 0; b < blocks; ++b) {
    block_first[b + 1] += block_first[b];
    out.complex_triangles += block_triangles[b];
    out.owned_triangles += block_owned_triangles[b];
  }
  if (block_first[blocks] > std::size_t(INT32_MAX))
    return {StatusCode::InvalidArgument, "the union has more boundary vertices than ballmesh can index"};
  out.vertices.resize(block_first[blocks]);
  parallel_for(progress.hooks(), blocks, 1, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      std::size_t at = block_first[b];
      for (std::size_t x = b * kGrain; x < std::min(cells.size(), (b + 1) * kGrain); ++x)
        for (int k = 0; k < 4; ++k) {
          if (facet_in[4 * x + std::size_t(k)] != 2) continue;
          add_boundary_vertices(rt, cells[x], k, std::int32_t(at), out);
          at += std::size_t(boundary_vertex_count(cells[x], k));
        }
    }
  });
  std::vector<std::uint8_t>().swap(facet_in);
  std::vector<Cell_handle>().swap(cells);
  const std::size_t facet_total = 2 * std::size_t(cell_count);
  const std::size_t work_total = facet_total + (rt.number_of_vertices() + 1 + cell_count);
  if (!progress.report("classification", facet_total, work_total))
    return {StatusCode::Cancelled, "cancelled"};

  // 3. Edges: arcs and full circles.
  std::vector<std::uint8_t> ball_in_complex(n, 0);
  UnionFind components(n);
  if (Status st = trace_boundary_arcs(rt, progress, facet_total, work_total, out,
                                      ball_in_complex, components, owned);
      !st.ok())
    return st;

  // 4. Vertices: a ball with no K edge is exposed whole iff its centre lies in its own
  // power cell (no neighbour's power at the centre is smaller); otherwise it is hidden.
  std::vector<Vertex_handle> adjacent;
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
    if (!is_real(rt, v) || ball_in_complex[v->info()]) continue;
    adjacent.clear();
    rt.finite_adjacent_vertices(v, std::back_inserter(adjacent));
    const Point centre = v->point().point();
    bool covered = false;
    for (const Vertex_handle w : adjacent) {
      if (CGAL::compare_power_distance(centre, w->point(), v->point()) == CGAL::SMALLER) {
        covered = true;
        break;
      }
    }
    if (!covered) {
      ball_in_complex[v->info()] = 1;
      out.isolated_balls.push_back(v->info());
    }
  }
  std::sort(out.isolated_balls.begin(), out.isolated_balls.end());

  // Topology of K: b0 from its edges, b2 from the components of the complement (cells out
  // of K joined through facets out of K, less the outer one), b1 from the Euler formula.
  std::uint32_t b0 = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!ball_in_complex[i]) {
      ++out.hidden_balls;
      continue;
    }
    ++out.complex_vertices;
    if (owned && (*owned)[i]) ++out.owned_vertices;
    if (components.find(i) == i) ++b0;
  }
  UnionFind outside(cell_count);
  for (auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c) {
    if (c->info().in_complex) continue;
    for (int k = 0; k < 4; ++k) {
      const Cell_handle nb = c->neighbor(k);
      if (!nb->info().in_complex && !((c->info().facet_in_complex >> k) & 1u))
        outside.unite(c->info().id, nb->info().id);
    }
  }
  std::uint32_t outside_components = 0;
  for (auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c)
    if (!c->info().in_complex && outside.find(c->info().id) == c->info().id)
      ++outside_components;
  const std::int64_t chi = std::int64_t(out.complex_vertices) - std::int64_t(out.complex_edges) +
                           std::int64_t(out.complex_triangles) - std::int64_t(out.complex_cells);
  out.topology.components = b0;
  out.topology.voids = outside_components - 1;
  const std::int64_t b1 = std::int64_t(b0) + std::int64_t(out.topology.voids) - chi;
  if (b1 < 0) return {StatusCode::Internal, "dual complex has a negative Betti number"};
  out.topology.tunnels = std::uint32_t(b1);
  out.owned_edges = out.owned_edge_list.size();
  std::sort(out.owned_edge_list.begin(), out.owned_edge_list.end());
  return Status::success();
}

// The vertex points of the complex's vertices, once the triangulation has been read.
void place_complex_vertices(const std::vector<Ball>& balls, Progress& progress, DualComplex& out) {
  canonicalize(progress.hooks(), out);
  out.vertex_points.resize(out.vertices.size());
  parallel_for(progress.hooks(), out.vertices.size(), 65536, [&](std::size_t b, std::size_t e) {
    for (std::size_t v = b; v < e; ++v) out.vertex_points[v] = boundary_vertex_point(balls, out.vertices[v]);
  });
  progress.report("classification", 1, 1);
}

// Brings the kept triangulation to these balls (in the box [lo, hi], whose fresh phantoms
// are `phantom`); false when it is not three-dimensional, which its phantoms should prevent.
bool update_kept(KeptTriangulation& kept, const std::vector<Ball>& balls, const std::vector<std::uint8_t>& duplicate,
                 const Vec3& lo, const Vec3& hi, const Vec3& mid, double extent, const Vec3 (&phantom)[4],
                 DualComplex& out) {
  kept.next.resize(balls.size());
  for (std::size_t i = 0; i < balls.size(); ++i)
    kept.next[i] = WPoint(Point(balls[i].c.x, balls[i].c.y, balls[i].c.z), balls[i].r * balls[i].r);
  FrameBalls frame;
  frame.points = &kept.next;
  frame.skip = &duplicate;
  frame.lo = lo;
  frame.hi = hi;
  frame.mid = mid;
  frame.extent = extent;
  for (int k = 0; k < 4; ++k) frame.fresh_phantoms[k] = WPoint(Point(phantom[k].x, phantom[k].y, phantom[k].z), 0.0);
  try {
    out.seconds_triangulation = update_kept_triangulation(kept, frame);
  } catch (...) {
    t_insertion_interrupted = true;
    clear_kept_triangulation(kept);
    throw;
  }
  if (kept.rt.dimension() == 3) return true;
  clear_kept_triangulation(kept);
  return false;
}

}  // namespace

std::size_t parallel_insertion_min() { return g_parallel_insertion_min.load(); }

std::size_t set_parallel_insertion_min(std::size_t balls) { return g_parallel_insertion_min.exchange(balls); }

Status compute_dual_complex(const std::vector<Ball>& balls, Progress& progress,
                            DualComplex& out, const std::vector<std::uint8_t>* owned, KeptTriangulation* kept) {
  out = DualComplex{};
  const std::size_t n = balls.size();

  // Bounding box of the balls, for the phantoms.
  Vec3 lo(HUGE_VAL), hi(-HUGE_VAL);
  double rmax = 0;
  for (const Ball& b : balls) {
    lo = glm::min(lo, b.c - b.r);
    hi = glm::max(hi, b.c + b.r);
    rmax = std::max(rmax, b.r);
  }
  const Vec3 mid = 0.5 * (lo + hi);
  const double extent = std::max(glm::length(hi - lo), rmax) + 1.0e-30;
  // A regular tetrahedron around the union, its corners 10 extents away: a phantom's power
  // on the union is then at least (9 extents)², far above any ball's.
  const double s = 10.0 * extent;
  const Vec3 phantom[4] = {mid + s * Vec3(1, 1, 1), mid + s * Vec3(1, -1, -1),
                           mid + s * Vec3(-1, 1, -1), mid + s * Vec3(-1, -1, 1)};

  // Of identical balls the triangulation keeps whichever it meets first, which depends on
  // the other balls (a tile's differ from the whole input's): keep the lowest-numbered one,
  // and leave the others out (they are hidden).
  std::vector<std::uint8_t> duplicate(n, 0);
  {
    struct Keyed {
      double x, y, z, r;
      std::uint32_t ball;
    };
    std::vector<Keyed> keyed(n);
    for (std::uint32_t i = 0; i < n; ++i) keyed[i] = {balls[i].c.x, balls[i].c.y, balls[i].c.z, balls[i].r, i};
    auto same_ball = [](const Keyed& a, const Keyed& b) { return a.x == b.x && a.y == b.y && a.z == b.z && a.r == b.r; };
    parallel_sort(progress.hooks(), keyed, [](const Keyed& a, const Keyed& b) {
      return std::tie(a.x, a.y, a.z, a.r, a.ball) < std::tie(b.x, b.y, b.z, b.r, b.ball);
    });
    for (std::size_t k = 1; k < n; ++k) duplicate[keyed[k].ball] = same_ball(keyed[k], keyed[k - 1]);
  }
  // The points a fresh triangulation inserts (a kept one has its own).
  std::vector<std::pair<WPoint, std::uint32_t>> points;
  auto fresh_points = [&] {
    points.reserve(n + 4);
    for (std::uint32_t i = 0; i < n; ++i)
      if (!duplicate[i])
        points.emplace_back(WPoint(Point(balls[i].c.x, balls[i].c.y, balls[i].c.z), balls[i].r * balls[i].r), i);
    for (std::uint32_t k = 0; k < 4; ++k)
      points.emplace_back(WPoint(Point(phantom[k].x, phantom[k].y, phantom[k].z), 0.0), kPhantom + k);
  };

  if (!progress.report("triangulation", 0, 1)) return {StatusCode::Cancelled, "cancelled"};
  if (t_insertion_interrupted)
    return {StatusCode::Internal,
            "an earlier out-of-memory inside CGAL's triangulation on this thread left CGAL 5.5's per-thread "
            "insertion table inconsistent; build from another thread"};
  if (g_parallel_insertion_interrupted.load())
    return {StatusCode::Internal,
            "an earlier out-of-memory inside CGAL's parallel triangulation may have left CGAL 5.5's per-thread "
            "insertion tables inconsistent on any of TBB's threads; restart the process to build again"};

  Status st;
  const bool kept_ready = kept && update_kept(*kept, balls, duplicate, lo, hi, mid, extent, phantom, out);
  if (!kept_ready) fresh_points();
  if (kept_ready) {
    st = classify(kept->rt, balls, progress, out, owned);
  } else if (n >= g_parallel_insertion_min.load() && tbb_arena_available(progress.hooks())) {
    progress.log(LogLevel::Debug, "triangulation: CGAL's parallel insertion (TBB)");
    // Its cells come from tbbmalloc, which cannot use the memory glibc holds free (an earlier
    // build's, in a reused context): glibc hands it back first. A context's second build of
    // the 1M blob peaked at 865 MiB without this, 818 MiB with it, and 800 MiB with the
    // sequential insertion.
#ifdef __GLIBC__
    malloc_trim(0);
#endif
    // The parallel triangulation's cells come from tbbmalloc, which would keep them for
    // itself once freed: given back when it is destroyed (declared first: destroyed last),
    // also when an exception leaves.
    struct TbbmallocHandBack {
      ~TbbmallocHandBack() { scalable_allocation_command(TBBMALLOC_CLEAN_ALL_BUFFERS, nullptr); }
    } hand_back;
    const CGAL::Bbox_3 box(lo.x, lo.y, lo.z, hi.x, hi.y, hi.z);
    ParallelRt::Lock_data_structure lock(box, kLockGridCells);  // outlives the triangulation
    ParallelRt rt;
    rt.set_lock_data_structure(&lock);
    out.seconds_triangulation = insert_points(rt, points, progress.hooks());
    rt.set_lock_data_structure(nullptr);  // the classification only reads
    std::vector<std::pair<WPoint, std::uint32_t>>().swap(points);  // the triangulation has copies
    st = classify(rt, balls, progress, out, owned);
  } else {
    SequentialRt rt;
    out.seconds_triangulation = insert_points(rt, points, progress.hooks());
    std::vector<std::pair<WPoint, std::uint32_t>>().swap(points);
    st = classify(rt, balls, progress, out, owned);
  }
  if (!st.ok()) return st;
  // Once the triangulation is freed: the sort's keys and buffer, and the vertices' points,
  // would add to its peak.
  place_complex_vertices(balls, progress, out);
  return Status::success();
}

}  // namespace ballmesh::detail
