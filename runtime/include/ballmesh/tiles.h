// SPDX-License-Identifier: GPL-3.0-or-later
// Tiled builds out of core (DESIGN.md §8): a plan written to a folder, each tile meshed by a
// process of its own that reads only its tile and halo, and a join. The joined mesh is
// build_mesh's with BuildOptions::tiles, which is the untiled mesh, array for array.
//
//   plan_tiles(context, balls, options, "plan")      once, on a machine that holds the balls
//   build_tile(context, "plan", k)                   for every k < tiles, anywhere, in any order
//   join_tiles(context, "plan", mesh, ...)           once every tile is built
//   join_tiles_streaming(context, "plan", sink, ...) or that, without holding the mesh
//
// The folder holds tiles.bin (a header, the tile index, then each tile's balls and halo in
// the build's working frame, so every process starts from the same bits), input.bin (the
// balls as given, for the join's output) and tile-K.bin (tile K's owned triangles and what
// the join checks). Files are written under temporary names and renamed into place.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <ballmesh/balls.h>
#include <ballmesh/build.h>
#include <ballmesh/context.h>
#include <ballmesh/mesh.h>
#include <ballmesh/mesh_sink.h>
#include <ballmesh/status.h>

namespace ballmesh {

// What a plan holds.
struct TilePlanInfo {
  std::uint32_t balls = 0;
  std::uint32_t tiles = 0;
  MeshMode mode = MeshMode::Tolerance;
  double tolerance_used = 0;  // absolute, in input units (0 in paper mode)
  double diagonal = 0;        // of the union's bounding box
  // Per tile: the balls it owns and the balls its process reads (owned and halo).
  std::vector<std::uint32_t> owned_balls, tile_balls;
};

// Splits the balls into `options.tiles` tiles (>= 1, at most the ball count; the k-d split of
// BuildOptions::tiles) and writes the plan to `directory` (created if missing; an existing
// plan there is replaced, and its tile-K.bin files removed). The build options are fixed here:
// every tile and the join read them from the plan. Finding each tile's halo this way needs
// every ball in memory: the plan of a 20M-ball packing peaked at 6.6 GiB, about 350 bytes
// per ball (plan_tiles_streaming does not hold them).
[[nodiscard]] Status plan_tiles(Context& context, const BallsView& balls, const BuildOptions& options,
                                const std::string& directory, TilePlanInfo* info = nullptr) noexcept;

// Balls read once, front to back, by plan_tiles_streaming: read() writes up to `max` balls
// (x, y, z, r) to `xyzr` and returns how many, 0 at the end. On bad input it returns 0 and
// sets `error` (the file and line, say), which the plan then returns.
struct BallReader {
  std::size_t (*read)(void* user, double* xyzr, std::size_t max, Status* error) = nullptr;
  void* user = nullptr;
  // Optional: how far through its input the reader is, 0 to 1 (for the progress callback).
  double (*fraction_read)(void* user) = nullptr;
};

struct StreamingPlanOptions {
  // Owned balls per tile: the tile count is then ceil(balls / tile_balls), once every ball is
  // read. 0: BuildOptions::tiles gives the count.
  std::uint64_t tile_balls = 0;
  // The memory the split's selections and the routing of balls to tiles may use.
  std::uint64_t memory_bytes = std::uint64_t(1) << 30;
};

// plan_tiles without holding the balls: the same plan, byte for byte (tiles.bin and
// input.bin), for the same balls and tile count. The balls are read once into input.bin,
// then in passes over it: one per level of the k-d split for its boxes and a few for its
// cuts, one for the tiles' boxes and one that copies each ball to the tiles it may be a halo
// ball of (every tile whose owned balls' box it is within 6 largest radii of, with a margin
// for the contact rule), into a file per tile. Each tile's halo is then found from its own
// file, one tile at a time. Memory: at most `memory_bytes` for the selections and the
// copying, and one tile's halo search (about 400 bytes per ball copied to the tile, 1.3 per
// ball in all for tiles of a million: the 20M-ball packing's plan peaked at 552 MiB); disk:
// input.bin (32 bytes per ball) and, while planning, about 80 per ball copied, besides
// tiles.bin.
[[nodiscard]] Status plan_tiles_streaming(Context& context, const BallReader& reader, const BuildOptions& options,
                                          const StreamingPlanOptions& streaming, const std::string& directory,
                                          TilePlanInfo* info = nullptr) noexcept;

// Reads the plan's header and index (not its balls).
[[nodiscard]] Status read_tile_plan(const std::string& directory, TilePlanInfo& out) noexcept;

// Meshes tile `tile` of the plan into directory/tile-K.bin, reading only that tile's balls
// and halo. `stats` gets the tile's counts (owned parts) and seconds.
[[nodiscard]] Status build_tile(Context& context, const std::string& directory, std::uint32_t tile,
                                BuildStats* stats = nullptr) noexcept;

// What the join found besides the mesh.
struct TileJoinReport {
  std::uint32_t missing_tiles = 0;  // tiles whose tile-K.bin is absent (the join then fails;
                                    // this count is the one figure set on failure)
  std::uint32_t reruns = 0;         // tiles the join ran again, their halo having met other
                                    // requests for finer arcs than their owners (rewritten)
  std::vector<std::uint32_t> ball_tile;  // per ball of the input: the tile owning it
  std::uint64_t vertices = 0, triangles = 0;  // of the joined mesh
};

// Joins the built tiles into `out`, the untiled build's mesh, checked as build_mesh checks
// its own (closed, manifold, oriented, the complex's topology). A tile whose halo saw other
// requests for finer arcs than the tiles owning those balls is run again here with theirs
// (DESIGN.md §8), up to 8 passes; after that the join fails with MeshCheckFailed, naming the
// tile and ball, and the balls must be built untiled. `balls_out`, when given, receives the
// input balls (x, y, z, r per ball, as given to plan_tiles) the mesh's ball indices refer to.
[[nodiscard]] Status join_tiles(Context& context, const std::string& directory, Mesh& out,
                                BuildStats* stats = nullptr, TileJoinReport* report = nullptr,
                                std::vector<double>* balls_out = nullptr) noexcept;

// The same join and check without holding the mesh or the balls: the mesh goes to `sink` in
// build_mesh's order, the same arrays join_tiles returns, once the whole has passed the check.
// The check is the same, done tile by tile and then across the seams (a fault is reported
// with the same message, though with several faults it may name another first). The join
// reads one tile at a time and then every tile side by side through small buffers (64 MiB
// in all). By the sizes of what it keeps: 9 bytes per ball, 4 per vertex of the tiles, about
// 170 per vertex on a seam and one tile's output with its check, where join_tiles holds the
// whole mesh and the balls (measured with bench_tiles: the 4M-ball packing in 8 tiles, 286 MiB
// against 1,639 MiB; the 20M one in 20 tiles, 784 MiB against 8,258 MiB).
[[nodiscard]] Status join_tiles_streaming(Context& context, const std::string& directory, const MeshSink& sink,
                                          BuildStats* stats = nullptr, TileJoinReport* report = nullptr) noexcept;

}  // namespace ballmesh
