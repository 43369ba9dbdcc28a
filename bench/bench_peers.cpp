// SPDX-License-Identifier: GPL-3.0-or-later
// ballmesh against its peers, on the same inputs in the same run, with ratios.
//
//   bench_peers [--repeat N] [--threads T] [--blobs N,N,...] [--loose N,N,...] [--data DIR]
//               [--no-files] [--only TEXT] [--skin-max-balls N] [--vdb-max-balls N]
//               [--tiles N,N,...] [--json FILE]
//
// Inputs: random blobs (default 10000,100000,1000000; one connected union, seed = size),
// loose random unions (--loose, none by default: radii uniform in [0.75, 1.25], centres in
// a cube of 60.6 units at 100,000 balls, the same density at other sizes; seed = size) and
// the molecules and sphere trees under DIR (default ../shared/data beside the checkout).
// Methods, each in its own child process so that its peak resident memory is its own:
//   ballmesh     build_mesh at the default tolerance (1e-3 of the diagonal), T threads, in
//                its default tiles (BuildOptions::tiles = 0)
//   tiles N      the same in N tiles (--tiles; 1 is untiled), for inputs of 100,000 balls
//                or more; "same mesh" when its arrays hash as the default build's do
//   paper        build_mesh in paper mode
//   floor        CGAL's Regular_triangulation_3 of the same weighted points, alone
//   floor-tbb    the same with CGAL's parallel (TBB) insertion
//   cgal-skin    CGAL's make_union_of_balls_mesh_3, the fewest subdivisions whose error is
//                at most ballmesh's measured error (up to 3, while a round takes under 30 s;
//                inputs up to --skin-max-balls, default 20000)
//   openvdb      ParticlesToLevelSet + volumeToMesh at the coarsest voxel (tolerance times
//                2^(k/2)) whose mesh->union error is at most the tolerance, and at twice that
//                voxel. (Its union->mesh error stays large: small voids and tunnels are lost.)
//                Inputs up to --vdb-max-balls, default 100000: at 1M balls the matched
//                voxel asks for tens of millions of triangles.
//   validate     validate_mesh of a ~1M-triangle mesh against the 100k blob (T threads)
// Every mesh is measured by ballmesh's validator (two-sided sampled distance, topology
// against the union's). Times are medians of N runs (one run when a run takes over 20 s).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/importers/import.h>
#include <ballmesh/importers/polar_balls.h>
#include <ballmesh/parallel.h>
#include <ballmesh/validate.h>

#include "peers/peers.h"
#include "random_blob.h"

namespace {

using namespace ballmesh;

struct Settings {
  int repeat = 3;
  int threads = 0;
  std::vector<std::size_t> blobs = {10000, 100000, 1000000};
  std::vector<std::size_t> loose;
  std::vector<std::size_t> tiles = {1, 2};
  std::string data = BALLMESH_SHARED_DATA;
  bool files = true;
  std::string only;
  std::size_t skin_max_balls = 20000;
  std::size_t vdb_max_balls = 100000;
  std::string json;
};

struct Input {
  std::string name;
  std::vector<double> xyzr;
  std::size_t balls() const { return xyzr.size() / 4; }
};

// What a child sends back through its pipe.
struct Measure {
  int ok = 0;
  double seconds = 0;       // median
  double peak_mib = 0;      // resident high-water mark after the method, before validating
  std::uint64_t triangles = 0;
  double error = -1;        // two-sided: max of mesh->union and union->mesh sampled distance
  double mesh_to_union = -1, union_to_mesh = -1;
  int topology_ok = -1;     // closed manifold with the union's shells and genus
  double tolerance = 0;     // ballmesh: the tolerance used
  std::uint64_t ignored = 0;  // openvdb: particles skipped
  std::uint64_t mesh_hash = 0;  // ballmesh: FNV-1a of the mesh's arrays
  std::uint32_t tiles = 0;      // ballmesh: BuildStats::tiles
  char message[200] = {};
};

struct Row {
  std::string input, method, setting;
  std::size_t balls = 0;
  Measure m;
};

ContextHooks threaded_hooks(TbbParallel& parallel) {
  ContextHooks hooks;
  use_tbb(hooks, parallel);
  return hooks;
}

double peak_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;
}

