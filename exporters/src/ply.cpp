// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/exporters/ply.h>

#include <charconv>
#include <cstring>
#include <new>

#include "atomic_file.h"

namespace ballmesh::exporters {
namespace {

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // x86-64 and aarch64 are little-endian
  out.append(bytes, sizeof(T));
}

void put_text(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, std::size_t(r.ptr - buf));
}

}  // namespace

Status write_ply(const std::string& path, const Mesh& mesh, const PlyOptions& options) noexcept {
  static_assert(sizeof(double) == 8 && sizeof(std::uint32_t) == 4, "PLY layout");
  return detail::guarded(path, [&]() -> Status {
    const std::size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
    std::string out;
    out += "ply\nformat ";
    out += options.binary ? "binary_little_endian" : "ascii";
    out += " 1.0\ncomment written by ballmesh\n";
    out += "element vertex " + std::to_string(nv) + "\n";
    out += "property double x\nproperty double y\nproperty double z\nproperty uint ball\n";
    out += "element face " + std::to_string(nt) + "\n";
    out += "property list uchar uint vertex_indices\nend_header\n";
    const bool have_balls = mesh.vertex_balls.size() == 3 * nv;
    out.reserve(out.size() + nv * 28 + nt * 13);
    for (std::size_t v = 0; v < nv; ++v) {
      const std::uint32_t ball = have_balls ? mesh.vertex_balls[3 * v] : Mesh::no_ball;
      if (options.binary) {
        for (int k = 0; k < 3; ++k) put(out, mesh.positions[3 * v + k]);
        put(out, ball);
      } else {
        for (int k = 0; k < 3; ++k) {
          put_text(out, mesh.positions[3 * v + k]);
          out += ' ';
        }
        out += std::to_string(ball);
        out += '\n';
      }
    }
    for (std::size_t t = 0; t < nt; ++t) {
      if (options.binary) {
        put(out, std::uint8_t(3));
        for (int k = 0; k < 3; ++k) put(out, mesh.triangles[3 * t + k]);
      } else {
        out += "3 " + std::to_string(mesh.triangles[3 * t]) + ' ' +
               std::to_string(mesh.triangles[3 * t + 1]) + ' ' +
               std::to_string(mesh.triangles[3 * t + 2]) + '\n';
      }
    }
    return detail::write_file_atomically(path, out);
  });
}

}  // namespace ballmesh::exporters
