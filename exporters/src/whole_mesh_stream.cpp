// SPDX-License-Identifier: GPL-3.0-or-later
#include "whole_mesh_stream.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "atomic_file.h"

namespace ballmesh::exporters::detail {

Status stream_whole_mesh(const std::string& path, const Mesh& mesh, MeshFileFormat format) noexcept {
  return guarded(path, [&]() -> Status {
    constexpr std::size_t kChunk = std::size_t(1) << 16;
    const std::size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
    // A mesh without per-vertex balls writes none (Mesh::no_ball) in PLY's `ball` column.
    const bool have_balls = mesh.vertex_balls.size() == 3 * nv;
    std::vector<std::uint32_t> no_balls(have_balls ? 0 : 3 * std::min(kChunk, nv), Mesh::no_ball);
    MeshFileStream file(path, format);
    const MeshSink sink = file.sink();
    if (!sink.begin(sink.user, nv, nt)) return file.status();
    for (std::size_t v = 0; v < nv; v += kChunk) {
      const std::size_t count = std::min(kChunk, nv - v);
      const std::uint32_t* balls = have_balls ? &mesh.vertex_balls[3 * v] : no_balls.data();
      if (!sink.vertices(sink.user, &mesh.positions[3 * v], balls, count)) return file.status();
    }
    for (std::size_t t = 0; t < nt; t += kChunk) {
      const std::size_t count = std::min(kChunk, nt - t);
      if (!sink.triangles(sink.user, &mesh.triangles[3 * t], nullptr, count)) return file.status();
    }
    return file.finish();
  });
}

}  // namespace ballmesh::exporters::detail
