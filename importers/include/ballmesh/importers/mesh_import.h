// SPDX-License-Identifier: GPL-3.0-or-later
// Reading triangle meshes to validate them: OBJ, PLY (ASCII or binary), OFF, glTF/GLB.
// Polygons are split into triangle fans. glTF meshes are placed by their node transforms;
// Draco-compressed glTF is not read (Unsupported). Per-triangle balls are not known.
#pragma once

#include <string>

#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh::importers {

// By extension (.obj, .ply, .off, .gltf, .glb). ParseError names the file and line.
[[nodiscard]] Status import_mesh_file(const std::string& path, Mesh& out) noexcept;

}  // namespace ballmesh::importers
