// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/exporters/ply.h>

#include "whole_mesh_stream.h"

namespace ballmesh::exporters {

Status write_ply(const std::string& path, const Mesh& mesh, const PlyOptions& options) noexcept {
  return detail::stream_whole_mesh(path, mesh, options.binary ? MeshFileFormat::Ply : MeshFileFormat::AsciiPly);
}

}  // namespace ballmesh::exporters
