// SPDX-License-Identifier: GPL-3.0-or-later
// join_tiles_streaming (ballmesh/tiles.h): the join of an out-of-core tiled build without the
// whole mesh in memory. Three passes over the tiles' files:
//   1. one tile at a time: the complex's share, the counts and the check within the tile
//      (SeamCheck), then the check across the seams;
//   2. every tile side by side, in build_mesh's order (each ball's triangles from the tile
//      owning it, balls ascending): vertices numbered by first use, sent as numbered;
//   3. the same order again: the triangles, sent with those numbers.
// A tile stores its owned triangles in that order and its vertices by first use in it
// (tile_run.cpp), so passes 2 and 3 read each tile's arrays front to back.
#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <ballmesh/tiles.h>

#include "detail/api_guard.h"
#include "detail/progress.h"
#include "tiles/out_of_core.h"
#include "tiles/seam_check.h"
#include "tiles/tile_files.h"
#include "tiles/tiled_build.h"

namespace ballmesh {
namespace {

using detail::kNone;

// Element sizes in the tile files.
constexpr std::size_t kTriangleBytes = 3 * sizeof(std::uint32_t), kPositionBytes = 3 * sizeof(double),
                      kVertexBallBytes = 3 * sizeof(std::uint32_t), kBallBytes = sizeof(std::uint32_t);
// What passes 2 and 3 buffer, over all tiles (each cursor between 4 KiB and 1 MiB), and
// how many vertices or triangles go to the sink at a time.
constexpr std::size_t kCursorBudget = std::size_t(64) << 20, kChunk = 4096;

std::size_t cursor_elements(std::uint32_t tiles, std::size_t cursors_per_tile, std::size_t element_bytes) {
  const std::size_t bytes =
      std::clamp<std::size_t>(kCursorBudget / (std::size_t(tiles) * cursors_per_tile), 4096, std::size_t(1) << 20);
  return std::max<std::size_t>(1, bytes / element_bytes);
}

template <class T>
T load(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

Status damaged(const std::string& path, const char* what) {
  return {StatusCode::ParseError, path + ": " + what + " (the file is damaged or changed during the join)"};
}

// Each tile's triangles and their balls, read in build_mesh's order.
class TriangleOrder {
 public:
  TriangleOrder(const std::string& directory, const std::vector<detail::TileMeshArrays>& arrays)
      : directory_(directory) {
    const std::uint32_t tiles = std::uint32_t(arrays.size());
    for (std::uint32_t k = 0; k < tiles; ++k) {
      const std::string path = detail::tile_output_path(directory, k);
      corners_.emplace_back(path, arrays[k].triangles, arrays[k].triangle_count, kTriangleBytes,
                            cursor_elements(tiles, 4, kTriangleBytes));
      balls_.emplace_back(path, arrays[k].triangle_ball, arrays[k].triangle_count, kBallBytes,
                          cursor_elements(tiles, 4, kBallBytes));
      next_ball_.push_back(advance(k));
    }
  }
  // The next triangle of ball `b` in tile k, or false when it has no more.
  bool next(std::uint32_t k, std::uint32_t b, std::uint32_t corners[3]) {
    if (next_ball_[k] != b) return false;
    const unsigned char* c = corners_[k].next();
    if (!c) return false;
    std::memcpy(corners, c, kTriangleBytes);
    next_ball_[k] = advance(k);
    return true;
  }
  // Every tile read to its end, and nothing failed.
  Status finished() const {
    for (std::uint32_t k = 0; k < next_ball_.size(); ++k) {
      if (!corners_[k].ok()) return {StatusCode::IoError, corners_[k].error()};
      if (!balls_[k].ok()) return {StatusCode::IoError, balls_[k].error()};
      if (next_ball_[k] != kNone || corners_[k].position() != balls_[k].position())
        return damaged(detail::tile_output_path(directory_, k), "its triangles are not its owned balls' in order");
    }
    return Status::success();
  }

 private:
  std::uint32_t advance(std::uint32_t k) {
    const unsigned char* b = balls_[k].next();
    return b ? load<std::uint32_t>(b) : kNone;
  }
  std::string directory_;
  std::vector<detail::ArrayCursor> corners_, balls_;
  std::vector<std::uint32_t> next_ball_;
};

}  // namespace

Status join_tiles_streaming(Context& context, const std::string& directory, const MeshSink& sink,
                            BuildStats* stats_out, TileJoinReport* report_out) noexcept {
  if (report_out) *report_out = TileJoinReport{};
  return detail::guarded_call([&]() -> Status {
    const auto t0 = std::chrono::steady_clock::now();
    if (!sink.begin || !sink.vertices || !sink.triangles)
      return {StatusCode::InvalidArgument, "a mesh sink needs its three callbacks"};
    TileJoinReport report;
    detail::PlanHeader header;
    std::vector<detail::PlanTile> index;
    if (Status st = detail::read_plan(directory, header, index); !st.ok()) return st;
    const std::uint32_t tiles = header.tiles;
    const std::size_t n = std::size_t(header.balls);
    detail::Progress progress(context.hooks());

    std::vector<detail::TileMeshArrays> arrays;
    {
      std::vector<detail::TileOutput> parts;
      if (Status st = detail::settle_tiles(directory, header, index, progress, true, parts, arrays, report);
          !st.ok()) {
        if (report_out) report_out->missing_tiles = report.missing_tiles;
        return st;
      }
    }
    std::uint64_t triangle_count = 0;
    for (const detail::TileMeshArrays& a : arrays) triangle_count += a.triangle_count;
    if (Status st = detail::check_triangle_limit(triangle_count, header.max_triangles); !st.ok()) return st;

    // Pass 1: tile by tile, the complex, the counts and the check.
    const auto t_check = std::chrono::steady_clock::now();
    BuildStats stats;
    stats.tile_reruns = report.reruns;
    detail::ComplexTally complex(n);
    detail::SeamCheck check(header.diagonal);
    report.ball_tile.assign(n, kNone);
    {
      std::vector<std::uint32_t> ids;
      std::vector<std::uint8_t> ring;
      std::vector<detail::Ball> balls;
      detail::TileOutput t;
      for (std::uint32_t k = 0; k < tiles; ++k) {
        if (!progress.report("join", k, tiles)) return {StatusCode::Cancelled, "cancelled"};
        if (Status st = detail::read_plan_tile(directory, header, index[k], ids, ring, balls); !st.ok()) return st;
        for (std::size_t x = 0; x < ids.size(); ++x)
          if (ring[x] == 0) report.ball_tile[ids[x]] = k;
        bool found = false;
        if (Status st = detail::read_tile_output(directory, header, k, t, found, &arrays[k]); !st.ok()) return st;
        if (!found)
          return {StatusCode::IoError, detail::tile_output_path(directory, k) + ": went away during the join"};
        complex.add(t);
        detail::add_tile_stats(t.stats, stats);
        std::string why;
        bool damaged = false;
        if (!check.add_tile(k, t, ids, ring, balls, why, damaged))
          return damaged ? Status{StatusCode::ParseError, detail::tile_output_path(directory, k) + ": " + why}
                         : Status{StatusCode::MeshCheckFailed,
                                  "mesh check failed: the joined mesh failed the check: " + why};
      }
    }
    for (std::size_t b = 0; b < n; ++b)
      if (report.ball_tile[b] == kNone)
        return {StatusCode::ParseError, detail::plan_path(directory) + ": ball " + std::to_string(b) +
                                            " is in no tile (the plan is damaged)"};
    detail::SelfCheckInput in;
    in.topology.components = complex.components();
    in.voids_from_mesh = true;
    in.euler = complex.euler();
    in.filled_voids = stats.filled_voids;
    const detail::SelfCheckResult verdict = check.finish(in);
    if (!verdict.ok)
      return {StatusCode::MeshCheckFailed, "mesh check failed: the joined mesh failed the check: " + verdict.message};
    stats.balls = std::uint32_t(n);
    stats.diagonal = header.diagonal;
    stats.tolerance_used = header.tolerance;
    stats.topology = {in.topology.components, verdict.genus, verdict.inner_shells + stats.filled_voids};
    stats.tiles = tiles;
    stats.seconds_check = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_check).count();
    for (std::size_t k = 0; k < stats.filled_void_boxes.size(); ++k)
      stats.filled_void_boxes[k] += header.origin[int(k % 3)];

    const std::uint64_t vertex_count = check.vertex_count();
    if (!sink.begin(sink.user, vertex_count, triangle_count))
      return {StatusCode::Cancelled, "the mesh's receiver stopped the join"};

    // Pass 2: vertices by first use. A vertex first used in its tile is that tile's next one.
    std::vector<std::vector<std::uint32_t>> number(tiles);
    std::vector<std::uint32_t> welded_number(check.welded_vertices(), kNone);
    std::vector<detail::ArrayCursor> positions, vertex_balls;
    for (std::uint32_t k = 0; k < tiles; ++k) {
      const std::string path = detail::tile_output_path(directory, k);
      number[k].assign(arrays[k].vertex_count, kNone);
      positions.emplace_back(path, arrays[k].positions, arrays[k].vertex_count, kPositionBytes,
                             cursor_elements(tiles, 4, kPositionBytes));
      vertex_balls.emplace_back(path, arrays[k].vertex_balls, arrays[k].vertex_count, kVertexBallBytes,
                                cursor_elements(tiles, 4, kVertexBallBytes));
    }
    std::vector<double> xyz;
    std::vector<std::uint32_t> vb;
    xyz.reserve(3 * kChunk);
    vb.reserve(3 * kChunk);
    std::uint32_t next = 0;
    auto flush_vertices = [&]() {
      const bool more = sink.vertices(sink.user, xyz.data(), vb.data(), xyz.size() / 3);
      xyz.clear();
      vb.clear();
      return more;
    };
    {
      TriangleOrder order(directory, arrays);
      std::uint32_t c[3];
      for (std::uint32_t b = 0; b < n; ++b) {
        const std::uint32_t k = report.ball_tile[b];
        while (order.next(k, b, c)) {
          for (const std::uint32_t local : c) {
            if (local >= number[k].size())
              return damaged(detail::tile_output_path(directory, k), "a triangle's corner is past its vertices");
            if (number[k][local] != kNone) continue;
            const unsigned char* p = positions[k].next();
            const unsigned char* q = vertex_balls[k].next();
            if (!p || !q)
              return {StatusCode::IoError, positions[k].ok() ? vertex_balls[k].error() : positions[k].error()};
            if (positions[k].position() != std::uint64_t(local) + 1)
              return damaged(detail::tile_output_path(directory, k), "its vertices are not numbered by first use");
            const std::uint32_t w = check.welded_vertex(k, local);
            if (w != kNone && welded_number[w] != kNone) {
              number[k][local] = welded_number[w];  // a copy of a vertex already sent
              continue;
            }
            if (next == vertex_count)
              return damaged(detail::tile_output_path(directory, k), "it uses more vertices than it holds");
            number[k][local] = next;
            if (w != kNone) welded_number[w] = next;
            ++next;
            const detail::Vec3 at = load<detail::Vec3>(p) + header.origin;
            xyz.insert(xyz.end(), {at.x, at.y, at.z});
            for (int m = 0; m < 3; ++m) vb.push_back(load<std::uint32_t>(q + 4 * m));
            if (xyz.size() == 3 * kChunk && !flush_vertices())
              return {StatusCode::Cancelled, "the mesh's receiver stopped the join"};
          }
        }
        if ((b & 0xFFFFF) == 0 && !progress.report("join", b, n)) return {StatusCode::Cancelled, "cancelled"};
      }
      if (Status st = order.finished(); !st.ok()) return st;
    }
    if (next != vertex_count)
      return {StatusCode::Internal, "the join numbered " + std::to_string(next) + " vertices where the check counted " +
                                        std::to_string(vertex_count)};
    if (!xyz.empty() && !flush_vertices()) return {StatusCode::Cancelled, "the mesh's receiver stopped the join"};
    std::vector<detail::ArrayCursor>().swap(positions);
    std::vector<detail::ArrayCursor>().swap(vertex_balls);
    std::vector<std::uint32_t>().swap(welded_number);

    // Pass 3: the triangles in the same order.
    {
      TriangleOrder order(directory, arrays);
      std::vector<std::uint32_t> corners, balls;
      corners.reserve(3 * kChunk);
      balls.reserve(kChunk);
      std::uint32_t c[3];
      for (std::uint32_t b = 0; b < n; ++b) {
        const std::uint32_t k = report.ball_tile[b];
        while (order.next(k, b, c)) {
          for (const std::uint32_t local : c) {
            if (local >= number[k].size() || number[k][local] == kNone)
              return damaged(detail::tile_output_path(directory, k), "its triangles changed between two readings");
            corners.push_back(number[k][local]);
          }
          balls.push_back(b);
          if (balls.size() == kChunk) {
            if (!sink.triangles(sink.user, corners.data(), balls.data(), balls.size()))
              return {StatusCode::Cancelled, "the mesh's receiver stopped the join"};
            corners.clear();
            balls.clear();
          }
        }
      }
      if (Status st = order.finished(); !st.ok()) return st;
      if (!balls.empty() && !sink.triangles(sink.user, corners.data(), balls.data(), balls.size()))
        return {StatusCode::Cancelled, "the mesh's receiver stopped the join"};
    }
    progress.report("join", n, n);
    report.vertices = vertex_count;
    report.triangles = triangle_count;
    stats.seconds_total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (stats_out) *stats_out = std::move(stats);
    if (report_out) *report_out = std::move(report);
    return Status::success();
  });
}

}  // namespace ballmesh
