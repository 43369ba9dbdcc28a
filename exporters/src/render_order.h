// SPDX-License-Identifier: GPL-3.0-or-later
// Triangles and vertices in the order a GPU draws them fastest (meshoptimizer): the
// post-transform vertex cache first, then the fetch order of the vertices.
#pragma once

#include <ballmesh/exporters/gltf.h>

#include "vertex_streams.h"

namespace ballmesh::exporters::detail {

// ACMR and ATVR of `indices` over `vertex_count` vertices, for the cache the report quotes.
// `vertex_bytes` is the size of one stored vertex (for the fetch figure).
RenderOrderStats render_order_stats(const std::vector<std::uint32_t>& indices, std::size_t vertex_count,
                                    std::size_t vertex_bytes);

// Reorders the triangles for the vertex cache, keeps the overdraw order when it draws fewer
// pixels, then renumbers the vertices in first-use order; every per-vertex stream of `vs` is
// permuted alike, so the mesh is the same set of triangles with the same orientation.
// Deterministic: the same streams give the same order.
void optimize_render_order(VertexStreams& vs, std::size_t vertex_bytes, RenderOrderReport& report);

}  // namespace ballmesh::exporters::detail
