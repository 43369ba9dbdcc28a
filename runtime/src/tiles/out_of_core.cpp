// SPDX-License-Identifier: GPL-3.0-or-later
// The out-of-core tiled build (ballmesh/tiles.h): the same tiles as BuildOptions::tiles, kept
// on disk between a plan, one process per tile and the join. No exception leaves this file.
#include <ballmesh/tiles.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <new>
#include <string>
#include <system_error>
#include <utility>

#include "detail/api_guard.h"
#include "detail/contact_rule.h"
#include "detail/meeting_balls.h"
#include "detail/progress.h"
#include "detail/scratch.h"
#include "detail/working_frame.h"
#include "tiles/out_of_core.h"
#include "tiles/tile_files.h"
#include "tiles/tile_plan.h"
#include "tiles/tiled_build.h"

namespace ballmesh {
namespace {

using detail::Ball;
using detail::PlanHeader;
using detail::PlanTile;
using detail::TileOutput;

// The meshing options every tile runs with, as the plan fixed them.
struct PlanMeshing {
  BuildOptions options;
  detail::UnionMeshing meshing;
  explicit PlanMeshing(const PlanHeader& h) {
    options.mode = h.mode;
    options.max_triangles = h.max_triangles;
    meshing.options = &options;
    meshing.tolerance = h.tolerance;
    meshing.merge = h.merge;
    meshing.diagonal = h.diagonal;
  }
  PlanMeshing(const PlanMeshing&) = delete;
};

Status run_and_write(Context::Scratch& scratch, const std::string& directory, const PlanHeader& header,
                     const PlanTile& entry, std::uint32_t tile, const std::vector<detail::Request>* imposed,
                     detail::Progress& progress, TileOutput& out) {
  std::vector<Ball> balls;
  out = TileOutput{};
  if (Status st = detail::read_plan_tile(directory, header, entry, out.ids, out.ring, balls); !st.ok()) return st;
  const PlanMeshing plan(header);
  detail::run_tile(scratch, balls, plan.meshing, imposed, progress, out);
  if (!out.status.ok()) {
    Status st = out.status;
    st.message = "tile " + std::to_string(tile) + ": " + st.message;
    return st;
  }
  return detail::write_tile_output(directory, header, tile, out);
}

}  // namespace

namespace detail {

void fill_info(const PlanHeader& h, const std::vector<PlanTile>& index, TilePlanInfo& info) {
  info = TilePlanInfo{};
  info.balls = std::uint32_t(h.balls);
  info.tiles = h.tiles;
  info.mode = h.mode;
  info.tolerance_used = h.tolerance;
  info.diagonal = h.diagonal;
  for (const PlanTile& t : index) {
    info.owned_balls.push_back(t.owned);
    info.tile_balls.push_back(t.count);
  }
}

PlanHeader plan_header(const BuildOptions& options, std::uint32_t tiles, std::uint64_t balls,
                       const UnionMeshing& meshing, const Vec3& origin) {
  PlanHeader header;
  header.tiles = tiles;
  header.balls = balls;
  header.mode = options.mode;
  header.max_triangles = options.max_triangles;
  header.tolerance = meshing.tolerance;
  header.merge = meshing.merge;
  header.diagonal = meshing.diagonal;
  header.origin = origin;
  return header;
}

Status prepare_plan_folder(const std::string& directory) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) return {StatusCode::IoError, directory + ": cannot create the folder: " + ec.message()};
  // A plan replaces the one before it; its tiles' outputs would be refused by their key.
  for (const auto& entry : std::filesystem::directory_iterator(directory, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("tile-", 0) == 0 && entry.path().extension() == ".bin") std::filesystem::remove(entry.path(), ec);
  }
  return Status::success();
}

