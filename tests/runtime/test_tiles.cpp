// SPDX-License-Identifier: GPL-3.0-or-later
// Tiled builds (DESIGN.md §8, issue 18): a build split into tiles, each meshing the balls it
// owns with a halo, returns the untiled build's mesh: the same arrays, bit for bit.
#include <catch2/catch.hpp>

#include <ballmesh/build.h>
#include <ballmesh/importers/import.h>
#include <ballmesh/parallel.h>
#include <ballmesh/tiles.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "random_blob.h"

using namespace ballmesh;

namespace {

struct Built {
  Status status;
  Mesh mesh;
  BuildStats stats;
};

Built build(const std::vector<double>& xyzr, MeshMode mode, std::uint32_t tiles, bool threads = true) {
  TbbParallel parallel;
  ContextHooks hooks;
  if (threads) use_tbb(hooks, parallel);
  Context context(hooks);
  BuildOptions o;
  o.mode = mode;
  o.tiles = tiles;
  Built b;
  b.status = build_mesh(context, BallsView::from_doubles(xyzr.data(), xyzr.size() / 4), o, b.mesh, &b.stats);
  return b;
}

// The tiled build is the untiled one: arrays, topology and counts.
void require_same(const Built& tiled, const Built& untiled) {
  REQUIRE(tiled.status.ok());
  CHECK(tiled.mesh.positions == untiled.mesh.positions);
  CHECK(tiled.mesh.triangles == untiled.mesh.triangles);
  CHECK(tiled.mesh.triangle_ball == untiled.mesh.triangle_ball);
  CHECK(tiled.mesh.vertex_balls == untiled.mesh.vertex_balls);
  CHECK(tiled.stats.topology.components == untiled.stats.topology.components);
  CHECK(tiled.stats.topology.tunnels == untiled.stats.topology.tunnels);
  CHECK(tiled.stats.topology.voids == untiled.stats.topology.voids);
  CHECK(tiled.stats.patches == untiled.stats.patches);
  CHECK(tiled.stats.arcs == untiled.stats.arcs);
  CHECK(tiled.stats.boundary_vertices == untiled.stats.boundary_vertices);
  CHECK(tiled.stats.hidden_balls == untiled.stats.hidden_balls);
  CHECK(tiled.stats.resampled_balls == untiled.stats.resampled_balls);
  CHECK(tiled.stats.filled_voids == untiled.stats.filled_voids);
}

std::vector<double> shared_balls(const char* file) {
  Balls balls;
  const Status s = importers::import_balls_file(std::string(BALLMESH_SHARED_DATA) + "/" + file, {}, balls);
  REQUIRE(s.ok());
  return balls.xyzr;
}

}  // namespace

TEST_CASE("a build in 2, 7 and 64 tiles returns the untiled mesh array for array in both modes") {
  const std::vector<double> xyzr = test::random_blob(10000, 42);
  for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
    const Built untiled = build(xyzr, mode, 1);
    REQUIRE(untiled.status.ok());
    CHECK(untiled.stats.tiles == 1);
    for (const std::uint32_t tiles : {2u, 7u, 64u}) {
      INFO((mode == MeshMode::Paper ? "paper" : "tolerance") << ", " << tiles << " tiles");
      const Built tiled = build(xyzr, mode, tiles);
      CHECK(tiled.stats.tiles == tiles);  // not fallen back to one tile
      require_same(tiled, untiled);
    }
  }
}

TEST_CASE("a tiled build of the loose 100k union is the untiled one") {
  const std::vector<double> xyzr = test::loose_blob(100000, 100000);
  const Built untiled = build(xyzr, MeshMode::Tolerance, 1);
  REQUIRE(untiled.status.ok());
  for (const std::uint32_t tiles : {2u, 7u, 64u}) {
    INFO(tiles << " tiles");
    const Built tiled = build(xyzr, MeshMode::Tolerance, tiles);
    CHECK(tiled.stats.tiles == tiles);
    require_same(tiled, untiled);
  }
}

TEST_CASE("tiles whose halo asked for other arcs than the owners did run again and match") {
  // Paper mode on ubiquitin resamples in chains that reach past a halo of 7 tiles.
  const std::vector<double> xyzr = shared_balls("molecules/apbs-ubq.pqr");
  const Built untiled = build(xyzr, MeshMode::Paper, 1);
  REQUIRE(untiled.status.ok());
  std::uint32_t reruns = 0;
  for (const std::uint32_t tiles : {2u, 7u, 64u}) {
    INFO(tiles << " tiles");
    const Built tiled = build(xyzr, MeshMode::Paper, tiles);
    CHECK(tiled.stats.tiles == tiles);
    require_same(tiled, untiled);
    reruns += tiled.stats.tile_reruns;
  }
  CHECK(reruns > 0);  // the case exercises the reruns
}

TEST_CASE("a tiled build is the same with and without threads") {
  const std::vector<double> xyzr = test::random_blob(5000, 7);
  const Built threaded = build(xyzr, MeshMode::Tolerance, 7, true);
  const Built one = build(xyzr, MeshMode::Tolerance, 7, false);
  REQUIRE(one.stats.tiles == 7);
  require_same(threaded, one);
}

