// SPDX-License-Identifier: GPL-3.0-or-later
// Why the joined mesh is the untiled one (DESIGN.md §8). A ball's triangles depend on its
// loops, which depend only on the balls meeting it (ring 1 of a tile), and on how finely its
// arcs are sampled. That last is not local: a patch whose chords cross asks for finer arcs,
// which changes the patches across them, which may ask in turn, round after round. Round
// r + 1 of a ball depends on round r of the balls meeting it. So a tile computes its owned
// and ring-1 balls' rounds exactly as the untiled build does as long as, in every round,
// its ring-2 balls (whose own neighbours, ring 3, are not all meshed) ask for what the tile
// owning them asks for; and ring 1 is needed exactly, because the clean-up of an owned
// triangle looks at the triangles next to it. The tiles record every request, and the join
// compares each halo ball's requests that reach an owned or ring-1 ball with its owner's:
// equal everywhere, by induction over the rounds every tile's owned balls went through the
// untiled build's rounds. A tile that saw something else runs again with its owners'
// requests imposed on its halo (which makes its rings 0 and 1 exact one round further out
// each pass), until every tile agrees; failing that, the caller builds untiled.
//
// What this does not cover: the clean-up's collapses are local (edges below 1e-5 of a
// radius, slivers' edges below 1e-2 of one), and an owned triangle's depend on ring-1
// triangles next to it; a chain of collapses across a whole ring-1 patch into ring 2 would
// escape the argument. None has been seen; at a seam between tiles the joined mesh's
// self-check would refuse one (its copies would not weld), and the tests compare every array.
#include "tiles/tile_run.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <string>

#include "detail/build_counts.h"
#include "detail/canonical_order.h"
#include "detail/union_find.h"
#include "tiles/tile_plan.h"

namespace ballmesh::detail {
namespace {

// The ring of a ball of the whole input in tile t, or kHaloRings + 1 when not in it.
std::uint8_t ring_in(const TileOutput& t, std::uint32_t ball) {
  const auto it = std::lower_bound(t.ids.begin(), t.ids.end(), ball);
  return it != t.ids.end() && *it == ball ? t.ring[std::size_t(it - t.ids.begin())] : std::uint8_t(kHaloRings + 1);
}

// Whether a request of a halo ball of tile t reaches t's owned triangles (DESIGN.md §8).
bool reaches_owned(const TileOutput& t, const Request& q) {
  const std::uint8_t a = ring_in(t, q[0]);
  return a != 0 && a < kHaloRings && (ring_in(t, q[2]) <= 1 || ring_in(t, q[3]) <= 1);
}

}  // namespace

WeldKey weld_key(const TileOutput& t, std::uint32_t v) {
  WeldKey key{};
  key[0] = (std::uint64_t(t.vertex_balls[3 * v]) << 32) | t.vertex_balls[3 * v + 1];
  key[1] = t.vertex_balls[3 * v + 2];
  for (int c = 0; c < 3; ++c) std::memcpy(&key[2 + c], &t.positions[v][c], sizeof(double));
  return key;
}

std::unique_ptr<Context::Scratch> TileScratchPool::take() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!free_.empty()) {
      std::unique_ptr<Context::Scratch> s = std::move(free_.back());
      free_.pop_back();
      return s;
    }
  }
  return std::make_unique<Context::Scratch>();
}

void TileScratchPool::give(std::unique_ptr<Context::Scratch> scratch) {
  const std::lock_guard<std::mutex> lock(mutex_);
  free_.push_back(std::move(scratch));
}

void TileScratchPool::clear() {
  const std::lock_guard<std::mutex> lock(mutex_);
  free_.clear();
}

