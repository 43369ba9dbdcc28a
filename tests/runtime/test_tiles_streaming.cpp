// SPDX-License-Identifier: GPL-3.0-or-later
// The streaming join of an out-of-core tiled build (ballmesh/tiles.h, issue 18): the mesh
// join_tiles returns, sent in pieces, checked tile by tile and across the seams, and written
// by exporters::MeshFileStream with the bytes of the whole-mesh writers.
#include <catch2/catch.hpp>

#include <ballmesh/build.h>
#include <ballmesh/exporters/mesh_stream.h>
#include <ballmesh/exporters/obj.h>
#include <ballmesh/exporters/ply.h>
#include <ballmesh/importers/import.h>
#include <ballmesh/tiles.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "random_blob.h"
#include "tiles/tile_files.h"  // to damage a built tile as a bad disk or another program might

using namespace ballmesh;

namespace {

std::string folder_for(const std::string& name) {
  const std::filesystem::path p = std::filesystem::current_path() / ("tiles-stream-test-" + name);
  std::filesystem::remove_all(p);
  return p.string();
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A sink that keeps what it is sent, as a Mesh, and checks the order of the calls.
struct Collected {
  Mesh mesh;
  std::uint64_t vertex_count = 0, triangle_count = 0;
  int begins = 0;
  bool in_order = true;
  MeshSink sink() {
    MeshSink s;
    s.user = this;
    s.begin = [](void* u, std::uint64_t v, std::uint64_t t) {
      auto* c = static_cast<Collected*>(u);
      ++c->begins;
      c->vertex_count = v;
      c->triangle_count = t;
      return true;
    };
    s.vertices = [](void* u, const double* p, const std::uint32_t* b, std::size_t n) {
      auto* c = static_cast<Collected*>(u);
      c->in_order = c->in_order && c->begins == 1 && c->mesh.triangles.empty();
      c->mesh.positions.insert(c->mesh.positions.end(), p, p + 3 * n);
      c->mesh.vertex_balls.insert(c->mesh.vertex_balls.end(), b, b + 3 * n);
      return true;
    };
    s.triangles = [](void* u, const std::uint32_t* t, const std::uint32_t* b, std::size_t n) {
      auto* c = static_cast<Collected*>(u);
      c->in_order = c->in_order && c->mesh.vertex_count() == c->vertex_count;
      c->mesh.triangles.insert(c->mesh.triangles.end(), t, t + 3 * n);
      c->mesh.triangle_ball.insert(c->mesh.triangle_ball.end(), b, b + n);
      return true;
    };
    return s;
  }
};

void plan_and_build(const std::vector<double>& xyzr, MeshMode mode, std::uint32_t tiles, const std::string& folder) {
  BuildOptions o;
  o.mode = mode;
  o.tiles = tiles;
  Context context;
  REQUIRE(plan_tiles(context, BallsView::from_doubles(xyzr.data(), xyzr.size() / 4), o, folder).ok());
  for (std::uint32_t k = 0; k < tiles; ++k) REQUIRE(build_tile(context, folder, k).ok());
}

void require_same_mesh(const Mesh& a, const Mesh& b) {
  CHECK(a.positions == b.positions);
  CHECK(a.triangles == b.triangles);
  CHECK(a.triangle_ball == b.triangle_ball);
  CHECK(a.vertex_balls == b.vertex_balls);
}

// Balls on a sphere, overlapping: one component around one void, cut by every tile split.
std::vector<double> hollow_shell(int count, double radius, double ball) {
  std::vector<double> xyzr;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / count, r = std::sqrt(1.0 - y * y), a = golden * i;
    xyzr.insert(xyzr.end(), {radius * r * std::cos(a), radius * y, radius * r * std::sin(a), ball});
  }
  return xyzr;
}

}  // namespace

