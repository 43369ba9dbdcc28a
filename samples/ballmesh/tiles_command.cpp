// SPDX-License-Identifier: GPL-3.0-or-later
#include "tiles_command.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <system_error>
#include <vector>

#include <ballmesh/context.h>
#include <ballmesh/exporters/file.h>
#include <ballmesh/exporters/mesh_stream.h>
#include <ballmesh/exporters/obj.h>
#include <ballmesh/exporters/ply.h>
#include <ballmesh/exporters/tileset.h>
#include <ballmesh/importers/ball_stream.h>
#include <ballmesh/parallel.h>
#include <ballmesh/tiles.h>
#include <ballmesh/validate.h>

#include "cli_text.h"
#include "convert.h"

namespace ballmesh::cli {
namespace {

// The process's peak resident memory so far, in MiB (what a tile process must fit in).
double peak_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

// A figure for people: `digits` after the point.
std::string fixed(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

struct Threads {
  TbbParallel parallel;
  ContextHooks hooks;
  explicit Threads(int threads) : parallel{threads} { use_tbb(hooks, parallel); }
};

// What a plan holds, said as the user asked (JSON or text).
int report_plan(const TilesPlanSettings& s, const TilePlanInfo& info, double seconds, std::ostream& out) {
  std::uint64_t read = 0;
  std::uint32_t largest = 0;
  for (std::uint32_t k = 0; k < info.tiles; ++k) {
    read += info.tile_balls[k];
    largest = std::max(largest, info.tile_balls[k]);
  }
  if (s.json) {
    out << "{\"plan\": " << json_string(s.plan) << ", \"balls\": " << info.balls << ", \"tiles\": " << info.tiles
        << ", \"tile_balls_max\": " << largest << ", \"halo_fraction\": " << num(double(read) / info.balls - 1.0)
        << ", \"tolerance\": " << num(info.tolerance_used) << ", \"seconds\": " << num(seconds)
        << ", \"peak_mib\": " << num(peak_mib()) << "}\n";
  } else if (!s.quiet) {
    out << s.plan << ": " << info.balls << " balls in " << info.tiles << " tiles; a tile process reads at most "
        << largest << " balls (halos add " << fixed(100.0 * (double(read) / info.balls - 1.0), 1)
        << "% over all tiles)\n"
        << "next: ballmesh tiles build " << s.plan << " K   (for K in 0.." << info.tiles - 1
        << "), then ballmesh tiles join " << s.plan << " OUTPUT\n";
  }
  return kExitOk;
}

// A .xyzr file as plan_tiles_streaming reads it.
std::size_t read_xyzr(void* user, double* xyzr, std::size_t max, Status* error) {
  auto* stream = static_cast<importers::XyzrStream*>(user);
  const std::size_t got = stream->read(xyzr, max);
  if (!stream->status().ok()) *error = stream->status();
  return got;
}

}  // namespace

int tiles_plan(const TilesPlanSettings& s, std::ostream& out, std::ostream& err) {
  if ((s.build.tiles == 0) == (s.tile_balls == 0)) {
    err << "ballmesh: error: tiles plan: give --tiles N or --tile-balls N (one of them)\n";
    return kExitUsage;
  }
  const auto t0 = std::chrono::steady_clock::now();
  Threads threads(s.threads);
  Context context(threads.hooks);
  TilePlanInfo info;
  // Balls that fit in --memory with their meeting balls (kPlanBytesPerBall) are planned in
  // memory (plan_tiles: faster, above all with small tiles). Others stream to the plan
  // (plan_tiles_streaming), which holds neither them nor their meeting balls: an .xyzr file a
  // piece at a time, any other format read whole and handed over from memory. The plan is
  // the same bytes either way (ballmesh/tiles.h).
  constexpr std::uint64_t kPlanBytesPerBall = 360;  // plan_tiles' peak: 351 for the 20M packing
  constexpr std::uint64_t kXyzrLineBytes = 16;      // fewer than most .xyzr lines hold
  const std::uint64_t memory = s.memory_mib << 20;
  auto too_many_tiles = [&](std::uint64_t tiles, std::uint64_t n) {
    err << "ballmesh: error: " << s.input << ": " << tiles << " tiles asked for " << n
        << " balls (at most one tile per ball)\n";
    return kExitUsage;
  };
  struct Source {
    std::unique_ptr<importers::XyzrStream> stream;
    Balls balls;
    std::size_t at = 0;  // balls handed over
  } source;
  BallReader reader;
  std::error_code size_error;
  const std::uint64_t file_bytes = std::filesystem::file_size(s.input, size_error);
  const bool stream_file =
      importers::reads_as_xyzr(s.input, s.import) &&
      (s.stream || size_error || file_bytes > s.import.max_bytes ||
       file_bytes / kXyzrLineBytes * kPlanBytesPerBall > memory);
  if (stream_file) {
    source.stream = std::make_unique<importers::XyzrStream>(s.input, s.import);
    reader = BallReader{&read_xyzr, source.stream.get()};
    reader.fraction_read = [](void* user) { return static_cast<importers::XyzrStream*>(user)->fraction_read(); };
  } else {
    if (Status st = importers::import_balls_file(s.input, s.import, source.balls); !st.ok()) {
      err << "ballmesh: error: " << st.message << "\n";
      return kExitInput;
    }
    const std::size_t n = source.balls.size();
    if (!s.stream && n * kPlanBytesPerBall <= memory) {
      BuildOptions build = s.build;
      if (s.tile_balls > 0) build.tiles = std::uint32_t(std::max<std::size_t>(1, (n + s.tile_balls - 1) / s.tile_balls));
      if (build.tiles > n) return too_many_tiles(build.tiles, n);
      if (Status st = plan_tiles(context, source.balls.view(), build, s.plan, &info); !st.ok()) {
        err << "ballmesh: error: " << s.input << ": tiles plan: " << st.message << "\n";
        return st.code == StatusCode::IoError ? kExitOutput : kExitBuild;
      }
      return report_plan(s, info, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), out);
    }
    reader.user = &source;
    reader.read = [](void* user, double* xyzr, std::size_t max, Status*) {
      auto* from = static_cast<Source*>(user);
      const std::size_t n = std::min(max, from->balls.size() - from->at);
      std::copy_n(from->balls.xyzr.begin() + std::ptrdiff_t(4 * from->at), 4 * n, xyzr);
      from->at += n;
      return n;
    };
    reader.fraction_read = [](void* user) {
      const auto* from = static_cast<const Source*>(user);
      return double(from->at) / double(std::max<std::size_t>(from->balls.size(), 1));
    };
  }
  StreamingPlanOptions streaming;
  streaming.tile_balls = s.tile_balls;
  streaming.memory_bytes = memory;
  if (Status st = plan_tiles_streaming(context, reader, s.build, streaming, s.plan, &info); !st.ok()) {
    if (source.stream && !source.stream->status().ok()) {
      err << "ballmesh: error: " << st.message << "\n";
      return kExitInput;
    }
    // More tiles than balls, known once every ball is counted.
    const std::uint64_t n = source.stream ? source.stream->balls() : source.balls.size();
    const std::uint64_t tiles = s.tile_balls > 0 ? (n + s.tile_balls - 1) / s.tile_balls : s.build.tiles;
    if (st.code == StatusCode::InvalidArgument && n > 0 && tiles > n) return too_many_tiles(tiles, n);
    err << "ballmesh: error: " << s.input << ": tiles plan: " << st.message << "\n";
    return st.code == StatusCode::IoError ? kExitOutput : kExitBuild;
  }
  return report_plan(s, info, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), out);
}


