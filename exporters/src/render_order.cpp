// SPDX-License-Identifier: GPL-3.0-or-later
#include "render_order.h"

#include <meshoptimizer.h>

#include <cstddef>
#include <vector>

namespace ballmesh::exporters::detail {
namespace {

// The cache the report quotes (the and gltfpack's figure): a FIFO of 16 vertices.
constexpr unsigned kCacheSize = 16;

template <typename T>
void permute(std::vector<T>& values, std::size_t per_vertex, const std::vector<unsigned>& remap,
             std::size_t unique) {
  if (values.empty()) return;
  std::vector<T> out(unique * per_vertex);
  for (std::size_t v = 0; v < remap.size(); ++v)
    if (remap[v] != ~0u)
      for (std::size_t k = 0; k < per_vertex; ++k) out[remap[v] * per_vertex + k] = values[v * per_vertex + k];
  values = std::move(out);
}

double overdraw_of(const std::vector<std::uint32_t>& indices, const VertexStreams& vs) {
  return meshopt_analyzeOverdraw(indices.data(), indices.size(), vs.positions.data(), vs.vertex_count(),
                                 3 * sizeof(float)).overdraw;
}

}  // namespace

RenderOrderStats render_order_stats(const std::vector<std::uint32_t>& indices, std::size_t vertex_count,
                                    std::size_t vertex_bytes) {
  RenderOrderStats s;
  if (indices.empty() || vertex_count == 0) return s;
  const meshopt_VertexCacheStatistics cache =
      meshopt_analyzeVertexCache(indices.data(), indices.size(), vertex_count, kCacheSize, 0, 0);
  s.acmr = cache.acmr;
  s.atvr = cache.atvr;
  s.overfetch = meshopt_analyzeVertexFetch(indices.data(), indices.size(), vertex_count, vertex_bytes).overfetch;
  return s;
}

void optimize_render_order(VertexStreams& vs, std::size_t vertex_bytes, RenderOrderReport& report) {
  const std::size_t n = vs.vertex_count();
  report.before = render_order_stats(vs.indices, n, vertex_bytes);
  report.before.overdraw = vs.indices.empty() ? 0 : overdraw_of(vs.indices, vs);
  report.optimized = true;
  if (vs.indices.empty()) return;

  std::vector<std::uint32_t> cache_order(vs.indices.size());
  meshopt_optimizeVertexCache(cache_order.data(), vs.indices.data(), vs.indices.size(), n);
  // The overdraw pass may give up to 5% of the cache's gain for fewer shaded pixels; it is
  // kept only where it draws fewer (a closed union seen from outside often gains nothing).
  std::vector<std::uint32_t> overdraw_order(vs.indices.size());
  meshopt_optimizeOverdraw(overdraw_order.data(), cache_order.data(), cache_order.size(), vs.positions.data(), n,
                           3 * sizeof(float), 1.05f);
  const double cache_overdraw = overdraw_of(cache_order, vs);
  const double reordered_overdraw = overdraw_of(overdraw_order, vs);
  report.overdraw_order = reordered_overdraw < cache_overdraw;
  vs.indices = report.overdraw_order ? std::move(overdraw_order) : std::move(cache_order);

  // Vertices in the order the triangles first use them.
  std::vector<unsigned> remap(n);
  const std::size_t unique = meshopt_optimizeVertexFetchRemap(remap.data(), vs.indices.data(), vs.indices.size(), n);
  meshopt_remapIndexBuffer(vs.indices.data(), vs.indices.data(), vs.indices.size(), remap.data());
  permute(vs.positions, 3, remap, unique);
  permute(vs.normals, 3, remap, unique);
  permute(vs.balls, 1, remap, unique);
  permute(vs.source, 1, remap, unique);

  report.after = render_order_stats(vs.indices, vs.vertex_count(), vertex_bytes);
  report.after.overdraw = overdraw_of(vs.indices, vs);
}

}  // namespace ballmesh::exporters::detail