// Runs `method` (returning a mesh, or an empty one for the floor) `repeat` times and
// measures its last mesh. In the child.
Measure measure(const Settings& s, const Input& in, int repeat,
                const std::function<Mesh(Measure&)>& method, double tolerance) {
  Measure m;
  std::vector<double> times;
  Mesh mesh;
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    mesh = method(m);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    times.push_back(t);
    if (t > 20) break;
  }
  std::sort(times.begin(), times.end());
  m.seconds = times[times.size() / 2];
  m.peak_mib = peak_mib();
  m.triangles = mesh.triangle_count();
  if (m.triangles > 0) {
    TbbParallel parallel{s.threads};
    Context context(threaded_hooks(parallel));
    ValidationOptions vo;
    vo.max_error = tolerance > 0 ? tolerance : m.tolerance;
    ValidationReport r;
    const Status st = validate_mesh(context, BallsView::from_doubles(in.xyzr.data(), in.balls()), mesh, vo, r);
    if (!st.ok()) throw std::runtime_error("validation: " + st.message);
    m.error = std::max(r.mesh_to_union_max, r.union_to_mesh_max);
    m.mesh_to_union = r.mesh_to_union_max;
    m.union_to_mesh = r.union_to_mesh_max;
    // Voids below the merge scale may be filled (ValidationReport::fillable_voids).
    const std::uint32_t shells = r.union_topology.components + r.union_topology.voids;
    m.topology_ok = r.closed_manifold && r.mesh_shells <= shells && r.mesh_shells + r.fillable_voids >= shells &&
                    r.mesh_genus == r.union_topology.tunnels;
  }
  m.ok = 1;
  return m;
}

// Forks, runs `body` in the child and returns what it measured.
Measure in_child(const std::function<Measure()>& body) {
  int fds[2];
  Measure m;
  if (pipe(fds) != 0) return m;
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    Measure r;
    try {
      r = body();
    } catch (const std::exception& e) {
      r = Measure{};
      std::snprintf(r.message, sizeof r.message, "%s", e.what());
    }
    const bool sent = write(fds[1], &r, sizeof r) == ssize_t(sizeof r);
    _exit(sent ? 0 : 1);
  }
  close(fds[1]);
  const bool got = read(fds[0], &m, sizeof m) == ssize_t(sizeof m);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!got) {
    m = Measure{};
    std::snprintf(m.message, sizeof m.message, "child died (%s)",
                  WIFSIGNALED(status) ? strsignal(WTERMSIG(status)) : "no result");
  }
  return m;
}

template <class T>
void hash_into(std::uint64_t& h, const std::vector<T>& v) {
  const auto* p = reinterpret_cast<const unsigned char*>(v.data());
  for (std::size_t k = 0; k < v.size() * sizeof(T); ++k) h = (h ^ p[k]) * 1099511628211ull;
}

Measure run_ballmesh(const Settings& s, const Input& in, MeshMode mode, std::uint32_t tiles = 0) {
  return in_child([&] {
    return measure(s, in, s.repeat, [&](Measure& m) {
      TbbParallel parallel{s.threads};
      Context context(threaded_hooks(parallel));
      BuildOptions o;
      o.mode = mode;
      o.tiles = tiles;
      Mesh mesh;
      BuildStats stats;
      const Status st = build_mesh(context, BallsView::from_doubles(in.xyzr.data(), in.balls()), o, mesh, &stats);
      if (!st.ok()) throw std::runtime_error(st.message);
      m.tolerance = mode == MeshMode::Tolerance ? stats.tolerance_used : 1e-3 * stats.diagonal;
      m.tiles = stats.tiles;
      m.mesh_hash = 14695981039346656037ull;
      hash_into(m.mesh_hash, mesh.positions);
      hash_into(m.mesh_hash, mesh.triangles);
      hash_into(m.mesh_hash, mesh.triangle_ball);
      hash_into(m.mesh_hash, mesh.vertex_balls);
      return mesh;
    }, 0);
  });
}

Measure run_floor(const Settings& s, const Input& in, bool parallel) {
  return in_child([&] {
    return measure(s, in, s.repeat, [&](Measure&) {
      if (bench::regular_triangulation(in.xyzr, parallel) == 0) throw std::runtime_error("no cells");
      return Mesh{};
    }, 0);
  });
}

Measure run_skin(const Settings& s, const Input& in, int subdivisions, double tolerance) {
  return in_child([&] {
    return measure(s, in, s.repeat, [&](Measure&) { return bench::cgal_union_of_balls(in.xyzr, subdivisions); },
                   tolerance);
  });
}

Measure run_vdb(const Settings& s, const Input& in, double voxel, double tolerance, int repeat) {
  return in_child([&] {
    return measure(s, in, repeat, [&](Measure& m) {
      std::size_t ignored = 0;
      Mesh mesh = bench::openvdb_particles(in.xyzr, voxel, ignored);
      m.ignored = ignored;
      return mesh;
    }, tolerance);
  });
}

