// SPDX-License-Identifier: GPL-3.0-or-later
// write_ply and write_obj: a whole Mesh sent through a MeshFileStream in chunks, so that the
// file's bytes never sit in memory beside the mesh (385 MB for the loose 1M union's PLY).
#pragma once

#include <string>

#include <ballmesh/exporters/mesh_stream.h>
#include <ballmesh/mesh.h>

namespace ballmesh::exporters::detail {

Status stream_whole_mesh(const std::string& path, const Mesh& mesh, MeshFileFormat format) noexcept;

}  // namespace ballmesh::exporters::detail
