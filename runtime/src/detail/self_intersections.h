// SPDX-License-Identifier: GPL-3.0-or-later
// The triangle pairs behind count_self_intersections, for stages that must mend them.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <ballmesh/mesh.h>
#include <ballmesh/status.h>

namespace ballmesh::detail {

// Pairs of triangle indices of `mesh` (a closed, oriented manifold) that intersect other than
// at the edge or vertex they share, up to `limit` of them.
Status self_intersecting_pairs(const Mesh& mesh, std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
                               std::uint64_t limit = 1'000'000) noexcept;

}  // namespace ballmesh::detail
