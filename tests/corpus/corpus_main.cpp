// SPDX-License-Identifier: GPL-3.0-or-later
// ballmesh_corpus: meshes a corpus of unions in both modes and checks each mesh the way a
// user needs it: it builds, passes the project's validator at its default threshold (paper
// mode: the largest radius, the bound of its coarse faces), has the union's topology with
// every shell facing the right way, no sliver, and vertices on their balls' spheres and on
// the union's boundary (within 1e-9 of the diagonal; "offset" prints both).
//
//   ballmesh_corpus [--data DIR] [--suite files|polar|random|all]... [--random-sizes N,N]
//                   [--seeds S,S] [--modes tolerance,paper] [--threads T] [--list]
//                   [--known FILE] [--only TEXT] [--skip TEXT] [--tiles N,N]
//                   [--tiles-max-balls N]
//
// --tiles also builds every case (of at most --tiles-max-balls balls) in N tiles and fails
// it unless the mesh is the untiled one, array for array, with the same topology and counts,
// without falling back to one tile (DESIGN.md §8).
// Prints one line per case and mode, then "corpus: N passed, M failed"; exits 1 on a failure.
// --known names cases that fail today ("name | mode" per line, # comments): they are still
// run and reported, as KNOWN, and do not fail the run; one that passes is reported as FIXED
// (take it off the list). The list is the open defects, not a way to hide them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/mesh_topology.h>
#include <ballmesh/parallel.h>
#include <ballmesh/validate.h>

#include "corpus_cases.h"

using namespace ballmesh;

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at <= s.size()) {
    const std::size_t comma = std::min(s.find(',', at), s.size());
    if (comma > at) out.push_back(s.substr(at, comma - at));
    at = comma + 1;
  }
  return out;
}

struct Outcome {
  bool passed = false;
  std::string why;
  std::size_t triangles = 0;
  std::uint32_t filled_voids = 0;
  double build_seconds = 0, check_seconds = 0, offset = 0, boundary_offset = 0;
};

// The sliver bound of build.h, computed here on its own.
double sliver_bound(double r, double diagonal) {
  const double s = std::min(r, 1e-2 * diagonal);
  return 1e-8 * s * s;
}

Outcome check(Context& context, const Balls& balls, MeshMode mode, Mesh& mesh, BuildStats& stats) {
  Outcome o;
  BuildOptions options;
  options.mode = mode;
  options.tiles = 1;
  const auto t0 = std::chrono::steady_clock::now();
  const Status s = build_mesh(context, balls.view(), options, mesh, &stats);
  o.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!s.ok()) {
    // The self-check's messages already say "mesh check failed".
    const std::string code = status_code_name(s.code);
    o.why = "build: " + (s.message.rfind(code, 0) == 0 ? s.message : code + ": " + s.message);
    return o;
  }
  o.triangles = mesh.triangle_count();
  o.filled_voids = stats.filled_voids;
  std::string why;
  auto fail = [&](const std::string& w) { why += (why.empty() ? "" : "; ") + w; };
  if (mode == MeshMode::Tolerance && std::fabs(stats.tolerance_used - 1e-3 * stats.diagonal) > 1e-12 * stats.diagonal)
    fail("tolerance used " + std::to_string(stats.tolerance_used) + " is not the requested 1e-3 of the diagonal");

  // Orientation of every shell, independently of the validator's shell count.
  const MeshTopologyReport topo = analyze_mesh_topology(mesh);
  std::uint32_t out = 0, in = 0;
  for (const double v : topo.shell_volumes) (v > 0 ? out : in) += 1;
  // Voids below the merge scale are filled (BuildStats::filled_voids); the validator checks
  // that no more are missing than are that small.
  const std::uint32_t voids = stats.topology.voids - stats.filled_voids;
  if (out != stats.topology.components || in != voids)
    fail(std::to_string(out) + " outer and " + std::to_string(in) + " inner shells for " +
         std::to_string(stats.topology.components) + " components and " + std::to_string(voids) + " voids");

  // Slivers, and how far vertices are from the spheres they are on.
  std::size_t slivers = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::uint32_t* f = &mesh.triangles[3 * t];
    const double* a = &mesh.positions[3 * f[0]];
    const double* b = &mesh.positions[3 * f[1]];
    const double* c = &mesh.positions[3 * f[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double area = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    slivers += area < sliver_bound(balls.xyzr[4 * mesh.triangle_ball[t] + 3], stats.diagonal);
  }
  if (slivers) fail(std::to_string(slivers) + " slivers");
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = mesh.vertex_balls[3 * v + k];
      if (i == Mesh::no_ball) continue;
      const double* p = &mesh.positions[3 * v];
      const double* c = &balls.xyzr[4 * i];
      const double d = std::sqrt((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2]));
      o.offset = std::max(o.offset, std::fabs(d - c[3]) / stats.diagonal);
    }
  // The contact rule moves the surface by 1e-9 of a radius; merged points stay on their own
  // spheres: 1e-9 of the diagonal bounds both with the rounding.
  if (o.offset > 1e-9) fail("a vertex " + std::to_string(o.offset) + " of the diagonal off its sphere");

  ValidationOptions vo;
  if (mode == MeshMode::Paper) {
    double rmax = 0;
    for (std::size_t i = 0; i < balls.size(); ++i) rmax = std::max(rmax, balls.xyzr[4 * i + 3]);
    vo.max_error = rmax;
  }
  ValidationReport report;
  const auto t1 = std::chrono::steady_clock::now();
  const Status vs = validate_mesh(context, balls.view(), mesh, vo, report);
  o.check_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  if (!vs.ok()) fail(std::string("validate: ") + vs.message);
  else if (!report.passed) fail("validation: " + report.failures);
  // Off the union's boundary (not inside another ball either): the same bound.
  if (vs.ok() && report.vertex_offset_max > 1e-9 * stats.diagonal)
    fail("a vertex " + std::to_string(report.vertex_offset_max / stats.diagonal) +
         " of the diagonal off the union's boundary");
  o.boundary_offset = report.vertex_offset_max / stats.diagonal;
  o.why = why;
  o.passed = why.empty();
  return o;
}

