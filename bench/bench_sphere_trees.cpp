// SPDX-License-Identifier: GPL-3.0-or-later
// Balls from surfaces against Bradshaw and O'Sullivan's sphere trees (../shared/data/sph/):
// for each tree beside the mesh it was made from, and each of its levels 1-3, the tree
// level's balls and ballmesh's surface balls with as many balls at most
// (SurfaceBallOptions::max_balls), side by side: the sampled two-sided distance from each
// union's mesh to the source surface (in units of its diagonal, the same measurement for
// both: a mesh at 1e-3 of the diagonal and SurfaceDistanceOptions's samples), and each
// union's Betti numbers against the surface's.
//
//   bench_sphere_trees [--data DIR] [--only NAME] [--max-samples N] [--json FILE]
//
// Adaptive sampling stops at --max-samples (default 20,000) per conversion; an unconverged
// union still gives its balls, and the table shows what they make.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/importers/import.h>
#include <ballmesh/importers/mesh_import.h>
#include <ballmesh/importers/surface_balls.h>
#include <ballmesh/parallel.h>
#include <ballmesh/surface.h>

using namespace ballmesh;

namespace {

struct Measured {
  std::size_t balls = 0;
  double distance = -1;  // over the diagonal; -1: no mesh
  Topology topology;
  std::string error;
};

Measured measure(Context& context, const Balls& balls, const Mesh& surface, double diagonal) {
  Measured m;
  m.balls = balls.size();
  BuildOptions o;
  o.tolerance = 1e-3 * diagonal;
  Mesh mesh;
  BuildStats stats;
  if (Status st = build_mesh(context, balls.view(), o, mesh, &stats); !st.ok()) {
    m.error = st.message;
    return m;
  }
  m.topology = stats.topology;
  SurfaceDistanceReport d;
  if (surface_distance(context, mesh, surface, SurfaceDistanceOptions{}, d).ok()) m.distance = d.max() / diagonal;
  return m;
}

std::string topology(const Topology& t) {
  return std::to_string(t.components) + "/" + std::to_string(t.tunnels) + "/" + std::to_string(t.voids);
}

bool same(const Topology& a, const Topology& b) {
  return a.components == b.components && a.tunnels == b.tunnels && a.voids == b.voids;
}

Mesh welded(const importers::SurfaceInput& s) {
  Mesh out;
  std::map<std::array<double, 3>, std::uint32_t> index;
  std::vector<std::uint32_t> remap(s.positions.size() / 3);
  for (std::size_t v = 0; v < remap.size(); ++v) {
    const std::array<double, 3> key{s.positions[3 * v], s.positions[3 * v + 1], s.positions[3 * v + 2]};
    const auto [it, added] = index.emplace(key, std::uint32_t(out.vertex_count()));
    if (added) out.positions.insert(out.positions.end(), key.begin(), key.end());
    remap[v] = it->second;
  }
  for (const std::uint32_t t : s.triangles) out.triangles.push_back(remap[t]);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = BALLMESH_SHARED_DATA, only, json_path;
  std::uint32_t max_samples = importers::SurfaceBallOptions{}.max_samples;  // adaptive sampling's limit, per mesh
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--data") && i + 1 < argc) data = argv[++i];
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
    else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json_path = argv[++i];
    else if (!std::strcmp(argv[i], "--max-samples") && i + 1 < argc) max_samples = std::uint32_t(std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: bench_sphere_trees [--data DIR] [--only NAME] [--max-samples N] [--json FILE]\n");
      return 1;
    }
  }
  const char* names[] = {"bunny-1500", "bunny-5000", "cow-1500", "cow-5000", "cup", "dragon-1500",
                         "dragon-5000", "lamp600", "lego", "shammy", "snakie", "teapot"};
  TbbParallel threads{0};
  ContextHooks hooks;
  use_tbb(hooks, threads);
  Context context(hooks);
  std::string json = "[";
  std::printf("%-12s %5s | %5s %10s %8s | %5s %9s %8s | %8s  %s\n", "tree", "level", "balls", "distance", "topology",
              "balls", "distance", "topology", "surface", "(distances over the diagonal, *: the tree moved to the mesh's box centre; topology b0/b1/b2)");
  for (const char* name : names) {
    if (!only.empty() && only != name) continue;
    importers::SurfaceInput s;
    if (Status st = importers::import_surface_file(data + "/sph/" + name + ".obj", s); !st.ok()) {
      std::printf("%-12s %s\n", name, st.message.c_str());
      continue;
    }
    const Mesh surface = welded(s);
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (std::size_t i = 0; i < surface.positions.size(); ++i) {
      lo[i % 3] = std::min(lo[i % 3], surface.positions[i]);
      hi[i % 3] = std::max(hi[i % 3], surface.positions[i]);
    }
    const double diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
    // The polar balls, once per mesh.
    importers::SurfaceBallOptions polar_options;
    polar_options.max_samples = max_samples;
    Balls polar;
    importers::SurfaceBallReport pr;
    auto start = std::chrono::steady_clock::now();
    if (Status st = importers::surface_balls(context, s, polar_options, polar, &pr); !st.ok()) {
      std::printf("%-12s surface balls: %s\n", name, st.message.c_str());
      continue;
    }
    const double polar_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const Measured p = measure(context, polar, surface, diagonal);
    std::printf("%-12s %5d | %5s %10s %8s | %5zu %9.4f %8s | %8s  %s%zu samples, %s, %.1f s\n", name, 0, "-", "-", "-", p.balls,
                p.distance, p.error.empty() ? topology(p.topology).c_str() : "error",
                pr.has_target ? topology(pr.surface_topology).c_str() : "unknown", p.error.empty() ? "" : (p.error + "; ").c_str(),
                pr.samples, pr.converged ? "converged" : "not converged", polar_seconds);
    char row[1024];
    std::snprintf(row, sizeof row,
                  "%s{\"tree\": \"%s\", \"level\": 0, \"balls\": %zu, \"distance\": %.6g, \"topology\": \"%s\", "
                  "\"topology_matches\": %s, \"surface_topology\": \"%s\", \"samples\": %zu, \"converged\": %s, \"seconds\": %.3f}",
                  json.size() > 1 ? ",\n " : "", name, p.balls, p.distance, topology(p.topology).c_str(),
                  pr.has_target && same(p.topology, pr.surface_topology) ? "true" : "false",
                  pr.has_target ? topology(pr.surface_topology).c_str() : "unknown", pr.samples, pr.converged ? "true" : "false",
                  polar_seconds);
    json += row;
    std::fflush(stdout);

    for (const int level : {1, 2, 3}) {
      importers::ImportOptions io;
      io.sphere_tree.level = level;
      Balls tree;
      if (Status st = importers::import_balls_file(data + "/sph/" + name + ".sph", io, tree); !st.ok()) {
        std::printf("%-12s %5d %s\n", name, level, st.message.c_str());
        continue;
      }
      // The toolkit moves some models (bunny, dragon, lamp600) to their box's centre before it
      // builds the tree: such a tree is measured where it fits, moved by the difference of the
      // boxes' centres, and the nearer of the two placements counts.
      Measured t = measure(context, tree, surface, diagonal);
      bool moved = false;
      {
        Balls shifted = tree;
        double tlo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, thi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
        for (std::size_t b = 0; b < tree.size(); ++b)
          for (int a = 0; a < 3; ++a) {
            tlo[a] = std::min(tlo[a], tree.xyzr[4 * b + a] - tree.xyzr[4 * b + 3]);
            thi[a] = std::max(thi[a], tree.xyzr[4 * b + a] + tree.xyzr[4 * b + 3]);
          }
        for (std::size_t b = 0; b < tree.size(); ++b)
          for (int a = 0; a < 3; ++a) shifted.xyzr[4 * b + a] += 0.5 * (lo[a] + hi[a]) - 0.5 * (tlo[a] + thi[a]);
        const Measured m = measure(context, shifted, surface, diagonal);
        if (m.error.empty() && (t.distance < 0 || m.distance < t.distance)) {
          t = m;
          moved = true;
        }
      }
      importers::SurfaceBallOptions o = polar_options;
      o.max_balls = std::uint32_t(tree.size());
      Balls ours;
      importers::SurfaceBallReport r;
      start = std::chrono::steady_clock::now();
      const Status st = importers::fewer_surface_balls(context, s, polar, o, ours, &r);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      Measured b;
      if (st.ok()) b = measure(context, ours, surface, diagonal);
      else b.error = st.message;
      std::printf("%-12s %5d | %5zu %9.4f%s %8s | %5zu %9.4f %8s | %8s  %s%s%.1f s\n", name, level, t.balls, t.distance, moved ? "*" : " ",
                  t.error.empty() ? topology(t.topology).c_str() : "error", b.balls, b.distance,
                  b.error.empty() ? topology(b.topology).c_str() : "error",
                  r.has_target ? topology(r.surface_topology).c_str() : "unknown", t.error.empty() ? "" : (t.error + "; ").c_str(),
                  b.error.empty() ? "" : (b.error + "; ").c_str(), seconds);
      std::fflush(stdout);
      std::snprintf(row, sizeof row,
                    "%s{\"tree\": \"%s\", \"level\": %d, \"tree_balls\": %zu, \"tree_distance\": %.6g, \"tree_topology\": \"%s\", "
                    "\"tree_topology_matches\": %s, \"tree_moved\": %s, \"balls\": %zu, \"distance\": %.6g, \"topology\": \"%s\", \"topology_matches\": %s, "
                    "\"surface_topology\": \"%s\", \"seconds\": %.3f}",
                    json.size() > 1 ? ",\n " : "", name, level, t.balls, t.distance, topology(t.topology).c_str(),
                    r.has_target && same(t.topology, r.surface_topology) ? "true" : "false", moved ? "true" : "false", b.balls, b.distance,
                    topology(b.topology).c_str(), r.has_target && same(b.topology, r.surface_topology) ? "true" : "false",
                    r.has_target ? topology(r.surface_topology).c_str() : "unknown", seconds);
      json += row;
    }
  }
  json += "]\n";
  if (!json_path.empty())
    if (FILE* f = std::fopen(json_path.c_str(), "w")) {
      std::fputs(json.c_str(), f);
      std::fclose(f);
    }
  return 0;
}
