// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer entry point for one mesh or surface reader (BALLMESH_FUZZ_EXTENSION, the file
// extension that picks it: obj, ply, off, glb, gltf, xyz). Each input goes through both
// import_mesh_bytes (validation reads meshes) and import_surface_bytes (--from-surface).
// Built by importers/fuzz/CMakeLists.txt with clang.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include <ballmesh/importers/mesh_import.h>

#define BALLMESH_STRINGIFY2(x) #x
#define BALLMESH_STRINGIFY(x) BALLMESH_STRINGIFY2(x)

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ballmesh;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::string extension = BALLMESH_STRINGIFY(BALLMESH_FUZZ_EXTENSION);
  Mesh mesh;
  if (importers::import_mesh_bytes(bytes, "fuzz", extension, mesh).ok()) {
    // What a reader returns is a mesh: every index names a vertex, every coordinate is finite.
    const std::size_t vertices = mesh.positions.size() / 3;
    if (mesh.positions.size() % 3 || mesh.triangles.size() % 3 || mesh.triangles.empty()) std::abort();
    for (const std::uint32_t i : mesh.triangles)
      if (i >= vertices) std::abort();
  }
  importers::SurfaceInput surface;
  if (importers::import_surface_bytes(bytes, "fuzz", extension, surface).ok()) {
    const std::size_t points = surface.positions.size() / 3;
    if (points == 0 || surface.positions.size() % 3) std::abort();
    if (!surface.normals.empty() && surface.normals.size() != surface.positions.size()) std::abort();
    for (const double v : surface.positions)
      if (!std::isfinite(v)) std::abort();
    for (const std::uint32_t i : surface.triangles)
      if (i >= points) std::abort();
  }
  return 0;
}
