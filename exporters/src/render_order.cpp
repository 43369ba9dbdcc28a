// SPDX-License-Identifier: GPL-3.0-or-later
#include "render_order.h"

#include <meshoptimizer.h>

#include <cstddef>
#include <vector>

namespace ballmesh::exporters::detail {
namespace {

// The cache the report quotes (the and gltfpack's figure): a FIFO of 16 vertices.
constexpr unsigned kCacheSize = 16;

double overdraw_of(const std::vector<std::uint32_t>& indices, const VertexStreams& vs) {
  return meshopt_analyzeOverdraw(indices.data(), indices.size(), vs.positions.data(), vs.vertex_count(),
                                 3 * sizeof(float)).overdraw;
}

// The overdraw pass may give up to 5% of the cache's gain for fewer shaded pixels; it is kept
// only where it draws fewer (a closed union seen from outside often gains nothing).
void optimize_overdraw(VertexStreams& vs, std::vector<std::uint32_t>& cache_order, RenderOrderReport& report) {
  std::vector<std::uint32_t> overdraw_order(cache_order.size());
  meshopt_optimizeOverdraw(overdraw_order.data(), cache_order.data(), cache_order.size(), vs.positions.data(),
                           vs.vertex_count(), 3 * sizeof(float), 1.05f);
  report.overdraw_order = overdraw_of(overdraw_order, vs) < overdraw_of(cache_order, vs);
  vs.indices = report.overdraw_order ? std::move(overdraw_order) : std::move(cache_order);
}

}  // namespace

VertexRemap first_use_remap(std::vector<std::uint32_t>& indices, std::size_t vertex_count) {
  VertexRemap r;
  r.old_to_new.resize(vertex_count);
  r.unique = meshopt_optimizeVertexFetchRemap(r.old_to_new.data(), indices.data(), indices.size(), vertex_count);
  meshopt_remapIndexBuffer(indices.data(), indices.data(), indices.size(), r.old_to_new.data());
  return r;
}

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

void optimize_render_order(VertexStreams& vs, std::size_t vertex_bytes, bool for_compression,
                           RenderOrderReport& report) {
  const std::size_t n = vs.vertex_count();
  report.before = render_order_stats(vs.indices, n, vertex_bytes);
  report.before.overdraw = vs.indices.empty() ? 0 : overdraw_of(vs.indices, vs);
  report.optimized = true;
  if (vs.indices.empty()) return;

  std::vector<std::uint32_t> cache_order(vs.indices.size());
  report.strip_order = for_compression;
  if (for_compression) {
    // meshopt's codecs store a triangle that shares an edge with the one before in a few
    // bits: the strip-like order gives up a little of the cache's gain (ACMR 0.78 against
    // 0.74 on the sample) for 0.9% smaller files than the cache order, and 1.7% than the
    // overdraw order, whose jumps the codecs pay for (measured on ubiquitin, README).
    meshopt_optimizeVertexCacheStrip(cache_order.data(), vs.indices.data(), vs.indices.size(), n);
    vs.indices = std::move(cache_order);
  } else {
    meshopt_optimizeVertexCache(cache_order.data(), vs.indices.data(), vs.indices.size(), n);
    optimize_overdraw(vs, cache_order, report);
  }

  // Vertices in the order the triangles first use them.
  const VertexRemap remap = first_use_remap(vs.indices, n);
  remap.apply(vs.positions, 3);
  remap.apply(vs.normals, 3);
  remap.apply(vs.balls, 1);
  remap.apply(vs.source, 1);

  report.after = render_order_stats(vs.indices, vs.vertex_count(), vertex_bytes);
  report.after.overdraw = overdraw_of(vs.indices, vs);
}

}  // namespace ballmesh::exporters::detail