TEST_CASE("a streaming join sends the arrays join_tiles returns and writes the whole-mesh writers' bytes") {
  struct Case {
    const char* name;
    std::vector<double> xyzr;
    MeshMode mode;
    std::uint32_t tiles;
  };
  const std::vector<Case> cases = {
      {"blob 7 tiles", test::random_blob(10000, 42), MeshMode::Tolerance, 7},
      {"blob paper 2 tiles", test::random_blob(10000, 42), MeshMode::Paper, 2},
      {"hollow shell 4 tiles", hollow_shell(600, 10.0, 1.2), MeshMode::Tolerance, 4},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const std::string folder = folder_for("same");
    plan_and_build(c.xyzr, c.mode, c.tiles, folder);
    Context context;
    Collected got;
    BuildStats streamed;
    TileJoinReport report;
    const Status st = join_tiles_streaming(context, folder, got.sink(), &streamed, &report);
    INFO(st.message);
    REQUIRE(st.ok());
    CHECK(got.begins == 1);
    CHECK(got.in_order);
    Mesh joined;
    BuildStats whole;
    TileJoinReport whole_report;
    REQUIRE(join_tiles(context, folder, joined, &whole, &whole_report).ok());
    require_same_mesh(got.mesh, joined);
    CHECK(got.vertex_count == joined.vertex_count());
    CHECK(got.triangle_count == joined.triangle_count());
    CHECK(report.vertices == joined.vertex_count());
    CHECK(report.triangles == joined.triangle_count());
    CHECK(report.ball_tile == whole_report.ball_tile);
    CHECK(streamed.topology.components == whole.topology.components);
    CHECK(streamed.topology.tunnels == whole.topology.tunnels);
    CHECK(streamed.topology.voids == whole.topology.voids);
    CHECK(streamed.patches == whole.patches);
    CHECK(streamed.filled_voids == whole.filled_voids);
    CHECK(streamed.tiles == c.tiles);
    if (c.name[0] == 'h') {  // the void's shell runs through every tile
      CHECK(streamed.topology.components == 1);
      CHECK(streamed.topology.voids == 1);
    }

    // The files, streamed, are the whole-mesh writers' bytes.
    const std::string ply = folder + "/whole.ply", ascii = folder + "/whole-ascii.ply", obj = folder + "/whole.obj";
    REQUIRE(exporters::write_ply(ply, joined).ok());
    REQUIRE(exporters::write_ply(ascii, joined, exporters::PlyOptions{false}).ok());
    REQUIRE(exporters::write_obj(obj, joined).ok());
    for (const auto& [format, whole_file] :
         {std::pair{exporters::MeshFileFormat::Ply, ply}, std::pair{exporters::MeshFileFormat::AsciiPly, ascii},
          std::pair{exporters::MeshFileFormat::Obj, obj}}) {
      const std::string path = folder + "/streamed" + whole_file.substr(whole_file.rfind('/') + 6);
      exporters::MeshFileStream file(path, format);
      REQUIRE(join_tiles_streaming(context, folder, file.sink()).ok());
      CHECK(!std::filesystem::exists(path));  // only once finished
      REQUIRE(file.finish().ok());
      CHECK(file_bytes(path) == file_bytes(whole_file));
    }
  }
}

TEST_CASE("a streaming join runs again the tiles whose halo asked for other arcs and sends the untiled mesh") {
  Balls balls;
  REQUIRE(importers::import_balls_file(std::string(BALLMESH_SHARED_DATA) + "/molecules/apbs-ubq.pqr", {}, balls).ok());
  const std::string folder = folder_for("reruns");
  plan_and_build(balls.xyzr, MeshMode::Paper, 64, folder);
  Context context;
  Collected got;
  TileJoinReport report;
  BuildStats stats;
  REQUIRE(join_tiles_streaming(context, folder, got.sink(), &stats, &report).ok());
  CHECK(report.reruns > 0);
  CHECK(stats.tile_reruns == report.reruns);
  BuildOptions o;
  o.mode = MeshMode::Paper;
  Mesh untiled;
  REQUIRE(build_mesh(context, BallsView::from_doubles(balls.xyzr.data(), balls.xyzr.size() / 4), o, untiled).ok());
  require_same_mesh(got.mesh, untiled);
}