// The same union built in `tiles` tiles must be the untiled mesh, array for array (DESIGN.md
// §8). Returns what differs, or empty; `note` says how the tiles went.
std::string check_tiled(Context& context, const Balls& balls, MeshMode mode, std::uint32_t tiles,
                        const Mesh& untiled, const BuildStats& untiled_stats, std::string& note) {
  BuildOptions options;
  options.mode = mode;
  options.tiles = tiles;
  Mesh mesh;
  BuildStats stats;
  const Status s = build_mesh(context, balls.view(), options, mesh, &stats);
  if (!s.ok()) return "tiles " + std::to_string(tiles) + ": " + s.message;
  // A build never has more tiles than balls.
  const std::uint32_t expected = std::uint32_t(std::min<std::size_t>(tiles, balls.size()));
  note += "  tiles " + std::to_string(tiles) +
          (stats.tiles != expected ? ": fell back" : stats.tile_reruns ? ": " + std::to_string(stats.tile_reruns) + " reruns" : ": ok");
  // A fallback gives the untiled mesh trivially: it is a failure of the tiles, which no case
  // of the corpus shows today.
  std::string why = stats.tiles != expected ? " fell back to one tile" : "";
  if (mesh.positions != untiled.positions) why += " positions";
  if (mesh.triangles != untiled.triangles) why += " triangles";
  if (mesh.triangle_ball != untiled.triangle_ball) why += " triangle_ball";
  if (mesh.vertex_balls != untiled.vertex_balls) why += " vertex_balls";
  const Topology &a = stats.topology, &b = untiled_stats.topology;
  if (a.components != b.components || a.tunnels != b.tunnels || a.voids != b.voids) why += " topology";
  if (stats.patches != untiled_stats.patches || stats.arcs != untiled_stats.arcs ||
      stats.boundary_vertices != untiled_stats.boundary_vertices || stats.hidden_balls != untiled_stats.hidden_balls ||
      stats.filled_voids != untiled_stats.filled_voids)
    why += " counts";
  return why.empty() ? why : "tiles " + std::to_string(tiles) + ":" + why;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = BALLMESH_SHARED_DATA;
  std::vector<std::string> suites, modes = {"tolerance", "paper"};
  std::vector<std::size_t> sizes = {20000, 50000};
  std::vector<std::uint64_t> seeds = {1};
  int threads = 0;
  std::vector<std::uint32_t> tile_counts;  // also build in these many tiles, and compare
  std::size_t tiles_max_balls = SIZE_MAX;  // but only cases of at most this many balls
  bool list = false;
  std::set<std::string> known;  // "name | mode" of the cases that fail today
  std::string only;             // run only the cases whose name holds this
  std::string skip;             // and not those whose name holds this
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&]() -> std::string {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "ballmesh_corpus: %s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++a];
    };
    if (arg == "--data") data = value();
    else if (arg == "--suite") suites.push_back(value());
    else if (arg == "--random-sizes") {
      sizes.clear();
      for (const std::string& x : split(value())) sizes.push_back(std::stoul(x));
    } else if (arg == "--seeds") {
      seeds.clear();
      for (const std::string& x : split(value())) seeds.push_back(std::stoull(x));
    } else if (arg == "--modes") modes = split(value());
    else if (arg == "--threads") threads = std::stoi(value());
    else if (arg == "--tiles-max-balls") tiles_max_balls = std::stoul(value());
    else if (arg == "--tiles") {
      for (const std::string& x : split(value())) tile_counts.push_back(std::uint32_t(std::stoul(x)));
    }
    else if (arg == "--list") list = true;
    else if (arg == "--only") only = value();
    else if (arg == "--skip") skip = value();
    else if (arg == "--known") {
      std::ifstream in(value());
      if (!in) {
        std::fprintf(stderr, "ballmesh_corpus: cannot read the known failures\n");
        return 2;
      }
      for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        const std::size_t bar = line.find(" | ");
        if (bar != std::string::npos) known.insert(line.substr(0, bar) + " | " + line.substr(bar + 3));
      }
    }
    else {
      std::fprintf(stderr, "ballmesh_corpus: unknown argument %s\n", arg.c_str());
      return 2;
    }
  }
  if (suites.empty()) suites = {"all"};
  auto wants = [&](const char* s) {
    return std::find(suites.begin(), suites.end(), s) != suites.end() ||
           std::find(suites.begin(), suites.end(), "all") != suites.end();
  };
  std::vector<corpus::Case> cases;
  if (wants("files"))
    for (auto& c : corpus::shared_file_cases(data)) cases.push_back(std::move(c));
  if (wants("polar"))
    for (auto& c : corpus::polar_cases(data)) cases.push_back(std::move(c));
  if (wants("random"))
    for (const std::uint64_t seed : seeds)
      for (const std::size_t n : sizes)
        for (const bool wide : {false, true}) cases.push_back(corpus::random_case(n, wide, seed));
  if (cases.empty()) {
    std::fprintf(stderr, "ballmesh_corpus: no cases (is %s there?)\n", data.c_str());
    return 2;
  }

  TbbParallel parallel{threads};
  ContextHooks hooks;
  use_tbb(hooks, parallel);
  Context context(hooks);
  std::size_t passed = 0, failed = 0, known_failed = 0, fell_back = 0;
  for (const corpus::Case& c : cases) {
    if (list) {
      std::printf("%s\n", c.name.c_str());
      continue;
    }
    if (!only.empty() && c.name.find(only) == std::string::npos) continue;
    if (!skip.empty() && c.name.find(skip) != std::string::npos) continue;
    Balls balls;
    const Status made = c.make(balls);
    if (!made.ok()) {
      std::printf("FAIL  %-52s input: %s\n", c.name.c_str(), made.message.c_str());
      ++failed;
      continue;
    }
    for (const std::string& m : modes) {
      const MeshMode mode = m == "paper" ? MeshMode::Paper : MeshMode::Tolerance;
      Mesh mesh;
      BuildStats stats;
      Outcome o = check(context, balls, mode, mesh, stats);
      std::string tiles_note;
      for (const std::uint32_t t : tile_counts) {
        if (!o.passed || balls.size() > tiles_max_balls) break;
        const std::string why = check_tiled(context, balls, mode, t, mesh, stats, tiles_note);
        if (!why.empty()) {
          o.passed = false;
          o.why = why;
        }
        fell_back += tiles_note.size() >= 11 && tiles_note.compare(tiles_note.size() - 11, 11, ": fell back") == 0;
      }
      const bool is_known = known.count(c.name + " | " + m) != 0;
      const char* verdict = o.passed ? (is_known ? "FIXED" : "ok  ") : (is_known ? "KNOWN" : "FAIL");
      std::printf("%s  %-52s %-9s %7zu balls %9zu triangles  build %7.3f s  check %6.2f s  offset %.1e/%.1e%s%s%s%s\n",
                  verdict, c.name.c_str(), m.c_str(), balls.size(), o.triangles,
                  o.build_seconds, o.check_seconds, o.offset, o.boundary_offset,
                  o.filled_voids ? ("  filled " + std::to_string(o.filled_voids) + " tiny voids").c_str() : "",
                  tiles_note.c_str(), o.passed ? "" : "  ", o.why.c_str());
      std::fflush(stdout);
      (o.passed ? passed : is_known ? known_failed : failed) += 1;
    }
  }
  if (list) return 0;
  if (!tile_counts.empty()) std::printf("corpus: %zu tiled builds fell back to one tile\n", fell_back);
  std::printf("corpus: %zu passed, %zu failed, %zu known failures\n", passed, failed, known_failed);
  return failed ? 1 : 0;
}