TEST_CASE("of identical balls the lowest-numbered carries the patch in tiles as untiled") {
  // sofa-sph/buffoon.sph holds one ball twice: which copy the triangulation keeps must not
  // depend on which other balls share its tile.
  const std::vector<double> xyzr = shared_balls("sofa-sph/buffoon.sph");
  const std::size_t n = xyzr.size() / 4;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> copies;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j)
      if (std::equal(&xyzr[4 * i], &xyzr[4 * i] + 4, &xyzr[4 * j])) copies.emplace_back(i, j);
  REQUIRE(copies.size() == 1);
  for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
    const Built untiled = build(xyzr, mode, 1);
    REQUIRE(untiled.status.ok());
    const auto& tb = untiled.mesh.triangle_ball;
    CHECK(std::find(tb.begin(), tb.end(), copies[0].first) != tb.end());
    CHECK(std::find(tb.begin(), tb.end(), copies[0].second) == tb.end());
    for (const std::uint32_t tiles : {2u, 7u, 64u}) {
      INFO(tiles << " tiles");
      require_same(build(xyzr, mode, tiles), untiled);
    }
  }
}

TEST_CASE("a build never has more tiles than balls") {
  const std::vector<double> xyzr = {0, 0, 0, 1, 1.5, 0, 0, 1, 0, 1.5, 0, 1};
  const Built untiled = build(xyzr, MeshMode::Tolerance, 1);
  const Built tiled = build(xyzr, MeshMode::Tolerance, 64);
  CHECK(tiled.stats.tiles == 3);
  require_same(tiled, untiled);
}

namespace {
struct ProgressLog {
  std::thread::id caller;
  std::atomic<int> calls{0}, foreign{0}, tile_reports{0};
  int cancel_after = -1;
};
bool on_progress(void* user, const char* stage, double) {
  auto* log = static_cast<ProgressLog*>(user);
  if (std::this_thread::get_id() != log->caller) ++log->foreign;
  if (std::string(stage) == "tiles") ++log->tile_reports;
  return log->cancel_after < 0 || ++log->calls <= log->cancel_after;
}
}  // namespace

TEST_CASE("a tiled build reports progress on the calling thread only and stops when cancelled") {
  const std::vector<double> xyzr = test::random_blob(20000, 3);
  TbbParallel parallel;
  for (const int cancel_after : {-1, 3}) {
    ProgressLog log;
    log.caller = std::this_thread::get_id();
    log.cancel_after = cancel_after;
    ContextHooks hooks;
    use_tbb(hooks, parallel);
    hooks.progress = on_progress;
    hooks.progress_user = &log;
    Context context(hooks);
    BuildOptions o;
    o.tiles = 7;
    Mesh mesh;
    const Status s = build_mesh(context, BallsView::from_doubles(xyzr.data(), xyzr.size() / 4), o, mesh);
    CHECK(log.foreign == 0);
    CHECK(log.tile_reports > 0);
    if (cancel_after < 0) {
      CHECK(s.ok());
    } else {
      CHECK(s.code == StatusCode::Cancelled);
      CHECK(mesh.triangle_count() == 0);
    }
  }
}

namespace {

// A folder of its own under the test's working directory, emptied.
std::string fresh_folder(const std::string& name) {
  const std::filesystem::path p = std::filesystem::current_path() / ("tiles-test-" + name);
  std::filesystem::remove_all(p);
  return p.string();
}

// Plans, builds every tile with a context of its own (as separate processes would), or all on
// one context one after another (as `ballmesh tiles build --all` does), and joins.
Built out_of_core(const std::vector<double>& xyzr, MeshMode mode, std::uint32_t tiles, const std::string& folder,
                  TileJoinReport* report = nullptr, std::vector<double>* balls = nullptr, bool one_context = false) {
  BuildOptions o;
  o.mode = mode;
  o.tiles = tiles;
  Built b;
  {
    Context context;
    TilePlanInfo info;
    b.status = plan_tiles(context, BallsView::from_doubles(xyzr.data(), xyzr.size() / 4), o, folder, &info);
    if (!b.status.ok()) return b;
    REQUIRE(info.tiles == tiles);
    REQUIRE(info.owned_balls.size() == tiles);
  }
  Context shared;
  for (std::uint32_t k = 0; k < tiles; ++k) {
    Context own;
    b.status = build_tile(one_context ? shared : own, folder, k);
    if (!b.status.ok()) return b;
  }
  Context context;
  b.status = join_tiles(one_context ? shared : context, folder, b.mesh, &b.stats, report, balls);
  return b;
}

}  // namespace

TEST_CASE("tiles planned built and joined through files return the untiled mesh array for array") {
  const std::vector<double> xyzr = test::random_blob(10000, 42);
  for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
    const Built untiled = build(xyzr, mode, 1);
    REQUIRE(untiled.status.ok());
    for (const std::uint32_t tiles : {2u, 7u}) {
      INFO((mode == MeshMode::Paper ? "paper" : "tolerance") << ", " << tiles << " tiles");
      TileJoinReport report;
      std::vector<double> balls;
      const Built joined = out_of_core(xyzr, mode, tiles, fresh_folder("blob"), &report, &balls);
      CHECK(joined.stats.tiles == tiles);
      require_same(joined, untiled);
      CHECK(balls == xyzr);
      REQUIRE(report.ball_tile.size() == xyzr.size() / 4);
      CHECK(*std::max_element(report.ball_tile.begin(), report.ball_tile.end()) == tiles - 1);
    }
  }
}