TEST_CASE("a streaming join refuses a damaged tile as the whole-mesh check does and sends nothing") {
  const std::vector<double> xyzr = test::random_blob(3000, 5);
  const std::string folder = folder_for("damaged");
  plan_and_build(xyzr, MeshMode::Tolerance, 3, folder);
  detail::PlanHeader header;
  std::vector<detail::PlanTile> index;
  REQUIRE(detail::read_plan(folder, header, index).ok());
  detail::TileOutput tile;
  bool found = false;
  REQUIRE(detail::read_tile_output(folder, header, 1, tile, found).ok());
  REQUIRE(found);
  const detail::TileOutput intact = tile;
  // Writes `damaged` as tile 1 and joins streaming: the status and whether the sink began.
  struct Joined {
    Status status;
    int begins = 0;
  };
  auto join_damaged = [&](const detail::TileOutput& damaged) {
    REQUIRE(detail::write_tile_output(folder, header, 1, damaged).ok());
    Context context;
    Collected got;
    Joined j;
    j.status = join_tiles_streaming(context, folder, got.sink());
    j.begins = got.begins;
    return j;
  };

  // A triangle turned over, with its corners inside the tile (checked there) or all on a seam
  // (checked across the seams).
  for (const bool on_seam : {false, true}) {
    INFO((on_seam ? "on a seam" : "inside the tile"));
    std::size_t t = 0;
    auto corners_are = [&](std::size_t f, bool shared) {
      for (int c = 0; c < 3; ++c)
        if (bool(tile.shared[tile.triangles[3 * f + c]]) != shared) return false;
      return true;
    };
    while (t < tile.triangle_ball.size() && !corners_are(t, on_seam)) ++t;
    REQUIRE(t < tile.triangle_ball.size());
    tile = intact;
    std::swap(tile.triangles[3 * t + 1], tile.triangles[3 * t + 2]);
    const Joined streamed = join_damaged(tile);
    CHECK(streamed.status.code == StatusCode::MeshCheckFailed);
    CHECK(streamed.status.message.find("not a closed oriented manifold") != std::string::npos);
    CHECK(streamed.begins == 0);
    Context context;
    Mesh mesh;
    const Status whole = join_tiles(context, folder, mesh);
    CHECK(whole.code == StatusCode::MeshCheckFailed);
    CHECK(whole.message.find("not a closed oriented manifold") != std::string::npos);
    tile = intact;
  }

  // A seam vertex moved by one ulp no longer welds to its copy in the other tile: a hole.
  {
    std::size_t v = 0;
    while (v < tile.shared.size() && !tile.shared[v]) ++v;
    REQUIRE(v < tile.shared.size());
    tile.positions[v].x = std::nextafter(tile.positions[v].x, HUGE_VAL);
    const Joined streamed = join_damaged(tile);
    CHECK(streamed.status.code == StatusCode::MeshCheckFailed);
    CHECK(streamed.status.message.find("a triangle on one side only") != std::string::npos);
    CHECK(streamed.begins == 0);
    tile = intact;
  }

  // A vertex no triangle uses is in no tile's output: the file is damaged.
  {
    tile.positions.push_back(tile.positions[0]);
    tile.vertex_balls.insert(tile.vertex_balls.end(), {tile.vertex_balls[0], Mesh::no_ball, Mesh::no_ball});
    tile.shared.push_back(0);
    const Joined streamed = join_damaged(tile);
    CHECK(streamed.status.code == StatusCode::ParseError);
    CHECK(streamed.status.message.find("tile-1.bin: tile 1 holds vertex") != std::string::npos);
    CHECK(streamed.begins == 0);
    tile = intact;
  }

  // Triangles out of canonical order are refused where the file is read.
  {
    std::size_t t = 1;
    while (t < tile.triangle_ball.size() && tile.triangle_ball[t] == tile.triangle_ball[0]) ++t;
    REQUIRE(t < tile.triangle_ball.size());
    std::swap(tile.triangle_ball[0], tile.triangle_ball[t]);
    for (int c = 0; c < 3; ++c) std::swap(tile.triangles[c], tile.triangles[3 * t + c]);
    const Joined streamed = join_damaged(tile);
    CHECK(streamed.status.code == StatusCode::ParseError);
    CHECK(streamed.status.message.find("tile-1.bin") != std::string::npos);
    CHECK(streamed.begins == 0);
  }

  // Intact again, it joins; a sink that stops the join stops it.
  REQUIRE(detail::write_tile_output(folder, header, 1, intact).ok());
  Context context;
  Collected got;
  REQUIRE(join_tiles_streaming(context, folder, got.sink()).ok());
  MeshSink stopping = got.sink();
  stopping.vertices = [](void*, const double*, const std::uint32_t*, std::size_t) { return false; };
  CHECK(join_tiles_streaming(context, folder, stopping).code == StatusCode::Cancelled);
  MeshSink incomplete;
  CHECK(join_tiles_streaming(context, folder, incomplete).code == StatusCode::InvalidArgument);
}

