// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/exporters/obj.h>

#include <charconv>
#include <new>

#include "atomic_file.h"

namespace ballmesh::exporters {

Status write_obj(const std::string& path, const Mesh& mesh) noexcept {
  return detail::guarded(path, [&]() -> Status {
    std::string out = "# written by ballmesh\n";
    out.reserve(mesh.positions.size() * 20 + mesh.triangles.size() * 8);
    char buf[32];
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      out += 'v';
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        const auto r = std::to_chars(buf, buf + sizeof(buf), mesh.positions[3 * v + k]);
        out.append(buf, std::size_t(r.ptr - buf));
      }
      out += '\n';
    }
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      out += 'f';
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        out += std::to_string(mesh.triangles[3 * t + k] + 1u);
      }
      out += '\n';
    }
    return detail::write_file_atomically(path, out);
  });
}

}  // namespace ballmesh::exporters