Measure run_validate(const Settings& s, const Input& in) {
  return in_child([&] {
    TbbParallel parallel{s.threads};
    Context context(threaded_hooks(parallel));
    BuildOptions o;
    o.relative_tolerance = 3e-4;  // about a million triangles for the 100k blob
    Mesh mesh;
    BuildStats stats;
    const BallsView view = BallsView::from_doubles(in.xyzr.data(), in.balls());
    if (Status st = build_mesh(context, view, o, mesh, &stats); !st.ok()) throw std::runtime_error(st.message);
    Measure m;
    std::vector<double> times;
    ValidationReport r;
    ValidationOptions vo;
    vo.max_error = stats.tolerance_used;
    for (int k = 0; k < s.repeat; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      if (Status st = validate_mesh(context, view, mesh, vo, r); !st.ok()) throw std::runtime_error(st.message);
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(times.begin(), times.end());
    m.seconds = times[times.size() / 2];
    m.peak_mib = peak_mib();
    m.triangles = mesh.triangle_count();
    m.error = std::max(r.mesh_to_union_max, r.union_to_mesh_max);
    m.mesh_to_union = r.mesh_to_union_max;
    m.union_to_mesh = r.union_to_mesh_max;
    m.topology_ok = r.passed;
    m.tolerance = stats.tolerance_used;
    m.ok = 1;
    return m;
  });
}

std::vector<Input> load_inputs(const Settings& s) {
  std::vector<Input> inputs;
  for (const std::size_t n : s.blobs) inputs.push_back({"blob-" + std::to_string(n), test::random_blob(n, n)});
  for (const std::size_t n : s.loose) inputs.push_back({"loose-" + std::to_string(n), test::loose_blob(n, n)});
  if (!s.files) return inputs;
  for (const char* folder : {"molecules", "sph", "sofa-sph"}) {
    const std::string dir = s.data + "/" + folder;
    DIR* d = opendir(dir.c_str());
    if (!d) {
      std::printf("# %s: not found, skipped\n", dir.c_str());
      continue;
    }
    std::vector<std::string> names;
    while (const dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      for (const char* ext : {".pqr", ".pdb", ".sph"})
        if (name.size() > 4 && name.compare(name.size() - 4, 4, ext) == 0) names.push_back(name);
    }
    closedir(d);
    std::sort(names.begin(), names.end());
    for (const std::string& name : names) {
      Balls balls;
      const Status st = importers::import_balls_file(dir + "/" + name, {}, balls);
      if (!st.ok()) {
        std::printf("# %s/%s: %s, skipped\n", folder, name.c_str(), st.message.c_str());
        continue;
      }
      inputs.push_back({std::string(folder) + "/" + name, balls.xyzr});
    }
  }
  // Unions of inner polar balls of the shared surfaces (importers/polar_balls.h, 4,000 area
  // samples): the degenerate inputs, many spheres through each sample.
  for (const char* file : {"meshes/spot.obj", "meshes/fandisk.obj", "meshes/rocker-arm.obj", "meshes/stanford-bunny.obj",
                           "ma/camilaceles-hand.off", "ma/chuyiyao-dolphin.off"}) {
    importers::SurfaceInput surface;
    Balls balls;
    Status st = importers::import_surface_file(s.data + "/" + file, surface);
    if (st.ok()) st = importers::polar_balls(surface, {}, balls);
    if (!st.ok()) {
      std::printf("# %s: %s, skipped\n", file, st.message.c_str());
      continue;
    }
    inputs.push_back({std::string("polar ") + file, balls.xyzr});
  }
  return inputs;
}

void print_header() {
  std::printf("%-32s %8s %-10s %-14s %9s %8s %8s %10s %7s %10s %10s %7s %5s %9s %7s\n", "input", "balls", "method",
              "setting", "seconds", "x_floor", "x_ballm", "triangles", "x_tris", "mesh>union", "union>mesh", "err/tol",
              "topo", "peak_MiB", "B/ball");
}

void print_row(const Row& r, double floor_s, const Measure& ballmesh) {
  const Measure& m = r.m;
  if (!m.ok) {
    std::printf("%-32s %8zu %-10s %-14s failed: %s\n", r.input.c_str(), r.balls, r.method.c_str(), r.setting.c_str(),
                m.message);
    return;
  }
  auto ratio = [](double a, double b) { return b > 0 && a > 0 ? a / b : NAN; };
  std::printf("%-32s %8zu %-10s %-14s %9.3f %8.2f %8.2f %10llu %7.2f %10.4g %10.4g %7.2f %5s %9.1f %7.0f\n",
              r.input.c_str(), r.balls, r.method.c_str(), r.setting.c_str(), m.seconds, ratio(m.seconds, floor_s),
              ratio(m.seconds, ballmesh.seconds), (unsigned long long)m.triangles,
              ratio(double(m.triangles), double(ballmesh.triangles)), m.mesh_to_union, m.union_to_mesh,
              ratio(m.error, ballmesh.tolerance),
              m.topology_ok < 0 ? "-" : m.topology_ok ? "ok" : "DIFF", m.peak_mib,
              m.peak_mib * 1048576.0 / double(std::max<std::size_t>(1, r.balls)));
  std::fflush(stdout);
}

std::string json_row(const Row& r) {
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "{\"input\": \"%s\", \"balls\": %zu, \"method\": \"%s\", \"setting\": \"%s\", \"ok\": %s, "
                "\"seconds\": %.6g, \"triangles\": %llu, \"mesh_to_union\": %.6g, \"union_to_mesh\": %.6g, "
                "\"topology_ok\": %d, \"peak_mib\": %.1f, "
                "\"tolerance\": %.6g, \"message\": \"%s\"}",
                r.input.c_str(), r.balls, r.method.c_str(), r.setting.c_str(), r.m.ok ? "true" : "false", r.m.seconds,
                (unsigned long long)r.m.triangles, r.m.mesh_to_union, r.m.union_to_mesh, r.m.topology_ok, r.m.peak_mib, r.m.tolerance,
                r.m.message);
  return buf;
}

