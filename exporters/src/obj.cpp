// SPDX-License-Identifier: GPL-3.0-or-later
#include <ballmesh/exporters/obj.h>

#include "whole_mesh_stream.h"

namespace ballmesh::exporters {

Status write_obj(const std::string& path, const Mesh& mesh) noexcept {
  return detail::stream_whole_mesh(path, mesh, MeshFileFormat::Obj);
}

}  // namespace ballmesh::exporters
