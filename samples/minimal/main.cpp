// SPDX-License-Identifier: GPL-3.0-or-later
// The smallest use of ballmesh: three balls in memory to a PLY file.
#include <cstdio>

#include <ballmesh/build.h>
#include <ballmesh/exporters/ply.h>

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : "minimal.ply";
  const double balls[] = {0, 0, 0, 1.0,   // x, y, z, r
                          1.2, 0, 0, 0.8,
                          0.6, 1.0, 0, 0.7};
  ballmesh::Context context;  // reusable across builds
  ballmesh::BuildOptions options;  // tolerance 1e-3 of the diagonal
  ballmesh::Mesh mesh;
  ballmesh::BuildStats stats;
  const ballmesh::Status built = ballmesh::build_mesh(
      context, ballmesh::BallsView::from_doubles(balls, 3), options, mesh, &stats);
  if (!built.ok()) {
    std::fprintf(stderr, "build failed: %s\n", built.message.c_str());
    return 1;
  }
  const ballmesh::Status saved = ballmesh::exporters::write_ply(path, mesh);
  if (!saved.ok()) {
    std::fprintf(stderr, "%s\n", saved.message.c_str());
    return 1;
  }
  std::printf("%zu vertices, %zu triangles, %u patches -> %s\n", mesh.vertex_count(),
              mesh.triangle_count(), stats.patches, path);
  return 0;
}
