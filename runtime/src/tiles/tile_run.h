// SPDX-License-Identifier: GPL-3.0-or-later
// One tile of a tiled build (DESIGN.md §8): its balls and halo meshed, and what the join
// needs of it. The same whether the tile runs on a thread of a build (tiled_build.cpp) or
// in a process of its own (out_of_core.cpp, which keeps it on disk between the two).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <ballmesh/build.h>

#include "detail/mesh_union.h"
#include "detail/union_find.h"

namespace ballmesh::detail {

using Request = TileRole::Request;

struct TileOutput {
  Status status;
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> vertex_balls;  // global, three per vertex
  std::vector<std::uint8_t> shared;         // the vertex may be another tile's too
  std::vector<std::uint32_t> triangles, triangle_ball;  // owned triangles; balls global
  // Requests for finer arcs: the owned balls', and the halo's (rings 1 and 2) on arcs that
  // touch an owned or ring-1 ball, the only ones that reach an owned ball's triangles.
  std::vector<Request> own_requests, halo_requests;
  std::vector<std::uint32_t> ids;  // the tile's balls, ascending
  std::vector<std::uint8_t> ring;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> complex_edges;  // K's edges from owned balls
  std::vector<std::uint32_t> isolated;  // owned balls exposed whole
  std::int64_t euler = 0;
  BuildStats stats;
};

// The key a vertex shared by tiles is welded on: its balls and its position's bits.
using WeldKey = std::array<std::uint64_t, 5>;
WeldKey weld_key(const TileOutput& t, std::uint32_t v);

// Meshes one tile into `out`, whose ids and ring are already gathered: `tile_balls` are the
// tile's balls in the order of `out.ids` (working frame, contact rule applied), `imposed`
// the owners' requests for its halo when it runs again (else null). `s` is the scratch it
// works in (what it held before does not matter; it keeps its buffers for the next tile).
void run_tile(Context::Scratch& s, const std::vector<Ball>& tile_balls, const UnionMeshing& meshing,
              const std::vector<Request>* imposed, Progress& progress, TileOutput& out);

// Reruns of the tiles whose halo saw other requests than their owners before the tiles are
// given up. Each pass carries the owners' requests one round further out.
inline constexpr int kMaxTilePasses = 8;

// After pass `pass` (0 first), the tiles whose halo saw other requests than the tiles owning
// those balls, into `rerun`, each with the owners' requests in `imposed[tile]`. Returns false
// (with `why` saying which tile saw what) when that is pass kMaxTilePasses - 1 and some tile
// still disagrees.
bool tiles_to_rerun(const std::vector<TileOutput>& parts, int pass, std::vector<std::uint32_t>& rerun,
                    std::vector<std::vector<Request>>& imposed, std::string& why);

// The whole complex's components and Euler characteristic, from each tile's share of it.
class ComplexTally {
 public:
  explicit ComplexTally(std::size_t balls) : components_(balls), in_complex_(balls, 0) {}
  void add(const TileOutput& t);
  std::uint32_t components();  // b0, once every tile is in
  std::int64_t euler() const { return euler_; }

 private:
  UnionFind components_;
  std::vector<std::uint8_t> in_complex_;
  std::int64_t euler_ = 0;
};

// Adds a tile's counts of owned parts and its seconds to `sum`.
void add_tile_stats(const BuildStats& tile, BuildStats& sum);

// The joined mesh of the tiles (which it empties) in canonical order, with the whole
// complex's components and Euler characteristic; `balls` is the whole input's count.
struct TiledMesh {
  std::vector<Vec3> positions;  // working frame
  std::vector<std::uint32_t> triangles, triangle_ball, vertex_balls;
  std::uint32_t components = 0;  // b0 of the whole complex
  std::int64_t euler = 0;        // χ of the whole complex
  BuildStats stats;              // the counts of the meshing stages, over owned parts
};
void join_tile_outputs(std::vector<TileOutput>& parts, std::size_t balls, TiledMesh& out);

}  // namespace ballmesh::detail
