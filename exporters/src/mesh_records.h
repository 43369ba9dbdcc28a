// SPDX-License-Identifier: GPL-3.0-or-later
// The records of the PLY and OBJ files, shared by the whole-mesh writers (ply.cpp, obj.cpp)
// and the streaming one (mesh_stream.cpp), so that both write the same bytes.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>

namespace ballmesh::exporters::detail {

inline void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);  // the shortest that reads back
  out.append(buf, std::size_t(r.ptr - buf));
}

template <typename T>
void append_bytes(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // x86-64 and aarch64 are little-endian
  out.append(bytes, sizeof(T));
}

// PLY: positions as doubles, the vertex's first ball as `uint ball`, faces as lists.
inline void append_ply_header(std::string& out, std::uint64_t vertices, std::uint64_t triangles, bool binary) {
  out += "ply\nformat ";
  out += binary ? "binary_little_endian" : "ascii";
  out += " 1.0\ncomment written by ballmesh\n";
  out += "element vertex " + std::to_string(vertices) + "\n";
  out += "property double x\nproperty double y\nproperty double z\nproperty uint ball\n";
  out += "element face " + std::to_string(triangles) + "\n";
  out += "property list uchar uint vertex_indices\nend_header\n";
}

inline void append_ply_vertex(std::string& out, const double* xyz, std::uint32_t ball, bool binary) {
  if (binary) {
    for (int k = 0; k < 3; ++k) append_bytes(out, xyz[k]);
    append_bytes(out, ball);
    return;
  }
  for (int k = 0; k < 3; ++k) {
    append_number(out, xyz[k]);
    out += ' ';
  }
  out += std::to_string(ball);
  out += '\n';
}

inline void append_ply_face(std::string& out, const std::uint32_t* corners, bool binary) {
  if (binary) {
    append_bytes(out, std::uint8_t(3));
    for (int k = 0; k < 3; ++k) append_bytes(out, corners[k]);
    return;
  }
  out += "3 " + std::to_string(corners[0]) + ' ' + std::to_string(corners[1]) + ' ' + std::to_string(corners[2]) + '\n';
}

// OBJ: `v x y z` with round-trip precision, `f a b c` 1-based.
inline void append_obj_header(std::string& out) { out += "# written by ballmesh\n"; }

inline void append_obj_vertex(std::string& out, const double* xyz) {
  out += 'v';
  for (int k = 0; k < 3; ++k) {
    out += ' ';
    append_number(out, xyz[k]);
  }
  out += '\n';
}

inline void append_obj_face(std::string& out, const std::uint32_t* corners) {
  out += 'f';
  for (int k = 0; k < 3; ++k) {
    out += ' ';
    out += std::to_string(corners[k] + 1u);
  }
  out += '\n';
}

}  // namespace ballmesh::exporters::detail
