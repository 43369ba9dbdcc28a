// SPDX-License-Identifier: GPL-3.0-or-later
// A plan that streams the balls (plan_tiles_streaming, issue 18): it holds neither the balls
// nor their meeting balls, and writes plan_tiles' files byte for byte, whatever memory it is
// given (small budgets force the split's radix selection through many passes).
#include <catch2/catch.hpp>

#include <ballmesh/build.h>
#include <ballmesh/importers/import.h>
#include <ballmesh/parallel.h>
#include <ballmesh/tiles.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>
#include <vector>

#include "random_blob.h"

using namespace ballmesh;

namespace {

std::string fresh_folder(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("ballmesh-streamed-plan-" + name)).string();
  std::filesystem::remove_all(dir);
  return dir;
}

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// Hands out the balls in pieces of `piece` (never more than asked).
struct VectorReader {
  const std::vector<double>* xyzr;
  std::size_t at = 0, piece;
  Status fail_at_end = Status::success();
  static std::size_t read(void* user, double* out, std::size_t max, Status* error) {
    auto* r = static_cast<VectorReader*>(user);
    const std::size_t left = r->xyzr->size() / 4 - r->at;
    const std::size_t n = std::min({left, max, r->piece});
    if (n == 0 && !r->fail_at_end.ok()) *error = r->fail_at_end;
    std::copy(r->xyzr->begin() + std::ptrdiff_t(4 * r->at), r->xyzr->begin() + std::ptrdiff_t(4 * (r->at + n)), out);
    r->at += n;
    return n;
  }
};

Status stream_plan(const std::vector<double>& xyzr, const BuildOptions& o, std::uint64_t memory,
                   const std::string& dir, TilePlanInfo* info = nullptr, std::size_t piece = 1000,
                   std::uint64_t tile_balls = 0) {
  TbbParallel parallel;
  ContextHooks hooks;
  use_tbb(hooks, parallel);
  Context context(hooks);
  VectorReader r{&xyzr, 0, piece};
  BallReader reader{&VectorReader::read, &r};
  StreamingPlanOptions so;
  so.memory_bytes = memory;
  so.tile_balls = tile_balls;
  return plan_tiles_streaming(context, reader, o, so, dir, info);
}

void require_same_plan(const std::vector<double>& xyzr, const BuildOptions& o, std::uint64_t memory,
                       const std::string& name) {
  const std::string whole = fresh_folder(name + "-whole"), streamed = fresh_folder(name + "-streamed");
  Context context;
  TilePlanInfo a, b;
  REQUIRE(plan_tiles(context, BallsView::from_doubles(xyzr.data(), xyzr.size() / 4), o, whole, &a).ok());
  const Status st = stream_plan(xyzr, o, memory, streamed, &b);
  INFO(st.message);
  REQUIRE(st.ok());
  CHECK(b.tile_balls == a.tile_balls);
  CHECK(b.owned_balls == a.owned_balls);
  CHECK(b.tolerance_used == a.tolerance_used);
  const std::string plan = bytes_of(whole + "/tiles.bin");
  REQUIRE(plan.size() > 0);
  CHECK(bytes_of(streamed + "/tiles.bin") == plan);
  CHECK(bytes_of(streamed + "/input.bin") == bytes_of(whole + "/input.bin"));
  // Nothing of the making is left behind: the plan's two files only.
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(streamed)) {
    INFO(e.path().string());
    CHECK((e.path().filename() == "tiles.bin" || e.path().filename() == "input.bin"));
    ++files;
  }
  CHECK(files == 2);
  std::filesystem::remove_all(whole);
  std::filesystem::remove_all(streamed);
}

// require_same_plan for each tile count, named `name`-K.
void require_same_plans(const std::vector<double>& xyzr, std::initializer_list<std::uint32_t> tile_counts,
                        std::uint64_t memory, const std::string& name) {
  BuildOptions o;
  for (const std::uint32_t tiles : tile_counts) {
    INFO(tiles << " tiles");
    o.tiles = tiles;
    require_same_plan(xyzr, o, memory, name + "-" + std::to_string(tiles));
  }
}

}  // namespace

TEST_CASE("a streamed plan writes the in-memory plan's files byte for byte at any memory budget") {
  const std::vector<double> xyzr = test::random_blob(20000, 7);
  for (const std::uint64_t memory : {std::uint64_t(1) << 30, std::uint64_t(4096)}) {
    INFO(memory << " bytes");
    require_same_plans(xyzr, {1u, 2u, 7u, 64u}, memory, "blob-" + std::to_string(memory));
  }
}

