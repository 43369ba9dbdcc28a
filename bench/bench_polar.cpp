// SPDX-License-Identifier: GPL-3.0-or-later
// The seed paper's Table 1, redone: unions of inner polar balls of surfaces (the shared
// meshes, a torus and a two-holed torus), meshed in both modes.
//
//   bench_polar [--repeat N] [--threads T] [--data DIR] [--json FILE]
//
// Per surface: samples, distinct balls, the inside test used, the time to make the balls;
// per mode: patches (connected exposed sphere regions) and loops (their boundary cycles: one
// face of the seed per loop, as its traversal goes around a hull vertex once per cycle),
// both over balls, triangles, the median build time of N runs, the sampled two-sided
// distance to the input surface (max and mean, in units of the surface's bounding-box
// diagonal), and the genus of the mesh against the surface's.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/exporters/file.h>
#include <ballmesh/importers/polar_balls.h>
#include <ballmesh/mesh_topology.h>
#include <ballmesh/parallel.h>
#include <ballmesh/surface.h>

#include "surfaces.h"

using namespace ballmesh;

namespace {

struct Surface {
  std::string name;
  Mesh mesh;
  std::uint32_t samples;  // chosen for 3k-6k balls, the seed's sizes
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3, threads = 0;
  std::string data = BALLMESH_SHARED_DATA, json_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--repeat" && has) repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--threads" && has) threads = std::max(0, std::atoi(argv[++i]));
    else if (a == "--data" && has) data = argv[++i];
    else if (a == "--json" && has) json_path = argv[++i];
    else {
      std::fprintf(stderr, "bench_polar: unknown argument %s (see the comment at the top of bench_polar.cpp)\n", argv[i]);
      return 1;
    }
  }
  std::vector<Surface> surfaces;
  surfaces.push_back({"torus (self-made)", test::torus_mesh(), 4000});
  surfaces.push_back({"two-holed torus (self-made)", test::two_holed_torus_mesh(), 6000});
  for (const char* file : {"meshes/spot.obj", "meshes/fandisk.obj", "meshes/rocker-arm.obj", "meshes/stanford-bunny.obj",
                           "ma/camilaceles-hand.off", "ma/chuyiyao-dolphin.off"}) {
    importers::SurfaceInput in;
    if (Status st = importers::import_surface_file(data + "/" + file, in); !st.ok()) {
      std::printf("# %s: %s, skipped\n", file, st.message.c_str());
      continue;
    }
    Mesh m;
    m.positions = in.positions;
    m.triangles = in.triangles;
    surfaces.push_back({file, m, 4000});
  }

  TbbParallel parallel{threads};
  ContextHooks hooks;
  use_tbb(hooks, parallel);
  std::printf("# threads %d (0 = all cores), build times are medians of %d; distances over the surface's diagonal\n",
              threads, repeat);
  std::printf("| surface | genus | samples | balls | inside | balls s | mode | patches | /ball | loops | /ball | triangles "
              "| build s | dist max | dist mean | mesh genus |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::string json = "[";
  for (const Surface& sf : surfaces) {
    const MeshTopologyReport input_topology = analyze_mesh_topology(sf.mesh);
    const std::string genus = input_topology.closed_manifold() ? std::to_string(input_topology.total_genus) : "open";
    importers::SurfaceInput in;
    in.positions = sf.mesh.positions;
    in.triangles = sf.mesh.triangles;
    importers::PolarBallOptions po;
    po.samples = sf.samples;
    importers::PolarBallReport report;
    Balls balls;
    const auto t0 = std::chrono::steady_clock::now();
    if (Status st = importers::polar_balls(in, po, balls, &report); !st.ok()) {
      std::printf("# %s: %s\n", sf.name.c_str(), st.message.c_str());
      continue;
    }
    const double polar_seconds = seconds_since(t0);
    for (const MeshMode mode : {MeshMode::Tolerance, MeshMode::Paper}) {
      Context context(hooks);
      BuildOptions o;
      o.mode = mode;
      Mesh mesh;
      BuildStats stats;
      std::vector<double> times;
      for (int r = 0; r < repeat; ++r) {
        const auto t = std::chrono::steady_clock::now();
        if (Status st = build_mesh(context, balls.view(), o, mesh, &stats); !st.ok()) {
          std::printf("# %s: build failed: %s\n", sf.name.c_str(), st.message.c_str());
          return 1;
        }
        times.push_back(seconds_since(t));
      }
      std::sort(times.begin(), times.end());
      const double median = times[times.size() / 2];
      SurfaceDistanceReport d;
      if (Status st = surface_distance(context, mesh, sf.mesh, SurfaceDistanceOptions{}, d); !st.ok()) {
        std::printf("# %s: distance failed: %s\n", sf.name.c_str(), st.message.c_str());
        return 1;
      }
      const MeshTopologyReport topo = analyze_mesh_topology(mesh);
      const double diag = d.diagonal > 0 ? d.diagonal : 1;
      const double max_rel = d.max() / diag, mean_rel = 0.5 * (d.a_to_b_mean + d.b_to_a_mean) / diag;
      const char* mode_name = mode == MeshMode::Paper ? "paper" : "tolerance";
      std::printf("| %s | %s | %zu | %zu | %s | %.3f | %s | %u | %.2f | %u | %.2f | %zu | %.3f | %.4f | %.5f | %u%s |\n",
                  sf.name.c_str(), genus.c_str(), report.samples, balls.size(), importers::inside_test_name(report.inside),
                  polar_seconds, mode_name, stats.patches, double(stats.patches) / double(balls.size()), stats.loops,
                  double(stats.loops) / double(balls.size()), mesh.triangle_count(), median, max_rel, mean_rel,
                  topo.total_genus, topo.shells > 1 ? (" (" + std::to_string(topo.shells) + " shells)").c_str() : "");
      std::fflush(stdout);
      char row[768];
      std::snprintf(row, sizeof row,
                    "%s{\"surface\": \"%s\", \"genus\": \"%s\", \"samples\": %zu, \"balls\": %zu, \"hidden\": %u, \"inside\": \"%s\", "
                    "\"polar_seconds\": %.6f, \"mode\": \"%s\", \"patches\": %u, \"loops\": %u, \"triangles\": %zu, "
                    "\"build_seconds\": %.6f, \"distance_max\": %.6g, \"distance_mean\": %.6g, \"diagonal\": %.6g, "
                    "\"mesh_genus\": %u, \"mesh_shells\": %u}",
                    json.size() > 1 ? ",\n " : "", sf.name.c_str(), genus.c_str(), report.samples, balls.size(),
                    stats.hidden_balls, importers::inside_test_name(report.inside), polar_seconds, mode_name, stats.patches,
                    stats.loops, mesh.triangle_count(), median, d.max(), 0.5 * (d.a_to_b_mean + d.b_to_a_mean), diag,
                    topo.total_genus, topo.shells);
      json += row;
    }
  }
  json += "]\n";
  if (!json_path.empty()) {
    if (Status st = exporters::write_file(json_path, json); !st.ok()) {
      std::fprintf(stderr, "bench_polar: %s\n", st.message.c_str());
      return 1;
    }
  }
  return 0;
}
