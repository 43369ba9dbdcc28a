// SPDX-License-Identifier: GPL-3.0-or-later
// PLY output (binary little-endian by default, or ASCII): positions as doubles, the first
// ball of each vertex as `uint ball`, triangles as `vertex_indices` lists.
#pragma once

#include <string>

#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh::exporters {

struct PlyOptions {
  bool binary = true;  // false: ASCII PLY
};

// Writes `mesh` to `path` atomically (a temporary file beside it, then renamed); on failure
// any existing file at `path` is left untouched and the status is IoError (InvalidArgument
// for a triangle whose corner is past the vertices). The file is written a few MB at a time,
// never held whole in memory.
[[nodiscard]] Status write_ply(const std::string& path, const Mesh& mesh,
                               const PlyOptions& options = {}) noexcept;

}  // namespace ballmesh::exporters
