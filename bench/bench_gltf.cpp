// SPDX-License-Identifier: GPL-3.0-or-later
// Bytes per triangle and per ball of each glTF variant.
//
//   bench_gltf XYZR_FILE [BLOB_SIZE]     (default blob: 100000 random balls)
//
// Meshes the file and a random blob (default tolerance 1e-3 of the diagonal) and writes
// every encoding x normals variant to a temporary folder, with the time each write takes.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

#include <ballmesh/build.h>

#include "random_blob.h"
#include <ballmesh/exporters/gltf.h>
#include <ballmesh/exporters/ply.h>
#include <ballmesh/importers/import.h>

namespace {

std::vector<double> blob(std::size_t n) { return ballmesh::test::random_blob(n, n); }

void run(const char* name, const std::vector<double>& xyzr, const std::string& dir) {
  using namespace ballmesh;
  Context context;
  Mesh mesh;
  BuildStats stats;
  const BallsView balls = BallsView::from_doubles(xyzr.data(), xyzr.size() / 4);
  if (!build_mesh(context, balls, {}, mesh, &stats).ok()) {
    std::printf("%s: build failed\n", name);
    return;
  }
  std::printf("\n%s: %zu balls, %zu triangles, tolerance %.4g\n", name, xyzr.size() / 4,
              mesh.triangle_count(), stats.tolerance_used);
  std::printf("%-10s %-7s %5s %12s %9s %9s %12s %8s\n", "encoding", "normals", "_BALL", "bytes",
              "B/tri", "B/ball", "error_bound", "write_s");
  const char* enc[] = {"float", "quantized", "draco"};
  const char* nrm[] = {"exact", "smooth", "none"};
  for (int e = 0; e < 3; ++e)
    for (int n = 0; n < 3; ++n)
      for (int b = 0; b < 2; ++b) {
        if (b == 1 && n != 0) continue;  // _BALL once per encoding
        exporters::GltfOptions o;
        o.encoding = exporters::Encoding(e);
        o.normals = exporters::NormalMode(n);
        o.ball_attribute = b == 1;
        o.max_position_error = 0.1 * stats.tolerance_used;
        exporters::GltfReport r;
        const auto t0 = std::chrono::steady_clock::now();
        const Status s = exporters::write_gltf(dir + "/bench.glb", mesh, balls, o, &r);
        const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!s.ok()) {
          std::printf("%s %s: %s\n", enc[e], nrm[n], s.message.c_str());
          continue;
        }
        std::printf("%-10s %-7s %5s %12zu %9.2f %9.2f %12.3g %8.3f\n", enc[e], nrm[n], b ? "yes" : "no",
                    r.bytes, double(r.bytes) / double(mesh.triangle_count()),
                    double(r.bytes) / double(xyzr.size() / 4), r.position_error_bound, sec);
      }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_gltf XYZR_FILE [BLOB_SIZE]\n");
    return 1;
  }
  ballmesh::Balls sample;
  if (!ballmesh::importers::import_balls_file(argv[1], {}, sample).ok()) {
    std::fprintf(stderr, "cannot read %s\n", argv[1]);
    return 1;
  }
  char tmpl[] = "/tmp/ballmesh-bench-XXXXXX";
  const std::string dir = mkdtemp(tmpl);
  run(argv[1], sample.xyzr, dir);
  const std::size_t n = argc > 2 ? std::size_t(std::strtoull(argv[2], nullptr, 10)) : 100000;
  run(("blob " + std::to_string(n)).c_str(), blob(n), dir);
  std::remove((dir + "/bench.glb").c_str());
  rmdir(dir.c_str());
  return 0;
}
