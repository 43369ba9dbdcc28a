// SPDX-License-Identifier: GPL-3.0-or-later
// The out-of-core tiled build at scale (issue 18): a generated molecular-like packing built by
// `ballmesh tiles plan`, one `ballmesh tiles build` process per tile (--jobs at a time) and
// `ballmesh tiles join`, each process timed and its peak resident memory taken from wait4().
// Prints per-tile figures, a fit of a tile process's peak against the balls it reads, and
// the extrapolation to 10^9 balls from them.
//
// The packing: globules ("proteins") of --globule atoms each, every one a dense random blob
// (radii 0.5 to 1.5, about one centre per unit cube: tests/support/random_blob.h), placed on
// a grid jittered by up to half a unit, at least a unit apart, so the union has one component per
// globule, each with its own tunnels and voids. Seeded: the same arguments, the same balls.
//
//   build/bench/bench_tiles --balls 20000000 --tile-balls 1000000 --tolerance 0.2 --jobs 2 --work /tmp/tiles20m
//       [--compare-in-memory 1]
// (--max-triangles, default 200M, is the plan's: the join's limit on the whole mesh)
//
// `tiles join` to .ply streams (join_tiles_streaming). --compare-in-memory also joins in a
// child process of its own with join_tiles and write_ply, as `tiles join` did before it
// streamed (and as it still does for glTF, tilesets and --validate), prints both peaks and
// compares the two files byte for byte.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <ballmesh/context.h>
#include <ballmesh/exporters/ply.h>
#include <ballmesh/parallel.h>
#include <ballmesh/tiles.h>

#include "random_blob.h"

