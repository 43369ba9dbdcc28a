// SPDX-License-Identifier: GPL-3.0-or-later
// One part of a mesh as a mesh of its own (a tile's triangles, for a tileset or a GLB with a
// node per tile).
#pragma once

#include <cstdint>
#include <vector>

#include <ballmesh/mesh.h>

namespace ballmesh::exporters::detail {

// The triangles t with triangle_part[t] == part, their vertices renumbered by first use
// (`index` is scratch of the mesh's vertex count), ball indices left as they are: the balls
// view stays the whole input's.
void part_mesh(const Mesh& mesh, const std::vector<std::uint32_t>& triangle_part, std::uint32_t part,
               std::vector<std::uint32_t>& index, Mesh& out);

// The centre of the mesh's bounding box.
void box_centre(const Mesh& mesh, double centre[3]);

}  // namespace ballmesh::exporters::detail