int tiles_build(const TilesBuildSettings& s, std::ostream& out, std::ostream& err) {
  TilePlanInfo info;
  if (Status st = read_tile_plan(s.plan, info); !st.ok()) {
    err << "ballmesh: error: " << st.message << "\n";
    return kExitInput;
  }
  if (s.tile >= std::int64_t(info.tiles)) {
    err << "ballmesh: error: " << s.plan << ": tile " << s.tile << " is not in the plan, whose tiles are 0 to "
        << info.tiles - 1 << "\n";
    return kExitUsage;
  }
  Threads threads(s.threads);
  Context context(threads.hooks);
  const std::uint32_t first = s.tile < 0 ? 0 : std::uint32_t(s.tile);
  const std::uint32_t last = s.tile < 0 ? info.tiles : first + 1;
  for (std::uint32_t k = first; k < last; ++k) {
    BuildStats stats;
    if (Status st = build_tile(context, s.plan, k, &stats); !st.ok()) {
      err << "ballmesh: error: " << s.plan << ": " << st.message << "\n";
      return st.code == StatusCode::ParseError ? kExitInput : st.code == StatusCode::IoError ? kExitOutput : kExitBuild;
    }
    if (s.json)
      out << "{\"tile\": " << k << ", \"owned_balls\": " << info.owned_balls[k] << ", \"tile_balls\": "
          << info.tile_balls[k] << ", \"patches\": " << stats.patches << ", \"seconds\": " << num(stats.seconds_total)
          << ", \"peak_mib\": " << num(peak_mib()) << "}\n";
    else if (!s.quiet)
      out << s.plan << ": tile " << k << ": " << info.owned_balls[k] << " balls owned, " << info.tile_balls[k]
          << " read, " << stats.patches << " patches in " << fixed(stats.seconds_total, 2) << " s (peak "
          << fixed(peak_mib(), 0) << " MiB)\n";
  }
  return kExitOk;
}

