// SPDX-License-Identifier: GPL-3.0-or-later
// The skeleton side of a skinned glTF: the rig's nodes, skins and animations carried into the
// model as the input had them, and the skin and node of the mesh.
#pragma once

#include <tiny_gltf.h>

#include <ballmesh/importers/rig.h>

#include "gltf_buffers.h"

namespace ballmesh::exporters::detail {

// Adds the rig's nodes (same indices, names and transforms; their colliders left out), its
// skins and animations (the same key times and values), a skin for the mesh (mesh 0) whose
// inverse bind matrices also undo how positions are stored (world = origin + scale · stored),
// the mesh's node (a root without a transform, as glTF wants of a skinned mesh) and the
// scene. With keep_colliders every ball becomes a KHR_implicit_shapes sphere collider on its
// node (a child node when the ball sits off its node's origin). Returns the mesh node.
int add_rig(tinygltf::Model& model, BufferBuilder& buf, const importers::Rig& rig, const double origin[3], double scale,
            bool keep_colliders);

}  // namespace ballmesh::exporters::detail