TEST_CASE("a streamed plan of many small tiles in little memory selects its cuts in batches of parts") {
  // 64 KiB holds the histogram of one part, or the candidates of one or two parts of 2,500:
  // each level's parts take their passes a batch at a time.
  require_same_plans(test::random_blob(5000, 13), {3u, 256u}, 65536, "batches");
}

TEST_CASE("a streamed plan splits ties and repeated coordinates as the in-memory plan") {
  // A lattice: every coordinate shared by many balls, so cuts fall among equal coordinates
  // and the ids decide; copies and near-copies (the contact rule snaps them) across the cuts;
  // -0 beside +0 (the box is symmetric in x, so the working frame keeps them).
  std::vector<double> xyzr;
  for (int x = 0; x < 25; ++x)
    for (int y = 0; y < 24; ++y)
      for (int z = 0; z < 12; ++z) {
        const double cx = x == 12 ? (y % 2 ? -0.0 : 0.0) : 0.8 * (x - 12);
        xyzr.insert(xyzr.end(), {cx, 0.8 * y, 0.8 * z, 0.5});
        if ((x + y + z) % 7 == 0) xyzr.insert(xyzr.end(), {cx, 0.8 * y, 0.8 * z, 0.5});  // a copy
        if ((x + y + z) % 11 == 0) xyzr.insert(xyzr.end(), {cx * (1 + 1e-12), 0.8 * y, 0.8 * z, 0.5});
      }
  require_same_plans(xyzr, {3u, 16u}, 4096, "lattice");
}

TEST_CASE("a streamed plan of a shared sphere tree builds and joins to the untiled mesh") {
  Balls balls;
  REQUIRE(importers::import_balls_file(std::string(BALLMESH_SHARED_DATA) + "/" + "sph/bunny-1500.sph", {}, balls)
              .ok());
  BuildOptions o;
  o.tiles = 5;
  require_same_plan(balls.xyzr, o, 4096, "bunny");

  const std::string dir = fresh_folder("bunny-built");
  TilePlanInfo info;
  REQUIRE(stream_plan(balls.xyzr, o, 4096, dir, &info).ok());
  Context context;
  for (std::uint32_t k = 0; k < info.tiles; ++k) REQUIRE(build_tile(context, dir, k).ok());
  Mesh joined, whole;
  REQUIRE(join_tiles(context, dir, joined).ok());
  BuildOptions untiled;
  REQUIRE(build_mesh(context, balls.view(), untiled, whole).ok());
  CHECK(joined.positions == whole.positions);
  CHECK(joined.triangles == whole.triangles);
  std::filesystem::remove_all(dir);
}

TEST_CASE("a streamed plan counts its tiles from balls per tile") {
  const std::vector<double> xyzr = test::random_blob(5000, 3);
  const std::string dir = fresh_folder("per-tile");
  TilePlanInfo info;
  BuildOptions o;
  REQUIRE(stream_plan(xyzr, o, 1 << 20, dir, &info, 777, 1200).ok());
  CHECK(info.tiles == 5);  // ceil(5000 / 1200)
  CHECK(info.balls == 5000);
  std::filesystem::remove_all(dir);
}