int tiles_join(const TilesJoinSettings& s, std::ostream& out, std::ostream& err) {
  const std::string ext = lower_extension(s.output);
  const bool tileset = ext == "json";
  if (!tileset && ext != "ply" && ext != "obj" && ext != "glb" && ext != "gltf") {
    err << "ballmesh: error: " << s.output << ": the join writes .ply, .obj, .glb, .gltf or a tileset (.json)\n";
    return kExitUsage;
  }
  if (s.single_mesh && ext != "glb" && ext != "gltf") {
    err << "ballmesh: error: " << s.output
        << ": --single-mesh writes .glb or .gltf (a .ply or .obj is one mesh anyway)\n";
    return kExitUsage;
  }
  Threads threads(s.threads);
  Context context(threads.hooks);
  Mesh mesh;
  BuildStats stats;
  TileJoinReport report;
  std::vector<double> xyzr;
  auto join_failed = [&](const Status& st) {
    err << "ballmesh: error: " << s.plan << ": tiles join: " << st.message << "\n";
    // Missing tiles and unreadable files are the input's fault; anything else the build's.
    return report.missing_tiles > 0 || st.code == StatusCode::ParseError || st.code == StatusCode::IoError ? kExitInput
                                                                                                         : kExitBuild;
  };
  // PLY and OBJ stream to the file: the join then holds neither the mesh nor the balls. The
  // validator needs both, so --validate joins in memory.
  const bool streamed = (ext == "ply" || ext == "obj") && !s.validate;
  if (streamed) {
    exporters::MeshFileStream file(s.output, ext == "obj"  ? exporters::MeshFileFormat::Obj
                                             : s.ascii_ply ? exporters::MeshFileFormat::AsciiPly
                                                           : exporters::MeshFileFormat::Ply);
    if (Status st = file.status(); !st.ok()) {  // said before the join, not after it
      err << "ballmesh: error: " << st.message << "\n";
      return kExitOutput;
    }
    if (Status st = join_tiles_streaming(context, s.plan, file.sink(), &stats, &report); !st.ok()) {
      if (Status why = file.status(); !why.ok()) {
        err << "ballmesh: error: " << why.message << "\n";
        return kExitOutput;
      }
      return join_failed(st);
    }
    if (Status st = file.finish(); !st.ok()) {
      err << "ballmesh: error: " << st.message << "\n";
      return kExitOutput;
    }
  } else if (Status st = join_tiles(context, s.plan, mesh, &stats, &report, &xyzr); !st.ok()) {
    return join_failed(st);
  }
  const BallsView balls = BallsView::from_doubles(xyzr.data(), xyzr.size() / 4);
  ValidationReport validation;
  if (s.validate) {
    ValidationOptions vo;
    vo.max_error = s.max_error > 0 ? s.max_error : stats.tolerance_used > 0 ? stats.tolerance_used : 1e-3 * stats.diagonal;
    if (Status st = validate_mesh(context, balls, mesh, vo, validation); !st.ok()) {
      err << "ballmesh: error: " << s.plan << ": validation: " << st.message << "\n";
      return kExitBuild;
    }
  }
  // The glTF records and encodes as `ballmesh convert` does, so with --single-mesh the bytes
  // are the same.
  exporters::GltfOptions g = s.gltf;
  g.binary = ext != "gltf";
  g.ball_count = stats.balls;
  g.mode = stats.tolerance_used > 0 ? "tolerance" : "paper";
  g.tolerance = stats.tolerance_used;
  if (s.validate) g.measured_error = validation.deviation_max;
  if (g.max_position_error == 0)
    g.max_position_error = stats.tolerance_used > 0 ? 0.1 * stats.tolerance_used : 1e-4 * stats.diagonal;
  Status saved;
  exporters::TilesetReport tiles_report;
  if (streamed) {
    saved = Status::success();  // written above
  } else if (tileset) {
    exporters::TilesetOptions to;
    to.gltf = g;
    to.error = stats.tolerance_used > 0 ? stats.tolerance_used
               : s.validate             ? validation.deviation_max
                                        : 1e-3 * stats.diagonal;
    saved = exporters::write_tileset(s.output, mesh, balls, report.ball_tile, stats.tiles, to, &tiles_report);
  } else if ((ext == "glb" || ext == "gltf") && s.single_mesh) {
    saved = exporters::write_gltf(s.output, mesh, balls, g);
  } else if (ext == "glb" || ext == "gltf") {
    // A mesh and node per tile, named after it (a tile whose balls are all hidden has none).
    std::vector<std::uint32_t> triangle_tile(mesh.triangle_count());
    for (std::size_t t = 0; t < triangle_tile.size(); ++t) triangle_tile[t] = report.ball_tile[mesh.triangle_ball[t]];
    std::vector<std::string> names;
    for (std::uint32_t k = 0; k < stats.tiles; ++k) names.push_back("tile " + std::to_string(k));
    saved = exporters::write_gltf_parts(s.output, mesh, balls, triangle_tile, names, g);
  } else if (ext == "obj") {
    saved = exporters::write_obj(s.output, mesh);
  } else {
    saved = exporters::write_ply(s.output, mesh, exporters::PlyOptions{!s.ascii_ply});
  }
  if (!saved.ok()) {
    err << "ballmesh: error: " << saved.message << "\n";
    return saved.code == StatusCode::Unsupported ? kExitUsage : kExitOutput;
  }
  const Topology& t = stats.topology;
  if (s.json) {
    out << "{\"output\": " << json_string(s.output) << ", \"balls\": " << stats.balls << ", \"tiles\": " << stats.tiles
        << ", \"reruns\": " << report.reruns << ", \"vertices\": " << report.vertices
        << ", \"triangles\": " << report.triangles << ", \"topology\": {\"components\": " << t.components
        << ", \"tunnels\": " << t.tunnels << ", \"voids\": " << t.voids << "}, \"tolerance\": "
        << num(stats.tolerance_used) << ", \"seconds\": " << num(stats.seconds_total)
        << ", \"peak_mib\": " << num(peak_mib());
    if (tileset) out << ", \"tileset_tiles\": " << tiles_report.tiles << ", \"bytes\": " << tiles_report.bytes;
    if (s.validate)
      out << ", \"validation\": {\"passed\": " << (validation.passed ? "true" : "false")
          << ", \"deviation_max\": " << num(validation.deviation_max) << "}";
    out << "}\n";
  } else if (!s.quiet) {
    out << s.output << ": " << report.triangles << " triangles from " << stats.tiles << " tiles ("
        << report.reruns << " run again); " << t.components << " components, " << t.tunnels << " tunnels, " << t.voids
        << " voids\n";
    if (tileset) out << "tileset: " << tiles_report.tiles << " tiles with content, " << tiles_report.bytes << " bytes\n";
    if (s.validate)
      out << "validation: " << (validation.passed ? "passed" : "FAILED") << ", deviation max "
          << num(validation.deviation_max) << (validation.passed ? "" : " (" + validation.failures + ")") << "\n";
  }
  return s.validate && !validation.passed ? kExitInvalid : kExitOk;
}