TEST_CASE("tiles built one after another on one context reuse its scratch and join to the untiled mesh") {
  // Each tile finds the buffers of the tile before it in the context: what they held must not
  // matter.
  const std::vector<double> xyzr = test::random_blob(10000, 42);
  for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
    INFO((mode == MeshMode::Paper ? "paper" : "tolerance"));
    const Built untiled = build(xyzr, mode, 1);
    REQUIRE(untiled.status.ok());
    const Built joined = out_of_core(xyzr, mode, 7, fresh_folder("shared"), nullptr, nullptr, true);
    CHECK(joined.stats.tiles == 7);
    require_same(joined, untiled);
  }
}

TEST_CASE("a join runs again the tiles whose halo asked for other arcs and matches") {
  // Ubiquitin in paper mode in 64 tiles: some halos see other requests than their owners.
  const std::vector<double> xyzr = shared_balls("molecules/apbs-ubq.pqr");
  const Built untiled = build(xyzr, MeshMode::Paper, 1);
  TileJoinReport report;
  const std::string folder = fresh_folder("ubq");
  const Built joined = out_of_core(xyzr, MeshMode::Paper, 64, folder, &report);
  CHECK(report.reruns > 0);
  CHECK(joined.stats.tile_reruns == report.reruns);
  require_same(joined, untiled);
  // The reruns were written back: joined again, nothing runs.
  Context context;
  Built again;
  TileJoinReport second;
  REQUIRE(join_tiles(context, folder, again.mesh, &again.stats, &second).ok());
  CHECK(second.reruns == 0);
  CHECK(again.mesh.triangles == untiled.mesh.triangles);
}

TEST_CASE("a tile plan refuses what it cannot do and a join names the tiles not built") {
  const std::vector<double> xyzr = test::random_blob(500, 7);
  const BallsView view = BallsView::from_doubles(xyzr.data(), xyzr.size() / 4);
  Context context;
  BuildOptions o;
  const std::string folder = fresh_folder("bad");
  o.tiles = 0;
  CHECK(plan_tiles(context, view, o, folder).code == StatusCode::InvalidArgument);
  o.tiles = 501;
  CHECK(plan_tiles(context, view, o, folder).code == StatusCode::InvalidArgument);
  o.tiles = 4;
  REQUIRE(plan_tiles(context, view, o, folder).ok());
  CHECK(build_tile(context, folder, 4).code == StatusCode::InvalidArgument);
  REQUIRE(build_tile(context, folder, 1).ok());
  Mesh mesh;
  TileJoinReport report;
  const Status st = join_tiles(context, folder, mesh, nullptr, &report);
  CHECK(st.code == StatusCode::InvalidArgument);
  CHECK(report.missing_tiles == 3);
  CHECK(st.message.find("3 of 4 tiles are not built (tile 0, 2, 3)") != std::string::npos);
  CHECK(mesh.triangle_count() == 0);
  // A new plan in the same folder removes the old plan's tiles.
  o.tiles = 3;
  REQUIRE(plan_tiles(context, view, o, folder).ok());
  CHECK(!std::filesystem::exists(folder + "/tile-1.bin"));
  TilePlanInfo info;
  REQUIRE(read_tile_plan(folder, info).ok());
  CHECK(info.tiles == 3);
  CHECK(info.balls == 500);
  CHECK(read_tile_plan(folder + "/nothing", info).code == StatusCode::IoError);
}

TEST_CASE("a tiled build holds the joined mesh to max_triangles as the untiled build does") {
  const std::vector<double> xyzr = test::random_blob(3000, 11);
  const BallsView view = BallsView::from_doubles(xyzr.data(), xyzr.size() / 4);
  const Built untiled = build(xyzr, MeshMode::Tolerance, 1);
  REQUIRE(untiled.status.ok());
  BuildOptions o;
  o.max_triangles = untiled.mesh.triangle_count() - 1;  // each tile holds far fewer
  Context context;
  Mesh mesh;
  CHECK(build_mesh(context, view, o, mesh).code == StatusCode::InvalidArgument);
  o.tiles = 7;
  const Status tiled = build_mesh(context, view, o, mesh);
  CHECK(tiled.code == StatusCode::InvalidArgument);
  CHECK(tiled.message.find("max_triangles") != std::string::npos);
  CHECK(mesh.triangle_count() == 0);
  const std::string folder = fresh_folder("limit");
  REQUIRE(plan_tiles(context, view, o, folder).ok());
  for (std::uint32_t k = 0; k < 7; ++k) REQUIRE(build_tile(context, folder, k).ok());
  CHECK(join_tiles(context, folder, mesh).code == StatusCode::InvalidArgument);
}
