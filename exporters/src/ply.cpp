// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/exporters/ply.h>

#include <new>

#include "atomic_file.h"
#include "mesh_records.h"

namespace ballmesh::exporters {

Status write_ply(const std::string& path, const Mesh& mesh, const PlyOptions& options) noexcept {
  static_assert(sizeof(double) == 8 && sizeof(std::uint32_t) == 4, "PLY layout");
  return detail::guarded(path, [&]() -> Status {
    const std::size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
    std::string out;
    detail::append_ply_header(out, nv, nt, options.binary);
    const bool have_balls = mesh.vertex_balls.size() == 3 * nv;
    out.reserve(out.size() + nv * 28 + nt * 13);
    for (std::size_t v = 0; v < nv; ++v)
      detail::append_ply_vertex(out, &mesh.positions[3 * v], have_balls ? mesh.vertex_balls[3 * v] : Mesh::no_ball,
                                options.binary);
    for (std::size_t t = 0; t < nt; ++t) detail::append_ply_face(out, &mesh.triangles[3 * t], options.binary);
    return detail::write_file_atomically(path, out);
  });
}

}  // namespace ballmesh::exporters
