// SPDX-License-Identifier: GPL-3.0-or-later
// build_mesh throughput and peak memory on random blobs, in both modes.
//
//   bench_build [--repeat N] [--threads T] [--loose] [SIZE...]
//     default sizes: 10000 100000 1000000; threads 0 = all cores, 1 = no threads;
//     --loose: the loose random unions of bench_peers (much exposed surface: the cost per
//     triangle) instead of the blobs
//
// Each (size, mode) runs in its own child process so that its peak resident memory is its
// own; the child builds N times (default 3) and reports the median time (the stage times
// are those of the last build).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/parallel.h>

#include "random_blob.h"

namespace {

bool g_loose = false;
std::vector<double> blob(std::size_t n) {
  return g_loose ? ballmesh::test::loose_blob(n, n) : ballmesh::test::random_blob(n, n);
}

struct Result {
  double median_seconds, complex_seconds, triangulation_seconds, patch_seconds, check_seconds;
  std::size_t triangles;
  std::uint32_t patches, resampled;
};

int child(std::size_t n, ballmesh::MeshMode mode, int repeat, int threads, int fd) {
  const std::vector<double> balls = blob(n);
  ballmesh::TbbParallel parallel{threads};
  ballmesh::ContextHooks hooks;
  ballmesh::use_tbb(hooks, parallel);
  ballmesh::Context context(hooks);
  ballmesh::BuildOptions options;
  options.mode = mode;
  std::vector<double> times;
  Result r{};
  for (int k = 0; k < repeat; ++k) {
    ballmesh::Mesh mesh;
    ballmesh::BuildStats stats;
    const auto t0 = std::chrono::steady_clock::now();
    const ballmesh::Status s =
        ballmesh::build_mesh(context, ballmesh::BallsView::from_doubles(balls.data(), n), options, mesh, &stats);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (!s.ok()) {
      std::fprintf(stderr, "build failed: %s\n", s.message.c_str());
      return 1;
    }
    r.complex_seconds = stats.seconds_complex;
    r.triangulation_seconds = stats.seconds_triangulation;
    r.patch_seconds = stats.seconds_patches;
    r.check_seconds = stats.seconds_check;
    r.triangles = mesh.triangle_count();
    r.patches = stats.patches;
    r.resampled = stats.resampled_balls;
  }
  std::sort(times.begin(), times.end());
  r.median_seconds = times[times.size() / 2];
  return write(fd, &r, sizeof r) == ssize_t(sizeof r) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3, threads = 0;
  std::vector<std::size_t> sizes;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc) threads = std::max(0, std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--loose") == 0) g_loose = true;
    else sizes.push_back(std::size_t(std::strtoull(argv[i], nullptr, 10)));
  }
  if (sizes.empty()) sizes = {10000, 100000, 1000000};
  std::printf("%s\n", g_loose ? "loose random unions (bench_peers --loose)" : "random blobs");
  std::printf("%10s %-9s %10s %12s %10s %8s %10s %8s %10s %9s %9s %9s\n", "balls", "mode", "median_s",
              "balls_per_s", "complex_s", "(rt_s)", "patches_s", "check_s", "triangles", "patches", "resampled",
              "peak_MiB");
  for (const std::size_t n : sizes) {
    for (const auto mode : {ballmesh::MeshMode::Tolerance, ballmesh::MeshMode::Paper}) {
      int pipefd[2];
      if (pipe(pipefd) != 0) return 1;
      const pid_t pid = fork();
      if (pid == 0) {
        close(pipefd[0]);
        _exit(child(n, mode, repeat, threads, pipefd[1]));
      }
      close(pipefd[1]);
      Result r{};
      const bool got = read(pipefd[0], &r, sizeof r) == ssize_t(sizeof r);
      close(pipefd[0]);
      int status = 0;
      rusage usage{};
      wait4(pid, &status, 0, &usage);
      if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::printf("%10zu failed\n", n);
        continue;
      }
      std::printf("%10zu %-9s %10.3f %12.0f %10.3f %8.3f %10.3f %8.3f %10zu %9u %9u %9.1f\n", n,
                  mode == ballmesh::MeshMode::Paper ? "paper" : "tolerance", r.median_seconds,
                  double(n) / r.median_seconds, r.complex_seconds, r.triangulation_seconds,
                  r.patch_seconds, r.check_seconds, r.triangles,
                  r.patches, r.resampled, double(usage.ru_maxrss) / 1024.0);
      std::fflush(stdout);
    }
  }
  return 0;
}
