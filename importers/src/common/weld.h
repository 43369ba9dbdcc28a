// SPDX-License-Identifier: GPL-3.0-or-later
// Equal positions made one vertex: glTF's split vertices, OBJ triangle soups.
#pragma once

#include <ballmesh/mesh.h>

namespace ballmesh::importers::detail {

// The first vertex at each position keeps it, in index order; triangles are renumbered.
void weld_equal_positions(Mesh& mesh);

}  // namespace ballmesh::importers::detail
