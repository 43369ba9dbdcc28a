// SPDX-License-Identifier: GPL-3.0-or-later
// Wavefront OBJ output: `v x y z` with round-trip precision, `f a b c` (1-based).
#pragma once

#include <string>

#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh::exporters {

// Writes `mesh` to `path` atomically, a few MB at a time; on failure an existing file is left
// untouched (IoError, or InvalidArgument for a triangle whose corner is past the vertices).
[[nodiscard]] Status write_obj(const std::string& path, const Mesh& mesh) noexcept;

}  // namespace ballmesh::exporters
