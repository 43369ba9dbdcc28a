// SPDX-License-Identifier: GPL-3.0-or-later
// Triangles and vertices in the order a GPU draws them fastest (meshoptimizer): the
// post-transform vertex cache first, then the fetch order of the vertices.
#pragma once

#include <ballmesh/exporters/gltf.h>

#include "vertex_streams.h"

namespace ballmesh::exporters::detail {

// A renumbering of the vertices: old_to_new[v] is v's new index (~0u: v is no longer used).
struct VertexRemap {
  std::vector<unsigned> old_to_new;
  std::size_t unique = 0;  // vertices left
  // Permutes a per-vertex stream of `per_vertex` values alike (an empty stream stays empty).
  template <typename T>
  void apply(std::vector<T>& values, std::size_t per_vertex) const {
    if (values.empty()) return;
    std::vector<T> out(unique * per_vertex);
    for (std::size_t v = 0; v < old_to_new.size(); ++v)
      if (old_to_new[v] != ~0u)
        for (std::size_t k = 0; k < per_vertex; ++k) out[old_to_new[v] * per_vertex + k] = values[v * per_vertex + k];
    values = std::move(out);
  }
};

// Renumbers the vertices of `indices` in the order the triangles first use them (in place),
// leaving out the vertices no triangle uses.
VertexRemap first_use_remap(std::vector<std::uint32_t>& indices, std::size_t vertex_count);

// ACMR and ATVR of `indices` over `vertex_count` vertices, for the cache the report quotes.
// `vertex_bytes` is the size of one stored vertex (for the fetch figure).
RenderOrderStats render_order_stats(const std::vector<std::uint32_t>& indices, std::size_t vertex_count,
                                    std::size_t vertex_bytes);

// Reorders the triangles for the vertex cache, then renumbers the vertices in first-use order;
// every per-vertex stream of `vs` is permuted alike, so the mesh is the same set of triangles
// with the same orientation. For a compressed file (`for_compression`) the cache order is
// meshoptimizer's strip-like one; else the overdraw order is kept where it draws fewer
// pixels. Deterministic: the same streams give the same order.
void optimize_render_order(VertexStreams& vs, std::size_t vertex_bytes, bool for_compression,
                           RenderOrderReport& report);

}  // namespace ballmesh::exporters::detail
