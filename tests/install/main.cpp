// SPDX-License-Identifier: GPL-3.0-or-later
// Links all three installed libraries: import, build, export.
#include <cstdio>
#include <string>

#include <ballmesh/build.h>
#include <ballmesh/exporters/gltf.h>
#include <ballmesh/importers/import.h>

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  ballmesh::Balls balls;
  if (!ballmesh::importers::import_balls_file(argv[1], {}, balls).ok()) return 3;
  ballmesh::Context context;
  ballmesh::Mesh mesh;
  if (!ballmesh::build_mesh(context, balls.view(), {}, mesh).ok()) return 4;
  if (!ballmesh::exporters::write_gltf(argv[2], mesh, balls.view(), {}).ok()) return 5;
  std::printf("consumer: %zu balls -> %zu triangles\n", balls.size(), mesh.triangle_count());
  return 0;
}