namespace {

struct Run {
  double seconds = 0, peak_mib = 0;
  int status = -1;
};

// Runs `args` as a child process (stdout to `log`), returning when it has ended.
pid_t start(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (std::freopen(log.c_str(), "w", stdout) == nullptr) _exit(127);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

Run wait_for(pid_t pid, std::chrono::steady_clock::time_point t0) {
  Run r;
  rusage u{};
  int status = 0;
  wait4(pid, &status, 0, &u);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.peak_mib = double(u.ru_maxrss) / 1024.0;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

Run run(const std::vector<std::string>& args, const std::string& log) {
  const auto t0 = std::chrono::steady_clock::now();
  return wait_for(start(args, log), t0);
}

std::string read_file(const std::string& path) {
  std::string s;
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
    std::fclose(f);
  }
  return s;
}

// The number after `"key": ` in a one-line JSON summary.
double json_number(const std::string& text, const std::string& key) {
  const auto at = text.find("\"" + key + "\": ");
  return at == std::string::npos ? -1 : std::atof(text.c_str() + at + key.size() + 4);
}

void write_packing(const std::string& path, std::size_t balls, std::size_t globule, std::uint64_t seed) {
  const double side = 10.0 * std::cbrt(double(globule) / 1000.0);  // random_blob's cube
  // The cube, radii up to 1.5 on either side, and a gap of two units less the jitter.
  const double pitch = side + 3.0 + 2.0;
  const std::size_t globules = (balls + globule - 1) / globule;
  const std::size_t per_axis = std::size_t(std::ceil(std::cbrt(double(globules))));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  std::FILE* f = std::fopen((path + ".tmp").c_str(), "w");
  if (!f) {
    std::perror(path.c_str());
    std::exit(1);
  }
  std::setvbuf(f, nullptr, _IOFBF, 1 << 22);
  std::fprintf(f, "# bench_tiles packing: %zu balls in globules of %zu (seed %llu)\n", balls, globule,
               static_cast<unsigned long long>(seed));
  std::size_t written = 0;
  for (std::size_t g = 0; g < globules; ++g) {
    const std::size_t n = std::min(globule, balls - written);
    const std::vector<double> blob = ballmesh::test::random_blob(n, seed + 1 + g);
    const double ox = double(g % per_axis) * pitch + jitter(rng), oy = double(g / per_axis % per_axis) * pitch + jitter(rng),
                 oz = double(g / per_axis / per_axis) * pitch + jitter(rng);
    for (std::size_t i = 0; i < n; ++i)
      std::fprintf(f, "%.6f %.6f %.6f %.6f\n", blob[4 * i] + ox, blob[4 * i + 1] + oy, blob[4 * i + 2] + oz, blob[4 * i + 3]);
    written += n;
  }
  if (std::fclose(f) != 0 || std::rename((path + ".tmp").c_str(), path.c_str()) != 0) {
    std::perror(path.c_str());
    std::exit(1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t balls = 20'000'000, globule = 5000, tile_balls = 1'000'000;
  int jobs = 2, threads = 1;
  bool compare_in_memory = false;
  std::string work = "/tmp/ballmesh-bench-tiles", ballmesh = BALLMESH_TOOL, tolerance = "0.1", output = "mesh.ply",
              max_triangles = "200000000";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--balls") balls = std::stoull(v);
    else if (a == "--globule") globule = std::stoull(v);
    else if (a == "--tile-balls") tile_balls = std::stoull(v);
    else if (a == "--jobs") jobs = std::max(1, std::stoi(v));
    else if (a == "--threads") threads = std::max(0, std::stoi(v));
    else if (a == "--work") work = v;
    else if (a == "--ballmesh") ballmesh = v;
    else if (a == "--tolerance") tolerance = v;
    else if (a == "--output") output = v;
    else if (a == "--max-triangles") max_triangles = v;
    else if (a == "--compare-in-memory") compare_in_memory = v != "0";
    else {
      std::fprintf(stderr, "bench_tiles: unknown option %s\n", a.c_str());
      return 1;
    }
  }
  std::filesystem::create_directories(work);
  const std::string input = work + "/packing-" + std::to_string(balls) + "-" + std::to_string(globule) + ".xyzr";
  if (!std::filesystem::exists(input)) {
    std::printf("writing %s ...\n", input.c_str());
    std::fflush(stdout);
    write_packing(input, balls, globule, 2026);
  }
  const std::string plan = work + "/plan";
  const std::string threads_text = std::to_string(threads);

  const Run p = run({ballmesh, "tiles", "plan", input, "-o", plan, "--tile-balls", std::to_string(tile_balls),
                     "--tolerance", tolerance, "--max-triangles", max_triangles, "--threads", "0", "--json"},
                    work + "/plan.log");
  const std::string plan_log = read_file(work + "/plan.log");
  if (p.status != 0) {
    std::printf("plan failed (%d): %s\n", p.status, plan_log.c_str());
    return 1;
  }
  const std::size_t tiles = std::size_t(json_number(plan_log, "tiles"));
  std::printf("plan: %zu balls, %zu tiles, %.1f s, peak %.0f MiB, halo fraction %.3f\n", balls, tiles, p.seconds,
              p.peak_mib, json_number(plan_log, "halo_fraction"));
  std::fflush(stdout);

  // The tiles, `jobs` processes at a time.
  std::vector<Run> tile_runs(tiles);
  std::vector<double> tile_read(tiles, 0);
  std::map<pid_t, std::pair<std::size_t, std::chrono::steady_clock::time_point>> running;
  std::size_t next = 0;
  const auto t_tiles = std::chrono::steady_clock::now();
  while (next < tiles || !running.empty()) {
    while (next < tiles && running.size() < std::size_t(jobs)) {
      const std::string log = work + "/tile-" + std::to_string(next) + ".log";
      running[start({ballmesh, "tiles", "build", plan, std::to_string(next), "--threads", threads_text, "--json"}, log)] = {
          next, std::chrono::steady_clock::now()};
      ++next;
    }
    rusage u{};
    int status = 0;
    const pid_t pid = wait4(-1, &status, 0, &u);
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t k = it->second.first;
    Run& r = tile_runs[k];
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.second).count();
    r.peak_mib = double(u.ru_maxrss) / 1024.0;
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const std::string log = read_file(work + "/tile-" + std::to_string(k) + ".log");
    tile_read[k] = json_number(log, "tile_balls");
    std::printf("tile %3zu: %8.0f balls read, %6.1f s, peak %6.0f MiB%s\n", k, tile_read[k], r.seconds, r.peak_mib,
                r.status == 0 ? "" : "  FAILED");
    std::fflush(stdout);
    running.erase(it);
    if (r.status != 0) return 1;
  }
  const double tiles_elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_tiles).count();

  const Run j = run({ballmesh, "tiles", "join", plan, work + "/" + output, "--threads", "0", "--json"}, work + "/join.log");
  const std::string join_log = read_file(work + "/join.log");
  if (j.status != 0) {
    std::printf("join failed (%d): %s\n", j.status, join_log.c_str());
    return 1;
  }
  std::printf("join: %.0f triangles, %.1f s, peak %.0f MiB, reruns %.0f\n  %s", json_number(join_log, "triangles"),
              j.seconds, j.peak_mib, json_number(join_log, "reruns"), join_log.c_str());
  if (compare_in_memory) {
    const std::string whole = work + "/in-memory-" + output;
    std::fflush(stdout);  // (the child leaves by _exit: it would not print the parent's lines anyway)
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid == 0) {
      ballmesh::TbbParallel parallel;
      ballmesh::ContextHooks hooks;
      ballmesh::use_tbb(hooks, parallel);
      ballmesh::Context context(hooks);
      ballmesh::Mesh mesh;
      const ballmesh::Status st = ballmesh::join_tiles(context, plan, mesh);
      _exit(st.ok() && ballmesh::exporters::write_ply(whole, mesh).ok() ? 0 : 1);
    }
    const Run m = wait_for(pid, t0);
    if (m.status != 0) {
      std::printf("in-memory join failed (%d)\n", m.status);
      return 1;
    }
    const bool same = read_file(whole) == read_file(work + "/" + output);
    std::printf("in-memory join (join_tiles, write_ply): %.1f s, peak %.0f MiB; streamed/in-memory peak %.3f; "
                "files %s\n",
                m.seconds, m.peak_mib, j.peak_mib / m.peak_mib, same ? "the same bytes" : "DIFFER");
    if (!same) return 1;
  }