void run_tile(Context::Scratch& s, const std::vector<Ball>& tile_balls, const UnionMeshing& base,
              const std::vector<Request>* imposed, Progress& progress, TileOutput& out) {
  const std::vector<std::uint32_t> ids = std::move(out.ids);
  const std::vector<std::uint8_t> ring = std::move(out.ring);
  out = TileOutput{};
  s.balls = tile_balls;
  std::vector<std::uint8_t> owned(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) owned[k] = ring[k] == 0;
  TileRole role;
  role.ring = &ring;
  role.edge_ring = kHaloRings;
  role.ids = &ids;
  if (imposed) {
    role.impose = true;
    role.imposed = *imposed;
  }
  std::vector<std::uint32_t> filled_lowest;
  UnionMeshing meshing = base;
  meshing.owned = &owned;
  meshing.tile = &role;
  meshing.filled_lowest_balls = &filled_lowest;
  meshing.keep_complex = true;  // its arcs, vertices and owned simplices are read below
  std::vector<std::uint32_t> vb;
  out.status = mesh_union(s, meshing, progress, out.stats, vb);
  out.ids = ids;
  out.ring = ring;
  if (!out.status.ok()) return;
  const DualComplex& complex = s.complex;
  auto global = [&](std::uint32_t local) { return local == kNone ? kNone : ids[local]; };

  // Owned triangles, and the vertices they use; a vertex on a ball this tile does not own,
  // or used by such a ball's triangle, may be another tile's as well.
  std::vector<std::uint8_t> foreign(s.positions.size(), 0);
  for (std::size_t t = 0; t < s.triangle_ball.size(); ++t)
    if (ring[s.triangle_ball[t]] != 0)
      for (int c = 0; c < 3; ++c) foreign[s.triangles[3 * t + c]] = 1;
  for (std::size_t v = 0; v < s.positions.size(); ++v)
    for (int k = 0; k < 3; ++k)
      if (vb[3 * v + k] != Mesh::no_ball && ring[vb[3 * v + k]] != 0) foreign[v] = 1;
  // In canonical order (canonical_order.h) within the tile: its owned triangles grouped by
  // ball, ascending (local and global indices sort alike), each ball's in the order its patch
  // made them; vertices numbered by first use. The joined order is then each ball's run from
  // its tile in turn, which a join can read tile by tile (join_tiles_streaming).
  std::vector<std::uint32_t> order;
  {
    std::vector<std::uint32_t> start(ids.size() + 1, 0);
    for (const std::uint32_t b : s.triangle_ball)
      if (ring[b] == 0) ++start[b + 1];
    for (std::size_t b = 0; b < ids.size(); ++b) start[b + 1] += start[b];
    order.resize(start[ids.size()]);
    for (std::uint32_t t = 0; t < s.triangle_ball.size(); ++t)
      if (ring[s.triangle_ball[t]] == 0) order[start[s.triangle_ball[t]]++] = t;
  }
  std::vector<std::uint32_t> index(s.positions.size(), kNone);
  for (const std::uint32_t t : order) {
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = s.triangles[3 * t + c];
      if (index[v] == kNone) {
        index[v] = std::uint32_t(out.positions.size());
        out.positions.push_back(s.positions[v]);
        for (int k = 0; k < 3; ++k) out.vertex_balls.push_back(global(vb[3 * v + k]));
        out.shared.push_back(foreign[v]);
      }
      out.triangles.push_back(index[v]);
    }
    out.triangle_ball.push_back(ids[s.triangle_ball[t]]);
  }

  // Requests for finer arcs, in global terms.
  for (const TileRole::Refine& r : role.refines) {
    const CircleArc& a = complex.arcs[r.arc];
    Request q{ids[r.ball], r.round, ids[a.i], ids[a.j], kNone, kNone, kNone, kNone};
    if (a.start >= 0) {
      const BoundaryVertex& v = complex.vertices[std::size_t(a.start)];
      q[4] = ids[v.ball[0]];
      q[5] = ids[v.ball[1]];
      q[6] = ids[v.ball[2]];
      q[7] = v.side;
    }
    if (ring[r.ball] == 0) out.own_requests.push_back(q);
    else if (reaches_owned(out, q)) out.halo_requests.push_back(q);
  }
  std::sort(out.halo_requests.begin(), out.halo_requests.end());

  // The tile's share of the complex.
  for (const auto& [i, j] : complex.owned_edge_list) out.complex_edges.emplace_back(ids[i], ids[j]);
  for (const std::uint32_t i : complex.isolated_balls)
    if (owned[i]) out.isolated.push_back(ids[i]);
  out.euler = std::int64_t(complex.owned_vertices) - std::int64_t(complex.owned_edges) +
              std::int64_t(complex.owned_triangles) - std::int64_t(complex.owned_cells);

  // Counts of owned parts (the patch stage's are already).
  BuildStats& st = out.stats;
  std::vector<std::uint8_t> used(complex.vertices.size(), 0);
  st.arcs = 0;
  for (const CircleArc& a : complex.arcs) {
    if (a.start >= 0) used[std::size_t(a.start)] = used[std::size_t(a.end)] = 1;
    st.arcs += owned[a.i];
  }
  st.boundary_vertices = 0;
  for (std::size_t v = 0; v < complex.vertices.size(); ++v)
    st.boundary_vertices += used[v] && owned[complex.vertices[v].ball[0]];
  std::uint32_t owned_count = 0;
  for (const std::uint8_t o : owned) owned_count += o;
  st.hidden_balls = owned_count - std::uint32_t(complex.owned_vertices);
  st.merged_vertices = 0;
  std::vector<double> boxes;
  st.filled_voids = 0;
  for (std::size_t f = 0; f < filled_lowest.size(); ++f) {
    if (!owned[filled_lowest[f]]) continue;
    ++st.filled_voids;
    boxes.insert(boxes.end(), st.filled_void_boxes.begin() + std::ptrdiff_t(6 * f),
                 st.filled_void_boxes.begin() + std::ptrdiff_t(6 * f + 6));
  }
  st.filled_void_boxes.swap(boxes);
}

namespace {

std::string describe(const Request& q) {
  return "ball " + std::to_string(q[0]) + " in round " + std::to_string(q[1]) + " asked for finer arcs on balls " +
         std::to_string(q[2]) + " and " + std::to_string(q[3]);
}

}  // namespace