TEST_CASE("a mesh file stream leaves nothing behind unless finished with every piece it announced") {
  const std::string folder = folder_for("file");
  std::filesystem::create_directories(folder);
  const std::string path = folder + "/mesh.ply";
  const double p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::uint32_t b[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  const std::uint32_t t[3] = {0, 1, 2}, tb[1] = {0}, past[3] = {0, 1, 3};
  {
    exporters::MeshFileStream file(path, exporters::MeshFileFormat::Ply);
    MeshSink s = file.sink();
    REQUIRE(s.begin(s.user, 3, 2));
    REQUIRE(s.vertices(s.user, p, b, 3));
    REQUIRE(s.triangles(s.user, t, tb, 1));
    CHECK(file.finish().code == StatusCode::InvalidArgument);  // one triangle short
  }
  {
    exporters::MeshFileStream file(path, exporters::MeshFileFormat::Obj);
    MeshSink s = file.sink();
    REQUIRE(s.begin(s.user, 3, 1));
    REQUIRE(s.vertices(s.user, p, b, 3));
    CHECK(!s.triangles(s.user, past, tb, 1));  // a corner past the vertices
    CHECK(file.status().code == StatusCode::InvalidArgument);
    CHECK(!file.finish().ok());
  }
  {
    exporters::MeshFileStream file(path, exporters::MeshFileFormat::Ply);
    MeshSink s = file.sink();
    REQUIRE(s.begin(s.user, 3, 1));
    CHECK(!s.triangles(s.user, t, tb, 1));  // before the vertices
  }
  // Nothing was written, not even a temporary file.
  CHECK(std::filesystem::is_empty(folder));
  {
    exporters::MeshFileStream file(folder + "/no/such/folder/mesh.ply", exporters::MeshFileFormat::Ply);
    MeshSink s = file.sink();
    CHECK(!s.begin(s.user, 3, 1));
    CHECK(file.status().code == StatusCode::IoError);
    CHECK(file.status().message.find("no/such/folder") != std::string::npos);
  }
  {
    exporters::MeshFileStream file(path, exporters::MeshFileFormat::Obj);
    MeshSink s = file.sink();
    REQUIRE(s.begin(s.user, 3, 1));
    REQUIRE(s.vertices(s.user, p, b, 3));
    REQUIRE(s.triangles(s.user, t, tb, 1));
    REQUIRE(file.finish().ok());
  }
  CHECK(file_bytes(path) == "# written by ballmesh\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  std::filesystem::remove_all(folder);
}
