// SPDX-License-Identifier: GPL-3.0-or-later
// The tiled build on one machine: the tiles on the context's threads, each in its own
// scratch; why the joined mesh is the untiled one is argued in tile_run.cpp.
#include "tiles/tiled_build.h"

#include <atomic>
#include <chrono>
#include <memory>
#include <new>
#include <string>

#include "detail/meeting_balls.h"
#include "detail/parallel.h"
#include "tiles/tile_plan.h"

namespace ballmesh::detail {

Status build_tiled(const std::vector<Ball>& balls, const std::vector<std::uint32_t>& owner, const UnionMeshing& meshing,
                   std::uint32_t tiles, TileScratchPool& pool, Progress& progress, TiledMesh& out, bool& equal, std::string& why) {
  equal = false;
  out = TiledMesh{};
  struct EmptyPool {
    TileScratchPool& pool;
    ~EmptyPool() { pool.clear(); }
  } empty_pool{pool};
  const std::size_t n = balls.size();
  if (!progress.report("tiles", 0, tiles)) return {StatusCode::Cancelled, "cancelled"};
  MeetingBalls meets;
  find_meeting_balls(balls, progress.hooks(), meets);

  // Each tile on its own thread, in its own scratch. Then the tiles whose halo saw other
  // requests than the owners saw run again with the owners' requests, until none does.
  std::vector<TileOutput> parts(tiles);
  for (std::uint32_t k = 0; k < tiles; ++k) gather_tile(meets, owner, k, parts[k].ids, parts[k].ring);
  meets = MeetingBalls{};
  std::vector<std::uint32_t> run(tiles);
  for (std::uint32_t k = 0; k < tiles; ++k) run[k] = k;
  std::vector<std::vector<Request>> imposed(tiles);
  std::atomic<std::size_t> done{0};
  for (int pass = 0;; ++pass) {
    parallel_for(progress.hooks(), run.size(), 1, [&](std::size_t begin, std::size_t end) {
      for (std::size_t x = begin; x < end; ++x) {
        const std::uint32_t k = run[x];
        Progress tile_progress(progress, "tiles", &done, tiles);
        try {
          std::vector<Ball> tile_balls(parts[k].ids.size());
          for (std::size_t b = 0; b < tile_balls.size(); ++b) tile_balls[b] = balls[parts[k].ids[b]];
          std::unique_ptr<Context::Scratch> scratch = pool.take();
          run_tile(*scratch, tile_balls, meshing, pass == 0 ? nullptr : &imposed[k], tile_progress, parts[k]);
          pool.give(std::move(scratch));
        } catch (const std::bad_alloc&) {
          parts[k].status = {StatusCode::OutOfMemory, "out of memory"};
        }
        if (pass == 0) done.fetch_add(1, std::memory_order_relaxed);
      }
    });
    if (!progress.report("tiles", done.load(), tiles)) return {StatusCode::Cancelled, "cancelled"};
    for (const std::uint32_t k : run) {
      const Status& st = parts[k].status;
      if (st.code == StatusCode::Cancelled || st.code == StatusCode::OutOfMemory) return st;
      if (!st.ok()) {
        why = "tile " + std::to_string(k) + " failed: " + st.message;
        return Status::success();
      }
    }
    if (!tiles_to_rerun(parts, pass, run, imposed, why)) return Status::success();
    if (run.empty()) break;
    out.stats.tile_reruns += std::uint32_t(run.size());
  }

  join_tile_outputs(parts, n, out);
  equal = true;
  return Status::success();
}

Status check_triangle_limit(std::uint64_t triangles, std::uint64_t max_triangles) {
  if (triangles <= max_triangles) return Status::success();
  return {StatusCode::InvalidArgument, "the tolerance asks for more triangles than max_triangles allows (the tiles hold " +
                                           std::to_string(triangles) + ", max_triangles is " +
                                           std::to_string(max_triangles) + ")"};
}

bool finish_tiled_mesh(TiledMesh& tiled, const std::vector<Ball>& balls, double diagonal, const Vec3& origin,
                       std::uint32_t tiles, SelfCheckScratch* scratch, const ContextHooks& hooks, Mesh& out,
                       BuildStats& stats, std::string& why) {
  const auto t_check = std::chrono::steady_clock::now();
  SelfCheckInput check;
  check.positions = &tiled.positions;
  check.triangles = &tiled.triangles;
  check.triangle_ball = &tiled.triangle_ball;
  check.balls = &balls;
  check.diagonal = diagonal;
  check.scratch = scratch;
  check.topology.components = tiled.components;
  check.voids_from_mesh = true;
  check.euler = tiled.euler;
  check.filled_voids = tiled.stats.filled_voids;
  const SelfCheckResult verdict = check_built_mesh(check, hooks);
  if (!verdict.ok) {
    why = "the joined mesh failed the check: " + verdict.message;
    return false;
  }
  const BuildStats frame_stats = stats;
  stats = std::move(tiled.stats);
  stats.balls = frame_stats.balls;
  stats.diagonal = frame_stats.diagonal;
  stats.tolerance_used = frame_stats.tolerance_used;
  stats.topology = {tiled.components, verdict.genus, verdict.inner_shells + stats.filled_voids};
  stats.tiles = tiles;
  stats.seconds_check = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_check).count();
  for (std::size_t k = 0; k < stats.filled_void_boxes.size(); ++k) stats.filled_void_boxes[k] += origin[int(k % 3)];
  write_output_mesh(tiled.positions, tiled.triangles, tiled.triangle_ball, tiled.vertex_balls, origin, out);
  return true;
}

}  // namespace ballmesh::detail
