// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/exporters/obj.h>

#include <new>

#include "atomic_file.h"
#include "mesh_records.h"

namespace ballmesh::exporters {

Status write_obj(const std::string& path, const Mesh& mesh) noexcept {
  return detail::guarded(path, [&]() -> Status {
    std::string out;
    detail::append_obj_header(out);
    out.reserve(mesh.positions.size() * 20 + mesh.triangles.size() * 8);
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) detail::append_obj_vertex(out, &mesh.positions[3 * v]);
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) detail::append_obj_face(out, &mesh.triangles[3 * t]);
    return detail::write_file_atomically(path, out);
  });
}

}  // namespace ballmesh::exporters
