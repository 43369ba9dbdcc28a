// SPDX-License-Identifier: GPL-3.0-or-later
// PLY and OBJ files written as a mesh arrives in pieces (ballmesh/mesh_sink.h), for meshes too
// large to hold, such as the join of a large tiled build (ballmesh::join_tiles_streaming). The
// bytes are those write_ply and write_obj write for the whole mesh. The file is written under
// a temporary name beside `path` and renamed into place by finish(); if finish() is not
// called or fails, nothing is left behind and an existing file at `path` is untouched.
//
//   exporters::MeshFileStream file("mesh.ply", exporters::MeshFileFormat::Ply);
//   Status st = join_tiles_streaming(context, "plan", file.sink());
//   if (st.ok()) st = file.finish();   else: file.status() may say why the sink stopped it
#pragma once

#include <memory>
#include <string>

#include <ballmesh/mesh_sink.h>
#include <ballmesh/status.h>

namespace ballmesh::exporters {

enum class MeshFileFormat {
  Ply,       // binary little-endian PLY, as write_ply by default
  AsciiPly,  // as write_ply with PlyOptions::binary false
  Obj,       // as write_obj
};

class MeshFileStream {
 public:
  MeshFileStream(const std::string& path, MeshFileFormat format) noexcept;
  ~MeshFileStream();
  MeshFileStream(const MeshFileStream&) = delete;
  MeshFileStream& operator=(const MeshFileStream&) = delete;

  // The sink to give the sender; valid while this object lives. Its callbacks stop the sender
  // on the first failure (a write error, counts that do not add up), kept in status().
  [[nodiscard]] MeshSink sink() noexcept;
  // Once the sender has succeeded: checks that every vertex and triangle the counts announced
  // came, flushes and renames the file into place.
  [[nodiscard]] Status finish() noexcept;
  // The first failure so far, naming the file (success when none).
  [[nodiscard]] Status status() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ballmesh::exporters