Status settle_tiles(const std::string& directory, const PlanHeader& header, const std::vector<PlanTile>& index,
                    Progress& progress, bool skip_mesh, std::vector<TileOutput>& parts,
                    std::vector<TileMeshArrays>& arrays, TileJoinReport& report) {
  const std::uint32_t tiles = header.tiles;
  parts.assign(tiles, TileOutput{});
  arrays.assign(tiles, TileMeshArrays{});
  std::string missing;
  for (std::uint32_t k = 0; k < tiles; ++k) {
    bool found = false;
    if (!progress.report("join", k, tiles)) return {StatusCode::Cancelled, "cancelled"};
    if (Status st = read_tile_output(directory, header, k, parts[k], found, &arrays[k], skip_mesh); !st.ok())
      return st;
    if (!found && ++report.missing_tiles <= 8) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  }
  if (report.missing_tiles)
    return {StatusCode::InvalidArgument,
            directory + ": " + std::to_string(report.missing_tiles) + " of " + std::to_string(tiles) +
                " tiles are not built (tile " + missing + (report.missing_tiles > 8 ? ", ..." : "") +
                "); run `ballmesh tiles build " + directory + " K` for each"};

  // Tiles whose halo saw other requests than the owners' run again here, with theirs.
  std::vector<std::uint32_t> rerun;
  std::vector<std::vector<Request>> imposed;
  std::string why;
  for (int pass = 0;; ++pass) {
    if (!tiles_to_rerun(parts, pass, rerun, imposed, why))
      return {StatusCode::MeshCheckFailed,
              "the tiles do not agree on how finely to sample their arcs (" + why +
                  "): a chain of resampling reaches past the halo; build these balls untiled (ballmesh convert)"};
    if (rerun.empty()) return Status::success();
    // Reruns share one scratch, gone before the join's own peak.
    Context::Scratch scratch;
    for (const std::uint32_t k : rerun) {
      std::string note = "tile " + std::to_string(k) + " runs again with its owners' requests for finer arcs";
      progress.log(LogLevel::Info, note.c_str());
      if (Status st = run_and_write(scratch, directory, header, index[k], k, &imposed[k], progress, parts[k]); !st.ok())
        return st;
      ++report.reruns;
      bool found = false;
      if (skip_mesh)  // where the rewritten file keeps its arrays, and the mesh let go
        if (Status st = read_tile_output(directory, header, k, parts[k], found, &arrays[k], true); !st.ok()) return st;
    }
  }
}

}  // namespace detail

Status plan_tiles(Context& context, const BallsView& view, const BuildOptions& options, const std::string& directory,
                  TilePlanInfo* info) noexcept {
  return detail::guarded_call([&]() -> Status {
    if (Status v = validate_balls(view); !v.ok()) return v;
    if (options.tiles == 0 || options.tiles > view.count)
      return {StatusCode::InvalidArgument, "a plan needs 1 to " + std::to_string(view.count) + " tiles (one per ball at most), not " +
                                               std::to_string(options.tiles)};
    if (view.count > 0xFFFFFFFEull) return {StatusCode::InvalidArgument, "a plan holds at most 2^32 - 2 balls"};
    std::vector<Ball> balls;
    const detail::WorkingFrame frame = detail::read_working_frame(view, balls);
    if (!std::isfinite(frame.diagonal))
      return {StatusCode::InvalidArgument, "the balls' extent overflows double precision"};
    // Split before the contact rule, as build_mesh splits and plan_tiles_streaming must.
    std::vector<std::uint32_t> owner;
    detail::split_into_tiles(balls, options.tiles, owner);
    detail::apply_contact_rule(balls);
    detail::UnionMeshing meshing;
    if (Status st = detail::meshing_parameters(options, frame.diagonal, meshing); !st.ok()) return st;

    if (Status st = detail::prepare_plan_folder(directory); !st.ok()) return st;

    detail::Progress progress(context.hooks());
    if (!progress.report("tiles", 0, 1)) return {StatusCode::Cancelled, "cancelled"};
    detail::MeetingBalls meets;
    detail::find_meeting_balls(balls, progress.hooks(), meets);

    PlanHeader header = detail::plan_header(options, options.tiles, view.count, meshing, frame.origin);
    struct Gather {
      const detail::MeetingBalls* meets;
      const std::vector<std::uint32_t>* owner;
    } gather{&meets, &owner};
    std::vector<PlanTile> index;
    if (Status st = detail::write_plan(
            directory, header, balls,
            [](void* user, std::uint32_t k, std::vector<std::uint32_t>& ids, std::vector<std::uint8_t>& ring) {
              const auto* g = static_cast<const Gather*>(user);
              detail::gather_tile(*g->meets, *g->owner, k, ids, ring);
            },
            &gather, index);
        !st.ok())
      return st;
    if (Status st = detail::write_input(directory, view); !st.ok()) return st;
    if (info) detail::fill_info(header, index, *info);
    progress.report("tiles", 1, 1);
    return Status::success();
  });
}