  // A tile process's peak against the balls it reads: least squares of peak = a + b * read.
  double sx = 0, sy = 0, sxx = 0, sxy = 0, peak = 0, cpu = 0, largest = 0;
  std::vector<double> seconds;
  for (std::size_t k = 0; k < tiles; ++k) {
    const double x = tile_read[k], y = tile_runs[k].peak_mib;
    sx += x, sy += y, sxx += x * x, sxy += x * y;
    peak = std::max(peak, y);
    largest = std::max(largest, x);
    cpu += tile_runs[k].seconds;
    seconds.push_back(tile_runs[k].seconds);
  }
  const double n = double(tiles);
  const double b = n > 1 && n * sxx - sx * sx > 0 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : sy / std::max(sx, 1.0);
  const double a = (sy - b * sx) / n;
  std::sort(seconds.begin(), seconds.end());
  const double median = seconds[seconds.size() / 2];
  std::printf("\ntiles: %zu in %.1f s elapsed (%d at a time, %d thread(s) each); median %.1f s per tile; "
              "largest peak %.0f MiB\n",
              tiles, tiles_elapsed, jobs, threads, median, peak);
  std::printf("tile process peak ~ %.0f MiB + %.0f bytes per ball read (fit over %zu tiles)\n", a,
              b * 1024.0 * 1024.0, tiles);
  const double per_ball_s = cpu / double(balls);
  const double tiles_1e9 = std::ceil(1e9 / double(tile_balls));
  std::printf("extrapolated to 10^9 balls at %zu balls per tile: %.0f tile processes, each ~%.0f MiB and ~%.0f s; "
              "%.0f process-hours in all (%.1f h on %d processes at a time)\n",
              tile_balls, tiles_1e9, peak, median, per_ball_s * 1e9 / 3600.0, per_ball_s * 1e9 / 3600.0 / jobs, jobs);
  return 0;
}