int tiles_slurm(const TilesSlurmSettings& s, std::ostream& out, std::ostream& err) {
  TilePlanInfo info;
  if (Status st = read_tile_plan(s.plan, info); !st.ok()) {
    err << "ballmesh: error: " << st.message << "\n";
    return kExitInput;
  }
  std::error_code ec;
  const std::string plan = std::filesystem::absolute(s.plan, ec).lexically_normal().string();
  std::string exe = s.ballmesh;
  if (exe.empty()) exe = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  const std::string folder = s.script.empty() ? plan + "/slurm" : s.script;
  const std::string output = s.output.empty() ? plan + "/mesh.ply" : s.output;
  std::filesystem::create_directories(folder, ec);
  if (ec) {
    err << "ballmesh: error: " << folder << ": cannot create the folder: " << ec.message() << "\n";
    return kExitOutput;
  }
  // Memory per task: the largest tile's balls at 3 KiB each, above the 2.1 KiB per ball a
  // whole build of the loose random union peaks at (README "Performance"), and at least 1 GiB.
  std::uint32_t largest = 0;
  for (const std::uint32_t b : info.tile_balls) largest = std::max(largest, b);
  const std::uint64_t mem_mib = std::max<std::uint64_t>(1024, (3ull * largest + 1023) / 1024);
  auto quote = [](const std::string& v) {
    std::string q = "'";
    for (const char c : v) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  std::string head = "#!/bin/bash\n# Written by `ballmesh tiles slurm` for the plan " + plan + " (" +
                     std::to_string(info.balls) + " balls, " + std::to_string(info.tiles) + " tiles).\n";
  std::string tiles = head + "#SBATCH --job-name=ballmesh-tiles\n#SBATCH --array=0-" + std::to_string(info.tiles - 1) +
                      (s.max_parallel ? "%" + std::to_string(s.max_parallel) : std::string()) +
                      "\n#SBATCH --cpus-per-task=" + std::to_string(s.cpus) + "\n#SBATCH --mem=" +
                      std::to_string(mem_mib) + "M\n#SBATCH --time=" + s.time + "\n#SBATCH --output=" + folder +
                      "/tile-%a.log\n" + (s.partition.empty() ? "" : "#SBATCH --partition=" + s.partition + "\n") +
                      "set -euo pipefail\n: \"${SLURM_ARRAY_TASK_ID:?submit this with sbatch (one array task per tile)}\"\n"
                      "exec " + quote(exe) + " tiles build " + quote(plan) +
                      " \"$SLURM_ARRAY_TASK_ID\" --threads \"${SLURM_CPUS_PER_TASK:-1}\" --json\n";
  std::string join = head + "#SBATCH --job-name=ballmesh-join\n#SBATCH --cpus-per-task=" + std::to_string(s.cpus) +
                     "\n#SBATCH --time=" + s.time + "\n#SBATCH --output=" + folder + "/join.log\n" +
                     (s.partition.empty() ? "" : "#SBATCH --partition=" + s.partition + "\n") +
                     "set -euo pipefail\nexec " + quote(exe) + " tiles join " + quote(plan) + " " + quote(output) +
                     " --threads \"${SLURM_CPUS_PER_TASK:-1}\" --json\n";
  std::string submit = "#!/bin/bash\n# Submits the tiles as a job array, then the join once every tile succeeded.\n"
                       "set -euo pipefail\nhere=$(cd \"$(dirname \"$0\")\" && pwd)\n"
                       "tiles=$(sbatch --parsable \"$@\" \"$here/tiles.sbatch\")\n"
                       "join=$(sbatch --parsable \"$@\" --dependency=afterok:\"${tiles%%;*}\" \"$here/join.sbatch\")\n"
                       "echo \"tiles: job ${tiles%%;*}, join: job ${join%%;*}\"\n";
  for (const auto& [name, text] : {std::pair<std::string, const std::string*>{"tiles.sbatch", &tiles},
                                   {"join.sbatch", &join}, {"submit.sh", &submit}}) {
    const std::string path = folder + "/" + name;
    if (Status st = exporters::write_file(path, *text); !st.ok()) {
      err << "ballmesh: error: " << st.message << "\n";
      return kExitOutput;
    }
    std::filesystem::permissions(path, std::filesystem::perms::owner_exec | std::filesystem::perms::group_exec |
                                           std::filesystem::perms::others_exec,
                                 std::filesystem::perm_options::add, ec);
  }
  if (!s.quiet)
    out << folder << "/submit.sh submits " << info.tiles << " array tasks (" << mem_mib << " MiB, " << s.cpus
      << " CPUs each) and the join to " << output << "\n";
  return kExitOk;
}

}  // namespace ballmesh::cli
