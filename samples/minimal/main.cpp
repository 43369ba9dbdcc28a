// SPDX-License-Identifier: GPL-3.0-or-later
// The smallest use of ballmesh: three balls in memory to a GLB file.
#include <cstdio>

#include <ballmesh/build.h>
#include <ballmesh/exporters/gltf.h>

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : "minimal.glb";
  const double balls[] = {0, 0, 0, 1.0,  // x, y, z, r
                          1.2, 0, 0, 0.8,
                          0.6, 1.0, 0, 0.7};
  const auto view = ballmesh::BallsView::from_doubles(balls, 3);
  ballmesh::Context context;       // reusable across builds
  ballmesh::BuildOptions options;  // tolerance 1e-3 of the diagonal
  ballmesh::Mesh mesh;
  ballmesh::BuildStats stats;
  if (auto s = ballmesh::build_mesh(context, view, options, mesh, &stats); !s.ok()) {
    std::fprintf(stderr, "build failed: %s\n", s.message.c_str());
    return 1;
  }
  if (auto s = ballmesh::exporters::write_gltf(path, mesh, view, {}); !s.ok()) {
    std::fprintf(stderr, "%s\n", s.message.c_str());
    return 1;
  }
  std::printf("%zu vertices, %zu triangles, %u patches -> %s\n", mesh.vertex_count(),
              mesh.triangle_count(), stats.patches, path);
  return 0;
}