bool tiles_to_rerun(const std::vector<TileOutput>& parts, int pass, std::vector<std::uint32_t>& rerun,
                    std::vector<std::vector<Request>>& imposed, std::string& why) {
  const std::uint32_t tiles = std::uint32_t(parts.size());
  imposed.resize(tiles);
  // Every halo ball's requests must be its owner's.
  std::vector<Request> owned_requests;
  for (const TileOutput& t : parts)
    owned_requests.insert(owned_requests.end(), t.own_requests.begin(), t.own_requests.end());
  std::sort(owned_requests.begin(), owned_requests.end());
  rerun.clear();
  std::vector<Request> expected;
  for (std::uint32_t k = 0; k < tiles; ++k) {
    const TileOutput& t = parts[k];
    expected.clear();
    for (const Request& q : owned_requests)
      if (reaches_owned(t, q)) expected.push_back(q);
    if (expected == t.halo_requests) continue;
    if (pass + 1 == kMaxTilePasses) {
      const auto [a, b] = std::mismatch(expected.begin(), expected.end(), t.halo_requests.begin(), t.halo_requests.end());
      why = "after " + std::to_string(kMaxTilePasses) + " passes, in tile " + std::to_string(k) + "'s halo, " +
            (a != expected.end() && (b == t.halo_requests.end() || *a < *b)
                 ? describe(*a) + " where this tile saw no such request"
                 : describe(*b) + " where its own tile saw no such request");
      return false;
    }
    imposed[k] = expected;
    rerun.push_back(k);
  }
  return true;
}

void ComplexTally::add(const TileOutput& t) {
  for (const auto& [i, j] : t.complex_edges) {
    components_.unite(i, j);
    in_complex_[i] = in_complex_[j] = 1;
  }
  for (const std::uint32_t i : t.isolated) in_complex_[i] = 1;
  euler_ += t.euler;
}

std::uint32_t ComplexTally::components() {
  std::uint32_t count = 0;
  for (std::uint32_t i = 0; i < in_complex_.size(); ++i) count += in_complex_[i] && components_.find(i) == i;
  return count;
}

void add_tile_stats(const BuildStats& p, BuildStats& st) {
  add_build_counts(p, st);
  st.seconds_complex += p.seconds_complex;
  st.seconds_triangulation += p.seconds_triangulation;
  st.seconds_patches += p.seconds_patches;
}

void join_tile_outputs(std::vector<TileOutput>& parts, std::size_t balls, TiledMesh& out) {
  const std::size_t n = balls;
  const std::uint32_t tiles = std::uint32_t(parts.size());
  // The whole complex's components and Euler characteristic.
  ComplexTally complex(n);
  for (const TileOutput& t : parts) complex.add(t);
  out.components = complex.components();
  out.euler = complex.euler();

  // The join: vertices of one tile keep their own; those several tiles may hold are welded.
  std::vector<std::uint32_t> first(tiles + 1, 0);
  for (std::uint32_t k = 0; k < tiles; ++k) first[k + 1] = first[k] + std::uint32_t(parts[k].positions.size());
  struct Shared {
    WeldKey key;
    std::uint32_t vertex;  // first[tile] + local
  };
  std::vector<Shared> shared;
  for (std::uint32_t k = 0; k < tiles; ++k)
    for (std::uint32_t v = 0; v < parts[k].positions.size(); ++v)
      if (parts[k].shared[v]) shared.push_back({weld_key(parts[k], v), first[k] + v});
  std::sort(shared.begin(), shared.end(), [](const Shared& a, const Shared& b) {
    return a.key < b.key || (a.key == b.key && a.vertex < b.vertex);
  });
  std::vector<std::uint32_t> welded(first[tiles]);
  for (std::uint32_t v = 0; v < first[tiles]; ++v) welded[v] = v;
  for (std::size_t x = 1; x < shared.size(); ++x)
    if (shared[x].key == shared[x - 1].key) welded[shared[x].vertex] = welded[shared[x - 1].vertex];
  out.positions.reserve(first[tiles]);
  out.vertex_balls.reserve(3 * std::size_t(first[tiles]));
  for (std::uint32_t k = 0; k < tiles; ++k) {
    TileOutput& t = parts[k];
    out.positions.insert(out.positions.end(), t.positions.begin(), t.positions.end());
    out.vertex_balls.insert(out.vertex_balls.end(), t.vertex_balls.begin(), t.vertex_balls.end());
    for (const std::uint32_t v : t.triangles) out.triangles.push_back(welded[first[k] + v]);
    out.triangle_ball.insert(out.triangle_ball.end(), t.triangle_ball.begin(), t.triangle_ball.end());
    std::vector<Vec3>().swap(t.positions);
    std::vector<std::uint32_t>().swap(t.triangles);
  }
  // Welded-away copies are left unused; the canonical order drops them.
  put_in_canonical_order(out.positions, out.triangles, out.triangle_ball, out.vertex_balls);

  for (const TileOutput& t : parts) add_tile_stats(t.stats, out.stats);
}

}  // namespace ballmesh::detail
