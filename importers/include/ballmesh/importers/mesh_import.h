// SPDX-License-Identifier: GPL-3.0-or-later
// Reading triangle meshes (to validate them, or to turn them into balls) and point sets:
// OBJ, PLY (ASCII or binary), OFF, glTF/GLB, and x y z [nx ny nz] text.
// Polygons are split into triangle fans. glTF meshes are placed by their node transforms;
// Draco-compressed glTF is read for its positions. Per-triangle balls are not known.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh::importers {

// By extension (.obj, .ply, .off, .gltf, .glb). ParseError names the file and line; a file
// without triangles is a ParseError.
[[nodiscard]] Status import_mesh_file(const std::string& path, Mesh& out) noexcept;

// A surface given as a point set (with or without normals) or as a triangle mesh.
struct SurfaceInput {
  std::vector<double> positions;         // x, y, z per point
  std::vector<double> normals;           // empty, or 3 per point: outward, any length
  std::vector<std::uint32_t> triangles;  // 3 indices per triangle; empty for a point set
};

// By extension: .ply (vertex x, y, z, optional nx, ny, nz, optional faces), .obj (v, and for
// a point set without faces vn paired with v in order), .off (NOFF: normals), .gltf/.glb,
// .xyz/.pts/.txt ("x y z" or "x y z nx ny nz" per line). Normals are read only for point
// sets: a mesh's faces say where outside is.
[[nodiscard]] Status import_surface_file(const std::string& path, SurfaceInput& out) noexcept;

// The same from bytes in memory (an asset pipeline's buffer, a fuzzer's input): `extension`
// (without the dot, any case) picks the format as the file name's would, and `name` is what
// error messages call the input.
[[nodiscard]] Status import_mesh_bytes(std::string_view bytes, const std::string& name,
                                       const std::string& extension, Mesh& out) noexcept;
[[nodiscard]] Status import_surface_bytes(std::string_view bytes, const std::string& name,
                                          const std::string& extension, SurfaceInput& out) noexcept;

}  // namespace ballmesh::importers
