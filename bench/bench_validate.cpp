// SPDX-License-Identifier: GPL-3.0-or-later
// The validator's speed: rays per second, and the time to validate a mesh of about a
// million triangles against 100,000 balls.
//
//   bench_validate [BALLS [RELATIVE_TOLERANCE [THREADS]]]   (defaults: 100000, 3e-4, 0)
//
// THREADS 0 uses every core through ballmesh::tbb_parallel_for, 1 none.
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include <ballmesh/build.h>
#include <ballmesh/parallel.h>
#include <ballmesh/validate.h>

#include "random_blob.h"

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

int main(int argc, char** argv) {
  using namespace ballmesh;
  const std::size_t n = argc > 1 ? std::size_t(std::strtoull(argv[1], nullptr, 10)) : 100000;
  const double rel = argc > 2 ? std::atof(argv[2]) : 3e-4;
  TbbParallel parallel{argc > 3 ? std::atoi(argv[3]) : 0};
  const std::vector<double> xyzr = test::random_blob(n, n);
  const BallsView balls = BallsView::from_doubles(xyzr.data(), n);
  ContextHooks hooks;
  use_tbb(hooks, parallel);
  Context context(hooks);
  BuildOptions build;
  build.relative_tolerance = rel;
  Mesh mesh;
  BuildStats stats;
  auto t0 = std::chrono::steady_clock::now();
  if (!build_mesh(context, balls, build, mesh, &stats).ok()) return 1;
  std::printf("%zu balls, %zu triangles (tolerance %.4g), built in %.2f s\n", n, mesh.triangle_count(),
              stats.tolerance_used, since(t0));

  // Rays alone.
  ValidationOptions rays_only;
  rays_only.parity_lines = rays_only.inside_points = rays_only.surface_samples = rays_only.volume_samples = 0;
  for (const std::uint32_t count : {20000u, 200000u}) {
    rays_only.rays = count;
    ValidationReport r;
    t0 = std::chrono::steady_clock::now();
    if (!validate_mesh(context, balls, mesh, rays_only, r).ok()) return 1;
    const double s = since(t0);
    std::printf("rays only: %u rays in %.2f s (scene build and topology included): %.0f rays/s overall\n", count, s,
                count / s);
  }
  ValidationOptions defaults;
  defaults.max_error = stats.tolerance_used;
  ValidationReport r;
  t0 = std::chrono::steady_clock::now();
  if (!validate_mesh(context, balls, mesh, defaults, r).ok()) return 1;
  std::printf("full validation with default sample counts: %.2f s, %s\n", since(t0), r.passed ? "passed" : r.failures.c_str());
  std::printf("deviation max %.3g p99 %.3g (threshold %.3g), union volume %.1f +- %.1f, mesh volume %.1f\n",
              r.deviation_max, r.deviation_p99, r.threshold, r.union_volume, r.union_volume_stderr, r.mesh_volume);
  return 0;
}