std::vector<std::size_t> parse_sizes(const char* text) {
  std::vector<std::size_t> out;
  for (const char* p = text; *p;) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(p, &end, 10);
    if (end == p) break;
    if (v > 0) out.push_back(std::size_t(v));
    p = *end == ',' ? end + 1 : end;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--repeat" && has) s.repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--threads" && has) s.threads = std::max(0, std::atoi(argv[++i]));
    else if (a == "--blobs" && has) s.blobs = parse_sizes(argv[++i]);
    else if (a == "--loose" && has) s.loose = parse_sizes(argv[++i]);
    else if (a == "--tiles" && has) {
      s.tiles.clear();
      for (const std::size_t t : parse_sizes(argv[++i])) s.tiles.push_back(std::uint32_t(t));
    }
    else if (a == "--data" && has) s.data = argv[++i];
    else if (a == "--no-files") s.files = false;
    else if (a == "--only" && has) s.only = argv[++i];
    else if (a == "--skin-max-balls" && has) s.skin_max_balls = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--vdb-max-balls" && has) s.vdb_max_balls = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--json" && has) s.json = argv[++i];
    else {
      std::fprintf(stderr, "bench_peers: unknown argument %s (see the comment at the top of bench_peers.cpp)\n", argv[i]);
      return 2;
    }
  }
  std::vector<Input> inputs = load_inputs(s);
  std::printf("# threads %d (0 = all cores), repeat %d; x_floor = seconds / floor seconds, x_ballm = seconds /"
              " ballmesh seconds, x_tris = triangles / ballmesh triangles, err/tol = error / ballmesh tolerance\n",
              s.threads, s.repeat);
  if (!bench::have_openvdb()) std::printf("# openvdb: not installed (libopenvdb-dev), skipped\n");
  print_header();
  std::vector<Row> rows;
  for (const Input& in : inputs) {
    if (!s.only.empty() && in.name.find(s.only) == std::string::npos) continue;
    auto add = [&](const std::string& method, const std::string& setting, const Measure& m, double floor_s,
                   const Measure& ballmesh) {
      rows.push_back({in.name, method, setting, in.balls(), m});
      print_row(rows.back(), floor_s, ballmesh);
    };
    const Measure floor = run_floor(s, in, false);
    const Measure ballmesh = run_ballmesh(s, in, MeshMode::Tolerance);
    const double floor_s = floor.ok ? floor.seconds : 0;
    add("floor", "sequential", floor, floor_s, ballmesh);
    add("floor-tbb", "parallel", run_floor(s, in, true), floor_s, ballmesh);
    char setting[64];
    std::snprintf(setting, sizeof setting, "tol %.3g", ballmesh.tolerance);
    std::snprintf(setting, sizeof setting, "tol %.3g, %u tiles", ballmesh.tolerance, ballmesh.tiles);
    add("ballmesh", setting, ballmesh, floor_s, ballmesh);
    if (in.balls() >= 100000)
      for (const std::uint32_t t : s.tiles) {
        const Measure m = run_ballmesh(s, in, MeshMode::Tolerance, t);
        std::snprintf(setting, sizeof setting, "%u tiles%s: %s", m.tiles, m.tiles != t ? " (fell back)" : "",
                      !m.ok || !ballmesh.ok ? "-" : m.mesh_hash == ballmesh.mesh_hash ? "same mesh" : "DIFFERENT MESH");
        add("tiles " + std::to_string(t), setting, m, floor_s, ballmesh);
      }
    add("paper", "paper mode", run_ballmesh(s, in, MeshMode::Paper), floor_s, ballmesh);
    if (!ballmesh.ok) continue;
    const double tol = ballmesh.tolerance;

    if (in.balls() <= s.skin_max_balls) {
      for (int sub = 0; sub <= 3; ++sub) {
        const Measure m = run_skin(s, in, sub, tol);
        std::printf("# %s: cgal-skin %d subdivisions: error %.4g in %.2f s, %llu triangles\n", in.name.c_str(), sub,
                    m.error, m.seconds, (unsigned long long)m.triangles);
        std::snprintf(setting, sizeof setting, "%d subdiv", sub);
        const bool matched = m.ok && m.error <= ballmesh.error;
        // Each subdivision quadruples the triangles and about the time: stop once a round took
        // over 30 s and report the best reached.
        if (matched || sub == 3 || !m.ok || m.seconds > 30) {
          add("cgal-skin", std::string(setting) + (matched ? "" : " (best)"), m, floor_s, ballmesh);
          break;
        }
      }
    } else {
      std::printf("# %s: cgal-skin skipped above %zu balls (--skin-max-balls)\n", in.name.c_str(), s.skin_max_balls);
    }

    if (bench::have_openvdb() && in.balls() <= s.vdb_max_balls) {
      // Coarse to fine until the measured error is within the tolerance.
      double matched_voxel = 0;
      bool failed = false;
      Measure matched;
      for (int k = 6; k >= -6; --k) {
        const double voxel = tol * std::pow(2.0, 0.5 * k);
        const Measure m = run_vdb(s, in, voxel, tol, 1);
        if (!m.ok) {
          std::snprintf(setting, sizeof setting, "voxel %.3g", voxel);
          add("openvdb", setting, m, floor_s, ballmesh);
          failed = true;
          break;
        }
        if (m.seconds > 120) break;
        std::printf("# %s: openvdb voxel %.4g: error %.4g (mesh->union %.4g, union->mesh %.4g) in %.2f s, %llu "
                    "triangles, topology %s\n", in.name.c_str(), voxel, m.error, m.mesh_to_union, m.union_to_mesh,
                    m.seconds, (unsigned long long)m.triangles, m.topology_ok ? "ok" : "differs");
        // Matched on the mesh's distance to the union: the other way, a voxel grid loses the
        // union's small voids and tunnels at any practical voxel size (reported as is).
        if (m.mesh_to_union <= tol) {
          matched_voxel = voxel;
          matched = m;
          break;
        }
      }
      if (matched_voxel > 0) {
        const Measure timed = matched.seconds < 20 ? run_vdb(s, in, matched_voxel, tol, s.repeat) : matched;
        std::snprintf(setting, sizeof setting, "voxel %.3g", matched_voxel);
        add("openvdb", setting, timed, floor_s, ballmesh);
        std::snprintf(setting, sizeof setting, "voxel %.3g", 2 * matched_voxel);
        add("openvdb", setting, run_vdb(s, in, 2 * matched_voxel, tol, s.repeat), floor_s, ballmesh);
      } else if (!failed) {
        std::printf("# %s: openvdb never reached the tolerance down to voxel %.3g\n", in.name.c_str(),
                    tol * std::pow(2.0, -3.0));
      }
    }
    if (in.name == "blob-100000") add("validate", "1M-tri mesh", run_validate(s, in), 0, ballmesh);
  }
  if (!s.json.empty()) {
    std::FILE* f = std::fopen((s.json + ".tmp").c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "bench_peers: cannot write %s\n", s.json.c_str());
      return 1;
    }
    std::fprintf(f, "[\n");
    for (std::size_t k = 0; k < rows.size(); ++k)
      std::fprintf(f, "  %s%s\n", json_row(rows[k]).c_str(), k + 1 < rows.size() ? "," : "");
    std::fprintf(f, "]\n");
    const bool written = std::fclose(f) == 0 && std::rename((s.json + ".tmp").c_str(), s.json.c_str()) == 0;
    if (!written) {
      std::fprintf(stderr, "bench_peers: cannot write %s\n", s.json.c_str());
      return 1;
    }
  }
  return 0;
}
