// SPDX-License-Identifier: GPL-3.0-or-later
// What a glTF client decodes must still be the mesh: an encoding that rounds positions
// (KHR_mesh_quantization's int16, Draco's quantization) can put two vertices of the mesh on
// one point, leaving zero-area triangles and a surface that is no longer a manifold. The
// exporter checks the positions as stored before it writes them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ballmesh::exporters::detail {

struct StoredMeshCheck {
  std::size_t merged_vertices = 0;  // mesh vertices that share a stored point with another
  std::size_t flat_triangles = 0;   // triangles with no area once stored
  std::size_t flipped_triangles = 0;  // triangles whose stored normal opposes the original's
  bool ok() const { return merged_vertices == 0 && flat_triangles == 0 && flipped_triangles == 0; }
  std::string describe() const;     // "3 vertices merge, 5 triangles are flat, 1 triangles turn over"
};

// `original` and `stored`: x, y, z per stream vertex before and after encoding (equal
// originals are one mesh vertex, split for its normals); `indices`: 3 per triangle.
StoredMeshCheck check_stored_positions(const std::vector<float>& original,
                                       const std::vector<double>& stored,
                                       const std::vector<std::uint32_t>& indices);

// Collapses what the quantum merges: drops the triangles that two corners on one stored
// point make flat, when what is left, welded by stored point, is a closed oriented manifold
// with no flat or turned-over triangle and the reference's shells and genus. Returns false,
// leaving `indices` as they were, otherwise.
bool drop_collapsed_triangles(const std::vector<float>& original, const std::vector<double>& stored,
                              std::vector<std::uint32_t>& indices,
                              std::uint32_t shells, std::uint32_t genus);

// For an encoder that renumbers the points (Draco): the mesh's distinct positions against
// the decoded ones, the decoded triangles' areas, and their orientation against the original
// triangles (each decoded point mapped to the nearest original position, within `bound`).
StoredMeshCheck check_decoded_mesh(const std::vector<float>& original, const std::vector<double>& decoded,
                                   const std::vector<std::uint32_t>& decoded_indices, double bound);

}  // namespace ballmesh::exporters::detail
