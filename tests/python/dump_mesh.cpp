// SPDX-License-Identifier: GPL-3.0-or-later
// The C++ API's mesh of a ball file, as raw arrays, for the Python tests to compare with
// ballmesh.build_mesh bit for bit:
//   dump_mesh BALLS (tolerance REL | paper) OUT
// writes OUT.positions (float64 x, y, z per vertex), OUT.triangles (uint32 3 per triangle),
// OUT.vertex_balls (uint32 3 per vertex) and OUT.triangle_ball (uint32 per triangle), in the
// machine's byte order.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <ballmesh/build.h>
#include <ballmesh/importers/import.h>
#include <ballmesh/parallel.h>

namespace {

template <typename T>
bool write_raw(const std::string& path, const std::vector<T>& values) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(values.data()), std::streamsize(values.size() * sizeof(T)));
  return bool(out);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 2 ? argv[2] : "";
  if (argc != (mode == "paper" ? 4 : 5) || (mode != "paper" && mode != "tolerance")) {
    std::cerr << "usage: dump_mesh BALLS (tolerance REL | paper) OUT\n";
    return 2;
  }
  ballmesh::Balls balls;
  if (auto st = ballmesh::importers::import_balls_file(argv[1], {}, balls); !st.ok()) {
    std::cerr << "dump_mesh: " << st.message << "\n";
    return 1;
  }
  ballmesh::BuildOptions options;
  if (mode == "paper") {
    options.mode = ballmesh::MeshMode::Paper;
  } else {
    options.relative_tolerance = std::strtod(argv[3], nullptr);
  }
  ballmesh::ContextHooks hooks;
  ballmesh::TbbParallel parallel;
  ballmesh::use_tbb(hooks, parallel);
  ballmesh::Context context(hooks);
  ballmesh::Mesh mesh;
  if (auto st = ballmesh::build_mesh(context, balls.view(), options, mesh); !st.ok()) {
    std::cerr << "dump_mesh: " << st.message << "\n";
    return 1;
  }
  const std::string out = argv[argc - 1];
  const bool ok = write_raw(out + ".positions", mesh.positions) && write_raw(out + ".triangles", mesh.triangles) &&
                  write_raw(out + ".vertex_balls", mesh.vertex_balls) &&
                  write_raw(out + ".triangle_ball", mesh.triangle_ball);
  if (!ok) std::cerr << "dump_mesh: cannot write " << out << ".*\n";
  return ok ? 0 : 1;
}