Status read_tile_plan(const std::string& directory, TilePlanInfo& out) noexcept {
  return detail::guarded_call([&]() -> Status {
    PlanHeader header;
    std::vector<PlanTile> index;
    if (Status st = detail::read_plan(directory, header, index); !st.ok()) return st;
    detail::fill_info(header, index, out);
    return Status::success();
  });
}

Status build_tile(Context& context, const std::string& directory, std::uint32_t tile, BuildStats* stats) noexcept {
  return detail::guarded_call([&]() -> Status {
    const auto t0 = std::chrono::steady_clock::now();
    PlanHeader header;
    std::vector<PlanTile> index;
    if (Status st = detail::read_plan(directory, header, index); !st.ok()) return st;
    if (tile >= header.tiles)
      return {StatusCode::InvalidArgument, "tile " + std::to_string(tile) + " is not in the plan, whose tiles are 0 to " +
                                               std::to_string(header.tiles - 1)};
    detail::Progress progress(context.hooks());
    TileOutput out;
    // In the context's scratch: tiles built one after another in one process reuse it.
    if (!context.scratch()) return {StatusCode::OutOfMemory, "context has no scratch memory"};
    if (Status st = run_and_write(*context.scratch(), directory, header, index[tile], tile, nullptr, progress, out);
        !st.ok())
      return st;
    if (stats) {
      *stats = out.stats;
      stats->balls = index[tile].owned;
      stats->tolerance_used = header.tolerance;
      stats->diagonal = header.diagonal;
      stats->seconds_total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return Status::success();
  });
}

Status join_tiles(Context& context, const std::string& directory, Mesh& out, BuildStats* stats_out,
                  TileJoinReport* report_out, std::vector<double>* balls_out) noexcept {
  out.clear();
  if (report_out) *report_out = TileJoinReport{};
  Status result = detail::guarded_call([&]() -> Status {
    const auto t0 = std::chrono::steady_clock::now();
    TileJoinReport report;
    PlanHeader header;
    std::vector<PlanTile> index;
    if (Status st = detail::read_plan(directory, header, index); !st.ok()) return st;
    const std::uint32_t tiles = header.tiles;
    const std::size_t n = std::size_t(header.balls);
    detail::Progress progress(context.hooks());

    std::vector<TileOutput> parts;
    std::vector<detail::TileMeshArrays> arrays;
    if (Status st = detail::settle_tiles(directory, header, index, progress, false, parts, arrays, report); !st.ok()) {
      if (report_out) report_out->missing_tiles = report.missing_tiles;
      return st;
    }

    // The whole input's balls in the working frame, for the check.
    std::vector<Ball> balls(n);
    report.ball_tile.assign(n, 0);
    {
      std::vector<std::uint32_t> ids;
      std::vector<std::uint8_t> ring;
      std::vector<Ball> tile_balls;
      for (std::uint32_t k = 0; k < tiles; ++k) {
        if (Status st = detail::read_plan_tile(directory, header, index[k], ids, ring, tile_balls); !st.ok()) return st;
        for (std::size_t x = 0; x < ids.size(); ++x)
          if (ring[x] == 0) {
            balls[ids[x]] = tile_balls[x];
            report.ball_tile[ids[x]] = k;
          }
      }
    }

    detail::TiledMesh tiled;
    tiled.stats.tile_reruns = report.reruns;
    detail::join_tile_outputs(parts, n, tiled);
    std::vector<TileOutput>().swap(parts);
    if (Status st = detail::check_triangle_limit(tiled.triangles.size() / 3, header.max_triangles); !st.ok())
      return st;
    BuildStats stats;
    stats.balls = std::uint32_t(n);
    stats.diagonal = header.diagonal;
    stats.tolerance_used = header.tolerance;
    if (!context.scratch()) return {StatusCode::OutOfMemory, "context has no scratch memory"};
    std::string why;
    if (!detail::finish_tiled_mesh(tiled, balls, header.diagonal, header.origin, tiles, &context.scratch()->check,
                                   progress.hooks(), out, stats, why))
      return {StatusCode::MeshCheckFailed, "mesh check failed: " + why};
    report.vertices = out.vertex_count();
    report.triangles = out.triangle_count();
    stats.seconds_total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (balls_out)
      if (Status st = detail::read_input(directory, header.balls, *balls_out); !st.ok()) return st;
    if (stats_out) *stats_out = std::move(stats);
    if (report_out) *report_out = std::move(report);
    return Status::success();
  });
  if (!result.ok()) out.clear();
  return result;
}

}  // namespace ballmesh