TEST_CASE("a streamed plan refuses bad balls and reader errors and leaves no plan behind or keeps the one before") {
  BuildOptions o;
  o.tiles = 2;
  auto leaves_nothing = [](const std::string& dir) {
    CHECK(!std::filesystem::exists(dir + "/tiles.bin"));
    CHECK(!std::filesystem::exists(dir + "/input.bin"));
    for (const auto& e : std::filesystem::directory_iterator(dir)) FAIL("left behind: " << e.path().string());
  };
  {
    std::vector<double> xyzr = test::random_blob(3000, 5);
    xyzr[4 * 2500 + 3] = -1;
    const std::string dir = fresh_folder("bad-radius");
    const Status st = stream_plan(xyzr, o, 1 << 20, dir);
    CHECK(st.code == StatusCode::InvalidArgument);
    CHECK(st.message.find("ball 2500 has radius") != std::string::npos);
    leaves_nothing(dir);
    xyzr[4 * 2500 + 3] = 1;
    xyzr[4 * 1234 + 1] = std::nan("");
    CHECK(stream_plan(xyzr, o, 1 << 20, dir).message.find("ball 1234 has a coordinate that is not finite") !=
          std::string::npos);
    leaves_nothing(dir);
    std::filesystem::remove_all(dir);
  }
  {
    const std::vector<double> xyzr = test::random_blob(3000, 5);
    const std::string dir = fresh_folder("reader-error");
    TbbParallel parallel;
    ContextHooks hooks;
    use_tbb(hooks, parallel);
    Context context(hooks);
    VectorReader r{&xyzr, 0, 1000, {StatusCode::ParseError, "balls.xyzr:3001: expected a number for r"}};
    const Status st = plan_tiles_streaming(context, BallReader{&VectorReader::read, &r}, o, StreamingPlanOptions{}, dir);
    CHECK(st.code == StatusCode::ParseError);
    CHECK(st.message == "balls.xyzr:3001: expected a number for r");
    leaves_nothing(dir);
    std::filesystem::remove_all(dir);
  }
  {
    // A plan there before is kept, with its built tiles, when the new one's balls are bad.
    std::vector<double> xyzr = test::random_blob(3000, 5);
    const std::string dir = fresh_folder("kept");
    REQUIRE(stream_plan(xyzr, o, 1 << 20, dir).ok());
    Context context;
    REQUIRE(build_tile(context, dir, 0).ok());
    const std::string plan = bytes_of(dir + "/tiles.bin"), tile = bytes_of(dir + "/tile-0.bin");
    xyzr[4 * 2999 + 3] = 0;
    CHECK(stream_plan(xyzr, o, 1 << 20, dir).message.find("ball 2999 has radius") != std::string::npos);
    CHECK(bytes_of(dir + "/tiles.bin") == plan);
    CHECK(bytes_of(dir + "/tile-0.bin") == tile);
    std::size_t files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
    CHECK(files == 3);  // tiles.bin, input.bin, tile-0.bin: no temporary left
    std::filesystem::remove_all(dir);
  }
  {
    const std::vector<double> none;
    const std::string dir = fresh_folder("empty");
    CHECK(stream_plan(none, o, 1 << 20, dir).message == "no balls given");
    const std::vector<double> one = {0, 0, 0, 1};
    CHECK(stream_plan(one, o, 1 << 20, dir).message.find("1 to 1 tiles") != std::string::npos);
    leaves_nothing(dir);
    std::filesystem::remove_all(dir);
  }
}

TEST_CASE("a streamed plan reports progress that never goes back and stops when cancelled at any point") {
  const std::vector<double> xyzr = test::random_blob(20000, 11);
  BuildOptions o;
  o.tiles = 8;
  struct Watch {
    std::vector<double> fractions;
    std::size_t cancel_at = ~std::size_t(0);
    static bool call(void* user, const char* stage, double fraction) {
      auto* w = static_cast<Watch*>(user);
      CHECK(std::string(stage) == "tiles");
      w->fractions.push_back(fraction);
      return w->fractions.size() < w->cancel_at;
    }
  };
  std::size_t read_balls = 0;
  auto plan = [&](Watch& w, const std::string& dir) {
    ContextHooks hooks;
    hooks.progress = &Watch::call;
    hooks.progress_user = &w;
    Context context(hooks);
    VectorReader r{&xyzr, 0, 500};
    BallReader reader{&VectorReader::read, &r};
    reader.fraction_read = [](void* user) {
      const auto* v = static_cast<const VectorReader*>(user);
      return double(v->at) / double(v->xyzr->size() / 4);
    };
    StreamingPlanOptions so;
    so.memory_bytes = 4096;  // many passes
    const Status st = plan_tiles_streaming(context, reader, o, so, dir);
    read_balls = r.at;
    return st;
  };
  Watch whole;
  const std::string dir = fresh_folder("progress");
  REQUIRE(plan(whole, dir).ok());
  REQUIRE(whole.fractions.size() > 20);
  CHECK(whole.fractions.back() == 1.0);
  for (std::size_t k = 1; k < whole.fractions.size(); ++k) CHECK(whole.fractions[k] >= whole.fractions[k - 1]);
  // Cancelled while reading, in the split's passes and among the tiles: nothing left behind.
  for (const double at : {0.05, 0.3, 0.75}) {
    INFO("cancelled at " << at);
    Watch w;
    w.cancel_at = 1;
    while (w.cancel_at < whole.fractions.size() && whole.fractions[w.cancel_at - 1] < at) ++w.cancel_at;
    const std::string cancelled = fresh_folder("cancelled");
    CHECK(plan(w, cancelled).code == StatusCode::Cancelled);
    CHECK(w.fractions.size() == w.cancel_at);
    CHECK((read_balls < 20000) == (at < 0.1));  // cancelled while reading, or after
    CHECK(std::filesystem::is_empty(cancelled));
    std::filesystem::remove_all(cancelled);
  }
  std::filesystem::remove_all(dir);
}
